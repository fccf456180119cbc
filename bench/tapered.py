"""Profiled blades and tip masses (issue 12): the 3D solid, the director plate, GEBT and the ANCF types against the
published tables and the 1D references of rotblade.published, at two or three meshes (the convergence).

Blade of rotblade.published.scene: L = 1, h₀ = 0.01, b₀ = 0.03, ν = 0, ρA₀L⁴/(EI₀) = 1 (frequencies
are the tables' ω̄).  Solid and plate Q2, resolution along the span × width (× thickness); GEBT
Lagrange degree 3, resolution the elements along the span; the ANCF types 16 and 32 elements.  A
model refusing a blade (the ANCF types a twist, as their registry flags say) gets no
row; the refusals are listed under the table.  About 4 minutes on 2 cores.

    python bench/tapered.py [--out docs/results]   -> tapered.md
"""
import argparse
import os
import platform
from pathlib import Path

import numpy as np
from mpi4py import MPI

from rotblade import published
from rotblade.models.labels import Family
from rotblade.registry import build
from rotblade.scene import SceneError, parse
from rotblade.study import modes_at

HERE = Path(__file__).resolve().parent
H, RHO_A_L = 0.01, 3e-4


def _modes(model, resolution, nmodes, **kw):
    degree = 3 if model == "gebt" else 2
    raw = published.scene(model=model, resolution=resolution, degree=degree, modes=nmodes, **kw)
    if model.startswith("ancf"):                   # the ANCF types take no degree (cubic Hermite elements)
        del raw["model"][0]["degree"]
    sc = parse(raw)
    return modes_at(build(sc.models[0], sc, MPI.COMM_WORLD), sc.rotation.speeds[0], nmodes)


def _family(modes, family, n):
    return [m.frequency_rad_s for m in modes if m.label == family][:n]


CASES = [
    # (case, reference's source, scene keys, reference values, which modes: "flap" or "all", count)
    ("stationary, c_h = 0.6, c_b = 0.4", "Özgümüş & Kaya (2006), IJMME 2015 Table 1",
     dict(c_h=0.6, c_b=0.4), published.ozgumus_kaya(0.6, 0.4), "flap", 3),
    ("stationary, c_h = 0.8, c_b = 0.8", "Özgümüş & Kaya (2006), IJMME 2015 Table 1",
     dict(c_h=0.8, c_b=0.8), published.ozgumus_kaya(0.8, 0.8), "flap", 3),
    ("rotating uniform, α = 12, δ = 0", "Hodges & Rutkowski (1981)",
     dict(alpha=12.0), published.ROTATING_UNIFORM_ALPHA12[:2], "flap", 2),
    ("rotating uniform, α = 4, δ = 0", "Hamza-Cherif & Houmat (2004), Table 2",
     dict(alpha=4.0), (published.HAMZA_CHERIF_HOUMAT_2004[4.0],), "flap", 1),
    ("rotating uniform, α = 10, δ = 0", "Hamza-Cherif & Houmat (2004), Table 2",
     dict(alpha=10.0), (published.HAMZA_CHERIF_HOUMAT_2004[10.0],), "flap", 1),
    ("rotating uniform, α = 6, δ = 1", "1D Euler–Bernoulli reference",
     dict(alpha=6.0, delta=1.0), published.euler_bernoulli(alpha=6.0, delta=1.0), "flap", 3),
    ("rotating, α = 6, δ = 1, c_h = 0.6, c_b = 0.4", "1D Euler–Bernoulli reference",
     dict(alpha=6.0, delta=1.0, c_h=0.6, c_b=0.4), published.euler_bernoulli(0.4, 0.6, alpha=6.0, delta=1.0), "flap", 3),
    ("pretwisted 0 → 90°, b/h = 3", "1D coupled flap–lag reference",
     dict(twist_deg=90.0), published.euler_bernoulli(aspect=3.0, twist=np.pi / 2, modes=4), "all", 4),
    ("pretwisted 0 → 45°, α = 6, δ = 0.5", "1D coupled flap–lag reference",
     dict(twist_deg=45.0, alpha=6.0, delta=0.5),
     published.euler_bernoulli(aspect=3.0, twist=np.pi / 4, alpha=6.0, delta=0.5, modes=5), "all", 5),
    ("untwisted, b/h = 3 (flap and lag)", "1D reference",
     dict(), published.euler_bernoulli(aspect=3.0, modes=5), "all", 5),
    ("untwisted, b/h = 1.5 (flap and lag)", "1D reference",
     dict(aspect=1.5), published.euler_bernoulli(aspect=1.5, modes=5), "all", 5),
    ("tip mass μ = 1, at rest", "frequency equation (flap 1); 1D with J = m h²/12",
     dict(tip_mass={"mass": RHO_A_L}),
     (published.tip_mass_frequencies(1.0)[0], published.euler_bernoulli(tip_mass=1.0, tip_rotary=H**2 / 12)[1]), "flap", 2),
    ("tip mass μ = 10, at rest", "frequency equation (flap 1); 1D with J = m h²/12",
     dict(tip_mass={"mass": 10 * RHO_A_L}),
     (published.tip_mass_frequencies(10.0)[0], published.euler_bernoulli(tip_mass=10.0, tip_rotary=10 * H**2 / 12)[1]), "flap", 2),
    ("tip mass μ = 1, α = 6, δ = 0.5", "1D reference",
     dict(tip_mass={"mass": RHO_A_L}, alpha=6.0, delta=0.5),
     published.euler_bernoulli(alpha=6.0, delta=0.5, tip_mass=1.0, tip_rotary=H**2 / 12)[:2], "flap", 2),
]
MESHES = {"solid3d": ((40, 2, 1), (80, 2, 1)), "plate": ((40, 2), (80, 2)), "gebt": (8, 16),
          **{t: (16, 32) for t in ("ancf_elastic_line", "ancf_elastic_line_hr", "ancf_continuum", "ancf_plate")}}


def rows(refused=None):
    """The table's rows; `refused` (a dict) collects {(model, the refusal): [cases]}."""
    out = []
    for case, source, keys, ref, which, n in CASES:
        for model, meshes in MESHES.items():
            if model == "solid3d" and "twist_deg" in keys:
                meshes = meshes + ((160, 2, 1),)
            for res in meshes:
                try:
                    modes = _modes(model, res, max(n + 2, 4), **keys)
                except SceneError as e:                     # a model that cannot take this blade yet
                    if refused is not None:
                        refused.setdefault((model, str(e)), []).append(case)
                    break
                got = [m.frequency_rad_s for m in modes][:n] if which == "all" else _family(modes, Family.FLAP, n)
                mesh = "x".join(map(str, res)) if isinstance(res, tuple) else f"{res} el."
                out.append((case, source, model, mesh, got, ref[:n]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    out = Path(ap.parse_args(argv).out)
    lines = [f"Solid and plate Q2, GEBT degree 3, ANCF (cubic Hermite, clamped root), ν = 0; each cell computed / reference, then the difference "
             f"in %. Machine: {platform.machine()}, {os.cpu_count()} cores. From `bench/tapered.py`.", "",
             "| case | reference | model | mesh | modes: computed / reference (diff %) |", "|---|---|---|---|---|"]
    refused = {}
    for case, source, model, res, got, ref in rows(refused):
        cells = "; ".join(f"{g:.5f} / {r:.5f} ({100 * (g / r - 1):+.3f})" for g, r in zip(got, ref))
        lines.append(f"| {case} | {source} | {model} | {res} | {cells} |")
    if refused:
        lines += ["", "Refused (no row):", ""]
        lines += [f"- {model}, {len(cases)} cases ({'; '.join(cases)}): `{msg}`" for (model, msg), cases in refused.items()]
    out.mkdir(parents=True, exist_ok=True)
    (out / "tapered.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
