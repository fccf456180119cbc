"""The performance targets of issue 13, measured in one run: docs/results/performance.md.

Each row of the targets table gets today's value, met or not met, and where not met the measured
breakdown of what the time is made of.  Every figure is taken in this one run, each against a
reference measured beside it:

* GEBT, one speed at ω0 (2 cubic elements): bench/peers.py's interleaved rounds — the ratio of CPU
  times to pyBModes 10 elements and to one dense LAPACK solve of the same linearisation, pair by
  pair (wall-time ratios beside them).
* Targets in seconds (`rotblade tables`, `./do.sh demo`): the process's CPU time (one BLAS thread:
  what a quiet machine's wall time would be, give or take the cache) and its wall time, with the
  yardstick read right before and after (pyBModes 10 elements, one speed, median CPU time of 7),
  so that a drift of the machine's speed is seen; the verdict is on the CPU time.
* The solid (Q2 80×4×1, in a process of its own): one speed from rest over one EPS GHEP
  shift-and-invert solve on the same K and M, in turn, and the time per speed of the demo scene's
  sweep of the solid over the same EPS solve, CPU times.
* The largest solid (≥ 1 000 000 DOFs) takes far more than 3 minutes: not run, said so.

A profile of GEBT at one speed (cProfile) closes the page: the input to closed-form operators.

    python bench/performance.py [--out docs/results] [--repeats 15]
    python bench/performance.py --page-only        # performance.md again from performance.json
    python bench/performance.py --only tables demo # re-measure these rows only; the others (and the GEBT
                                                   # rounds of bench/peers.py) are kept from performance.json

Needs the bench venv of bench/peers.py (`sh bench/peers_venv.sh`).
"""
import os

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_k] = "1"            # as bench/peers.py: one BLAS thread here and in the worker

import argparse                                                      # noqa: E402
import cProfile                                                      # noqa: E402
import io                                                            # noqa: E402
import json                                                          # noqa: E402
import pstats                                                        # noqa: E402
import resource                                                      # noqa: E402
import subprocess                                                    # noqa: E402
import sys                                                           # noqa: E402
import tempfile                                                      # noqa: E402
import time                                                          # noqa: E402
from pathlib import Path                                             # noqa: E402

import numpy as np                                                   # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import peers                                                         # noqa: E402
from machine import busy_since_boot, conditions, others_share      # noqa: E402  (bench/machine.py)
from solid3d_large import meets_million_target, peak_gb              # noqa: E402  (its page's verdict)

QUIET_YARDSTICK_MS = 3.0      # pyBModes 10 el., one speed, on the quiet machine of the issue's table (commit 11cc754)
SKIP_SECONDS = 180            # a row whose work takes longer (on a quiet machine) is not run: the largest solid
DEMO_RUNS = 3                 # the demo's measured runs (after one warm-up): the median run is reported
WALL_BOUND = 600              # a command's wall-time bound here, on a machine loaded by other jobs


class Yardstick:
    """pyBModes 10 elements at ω0, one speed, median CPU time of 7, in the bench venv's worker [ms]."""

    def __init__(self, folder):
        from rotblade.models.beams import paper
        self.worker = peers.PyBModes()
        self.bmi = self.worker.ask(cmd="deck", dir=str(folder), blade=dict(paper.BLADE),
                                   elements=peers.PYBMODES_MAIN)["bmi"]
        self.worker.ask(cmd="solve", bmi=self.bmi, omega=peers.OMEGA0, modes=peers.NMODES, repeats=3)

    def __call__(self):
        ans = self.worker.ask(cmd="solve", bmi=self.bmi, omega=peers.OMEGA0, modes=peers.NMODES, repeats=7)
        return 1e3 * float(np.median(ans["cpu_seconds"]))

    def close(self):
        self.worker.close()


def bracket(stick, fn):
    """fn() between two yardstick readings: (fn's result, [ms before, ms after])."""
    before = stick()
    out = fn()
    return out, [before, stick()]


def gebt_pair_ratio(doc, num, den, key="rounds_cpu_ratio"):
    """Median (min, max) over the rounds of row num's time / row den's time, each taken as its ratio to the
    reference read beside it in the same round."""
    a = np.array(next(r for r in doc["rows"] if r["what"] == num)[key])
    b = np.array(next(r for r in doc["rows"] if r["what"] == den)[key])
    q = a / b
    return float(np.median(q)), float(q.min()), float(q.max())


def children_cpu():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def compile_bytecode():
    """Byte-compile rotblade's modules, as pip does when it installs a package: the timed commands then
    load them as an installed rotblade does.  (An editable install compiles nothing, and where the
    environment sets PYTHONDONTWRITEBYTECODE, as this workplace's does, every process would otherwise
    compile all of rotblade again: about 0.1 s of CPU per command.)  The caches go to __pycache__
    beside the sources, which git ignores."""
    import compileall
    import importlib.util
    for pkg in ("rotblade", "rotblade.readers", "rotblade.forms", "rotblade.models", "rotblade.models.beams",
                "rotblade.solvers", "rotblade.compat"):
        for folder in importlib.util.find_spec(pkg).submodule_search_locations:
            compileall.compile_dir(folder, maxlevels=0, quiet=1)


def run_cli(args, timeout, env=None):
    """`rotblade ARGS` as a process: (wall seconds, CPU seconds of the process); `env`: variables set over
    the MPI-ready environment."""
    from rotblade.examples import mpi_env, rotblade_command
    c0, t0 = children_cpu(), time.perf_counter()
    r = subprocess.run(rotblade_command() + list(args), capture_output=True, text=True, env={**mpi_env(), **(env or {})},
                       timeout=timeout)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    if r.returncode != 0:
        raise RuntimeError(f"rotblade {' '.join(args)} exited {r.returncode}: {r.stderr.strip()[-400:]}")
    return wall, cpu


#: a child that runs `rotblade ARGV` in itself and prints, as JSON, the third-party modules it holds at the end
#: (every module loaded from outside the standard library and rotblade)
_LIBRARY_MODULES = r"""
import json, sys, sysconfig
from rotblade.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
std = (sysconfig.get_paths()["stdlib"], sysconfig.get_paths()["platstdlib"])
names = sorted(n for n, m in list(sys.modules.items())
               if n.split(".")[0] != "rotblade" and not n.startswith("_") and getattr(m, "__file__", None)
               and not str(m.__file__).startswith(std) and ("-packages" in str(m.__file__)))
print(json.dumps(names))
"""


def library_modules(args, timeout):
    """The third-party modules a `rotblade ARGS` process loads (the command run once, in a child)."""
    from rotblade.examples import mpi_env
    r = subprocess.run([sys.executable, "-c", _LIBRARY_MODULES] + list(args), capture_output=True, text=True,
                       env=mpi_env(), timeout=timeout)
    if r.returncode != 0:
        raise RuntimeError(f"listing the modules of rotblade {' '.join(args)} failed: {r.stderr.strip()[-400:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def library_floor(modules, timeout):
    """CPU seconds of a process of the same interpreter that only imports `modules` (MPI and PETSc start
    with their modules): what any process of rotblade's pays before its first line of work."""
    from rotblade.examples import mpi_env
    c0 = children_cpu()
    subprocess.run([sys.executable, "-c", "import importlib, sys\nfor n in sys.argv[1:]: importlib.import_module(n)"]
                   + list(modules), check=True, env=mpi_env(), timeout=timeout)
    return children_cpu() - c0


def tables_inprocess():
    """`rotblade tables`' computation in this process: total and per model [s], labels' share."""
    from mpi4py import MPI
    from rotblade import tables
    timings = {}
    c0, t0 = time.process_time(), time.perf_counter()
    runs = tables.run_scenes(MPI.COMM_WORLD, timings)
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    labels = sum(s.seconds["labels"] for _, r in runs for s in r.speeds)
    per_model = {}
    for scene, r in runs:
        key = f"{r.name} ({Path(scene.path).name})" if getattr(scene, "path", "") else r.name
        per_model[key] = {"seconds": timings[r.name], "setup": r.setup_seconds, "speeds": len(r.speeds),
                          "labels": sum(s.seconds["labels"] for s in r.speeds),
                          "equilibrium": sum(s.seconds["equilibrium"] for s in r.speeds),
                          "operators": sum(s.seconds["operators"] for s in r.speeds),
                          "eigen": sum(s.seconds["eigen"] for s in r.speeds)}
    share = cpu / total                    # wall → CPU seconds, the parts as shares of the wall time
    for v in per_model.values():
        for k in ("seconds", "setup", "labels", "equilibrium", "operators", "eigen"):
            v[k] *= share
    return {"total": total, "cpu": cpu, "labels": labels * share, "per_model": per_model}


def demo_run(folder, timeout):
    """`rotblade run scenes/maqueda2007.toml --quiet`: wall, and per model the set-up and speeds."""
    out = Path(folder) / "demo"
    wall, cpu = run_cli(["run", str(ROOT / "scenes" / "maqueda2007.toml"), "--out", str(out), "--quiet"], timeout)
    doc = json.loads((out / "results.json").read_text())
    models = {}
    for m in doc["models"]:
        sp = [s for s in m["speeds"] if s.get("seconds")]
        parts = {k: sum(s["seconds"].get(k, 0.0) for s in sp) for k in
                 ("equilibrium", "operators", "eigen", "labels", "total")}
        moving = [s["seconds"]["total"] for s in sp if s["omega"] > 0]
        models[m["name"]] = {"setup": m["setup_seconds"], "ndofs": m["ndofs"], **parts,
                             "per_speed_median": float(np.median(moving)) if moving else None,
                             "per_speed_mean": parts["total"] / len(sp) if sp else None}
    share = cpu / wall                     # wall → CPU seconds: each part as its share of the process's wall time
    for v in models.values():
        for k in ("setup", "equilibrium", "operators", "eigen", "labels", "total", "per_speed_median", "per_speed_mean"):
            if v[k] is not None:
                v[k] *= share
    return {"wall": wall, "cpu": cpu, "share": share, "wall_seconds_json": doc["wall_seconds"], "models": models}


#: the solver flow before issue 13's shared factorisation: an LU in every Newton iteration, a fresh one for the ST
UNSHARED = "-equilibrium_snes_mf_operator false -equilibrium_ksp_type preonly"


def solid_cost(timeout, petsc_options="", env=None):
    """`python bench/performance.py --solid` in its own process (the solid's PETSc state stays there),
    PETSC_OPTIONS set to `petsc_options`, `env`'s variables over the environment."""
    env = dict(os.environ, PETSC_OPTIONS=petsc_options, **(env or {}))
    r = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--solid"], capture_output=True, text=True,
                       timeout=timeout, check=True, env=env)
    return json.loads(r.stdout.strip().splitlines()[-1])


def solid_pair(timeout):
    """The solid's measurement with today's flow and with the unshared one (UNSHARED), one after the other."""
    return {"cost": solid_cost(timeout), "unshared": solid_cost(timeout, UNSHARED), "yardstick_ms": []}


#: PETSc's events of the kernels whose time a speed of the solid cannot do without (its factorisations and
#: triangular solves, MUMPS LDLᵀ or LU); the assemblies are timed by kernel_units.  Not its products with K, G
#: and M: PETSc's MatMult event also times the spectral transformation's shell operator, whose solves it nests,
#: so the products alone are not in the log (the floor leaves them out: it is a lower bound)
KERNEL_EVENTS = {"numeric factorisation": ("MatCholFctrNum", "MatLUFactorNum"),
                 "symbolic factorisation": ("MatCholFctrSym", "MatLUFactorSym"), "triangular solve": ("MatSolve",)}
#: the model's assemblies per speed whose unit time kernel_units measures (models/fem.py counts them: `assembled`)
KERNEL_FORMS = ("tangent", "residual", "stiffness_quadratic")


def kernel_marks(model):
    """The counts and seconds so far of KERNEL_EVENTS (PETSc's log, begun) and the model's assembly counts."""
    from petsc4py import PETSc
    marks = {}
    for kind, names in KERNEL_EVENTS.items():
        infos = [PETSc.Log.Event(n).getPerfInfo() for n in names]
        marks[kind] = (sum(i["count"] for i in infos), sum(i["time"] for i in infos))
    for name in KERNEL_FORMS:
        marks[name] = (model.assembled.get(name, 0), 0.0)
    return marks


def kernel_counts(a, b, cpu_share=1.0):
    """{kind: [count, seconds]} between two kernel_marks (seconds 0 for the assemblies: see kernel_units); PETSc's
    wall seconds × `cpu_share`, the CPU/wall ratio of the measurement they belong to."""
    return {k: [b[k][0] - a[k][0], (b[k][1] - a[k][1]) * cpu_share] for k in a}


def kernel_units(model, repeats=5):
    """The CPU seconds of one assembly of each KERNEL_FORMS at the model's current state (median of
    `repeats`): the tangent into the model's own matrix, the residual, vᵀKv of a vector."""
    A, b = model.create_matrix(), model.create_vector()
    v = b.duplicate()
    v.setRandom()
    calls = {"tangent": lambda: model.J(model.x, A), "residual": lambda: model.F(model.x, b),
             "stiffness_quadratic": lambda: model.stiffness_quadratic(v)}
    units = {}
    for name, call in calls.items():
        ts = []
        for _ in range(repeats):
            c0 = time.process_time()
            call()
            ts.append(time.process_time() - c0)
        units[name] = float(np.median(ts))
    b.destroy(), v.destroy()
    return units


def kernel_floor(counts, units):
    """(seconds, {kind: [count, seconds]}): the time of a speed's kernels alone — its factorisations and solves as
    PETSc timed them, its assemblies at their unit times."""
    parts = {k: [c, t if k not in units else c * units[k]] for k, (c, t) in counts.items() if c}
    return sum(t for _, t in parts.values()), parts


def solid_measure(repeats=3):
    """The solid Q2 80×4×1 (the demo's): one speed at ω0 from rest, its parts, and one EPS GHEP
    shift-invert solve for 6 modes on its K and M, in turn, `repeats` times; then the scene's sweep of
    11 speeds (the demo's path, rotblade.study.Study) with the CPU time of each speed, each paired with
    the EPS solve on its own K.  The EPS solve factors K as the model's own eigen solves do (its
    eigen_options: MUMPS LDLᵀ by default).  CPU times (time.process_time; one thread), medians."""
    from mpi4py import MPI
    from rotblade.examples import paper_scene
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import load, parse
    from rotblade.solvers.eigen import solve_modes
    from rotblade.study import SpeedSolver, Study
    sc = parse(paper_scene(rotation={"speed_fractions": [0.0, 1.0]}))
    m = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=2, resolution=(80, 4, 1), comm=MPI.COMM_WORLD)
    for name in ("residual", "tangent", "mass", "gyroscopic"):
        m.form(name)                    # JIT compilation is not what is measured
    from petsc4py import PETSc
    PETSc.Log.begin()
    lu_events = [PETSc.Log.Event(n) for n in KERNEL_EVENTS["numeric factorisation"]]   # LDLᵀ (the default) or LU
    lu_count = lambda: sum(e.getPerfInfo()["count"] for e in lu_events)   # noqa: E731
    omega = peers.OMEGA0

    def eps():
        """(CPU seconds, its kernels) of the EPS solve on the model's K and M."""
        K, _, M = m.operators(omega)
        k0, c0, t0 = kernel_marks(m), time.process_time(), time.perf_counter()
        solve_modes(K, M, None, nmodes=6, refine=False, options=m.eigen_options)
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
        return cpu, kernel_counts(k0, kernel_marks(m), cpu / wall)

    speed, parts, ref, lus, newton, kernels = [], [], [], [], [], []
    for _ in range(repeats):
        m.reset()
        solver = SpeedSolver(m, 6)      # a new one each time: from rest, with no factorisation to start from
        c0, t0, n0, k0 = time.process_time(), time.perf_counter(), lu_count(), kernel_marks(m)
        res = solver.solve(omega, None)
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
        kernels.append(kernel_counts(k0, kernel_marks(m), cpu / wall))
        lus.append(lu_count() - n0)
        newton.append(res.equilibrium["iterations"])
        solver.close()
        speed.append(cpu)
        parts.append({k: v / wall * cpu for k, v in res.seconds.items()})
        cpu_eps, k_eps = eps()
        ref.append(cpu_eps)
        kernels[-1] = {"speed": kernels[-1], "eps": k_eps}
    units = kernel_units(m)             # at the equilibrium at ω0, where the last speed left the model
    # the default sweep (the demo scene's solid alone), CPU time per speed from the study's callback, each
    # speed > 0 paired with an independent EPS solve on its own K (a copy) and M, timed right after it
    # (the VM's speed drifts by up to 1.5× within a run: a pair shares the moment, so the ratio is per speed)
    raw = dict(load(ROOT / "scenes" / "maqueda2007.toml").source)
    raw["model"] = [x for x in raw["model"] if x["type"] == "solid3d"]
    marks, lu_marks, paired = [time.process_time()], [lu_count()], {}
    M = m.operators(omega)[2]          # constant: the same mass matrix as the study's model (same mesh)
    sweep_kernels, last = {}, [None, 0.0, 0.0]   # speed index → its kernels; marks after the previous speed's reference

    def reference(model, name, index, omega, modes):
        # called after each speed's solve: the kernels since the previous call are this speed's own
        before = kernel_marks(model)
        if last[0] is not None:
            share = (time.process_time() - last[1]) / (time.perf_counter() - last[2])
            sweep_kernels[index] = kernel_counts(last[0], before, share)
        if omega > 0:
            K = model.create_matrix().copy()    # the speed's converged K (its own Mat untouched: its LU is shared)
            c0 = time.process_time()
            solve_modes(K, M, None, nmodes=6, refine=False, options=m.eigen_options)
            paired[index] = time.process_time() - c0
            K.destroy()
        last[:] = [kernel_marks(model), time.process_time(), time.perf_counter()]

    def done(st):
        marks.append(time.process_time())
        lu_marks.append(lu_count())
    study = Study(parse(raw), MPI.COMM_WORLD, on_speed_done=done, mode_writer=reference)
    study.run()
    per_speed = np.diff(marks)[:len(study.runs[0].speeds)]     # the last callback closes the model
    per_speed = per_speed - np.array([paired.get(i, 0.0) for i in range(len(per_speed))])
    sweep_lus = [int(x) for x in np.diff(lu_marks)[:len(study.runs[0].speeds)]]
    sweep_lus = [n - (1 if i in paired else 0) for i, n in enumerate(sweep_lus)]   # less the reference's own
    sweep_newton = [s.equilibrium["iterations"] if s.equilibrium else 0 for s in study.runs[0].speeds]
    pairs = np.array([(per_speed[i], paired[i]) for i in sorted(paired)])
    med = lambda xs: float(np.median(xs))                       # noqa: E731
    ratios = pairs[:, 0] / pairs[:, 1]
    # the parts of each paired speed, its own (wall) timings as shares of its CPU time
    shares = [{k: v / sp.seconds["total"] * per_speed[i] for k, v in sp.seconds.items() if k != "total"}
              for i, sp in enumerate(study.runs[0].speeds) if i in paired]
    return {"ndofs": m.ndofs, "speed": med(speed), "eps_reference": med(ref),
            "ratio": med(np.array(speed) / np.array(ref)),
            **{k: med([p[k] for p in parts]) for k in ("equilibrium", "operators", "eigen", "labels")},
            "sweep_per_speed": med(pairs[:, 0]), "sweep_first_speed": float(per_speed[0]),
            "sweep_eps_reference": med(pairs[:, 1]), "sweep_ratio": med(ratios),
            "sweep_ratio_range": [float(ratios.min()), float(ratios.max())],
            "sweep_parts": {k: med([p[k] for p in shares]) for k in shares[0]},
            "lu_from_rest": lus, "newton_from_rest": newton, "sweep_lu": sweep_lus, "sweep_newton": sweep_newton,
            "kernel_units": units, "kernels_from_rest": kernels, "sweep_kernels": sweep_kernels,
            "petsc_options": os.environ.get("PETSC_OPTIONS", "")}


#: the pauses before a call in idle_wake (seconds): none, about one pyBModes round-trip, and a long one
IDLE_PAUSES = (0.0, 0.005, 0.03)


def idle_wake(elements=2, degree=3, calls=120, skip=20):
    """The same GEBT speed (Coriolis on, from rest, the model warm) called `calls` times after a pause of
    each IDLE_PAUSES, the median CPU time per call after the first `skip`: what the machine's wake from
    idling (caches, clocks) adds to a call's own work.  A single call between two readings of pyBModes
    (bench/peers.py's rounds) comes after such a pause; a sweep's speeds do not."""
    from rotblade.examples import paper_model
    from rotblade.study import SpeedSolver
    m = paper_model("gebt", resolution=elements, degree=degree)
    s = SpeedSolver(m, peers.NMODES)
    out = {}
    for pause in IDLE_PAUSES:
        cpu = []
        for _ in range(calls):
            if pause:
                time.sleep(pause)
            m.reset()
            c0 = time.process_time()
            s.solve(peers.OMEGA0, None)
            cpu.append(time.process_time() - c0)
        out[str(pause)] = float(np.median(cpu[skip:]))
    s.close()
    return out


def profile_gebt(elements=2, degree=3, top=18):
    """cProfile of GEBT one speed at ω0 from rest (Coriolis on), the model built beforehand."""
    from rotblade.examples import paper_model
    from rotblade.study import SpeedSolver
    m = paper_model("gebt", resolution=elements, degree=degree)
    s = SpeedSolver(m, peers.NMODES)
    s.solve(peers.OMEGA0, None)               # warm
    m.reset()
    pr = cProfile.Profile(time.process_time)     # CPU time: the machine is shared
    pr.enable()
    res = s.solve(peers.OMEGA0, None)
    pr.disable()
    s.close()
    texts = {}
    st = pstats.Stats(pr)
    own = {}
    for (fname, _, _), (_, _, tt, _, _) in st.stats.items():
        key = Path(fname).name if fname.endswith(".py") else "other"
        own[key] = own.get(key, 0.0) + tt
    shares = {k: v / st.total_tt for k, v in sorted(own.items(), key=lambda kv: -kv[1])[:6]}
    for key in ("cumulative", "tottime"):
        buf = io.StringIO()
        st = pstats.Stats(pr, stream=buf)
        st.sort_stats(key).print_stats(top)
        lines = buf.getvalue().splitlines()
        start = next(i for i, line in enumerate(lines) if line.strip().startswith("ncalls"))
        keep = [line.replace(str(ROOT) + "/", "").replace(sys.prefix, "<venv>") for line in lines[start:]
                if line.strip()]
        texts[key] = "\n".join(keep)
        if key == "cumulative":
            head = next((line for line in lines if "function calls" in line), "").strip()
    return {"case": f"GEBT {elements} × p{degree}, Coriolis on, {m.ndofs} DOFs", "header": head, "own_shares": shares,
            "seconds": res.seconds, **texts}


def large_row(L):
    """The largest-solid row from bench/solid3d_large.py's JSON (docs/results/solid3d_large.json)."""
    done = [r for r in L["rows"] if r.get("ok") and r["ranks"] == 1]
    big = max(done, key=lambda r: r["ndofs"])
    gb, ok = peak_gb(big), meets_million_target(big)
    amg = max((r for r in done if r["solver"] == "amg"), key=lambda r: r["ndofs"], default=None)
    F = L.get("fits", {})
    proj = "; ".join(f"{k}: {f['cpu_at_target'] / 60:.0f} min CPU (at its largest run's CPU per DOF "
                     f"{f.get('cpu_at_target_linear', float('nan')) / 60:.0f}), {f['memory_gb_at_target']:.0f} GiB"
                     for k, f in F.items())
    return (f"| largest solid: ≥ 1 000 000 DOFs at one speed in ≤ 10 min and ≤ 16 GB | largest run "
            f"(`bench/solid3d_large.py`, {L['case']}): {big['ndofs']:,} DOFs with {big['solver']} in "
            f"{big['wall'] / 60:.1f} min wall ({big['cpu'] / 60:.1f} min CPU), {big['maxrss_gb']:.2f} GiB ({gb:.1f} GB)"
            + (f"; the AMG path's largest {amg['ndofs']:,} DOFs in {amg['wall'] / 60:.1f} min wall" if amg else "")
            + f" | {verdict(ok)} | "
            + (f"measured: equilibrium {big['seconds']['equilibrium']:.0f} s ({big['newton']} Newton it.), operators "
               f"{big['seconds']['operators']:.0f} s, modes {big['seconds']['eigen']:.0f} s (MUMPS LDLᵀ, "
               f"{'×'.join(map(str, big['resolution']))}); " if big["ndofs"] >= 1_000_000 else
               f"projected to 1M DOFs (power laws of the largest runs, not measured): {proj}; ")
            + "[solid3d_large.md](solid3d_large.md), [docs/solvers.md](../solvers.md) |")


def idle_text(w):
    """The idle-wake measurement (idle_wake) as a clause of the GEBT row, or nothing."""
    if not w:
        return ""
    base = w[str(IDLE_PAUSES[0])]
    after = ", ".join(f"{1e3 * w[str(p)]:.2f} ms after {1e3 * p:.0f} ms ({w[str(p)] / base:.2f} ×)" for p in IDLE_PAUSES[1:])
    return (f"; the same call, the model warm, takes {1e3 * base:.2f} CPU ms back to back, {after} idle (`idle_wake`): "
            "a single call between two of pyBModes' pays for the machine's wake, which a sweep does not")


#: a row whose yardstick readings (before and after it) differ by more than this factor was measured while the
#: machine's own speed changed: its split between two measurements taken at different moments is not reliable
DRIFT_LIMIT = 1.25


def drift_note(row):
    """A caution for a row whose yardstick drifted past DRIFT_LIMIT, or nothing."""
    ys = row.get("yardstick_ms") or []
    if len(ys) < 2 or max(ys) / min(ys) <= DRIFT_LIMIT:
        return ""
    return (f"; the yardstick read {min(ys):.2f}–{max(ys):.2f} ms around this row ({max(ys) / min(ys):.2f} ×): the "
            "machine's speed changed meanwhile, so the split between the CLI runs and the in-process computation, "
            "measured at different moments, is not reliable")


def tables_floor_text(T):
    """What the libraries alone cost of `rotblade tables`' CPU time, and what the target leaves rotblade."""
    return (f"; **the libraries alone take {T['floor_median']:.2f} s CPU**, {at_issue_speed(T['floor_median'], T):.2f} s at "
            f"the issue's machine speed (a process of the same interpreter that "
            f"only imports the third-party modules the command loads — {', '.join(T['libraries'])}; MPI and PETSc "
            f"start with them — run beside each CLI run: {', '.join(f'{x:.2f}' for x in T['floor'])} s), so the "
            f"target leaves {max(0.5 - at_issue_speed(T['floor_median'], T), 0):.2f} s (at that speed) for rotblade: its "
            f"imports, 56 speeds of six models and the files take {at_issue_speed(T['own_median'], T):.2f} s at that speed ({T['own_median']:.2f} s "
            "here: each run's CPU time less its neighbour's floor, median)")


def kernel_text(counts, units):
    """"2 numeric factorisation 0.14 s, …": a speed's kernels (kernel_floor) in words."""
    total, parts = kernel_floor(counts, units)
    return total, ", ".join(f"{c} × {k.replace('_', ' ')} {t:.3f} s" for k, (c, t) in parts.items())


def solid_floor_text(S, sweep=False):
    """The kernels-alone floor of the solid's speed from rest (or, `sweep`, of a speed of the sweep) against
    the EPS reference, from the PETSc log and the assemblies' unit times of bench/performance.py --solid."""
    if "kernel_units" not in S:
        return ""
    units = S["kernel_units"]
    if not sweep:
        runs = sorted(S["kernels_from_rest"], key=lambda r: kernel_floor(r["speed"], units)[0])
        mid = runs[len(runs) // 2]
        total, words = kernel_text(mid["speed"], units)
        eps, eps_words = kernel_text(mid["eps"], units)
        return (f"; **the flow's kernels alone take {total:.2f} s = {total / S['eps_reference']:.2f} EPS solves**, a lower "
                "bound (its products with K, G, M not counted) "
                f"({words}; the EPS solve's own: {eps_words}, {eps:.2f} s of its {S['eps_reference']:.2f} s)"
                + floor_verdict(total / S["eps_reference"], S["ratio"], 2.0)
                + "; its two factorisations are the fewest a direct flow with an exact shift-and-invert can have: "
                  "one for the Newton from rest, one of K at the equilibrium")
    kernels = {int(i): k for i, k in S["sweep_kernels"].items() if int(i) > 0}     # the speeds > 0 (JSON: str keys)
    floors = {i: kernel_floor(k, units)[0] for i, k in kernels.items()}
    ratio = float(np.median([f / S["sweep_eps_reference"] for f in floors.values()]))
    mid = sorted(floors, key=floors.get)[len(floors) // 2]
    total, words = kernel_text(kernels[mid], units)
    return (f"; **a speed's kernels alone take {ratio:.2f} EPS solves**, a lower bound (median over the speeds; "
            "its products with K, G, M not counted; the median speed: "
            f"{words}, {total:.2f} s)" + floor_verdict(ratio, S["sweep_ratio"], 1.3))


def floor_verdict(floor, measured, target):
    """What a kernels-alone floor (in EPS solves) says of a target: below the floor, or how much it leaves."""
    if floor >= target:
        return f": the target {target:g} is below this floor, so no removal of glue can meet it"
    return (f": the target {target:g} leaves {target - floor:.2f} EPS solves for everything else (Python, vector "
            f"operations, labels, strain), which takes {measured - floor:.2f} today")


def yardstick_around(row):
    """The geometric mean of `row`'s yardstick readings before and after it [ms], or None."""
    ys = row.get("yardstick_ms") or []
    return float(np.sqrt(ys[0] * ys[1])) if len(ys) >= 2 else None


def at_issue_speed(seconds, row):
    """`seconds` measured beside `row`'s yardstick readings, at the speed of the issue's quiet machine (where
    the yardstick read QUIET_YARDSTICK_MS): a target in seconds was set there, and this machine's own speed
    drifts by up to 2× within a day with no other process running (its host's load)."""
    ms = yardstick_around(row)
    return seconds * QUIET_YARDSTICK_MS / ms if ms else seconds


def speed_note(seconds, row):
    """" (at the issue's machine speed: X s)", the figure the verdict is on."""
    ms = yardstick_around(row)
    return (f" (**{at_issue_speed(seconds, row):.2f} s at the issue's machine speed**: × {QUIET_YARDSTICK_MS:g} ms / "
            f"the yardstick's {ms:.2f} ms around this row)" if ms else "")


def verdict(ok):
    return "**met**" if ok else "**not met**"


def page(P, R):
    rows = {r["what"]: r for r in P["rows"]}
    main = P["main"]
    g_on, g_off = "GEBT 2 × p3, Coriolis on", "GEBT 2 × p3, Coriolis off"
    dense = next(r["what"] for r in P["rows"] if r["kind"] == "dense" and r["coriolis"])
    on, off = rows[g_on], rows[g_off]
    r_dense = gebt_pair_ratio(P, g_on, dense)
    api = next(r for r in P["rows"] if r.get("api"))
    stick = [x for k in ("tables", "demo", "solid") if k in R for x in R[k]["yardstick_ms"]]
    stick_txt = (f"{min(stick):.2f}–{max(stick):.2f} ms" if stick else "—")
    lines = [
        "Issue 13's targets, measured by `bench/performance.py` in one run.", "",
        f"Conditions: {P['conditions']}  One BLAS/OpenMP thread.  rotblade's modules byte-compiled beforehand, "
        "as an installed package's are (`compile_bytecode`).  Yardstick for targets in seconds: pyBModes "
        f"{peers.PYBMODES_MAIN} elements, one speed, median CPU time of 7, read before and after each such "
        "measurement: "
        f"{stick_txt} today.  The issue's 3.0 ms (quiet machine) matches pyBModes' documented call with its "
        "defaults, `RotatingBlade.run()` (20 modes, input checks, the section file re-read): "
        f"{api['ms_median']:.2f} ms wall today, {api['cpu_ratio_median']:.2f} × (CPU time) the leaner per-speed call used as the "
        "reference here (the one pyBModes' own Campbell sweep makes), so every ratio below is against the faster "
        "pyBModes.", "",
        *([f"Updated in part: the rows of {', '.join(R['partial']['rows'])} were measured again "
           f"({R['partial']['conditions']}); the others, and the conditions above, are those of the earlier run.", ""]
          if R.get("partial") else []),
        f"| target | measured today ({'loaded' if P.get('loaded') else 'quiet'}) | | what remains (measured breakdown) |",
        "|---|---|---|---|"]
    # 1. GEBT vs pyBModes, full physics
    def warm(r):
        if "warm_cpu_ms" not in r:
            return ""
        return (f"; in a warm loop (speed after speed, as a sweep runs: [peers.md](peers.md)) CPU "
                f"{r['warm_cpu_ms']:.2f} ms vs {rows[main]['warm_cpu_ms']:.2f} ms: ratio "
                f"**{r['warm_cpu_ratio_median']:.2f}** ({r['warm_cpu_ratio_min']:.2f}–{r['warm_cpu_ratio_max']:.2f})")
    acc = (f"flap 1/2 at ω0 within {100 * on['error_flap']:.3f} % (pyBModes {peers.PYBMODES_MAIN} el.: "
           f"{100 * rows[main]['error_flap']:.3f} %)")
    lines.append(
        f"| GEBT, paper blade, one speed, library call, 2 cubic elements ({acc}): full physics ≤ pyBModes' "
        f"time | CPU {on['cpu_ms_median']:.2f} ms vs {rows[main]['cpu_ms_median']:.2f} ms: ratio "
        f"**{on['cpu_ratio_median']:.2f}** ({on['cpu_ratio_min']:.2f}–{on['cpu_ratio_max']:.2f}); wall time ratio "
        f"{on['ratio_median']:.2f}; against `RotatingBlade.run()` with its defaults "
        f"{gebt_pair_ratio(P, g_on, api['what'])[0]:.2f}{warm(on)} | "
        f"{verdict(max(on['cpu_ratio_median'], on.get('warm_cpu_ratio_median', 0)) <= 1.0)} | "
        f"CPU ms: equilibrium {on['equilibrium_cpu_ms']:.1f} ({on['newton_iterations']} Newton it.) + operators "
        f"{on['operators_cpu_ms']:.1f} + eigen {on['eigen_cpu_ms']:.1f} + labels {on['labels_cpu_ms']:.1f}; the "
        "equilibrium alone is " + f"{on['equilibrium_cpu_ms'] / rows[main]['cpu_ms_median']:.2f} × pyBModes' "
        "whole speed (profile below)" + idle_text(R.get("idle_wake")) + " |")
    lp = rows.get(peers.PYBMODES_PHYSICS, off)      # an earlier run's page had no linear-prestress row
    lines.append(
        f"| GEBT with pyBModes' physics (Coriolis off, the centrifugal tension of the undeformed blade: "
        f"`equilibrium = \"linear_prestress\"`) ≤ 1/5 of pyBModes' time | CPU time ratio "
        f"**{lp['cpu_ratio_median']:.2f}** ({lp['cpu_ratio_min']:.2f}–{lp['cpu_ratio_max']:.2f}), wall "
        f"{lp['ratio_median']:.2f}; target 0.2; with the nonlinear equilibrium (Coriolis off) "
        f"{off['cpu_ratio_median']:.1f}{warm(lp)} | "
        f"{verdict(max(lp['cpu_ratio_median'], lp.get('warm_cpu_ratio_median', 0)) <= 0.2)} | "
        f"CPU ms: equilibrium (one linear solve) {lp['equilibrium_cpu_ms']:.2f} + operators (K + K_σ) "
        f"{lp['operators_cpu_ms']:.2f} + eigen {lp['eigen_cpu_ms']:.2f} + labels {lp['labels_cpu_ms']:.2f}; "
        f"the dense eigh of K, M alone is "
        f"{rows[next(r['what'] for r in P['rows'] if r['kind'] == 'dense' and not r['coriolis'])]['cpu_ratio_median']:.2f}"
        " × pyBModes |")
    lines.append(
        f"| GEBT full physics ≤ 3 × one dense LAPACK solve of the linearisation | CPU {on['cpu_ms_median']:.1f} ms "
        f"vs {rows[dense]['cpu_ms_median']:.2f} ms (scipy.linalg.eig, {2 * on['ndofs']}×{2 * on['ndofs']} pencil, with "
        f"vectors): ratio **{r_dense[0]:.1f}** ({r_dense[1]:.1f}–{r_dense[2]:.1f}) | {verdict(r_dense[0] <= 3.0)} | "
        f"eigen alone is {on['eigen_cpu_ms']:.1f} CPU ms (rotblade's dense path up to 80 DOFs: the Hermitian form of the "
        f"gyroscopic problem, by Ward & Gray's skew-tridiagonal route, {on['eigen_cpu_ms'] / rows[dense]['cpu_ms_median']:.2f} × the dense solve); the rest is equilibrium + operators + "
        "labels |")
    # 2. labels in the default sweep
    if "demo" in R:
        g = R["demo"]["models"]["gebt"]
        shares = R["demo"].get("gebt_label_shares") or [g["labels"] / g["total"]]
        share = float(np.median(shares))
        spread = (f" (median of the {len(shares)} demo runs: {', '.join(f'{100 * x:.1f}' for x in shares)} %)"
                  if len(shares) > 1 else "")
        lines.append(
            f"| GEBT in the default sweep: labels ≤ 10 % of a speed | {1e3 * g['per_speed_mean']:.1f} ms per speed, "
            f"labels {1e3 * g['labels'] / 11:.1f} ms: **{100 * share:.1f} %**{spread} | {verdict(share <= 0.10)} | "
            f"per speed: equilibrium {1e3 * g['equilibrium'] / 11:.1f}, operators {1e3 * g['operators'] / 11:.1f}, "
            f"eigen {1e3 * g['eigen'] / 11:.1f}, labels {1e3 * g['labels'] / 11:.1f} ms (mean of the 11 speeds of "
            "the median demo run below) |")
    # 3. tables
    if "tables" in R:
        T = R["tables"]
        worst = sorted(T["inprocess"]["per_model"].items(), key=lambda kv: -kv[1]["seconds"])[:3]
        lines.append(
            f"| `rotblade tables` (174 cells) ≤ 0.5 s | the process's CPU time **{T['cpu_median']:.2f} s**"
            f"{speed_note(T['cpu_median'], T)}, wall {T['cli_median']:.2f} s (medians of {len(T['cli'])} runs; the "
            f"computation alone {T['inprocess']['cpu']:.2f} s CPU, in this process) | "
            f"{verdict(at_issue_speed(T['cpu_median'], T) <= 0.5)} | " + "; ".join(
                f"{k} {v['seconds']:.2f} s" for k, v in worst) + " (CPU; table below)" + tables_floor_text(T)
            + drift_note(T) + " |")
    # 4. solid one speed / EPS
    if "solid" in R:
        S = R["solid"]["cost"]
        U = R["solid"].get("unshared")
        lu_rest = f"{int(np.median(S['lu_from_rest']))} numeric LU" if "lu_from_rest" in S else ""
        before = (f"; the unshared flow (`{UNSHARED}`: an LU per Newton iteration and one for the ST), same run: "
                  f"**{U['ratio']:.2f}** ({U['speed']:.2f} s vs {U['eps_reference']:.2f} s, "
                  f"{int(np.median(U['lu_from_rest']))} LU, {int(np.median(U['newton_from_rest']))} Newton it.)"
                  if U else "")
        lines.append(
            f"| solid Q2 80×4×1, one speed from rest / one EPS GHEP shift-invert solve (6 modes; MUMPS LDLᵀ, the "
            f"factorisation of the model's own solves) ≤ 2.0 | CPU "
            f"{S['speed']:.2f} s vs {S['eps_reference']:.2f} s: **{S['ratio']:.2f}**{before} | {verdict(S['ratio'] <= 2.0)} | "
            f"CPU s: equilibrium {S['equilibrium']:.2f} + operators {S['operators']:.2f} + modes {S['eigen']:.2f} + "
            f"labels {S['labels']:.2f}: the equilibrium from rest is {S['equilibrium'] / S['eps_reference']:.2f} EPS "
            f"solves, the modes (PEP + refinement) {S['eigen'] / S['eps_reference']:.2f} (medians of 3, each speed "
            "next to its EPS solve, one process)"
            + (f"; {lu_rest} in all ({int(np.median(S['newton_from_rest']))} Newton it. on the LU of the tangent at "
               "rest, matrix-free operator, GMRES; one LU of K at the equilibrium for the ST)" if lu_rest else "")
            + solid_floor_text(S) + " |")
        sweep_lu = (f"; numeric LUs per speed {S['sweep_lu']}, Newton it. {S['sweep_newton']}" if "sweep_lu" in S else "")
        before = (f"; unshared flow, same run: **{U['sweep_ratio']:.2f}** (LUs per speed {U['sweep_lu']})" if U else "")
        lines.append(
            f"| solid, per speed inside the default sweep / an independent EPS solve on the same mesh ≤ 1.3 | CPU "
            f"{S['sweep_per_speed']:.2f} s (median of the 10 speeds > 0 of the demo scene's sweep of the solid) vs "
            f"{S['sweep_eps_reference']:.2f} s: **{S['sweep_ratio']:.2f}** (median of the speeds' ratios, "
            f"{S['sweep_ratio_range'][0]:.2f}–{S['sweep_ratio_range'][1]:.2f}){before} | "
            f"{verdict(S['sweep_ratio'] <= 1.3)} | "
            + (("CPU s per speed: " + " + ".join(f"{k} {v:.3f}" for k, v in S["sweep_parts"].items()) + "; ")
               if "sweep_parts" in S else "")
            + "a speed of the sweep starts from the predicted equilibrium and "
            "iterates on the LU of the previous speed's K (the one the ST factored there), so its one LU is that of "
            f"its own K for the ST{sweep_lu}; the first speed (Ω = 0, no equilibrium) "
            f"{S['sweep_first_speed']:.2f} s; each speed paired with an independent EPS solve on a copy of its "
            "own K, timed right after it in the same process" + solid_floor_text(S, sweep=True) + " |")
    # 5. demo
    if "demo" in R:
        D = R["demo"]
        parts = sorted(D["models"].items(), key=lambda kv: -(kv[1]["setup"] + kv[1]["total"]))
        used = sum(v["setup"] + v["total"] for v in D["models"].values())
        lines.append(
            f"| `./do.sh demo`, warm (JIT cached) ≤ 15 s | `rotblade run scenes/maqueda2007.toml --quiet`: "
            f"CPU time **{D['cpu']:.1f} s**{speed_note(D['cpu'], D)}, wall {D['wall']:.1f} s"
            + (f" (the median of {len(D['cpu_runs'])} runs: CPU " + ", ".join(f"{c:.1f}" for c in D["cpu_runs"])
               + " s)" if "cpu_runs" in D else "")
            + f" | {verdict(at_issue_speed(D['cpu'], D) <= 15.0)} | " + ", ".join(
                f"{k} {v['setup'] + v['total']:.1f} s" for k, v in parts[:3]) + f", the other models "
            f"{sum(v['setup'] + v['total'] for _, v in parts[3:]):.1f} s; start-up, tracking, plots and files "
            f"{D['cpu'] - used:.1f} s (CPU; the models' parts are results.json's wall times × the process's CPU/wall) |")
    for name, why in R.get("skipped", {}).items():
        lines.append(f"| {name} | {why} | not measured | — |")
    if "large" in R:
        lines.append(large_row(R["large"]))
    else:
        lines.append("| largest solid: ≥ 1 000 000 DOFs at one speed in ≤ 10 min and ≤ 16 GB | not run: longer than "
                     f"the {SKIP_SECONDS // 60} min this bench allows a row (last measured: Q3 160×8×2, 252 525 DOFs, "
                     "15 GB, 6 min with MUMPS, docs/accuracy.md) | not measured | — |")
    # what the figures say
    slow, slow_what = [], []
    for key, what, w, c in (("tables", "`rotblade tables`", "cli_median", "cpu_median"), ("demo", "the demo", "wall", "cpu")):
        if key in R:
            slow.append(R[key][w] / R[key][c])
            slow_what.append(what)
    prof = R.get("profile", {})
    jets = prof.get("own_shares", {}).get("jet.py")
    share = lambda k: 100 * on[k + "_cpu_ms"] / on["cpu_ms_median"]
    rest_ms = on["cpu_ms_median"] - on["eigen_cpu_ms"] - on["labels_cpu_ms"]
    lines += ["", f"Reading: at the same accuracy GEBT costs {on['cpu_ratio_median']:.2f} × pyBModes' speed with "
              f"Coriolis, {off['cpu_ratio_median']:.2f} × without.  Of GEBT's speed the equilibrium from rest is "
              f"{share('equilibrium'):.0f} %, the operators {share('operators'):.0f} %, the labels "
              f"{share('labels'):.0f} % and the eigen solve {share('eigen'):.0f} % (the Hermitian form of the "
              f"gyroscopic problem by Ward & Gray's skew-tridiagonal route, solvers/dense.py: {on['eigen_cpu_ms'] / rows[dense]['cpu_ms_median']:.2f} × the "
              "full dense eig of the linearisation)"
              + (f"; {100 * jets:.0f} % of the speed's own time is still in models/beams/jet.py" if jets else "")
              + f".  The equilibrium and operators take {rest_ms:.2f} ms: {on['newton_iterations']} Newton "
              "iterations from rest, each one evaluation of the energy's gradient and Hessian by the compiled point "
              "derivatives (models/beams/gebt_points.c, about 0.03 ms on 2 elements; the numpy closed forms they "
              "replace took about 0.37 ms), so most of it is now the SNES's Python callbacks, the dense LU and the "
              "mass and gyroscopic matrices (numpy); the eigen solve is the largest part left." + (
                  "" if R.get("compiled", {}).get("library", True) else
                  "  (This run had no compiled library: " + str(R["compiled"].get("reason")) + ".)")
              + (f"  With pyBModes' physics (linear prestress, no Coriolis) GEBT costs {lp['cpu_ratio_median']:.2f} × "
                 f"pyBModes: its linear solve, K + K_σ, eigen solve and labels take {lp['equilibrium_cpu_ms']:.2f}, "
                 f"{lp['operators_cpu_ms']:.2f}, {lp['eigen_cpu_ms']:.2f} and {lp['labels_cpu_ms']:.2f} CPU ms, "
                 f"against the target's {0.2 * rows[main]['cpu_ms_median']:.2f} ms for the whole speed: the eigen "
                 "solve alone (with its backward errors) is "
                 f"{lp['eigen_cpu_ms'] / (0.2 * rows[main]['cpu_ms_median']):.1f} × that budget, and the pipeline "
                 "also measures the strain, which pyBModes does not." if lp is not off else "")
              + "  Targets in seconds are judged on the process's CPU time at the issue's machine speed: each "
                f"row's CPU time × {QUIET_YARDSTICK_MS:g} ms (the yardstick on the quiet machine of the issue's table) / "
                "the yardstick read around the row, as this VM's speed drifts through the day with no other "
                "process running (a ratio to a reference measured beside it, as every other row is)."
              + (f"  On this shared machine the wall time "
                 f"was {' and '.join(f'{x:.1f}' for x in slow)} × the CPU time ({' and '.join(slow_what)})." if slow else "")]
    # details
    lines += ["", "### GEBT and pyBModes, one speed at ω0 (bench/peers.py's rounds, this run)", "",
              "| what | DOFs | error flap 1/2 [%] | CPU ms | ratio to pyBModes 10 el., CPU | wall ms median "
              "(min–max) | equilibrium | operators | eigen | labels |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in P["rows"]:
        e = f"{100 * r['error_flap']:.3f}" if "error_flap" in r else "—"
        parts = (" | ".join(f"{r[k + '_cpu_ms']:.2f}" for k in ("equilibrium", "operators", "eigen", "labels"))
                 if r["kind"] == "gebt" else "— | — | — | —")
        lines.append(f"| {r['what']} | {r['ndofs']} | {e} | {r['cpu_ms_median']:.2f} | {r['cpu_ratio_median']:.2f} | "
                     f"{r['ms_median']:.2f} ({r['ms_min']:.2f}–{r['ms_max']:.2f}) | {parts} |")
    lines += ["", f"Median of {P['repeats']} rounds, each item between two readings of pyBModes 10 el.; the parts "
              "are rotblade's own `seconds` as shares of the speed's CPU time (CPU ms).  The page with the errors and the comparison of the "
              "blades: [peers.md](peers.md)."]
    if "tables" in R:
        T = R["tables"]
        lines += ["", "### `rotblade tables`, per model (the computation in this process; rotblade's own timings as "
                  "shares of its CPU time, s)", "",
                  "| model (scene) | speeds | set-up | equilibrium | operators | eigen | labels | total |",
                  "|---|---|---|---|---|---|---|---|"]
        for k, v in sorted(T["inprocess"]["per_model"].items(), key=lambda kv: -kv[1]["seconds"]):
            lines.append(f"| {k} | {v['speeds']} | {v['setup']:.3f} | {v['equilibrium']:.3f} | {v['operators']:.3f} | "
                         f"{v['eigen']:.3f} | {v['labels']:.3f} | {v['seconds']:.3f} |")
        lines += ["", f"CLI wall times: {', '.join(f'{x:.2f}' for x in T['cli'])} s; CPU times: "
                  f"{', '.join(f'{x:.2f}' for x in T['cpu'])} s; yardstick (CPU) before/after: "
                  f"{T['yardstick_ms'][0]:.2f} / {T['yardstick_ms'][1]:.2f} ms."]
    if "demo" in R:
        D = R["demo"]
        lines += ["", "### The demo run, per model (results.json of this run: its wall times × the process's CPU/wall "
                  f"= {R['demo']['share']:.2f}, i.e. CPU seconds estimated, s)", "",
                  "| model | DOFs | set-up | equilibrium | operators | eigen | labels | speeds total | "
                  "median per speed > 0 |", "|---|---|---|---|---|---|---|---|---|"]
        for k, v in D["models"].items():
            lines.append(f"| {k} | {v['ndofs']} | {v['setup']:.2f} | {v['equilibrium']:.2f} | {v['operators']:.2f} | "
                         f"{v['eigen']:.2f} | {v['labels']:.2f} | {v['total']:.2f} | {v['per_speed_median']:.3f} |")
        lines += ["", f"Wall {D['wall']:.1f} s (results.json `wall_seconds` {D['wall_seconds_json']:.1f} s); "
                  f"CPU {D['cpu']:.1f} s; yardstick (CPU) before/after: {D['yardstick_ms'][0]:.2f} / {D['yardstick_ms'][1]:.2f} ms."
                  + (f"  A warm-up run before it, not counted: {D['warmup_wall']:.1f} s." if D.get("warmup_wall")
                     else "")]
    if "profile" in R:
        F = R["profile"]
        lines += ["", f"### Profile: {F['case']}, one speed at ω0 from rest", "",
                  f"cProfile with the process's CPU time as its clock, the model built and warmed beforehand; "
                  f"{F['header']} (the profiler's overhead included).  Own time by file: "
                  + ", ".join(f"{k} {100 * v:.0f} %" for k, v in F.get("own_shares", {}).items()) + ".",
                  "", "Top functions by cumulative time:", "", "```", F["cumulative"], "```", "",
                  "Top functions by own time:", "", "```", F["tottime"], "```"]
    lines += ["", "Written by `bench/performance.py` (`sh bench/peers_venv.sh` first)."]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--repeats", type=int, default=15, help="rounds of bench/peers.py (at least 15)")
    ap.add_argument("--tables-runs", type=int, default=3)
    ap.add_argument("--skip", nargs="*", default=[], choices=["tables", "demo", "solid", "profile"])
    ap.add_argument("--solid", action="store_true", help="only the solid's measurement, JSON on stdout")
    ap.add_argument("--page-only", action="store_true", help="performance.md again from performance.json")
    ap.add_argument("--only", nargs="+", choices=["peers", "tables", "demo", "solid", "profile"],
                    help="re-measure only these rows; the others are kept from performance.json (the page says which)")
    args = ap.parse_args(argv)
    if args.solid:
        print(json.dumps(solid_measure()))
        return 0
    out = Path(args.out)
    if args.page_only:
        doc = json.loads((out / "performance.json").read_text())
        if (out / "solid3d_large.json").exists():
            doc["rest"]["large"] = json.loads((out / "solid3d_large.json").read_text())
        (out / "performance.md").write_text(page(doc["peers"], doc["rest"]) + "\n")
        return 0
    kept, load0, mark = {}, os.getloadavg()[0], busy_since_boot()
    if args.only:
        previous = json.loads((out / "performance.json").read_text())
        args.skip = [k for k in ("tables", "demo", "solid", "profile") if k not in args.only]
        kept = {k: v for k, v in previous["rest"].items() if k in args.skip}
    P = peers.measure(max(args.repeats, 15)) if not args.only or "peers" in args.only else previous["peers"]
    R, skipped = {}, {}
    from rotblade.models.beams import compiled
    R["compiled"] = {"library": compiled.library() is not None, "reason": compiled.reason()}

    def row(name, fn):
        """fn() into R[name]; a row that runs past its bound is recorded as skipped, not fatal."""
        try:
            R[name] = fn()
        except subprocess.TimeoutExpired as e:
            skipped[name] = f"not run to the end: past {e.timeout:.0f} s wall on this loaded machine"
            print(f"{name}: {skipped[name]}", flush=True)

    compile_bytecode()
    with tempfile.TemporaryDirectory(prefix="rotblade-perf-") as d:
        stick = Yardstick(d)
        try:
            if "tables" not in args.skip:
                def tables():
                    command = ["tables", "--out", str(Path(d) / "tables")]
                    modules = library_modules(command + ["--quiet"], WALL_BOUND)
                    runs, floor = [], []
                    for _ in range(args.tables_runs):      # each CLI run beside a process that only imports
                        floor.append(library_floor(modules, WALL_BOUND))
                        runs.append(run_cli(command, WALL_BOUND))
                    cli, cpu = [w for w, _ in runs], [c for _, c in runs]
                    own = [c - f for c, f in zip(cpu, floor)]
                    return {"cli": cli, "cli_median": float(np.median(cli)), "cpu": cpu,
                            "cpu_median": float(np.median(cpu)), "floor": floor,
                            "floor_median": float(np.median(floor)), "own_median": float(np.median(own)),
                            "libraries": sorted({m.split(".")[0] for m in modules}),
                            "inprocess": tables_inprocess()}

                def tables_row():
                    out, ys = bracket(stick, tables)
                    return dict(out, yardstick_ms=ys)
                row("tables", tables_row)
            if "demo" not in args.skip:
                def demo_row():
                    warm, _ = run_cli(["run", str(ROOT / "scenes" / "maqueda2007.toml"), "--out",
                                       str(Path(d) / "warm"), "--quiet"], WALL_BOUND)
                    runs, ys = bracket(stick, lambda: [demo_run(d, WALL_BOUND) for _ in range(DEMO_RUNS)])
                    out = sorted(runs, key=lambda r: r["cpu"])[len(runs) // 2]     # the median run, its parts
                    return dict(out, yardstick_ms=ys, warmup_wall=warm, cpu_runs=[r["cpu"] for r in runs],
                                wall_runs=[r["wall"] for r in runs],
                                gebt_label_shares=[r["models"]["gebt"]["labels"] / r["models"]["gebt"]["total"]
                                                   for r in runs])
                row("demo", demo_row)
            if "solid" not in args.skip:
                def solid_row():
                    pair, ys = bracket(stick, lambda: solid_pair(WALL_BOUND))
                    return dict(pair, yardstick_ms=ys)
                row("solid", solid_row)
        finally:
            stick.close()
    if "profile" not in args.skip:
        R["profile"] = profile_gebt()
        R["idle_wake"] = idle_wake()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    R["skipped"] = skipped
    if args.only:
        R["partial"] = {"rows": list(args.only), "conditions": conditions(load0, os.getloadavg()[0], others_share(mark))}
        R = {**kept, **R}
    if (out / "solid3d_large.json").exists():          # bench/solid3d_large.py's measurement (its own run)
        R["large"] = json.loads((out / "solid3d_large.json").read_text())
    text = page(P, R)
    (out / "performance.md").write_text(text + "\n")
    (out / "performance.json").write_text(json.dumps({"peers": P, "rest": R}, indent=1, default=str) + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
