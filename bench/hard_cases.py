"""The hard cases of rotblade/hard_cases.py for every model that can represent them, as the table of
docs/hard-cases.md.

    python bench/hard_cases.py [--out docs/results]     -> hard_cases.md, hard_cases.json
"""
import argparse
import json
import os
from pathlib import Path

from machine import busy_since_boot, conditions, others_share          # bench/machine.py

HERE = Path(__file__).resolve().parent


def main():
    from rotblade import hard_cases as hc
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    out = Path(ap.parse_args().out)
    plate = {"name": "plate", "type": "plate", "degree": 2, "resolution": [80, 4]}
    ancf80 = [dict(m, resolution=80) for m in hc.BEAMS[1:]]
    load0, mark = os.getloadavg()[0], busy_since_boot()
    rows = []
    rows += hc.omega_to_zero(hc.ALL + [plate])
    rows += hc.spinning_cable(hc.ALL + [plate])
    rows += hc.spinning_cable([dict(hc.SOLID, resolution=[80, 4, 1]), hc.BEAMS[0], plate] + ancf80,
                              fractions=(1.0,), thin=20)
    rows += hc.axial_stretch(5.0)
    rows += hc.thin([dict(hc.SOLID, degree=3), hc.BEAMS[0], hc.BEAMS[2], plate])
    rows += hc.thin([dict(hc.SOLID, degree=1, name="solid3d_Q1"), dict(hc.SOLID, name="solid3d_Q2")], factors=(1, 4))
    rows += hc.spinning_cable(ancf80, fractions=(1.0, 2.0, 3.0, 4.0, 5.0))
    rows += hc.incompressible()
    rows += hc.square_section()
    rows += hc.units_and_scale(hc.ALL + [plate])
    rows += hc.frame(hc.ALL + [plate])
    rows += hc.own_axis()
    out.mkdir(parents=True, exist_ok=True)
    (out / "hard_cases.json").write_text(json.dumps(rows, indent=1, default=str))
    fmt = lambda e: "—" if e is None else f"{e:.1e}"
    lines = [f"Conditions: {conditions(load0, os.getloadavg()[0], others_share(mark))}  `error`: deviation from the reference "
             "(relative); time: the wall seconds of the case's study per model (set-ups included).", "",
             "| case | model | result | error | reference | time [s] |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['model']} | {r['result']} | {fmt(r['error'])} | {r['reference']} | "
                     f"{r['seconds']:.2f} |")
    (out / "hard_cases.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
