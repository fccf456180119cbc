"""GEBT, one speed on the paper blade (2 cubic elements, Coriolis on, from rest at ω0): the closed-form
operators with their point derivatives compiled (the default, models/beams/gebt_points.c), the same closed
forms in numpy (`GEBT.compiled = False`) and the jets (differentiation = "jets", the oracle of both),
interleaved in one process.

Each round times, for each path in turn, with the process's CPU time (the machine is shared) and one
BLAS thread: the whole speed (rotblade.study.SpeedSolver.solve from rest), the equilibrium alone (from
rest) and the operators alone (K, G, M at that state).  Each ratio to the compiled path is taken within a
round, then the median over rounds: the figure to quote on a loaded machine.  Writes docs/results/gebt_speed.md.

    python bench/gebt_speed.py [--rounds 15]
"""
import argparse
import os
import sys
import time
from pathlib import Path

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import numpy as np  # noqa: E402

from machine import busy_since_boot, conditions, others_share  # noqa: E402
from peers import NMODES, OMEGA0  # noqa: E402
from rotblade.examples import paper_model  # noqa: E402
from rotblade.study import SpeedSolver  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PATHS = ("jets", "numpy", "compiled")


def use(m, how):
    """The model on path `how`: the jets, the numpy closed forms, or the compiled ones."""
    m.differentiation = "jets" if how == "jets" else "closed"
    m.compiled = how == "compiled"


def cpu(f, repeats=3):
    """Median CPU seconds of f() over `repeats` calls."""
    out = []
    for _ in range(repeats):
        t = time.process_time()
        f()
        out.append(time.process_time() - t)
    return float(np.median(out))


def measure(rounds, elements=2, degree=3):
    m = paper_model("gebt", resolution=elements, degree=degree)
    s = SpeedSolver(m, NMODES)
    freqs = {}

    def speed():
        m.reset()
        return s.solve(OMEGA0, None)

    def equilibrium():
        m.reset()
        s.equilibrium(OMEGA0, None)

    def operators():
        m._kept_tangent = None                              # K recomputed (in a speed the last F's is reused)
        m.operators(OMEGA0)

    for how in PATHS:                                       # warm all, and keep their frequencies
        use(m, how)
        freqs[how] = np.array([md.frequency_hz for md in speed().modes])
    rows = {how: {"speed": [], "equilibrium": [], "operators": []} for how in PATHS}
    for _ in range(rounds):
        for how in PATHS:
            use(m, how)
            rows[how]["speed"].append(cpu(speed))
            rows[how]["equilibrium"].append(cpu(equilibrium))
            rows[how]["operators"].append(cpu(operators))
    s.close()
    gap = {how: float(np.max(np.abs(freqs[how] / freqs["jets"] - 1.0))) for how in ("numpy", "compiled")}
    return m, rows, gap


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=15)
    args = ap.parse_args()
    load0, mark = os.getloadavg()[0], busy_since_boot()
    m, rows, gap = measure(args.rounds)
    cond = conditions(load0, os.getloadavg()[0], others_share(mark))
    med = {h: {k: 1e3 * float(np.median(v)) for k, v in r.items()} for h, r in rows.items()}

    def ratio(old, k):
        r = np.array(rows[old][k]) / np.array(rows["compiled"][k])
        return f"**{np.median(r):.2f}** ({np.min(r):.2f}–{np.max(r):.2f})"
    lines = [
        "GEBT, paper blade, one speed at ω0 from rest, 2 cubic elements (36 DOFs), Coriolis on: the "
        "closed-form operators with compiled point derivatives (default, models/beams/gebt_points.c), the same "
        "closed forms in numpy (`GEBT.compiled = False`) and the jets (`differentiation = \"jets\"`, the oracle), "
        "same process, interleaved.", "",
        f"Conditions: {cond}  One BLAS thread; process CPU time; {args.rounds} rounds, each part the median of 3 "
        "calls.", "",
        "| CPU ms (median of rounds) | jets | numpy closed forms | compiled (default) | jets / compiled, same "
        "round: median (min–max) | numpy / compiled |",
        "|---|---|---|---|---|---|",
    ]
    names = {"speed": "whole speed (SpeedSolver.solve)", "equilibrium": "equilibrium from rest (Newton)",
             "operators": "operators K, G, M at the state (K recomputed)"}
    for k in ("speed", "equilibrium", "operators"):
        lines.append(f"| {names[k]} | {med['jets'][k]:.2f} | {med['numpy'][k]:.2f} | {med['compiled'][k]:.2f} | "
                     f"{ratio('jets', k)} | {ratio('numpy', k)} |")
    rest = med["compiled"]["speed"] - med["compiled"]["equilibrium"] - med["compiled"]["operators"]
    lines += ["", f"The rest of the compiled path's speed, ≈ {rest:.2f} ms (whole − equilibrium − operators), is the "
              "strain probe, the eigen solve (solvers/) and the labels (models/labels.py): what a speed needs beyond "
              "GEBT's operators.",
              "", f"Frequencies at ω0 against the jets': numpy closed forms {gap['numpy']:.1e}, compiled "
              f"{gap['compiled']:.1e} relative at most (tests/test_gebt_oracle.py holds every operator to 1e-12).  "
              "The closed paths keep the element Hessians computed with each residual for the tangent at the same "
              "state (Newton's J follows its F; the operators' K follows the last F): in a speed the tangents cost "
              "nothing beyond their residuals, so the split puts them in the equilibrium; the operators row "
              "recomputes K.  Written by `bench/gebt_speed.py`.", ""]
    out = ROOT / "docs" / "results" / "gebt_speed.md"
    out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
