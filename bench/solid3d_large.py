"""The solid on growing meshes, one speed: the direct path (MUMPS) against the AMG path (issue 13).

One speed at ω0 from rest — the nonlinear equilibrium, then the modes — without Coriolis, so the
eigenproblem is the EPS (generalised Hermitian, shift-and-invert about 0, 6 modes): the PEP's TOAR
would add ~40 % more solves on either path.  Each case runs in its own process (`--one`), which
reports the wall time, the CPU time and the peak resident memory (resource.getrusage maxrss), each
summed over its MPI ranks, and the frequencies; a case past its wall-time bound is recorded as such.
The mpirun -n 1 / -n 2 speed-up is measured on one mid-size mesh per path.

    python bench/solid3d_large.py [--out docs/results] [--bound 600]
    python bench/solid3d_large.py --one NX NY NZ SOLVER     # one case, JSON on stdout (any mpirun -n)
    python bench/solid3d_large.py --merge FILE ...           # --one outputs into the page's rows

A `--merge`d row keeps the conditions it was measured in (FILE's second line, if any, is a JSON object
{"conditions": ...}); it replaces the row of the same mesh, solver and ranks.

Writes solid3d_large.json and solid3d_large.md.
"""
import os

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_k] = "1"

import argparse                                                      # noqa: E402
import json                                                          # noqa: E402
import resource                                                      # noqa: E402
import shutil                                                        # noqa: E402
import subprocess                                                    # noqa: E402
import sys                                                           # noqa: E402
import time                                                          # noqa: E402
from pathlib import Path                                             # noqa: E402

OMEGA0 = 27.02
DEGREE = 2
#: (resolution, solvers): MUMPS where it fits this shared 24 GB machine, AMG from the demo's mesh up
CASES = [((20, 2, 1), ("direct",)), ((40, 2, 1), ("direct",)), ((80, 4, 1), ("direct",)),
         ((160, 8, 1), ("direct",)), ((160, 8, 2), ("direct",)), ((240, 12, 2), ("direct",)),
         ((320, 16, 2), ("direct",)), ((20, 2, 1), ("amg",)), ((40, 2, 1), ("amg",)), ((80, 4, 1), ("amg",))]
#: the -n 1 / -n 2 comparison
SPEEDUP = [((160, 8, 2), "direct"), ((20, 2, 1), "amg")]


def peak_gb(row):
    """A row's peak memory in GB of 10⁹ bytes, the issue's unit (its maxrss_gb is getrusage's KiB / 1024², GiB)."""
    return row["maxrss_gb"] * 1024 ** 3 / 1e9


def meets_million_target(row):
    """Issue 13's largest-solid target: at least 1 000 000 DOFs at one speed in ≤ 10 min and ≤ 16 GB."""
    return row["ndofs"] >= 1_000_000 and row["wall"] <= 600 and peak_gb(row) <= 16


def ndofs(res, degree=DEGREE):
    nx, ny, nz = res
    return 3 * (degree * nx + 1) * (degree * ny + 1) * (degree * nz + 1)


def one(res, solver):
    from mpi4py import MPI
    from rotblade.examples import paper_scene
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import parse
    from rotblade.study import SpeedSolver
    comm = MPI.COMM_WORLD
    sc = parse(paper_scene(effects={"coriolis": False}, rotation={"speed_fractions": [0.0, 1.0]}))
    c0, t0 = time.process_time(), time.perf_counter()
    m = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=DEGREE, resolution=res, comm=comm,
                linear_solver=solver)
    s = SpeedSolver(m, 6)
    t1 = time.perf_counter()
    r = s.solve(OMEGA0, None)
    wall = time.perf_counter() - t0
    s.close()
    cpu = comm.allreduce(time.process_time() - c0, op=MPI.SUM)
    rss = comm.allreduce(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, op=MPI.SUM)   # KiB on Linux
    return {"resolution": list(res), "solver": solver, "ndofs": m.ndofs, "ranks": comm.size, "ok": True,
            "wall": wall, "setup_wall": t1 - t0, "cpu": cpu, "maxrss_gb": rss / 1024 ** 2,
            "seconds": r.seconds, "newton": r.equilibrium["iterations"],
            "frequencies": [x.frequency_rad_s for x in r.modes],
            "backward_error": max(x.backward_error for x in r.modes)}


def run(res, solver, bound, ranks=1):
    from rotblade.examples import mpi_env
    cmd = [sys.executable, str(Path(__file__).resolve()), "--one", *map(str, res), solver]
    if ranks > 1:
        cmd = [shutil.which("mpirun"), "-n", str(ranks)] + cmd
    t0 = time.perf_counter()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=bound, env=mpi_env())
    except subprocess.TimeoutExpired:
        return {"resolution": list(res), "solver": solver, "ndofs": ndofs(res), "ranks": ranks, "ok": False,
                "why": f"past {bound:.0f} s wall", "wall": time.perf_counter() - t0}
    if r.returncode != 0:
        return {"resolution": list(res), "solver": solver, "ndofs": ndofs(res), "ranks": ranks, "ok": False,
                "why": f"exit {r.returncode}: {r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ''}"}
    return json.loads(r.stdout.strip().splitlines()[-1])


def fits(rows, target=1_000_000):
    """Per solver, power laws CPU ∝ N^a and memory ∝ N^b fitted to the serial runs that finished (the three
    largest), and what they project for `target` DOFs: a projection, not a measurement."""
    import numpy as np
    out = {}
    for solver in sorted({r["solver"] for r in rows}):
        ok = sorted((r for r in rows if r["solver"] == solver and r.get("ok") and r["ranks"] == 1),
                    key=lambda r: r["ndofs"])[-3:]
        if len(ok) < 2:
            continue
        n = np.log([r["ndofs"] for r in ok])
        a, ca = np.polyfit(n, np.log([r["cpu"] for r in ok]), 1)
        b, cb = np.polyfit(n, np.log([r["maxrss_gb"] for r in ok]), 1)
        out[solver] = {"sizes": [r["ndofs"] for r in ok], "cpu_exponent": float(a), "memory_exponent": float(b),
                       "cpu_at_target": float(np.exp(ca) * target ** a),
                       "memory_gb_at_target": float(np.exp(cb) * target ** b), "target": target,
                       "cpu_at_target_linear": ok[-1]["cpu"] / ok[-1]["ndofs"] * target}
    return out


def load_verdict(doc):
    """The verdict, quiet or loaded, of a run whose conditions do not say it: bench/machine.py's `conditions`
    sentence does (the runs since it is used here); an older run's is judged by the 1-minute loads it records."""
    import re
    from machine import quiet
    m = re.search(r"1-min load ([0-9.]+) before, ([0-9.]+) after", doc["conditions"])
    if "**quiet**" in doc["conditions"] or "**loaded**" in doc["conditions"] or not m:
        return ""
    return ("  **Quiet machine.**" if quiet(float(m[1]), float(m[2])) else
            "  **Loaded machine** (other jobs shared the 2 cores): absolute times are upper bounds.")


def page(doc):
    rows = doc["rows"]
    direct = {tuple(r["resolution"]): r for r in rows if r["solver"] == "direct" and r.get("ok") and r["ranks"] == 1}
    lines = ["# The solid on large meshes: MUMPS against CG + GAMG", "",
             f"Conditions: {doc['conditions'].rstrip('.')}.  `bench/solid3d_large.py`: the paper's blade, Q{DEGREE} hexahedra, "
             "one speed at ω0 from rest (nonlinear equilibrium), Coriolis off (EPS GHEP, shift-and-invert about 0, "
             "6 modes), each case in a process of its own; time and memory summed over the ranks "
             "(getrusage maxrss); one BLAS thread." + load_verdict(doc), "",
             "| mesh | DOFs | solver | ranks | wall [s] | CPU [s] | peak memory [GiB] | CPU µs / DOF | memory KiB / DOF | "
             "Newton it. | flap 1 [rad/s] | vs MUMPS |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        mesh = "×".join(map(str, r["resolution"]))
        if not r.get("ok"):
            lines.append(f"| {mesh} | {r['ndofs']:,} | {r['solver']} | {r['ranks']} | — | — | — | — | — | — | — | "
                         f"not finished: {r['why']} |")
            continue
        ref = direct.get(tuple(r["resolution"]))
        rel = (f"{max(abs(a / b - 1) for a, b in zip(r['frequencies'], ref['frequencies'])):.1e}"
               if ref and (r["solver"] != "direct" or r["ranks"] > 1) else "—")
        lines.append(f"| {mesh} | {r['ndofs']:,} | {r['solver']} | {r['ranks']} | {r['wall']:.1f} | {r['cpu']:.1f} | "
                     f"{r['maxrss_gb']:.2f} | {1e6 * r['cpu'] / r['ndofs']:.0f} | "
                     f"{1024 ** 2 * r['maxrss_gb'] / r['ndofs']:.1f} | {r['newton']} | {r['frequencies'][0]:.6f} | {rel} |")
    lines += ["", "\"vs MUMPS\": the largest relative difference of the 6 frequencies from the direct path's on "
              "the same mesh.", ""]
    apart = {}                   # rows --merge'd from runs of their own, by their conditions
    for r in rows:
        if r.get("conditions"):
            apart.setdefault(r["conditions"], []).append(f"{'×'.join(map(str, r['resolution']))} {r['solver']} "
                                                         f"-n {r['ranks']}")
    if apart:
        lines += ["Rows measured in runs of their own, not in the run of the conditions at the top: "
                  + "; ".join(f"{', '.join(v)} ({k})" for k, v in apart.items()) + ".", ""]
    F = fits(rows)
    if F:
        lines += ["**Projection to 1 000 000 DOFs** (power laws fitted to the largest serial runs of each path; "
                  "not measured):", "", "| solver | fitted on DOFs | CPU ∝ N^a | memory ∝ N^b | CPU at 1M [min] | "
                  "memory at 1M [GiB] | CPU at 1M at the largest run's CPU per DOF [min] |", "|---|---|---|---|---|---|---|"]
        for k, f in F.items():
            lines.append(f"| {k} | {', '.join(f'{n:,}' for n in f['sizes'])} | a = {f['cpu_exponent']:.2f} | "
                         f"b = {f['memory_exponent']:.2f} | {f['cpu_at_target'] / 60:.0f} | {f['memory_gb_at_target']:.1f} | "
                         f"{f.get('cpu_at_target_linear', float('nan')) / 60:.0f} |")
        lines.append("")
    sp = {}
    for r in rows:
        if r.get("ok") and tuple(r["resolution"]) in {tuple(x) for x, _ in SPEEDUP} and \
                (tuple(r["resolution"]), r["solver"]) in {(tuple(x), s) for x, s in SPEEDUP}:
            sp.setdefault((tuple(r["resolution"]), r["solver"]), {})[r["ranks"]] = r
    for (res, solver), by in sp.items():
        if 1 in by and 2 in by:
            lines.append(f"mpirun -n 1 vs -n 2, {'×'.join(map(str, res))} {solver}: wall {by[1]['wall']:.1f} s → "
                         f"{by[2]['wall']:.1f} s, speed-up **{by[1]['wall'] / by[2]['wall']:.2f}** (CPU summed over "
                         f"ranks {by[1]['cpu']:.1f} → {by[2]['cpu']:.1f} s; memory {by[1]['maxrss_gb']:.2f} → "
                         f"{by[2]['maxrss_gb']:.2f} GiB; frequencies equal to "
                         f"{max(abs(a / b - 1) for a, b in zip(by[2]['frequencies'], by[1]['frequencies'])):.0e}); "
                         + (f"{by[2]['conditions']}." if by[2].get("conditions") else "two cores shared with other jobs."))
    million = [r for r in rows if r.get("ok") and r["ndofs"] >= 1_000_000]
    for r in million:
        s = r["seconds"]
        gb, met = peak_gb(r), meets_million_target(r)
        lines.append(f"**{r['ndofs']:,} DOFs, measured** ({'×'.join(map(str, r['resolution']))}, {r['solver']}, "
                     f"{r['ranks']} rank{'s' if r['ranks'] > 1 else ''}"
                     + (f"; {r['conditions']}" if r.get("conditions") else "") + f"): wall {r['wall']:.0f} s "
                     f"({r['wall'] / 60:.1f} min), CPU {r['cpu']:.0f} s, peak memory {r['maxrss_gb']:.2f} GiB ({gb:.1f} GB); "
                     f"equilibrium {s['equilibrium']:.0f} s ({r['newton']} Newton it.), operators "
                     f"{s['operators']:.0f} s, modes {s['eigen']:.0f} s; flap 1 {r['frequencies'][0]:.6f} rad/s, "
                     f"largest backward error {r['backward_error']:.1e}.  Target ≤ 10 min and ≤ 16 GB: "
                     f"**{'met' if met else 'not met'}**.")
        lines.append("")
    lines.append("")
    for note in doc.get("notes", []):
        if million and note.startswith("1 000 000 DOFs: not run"):
            continue                    # the measurement above replaces the projection's verdict
        lines.append(note)
    lines += ["", "Written by `bench/solid3d_large.py`."]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "docs" / "results"))
    ap.add_argument("--bound", type=float, default=600.0, help="wall-time bound of one case [s]")
    ap.add_argument("--one", nargs=4, metavar=("NX", "NY", "NZ", "SOLVER"))
    ap.add_argument("--cases", nargs="*", default=None, help="NXxNYxNZ:SOLVER ... instead of CASES")
    ap.add_argument("--no-speedup", action="store_true")
    ap.add_argument("--page-only", action="store_true")
    ap.add_argument("--merge", nargs="+", metavar="FILE", help="rows from --one outputs into the page")
    args = ap.parse_args(argv)
    if args.one:
        from mpi4py import MPI
        out = one(tuple(int(x) for x in args.one[:3]), args.one[3])
        if MPI.COMM_WORLD.rank == 0:
            print(json.dumps(out))
        return 0
    out = Path(args.out)
    if args.merge:
        doc = json.loads((out / "solid3d_large.json").read_text())
        for f in args.merge:
            lines = [json.loads(x) for x in Path(f).read_text().splitlines() if x.strip().startswith("{")]
            row = dict(lines[0], **(lines[1] if len(lines) > 1 else {}))
            key = lambda r: (tuple(r["resolution"]), r["solver"], r["ranks"])     # noqa: E731
            doc["rows"] = [r for r in doc["rows"] if key(r) != key(row)] + [row]
        doc["fits"] = fits(doc["rows"])
        (out / "solid3d_large.json").write_text(json.dumps(doc, indent=1) + "\n")
        (out / "solid3d_large.md").write_text(page(doc) + "\n")
        return 0
    if args.page_only:
        doc = json.loads((out / "solid3d_large.json").read_text())
        (out / "solid3d_large.md").write_text(page(doc) + "\n")
        return 0
    cases = ([(tuple(int(v) for v in c.split(":")[0].split("x")), c.split(":")[1]) for c in args.cases]
             if args.cases is not None else [(res, s) for res, solvers in CASES for s in solvers])
    from machine import busy_since_boot, conditions, others_share
    rows = []
    load0, mark = os.getloadavg()[0], busy_since_boot()
    for res, solver in cases:
        r = run(res, solver, args.bound)
        print(json.dumps({k: v for k, v in r.items() if k != "seconds"}), flush=True)
        rows.append(r)
    if not args.no_speedup and shutil.which("mpirun"):
        for res, solver in SPEEDUP:
            for n in (1, 2):
                r = run(res, solver, args.bound, ranks=n)
                print(json.dumps({k: v for k, v in r.items() if k != "seconds"}), flush=True)
                rows.append(r)
    doc = {"conditions": conditions(load0, os.getloadavg()[0], others_share(mark)),
           "case": f"paper blade Q{DEGREE}, EPS (Coriolis off)", "rows": rows}
    doc["fits"] = fits(rows)
    prev = out / "solid3d_large.json"
    if prev.exists():
        doc["notes"] = json.loads(prev.read_text()).get("notes", [])
    out.mkdir(parents=True, exist_ok=True)
    prev.write_text(json.dumps(doc, indent=1) + "\n")
    (out / "solid3d_large.md").write_text(page(doc) + "\n")
    print(page(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
