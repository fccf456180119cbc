"""Write the paper blade of scenes/maqueda2007.toml as a BModes .bmi + section file and as a
BeamDyn blade file (scenes/maqueda2007_blade/), the uniform-blade files of the readers' round trip:
read back, each gives rectangle(w, h, ρ, E, ν) of models/sections.py to rounding
(tests/test_readers.py).

    .venv/bin/python scripts/write_blade_files.py
"""
import math
from pathlib import Path
import tomllib

from rotblade.models.sections import RectangularSection, rectangle
from rotblade.readers import beamdyn, bmodes

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "scenes" / "maqueda2007_blade"


def main():
    scene = tomllib.loads((ROOT / "scenes" / "maqueda2007.toml").read_text())
    b, m, r = scene["blade"], scene["material"], scene["rotation"]
    s = RectangularSection(b["width"], b["thickness"], m["density"], m["youngs_modulus"], m["poisson_ratio"])
    OUT.mkdir(exist_ok=True)
    title = (f"Maqueda, Bauchau & Shabana (2007) Table 1 blade: L = {b['length']} m, w = {b['width']} m, "
             f"h = {b['thickness']} m, rho = {m['density']}, E = {m['youngs_modulus']}, nu = {m['poisson_ratio']}")
    columns = bmodes.rectangle_columns(s)
    bmodes.write(OUT / "maqueda2007.bmi", columns, radius=b["length"], hub_rad=0.0,
                 rot_rpm=r["reference_speed"] * 60.0 / (2.0 * math.pi), title=title)
    beamdyn.write(OUT / "maqueda2007_BeamDyn_Blade.dat",
                  rectangle(b["width"], b["thickness"], m["density"], m["youngs_modulus"], m["poisson_ratio"]),
                  title=title)


if __name__ == "__main__":
    main()
