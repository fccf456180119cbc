"""Mesh convergence of the 3D solid on the paper blade: first flap, second flap, first lag at 0 and ω0.

Sequence: Lagrange Q2 with 20, 40, 80, 160 elements along the span (section 4 x 1);
a section check (80 x 8 x 2); finest: Q3 160 x 8 x 2.  The rate p of e(h) ≈ C h^p is fitted
on the Q2 sequence against the finest (np.polyfit of log e on log h).  ν = 0.3 (the paper's
material; a clamped root with Poisson contraction has a corner singularity, hence a low
rate) and ν = 0 (smooth; the rate of Q2 bending).

    python bench/solid3d_convergence.py [--out docs/results]
"""
import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

SEQUENCE = [((20, 4, 1), 2), ((40, 4, 1), 2), ((80, 4, 1), 2), ((160, 4, 1), 2)]
SECTION = ((80, 8, 2), 2)
FINEST = ((160, 8, 2), 3)
DEFAULT = ((80, 4, 1), 2)
NAMES = ["flap1_0", "flap2_0", "lag1_0", "flap1_w0", "flap2_w0", "lag1_w0"]


def frequencies(res, degree, poisson):
    from rotblade.examples import flap_lag, paper_scene, run_study
    t0 = time.perf_counter()
    st = run_study(paper_scene(effects={"poisson": poisson}, rotation={"speed_fractions": [0.0, 1.0]},
                               model=[{"name": "s", "type": "solid3d", "degree": degree,
                                       "resolution": list(res)}], output={"modes": 4}))
    assert not st.failures, st.failures
    f = [x for s in st.runs[0].speeds for x in flap_lag(s.modes)]
    return {"resolution": list(res), "degree": degree, "ndofs": st.runs[0].ndofs,
            "seconds": time.perf_counter() - t0, "f": f}


def study(poisson):
    rows = []
    for r, d in SEQUENCE + [SECTION, FINEST]:
        rows.append(frequencies(r, d, poisson))
        print(json.dumps({"nu": 0.3 if poisson else 0.0, **rows[-1]}), flush=True)
    fine = rows[-1]["f"]
    for r in rows:
        r["err"] = [abs(a / b - 1) for a, b in zip(r["f"], fine)]
    h = np.array([1.0 / r["resolution"][0] for r in rows[:len(SEQUENCE)]])
    rates = []
    for j in range(len(NAMES)):
        e = np.array([r["err"][j] for r in rows[:len(SEQUENCE)]])
        rates.append(float(np.polyfit(np.log(h), np.log(e), 1)[0]))
    return {"rows": rows, "rates": rates}


def markdown(res, nu):
    lines = [f"ν = {nu}: errors against Q{FINEST[1]} {'x'.join(map(str, FINEST[0]))}; fitted rate on the Q2 "
             "span sequence (error ∝ h^p).", "",
             "| mesh | Q | DOFs | time [s] | " + " | ".join(NAMES) + " |", "|---" * (4 + len(NAMES)) + "|"]
    for r in res["rows"]:
        tag = " (default)" if (tuple(r["resolution"]), r["degree"]) == DEFAULT else ""
        lines.append(f"| {'x'.join(map(str, r['resolution']))}{tag} | {r['degree']} | {r['ndofs']} | "
                     f"{r['seconds']:.1f} | " + " | ".join(f"{e:.1e}" for e in r["err"]) + " |")
    lines.append("| fitted rate p | | | | " + " | ".join(f"{p:.2f}" for p in res["rates"]) + " |")
    fine = res["rows"][-1]
    lines.append("| finest [rad/s] | | | | " + " | ".join(f"{x:.4f}" for x in fine["f"]) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    out = Path(ap.parse_args().out)
    from machine import busy_since_boot, conditions as measured, others_share     # bench/machine.py
    load0, mark = os.getloadavg()[0], busy_since_boot()
    results = {nu: study(nu > 0) for nu in (0.3, 0.0)}
    conditions = (measured(load0, os.getloadavg()[0], others_share(mark)) + "  Time: the study of the two speeds "
                  "(0 and ω0) in this process, the model's set-up included (the first case also loads the JIT cache)")
    out.mkdir(parents=True, exist_ok=True)
    (out / "solid3d_convergence.json").write_text(json.dumps({"conditions": conditions,
                                                              **{str(k): v for k, v in results.items()}}, indent=1))
    md = f"Conditions: {conditions}.\n\n" + "\n\n".join(markdown(results[nu], nu) for nu in (0.3, 0.0))
    (out / "solid3d_convergence.md").write_text(md + "\n")
    print(md)


if __name__ == "__main__":
    main()
