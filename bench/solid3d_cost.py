"""What accuracy costs in time for the 3D solid (paper blade, ν = 0.3, at 0 and ω0).

For each (resolution, degree): DOFs, time of the equilibrium at ω0, of the operators,
of the modes (PEP + Rayleigh refinement + backward errors), peak memory, the error
of first flap, second flap and first lag against the finest case, and the ratio
(equilibrium + operators + modes at one speed) / (one EPS GHEP shift-and-invert solve
for 6 modes on the same K and M), measured in the same process.

    python bench/solid3d_cost.py [--out docs/results]      # all cases, one subprocess each
    python bench/solid3d_cost.py --one NX NY NZ DEGREE       # one case, JSON on stdout

Writes solid3d_cost.csv, solid3d_cost.md and solid3d_cost.png.
"""
import argparse
import csv
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

OMEGA0 = 27.02
CASES = [((20, 4, 1), 2), ((40, 4, 1), 2), ((80, 4, 1), 2), ((160, 4, 1), 2), ((40, 4, 1), 3), ((80, 8, 2), 3)]
#: errors are against the finest case of bench/solid3d_convergence.py (Q3 160x8x2, ν = 0.3: 252 525
#: DOFs, 6 min and 15 GB here), read from its results rather than recomputed
FINEST = ((160, 8, 2), 3)


def paper(effects=None):
    from rotblade.examples import paper_scene
    return paper_scene(effects=effects or {}, rotation={"speed_fractions": [0.0, 1.0]})


def measure(res, degree, repeats=3):
    from mpi4py import MPI
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import parse
    from rotblade.solvers.eigen import solve_modes
    from rotblade.solvers.equilibrium import EquilibriumSolver
    from rotblade.examples import flap_lag
    from rotblade.study import label_modes

    sc = parse(paper())
    comm = MPI.COMM_WORLD
    m = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=degree, resolution=res, comm=comm)
    for name in ("residual", "tangent", "mass", "gyroscopic"):
        m.form(name)                 # JIT compilation is not what this bench measures
    freqs, best = {}, {}

    def modes_at(omega, eq):
        t0 = time.perf_counter()
        if omega:
            eq.solve(omega)
        else:
            m.reset()
        t1 = time.perf_counter()
        K, G, M = m.operators(omega)
        t2 = time.perf_counter()
        ms = solve_modes(K, M, G, nmodes=6, stiffness_quadratic=m.stiffness_quadratic, options=m.eigen_options)
        t3 = time.perf_counter()
        return (t1 - t0, t2 - t1, t3 - t2), flap_lag(label_modes(m, ms.modes)), (K, M)

    for rep in range(repeats):           # best of `repeats`: the machine's noise is not the code's cost
        for omega in (0.0, OMEGA0):
            m.reset()
            eq = EquilibriumSolver(m)    # a new one: from rest, with no factorisation kept from before
            (te, to, tm), f, (K, M) = modes_at(omega, eq)
            eq.destroy()
            freqs[omega] = f
            if omega:
                t0 = time.perf_counter()
                solve_modes(K, M, None, nmodes=6, refine=False, options=m.eigen_options)   # MUMPS LDLᵀ, as the model
                tref = time.perf_counter() - t0
                cur = {"equilibrium": te, "operators": to, "modes": tm, "eps_reference": tref}
                best = {k: min(v, best.get(k, v)) for k, v in cur.items()}
    total = best["equilibrium"] + best["operators"] + best["modes"]
    return {"resolution": list(res), "degree": degree, "ndofs": m.ndofs, **best,
            "ratio": total / best["eps_reference"],
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "f0": freqs[0.0], "f1": freqs[OMEGA0]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--one", nargs=4, type=int)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "docs" / "results"))
    a = ap.parse_args()
    if a.one:
        print(json.dumps(measure(tuple(a.one[:3]), a.one[3])))
        return
    rows = []
    for res, deg in CASES:
        r = subprocess.run([sys.executable, __file__, "--one", *map(str, res), str(deg)],
                           capture_output=True, text=True, check=True)
        rows.append(json.loads(r.stdout.strip().splitlines()[-1]))
        print(rows[-1], flush=True)
    conv = json.loads((Path(a.out) / "solid3d_convergence.json").read_text())["0.3"]["rows"]
    fine = next(r for r in conv if (tuple(r["resolution"]), r["degree"]) == FINEST)["f"]
    fine = {"f0": fine[:3], "f1": fine[3:]}
    names = ["flap1", "flap2", "lag1"]
    for r in rows:
        for when, key in (("0", "f0"), ("w0", "f1")):
            for i, n in enumerate(names):
                r[f"err_{n}_{when}"] = abs(r[key][i] / fine[key][i] - 1)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    cols = ["resolution", "degree", "ndofs", "equilibrium", "operators", "modes", "eps_reference", "ratio",
            "peak_rss_mb"] + [f"err_{n}_{w}" for w in ("0", "w0") for n in names]
    with open(out / "solid3d_cost.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow(["x".join(map(str, r["resolution"])) if c == "resolution" else r[c] for c in cols])
    machine = f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}"
    lines = [f"Paper blade (ν = 0.3) at ω0 = {OMEGA0} rad/s; machine: {machine}; best of 3; errors against "
             f"Q{FINEST[1]} {'x'.join(map(str, FINEST[0]))}.", "",
             "| mesh | Q | DOFs | equilibrium [s] | operators [s] | modes [s] | EPS ref. [s] | ratio | peak RSS [MiB] "
             "| max err at 0 | max err at ω0 |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        e0 = max(r[f"err_{n}_0"] for n in names)
        e1 = max(r[f"err_{n}_w0"] for n in names)
        lines.append(f"| {'x'.join(map(str, r['resolution']))} | {r['degree']} | {r['ndofs']} | "
                     f"{r['equilibrium']:.3f} | {r['operators']:.3f} | {r['modes']:.3f} | {r['eps_reference']:.3f} | "
                     f"{r['ratio']:.2f} | {r['peak_rss_mb']:.0f} | {e0:.2e} | {e1:.2e} |")
    (out / "solid3d_cost.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    for deg in sorted({r["degree"] for r in rows}):
        rs = [r for r in rows if r["degree"] == deg]
        ax.loglog([r["equilibrium"] + r["operators"] + r["modes"] for r in rs],
                  [max(r[f"err_{n}_w0"] for n in names) for r in rs], "o-", label=f"Q{deg}")
    ax.set_xlabel("equilibrium + modes at ω0 [s]")
    ax.set_ylabel("max rel. error, flap 1/2, lag 1 at ω0")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "solid3d_cost.png", dpi=120)


if __name__ == "__main__":
    main()
