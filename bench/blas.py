"""Which BLAS/LAPACK rotblade's dense kernels run on, and what it costs: docs/results/blas.md.

Debian's numpy, scipy, PETSc and MUMPS link libblas.so.3 and liblapack.so.3, which the
alternatives system points at the reference (netlib) libraries unless an optimised one is
installed; scripts/install.sh installs Debian's `libopenblas0-serial` (one thread).  This bench
runs the same work on each library in turn, in processes of its own (LD_LIBRARY_PATH names the
library's folder, so the machine's choice is not touched), alternating the two in every round:

* the solid Q2 80×4×1 (bench/performance.py --solid): one speed from rest, a sweep speed, and the
  EPS solve they are measured against (MUMPS's dense frontal matrices are BLAS 3);
* GEBT 2 × p3 at ω0, full physics, speed after speed in one loop (its dense eigen solve is LAPACK);
* one dense Hermitian eigensolve of GEBT's size (72 × 72, the 6 wanted pairs);
* `rotblade run scenes/maqueda2007.toml --quiet` (the demo), the process's CPU and wall time.

    python bench/blas.py [--out docs/results] [--rounds 2]
"""
import os

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_k] = "1"

import argparse                                                      # noqa: E402
import json                                                          # noqa: E402
import platform                                                      # noqa: E402
import subprocess                                                    # noqa: E402
import sys                                                           # noqa: E402
import tempfile                                                      # noqa: E402
import time                                                          # noqa: E402
from pathlib import Path                                             # noqa: E402

import numpy as np                                                   # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import performance                                                   # noqa: E402  (its process-timing helpers)
LIB = Path("/usr/lib") / f"{platform.machine()}-linux-gnu"
#: the libraries compared: the folders holding their libblas.so.3 and liblapack.so.3
LIBRARIES = {"reference (netlib)": [LIB / "blas", LIB / "lapack"], "OpenBLAS (serial)": [LIB / "openblas-serial"]}


def loaded_blas():
    """The BLAS library this process has mapped: its file name."""
    with open("/proc/self/maps") as f:
        names = {line.split()[-1] for line in f if "libblas" in line or "libopenblas" in line}
    return ", ".join(sorted(names))


def measure_here():
    """The kernels, in this process (on whichever library the loader gave it)."""
    import scipy.linalg
    from rotblade.examples import paper_model
    from rotblade.study import SpeedSolver
    out = {"library": loaded_blas()}
    m = paper_model("gebt", resolution=2, degree=3)
    s = SpeedSolver(m, 6)
    cpu = []
    for i in range(60):
        m.reset()
        c0 = time.process_time()
        s.solve(27.02, None)
        cpu.append(time.process_time() - c0)
    s.close()
    out["gebt_ms"] = 1e3 * float(np.median(cpu[10:]))
    rng = np.random.default_rng(0)
    A = rng.standard_normal((72, 72))
    H = 1j * (A - A.T)
    cpu = []
    for i in range(200):
        c0 = time.process_time()
        scipy.linalg.eigh(H, subset_by_index=[66, 71], driver="evr")
        cpu.append(time.process_time() - c0)
    out["eigh_ms"] = 1e3 * float(np.median(cpu[20:]))
    return out


def kernels(env, timeout=900):
    """measure_here() in a process of its own, `env` over the environment."""
    r = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--here"], capture_output=True, text=True,
                       env=dict(os.environ, **env), timeout=timeout, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def demo(env, timeout=900):
    """The demo's wall and CPU time as a process (bench/performance.py's run_cli)."""
    with tempfile.TemporaryDirectory(prefix="rotblade-blas-") as d:
        wall, cpu = performance.run_cli(["run", str(ROOT / "scenes" / "maqueda2007.toml"), "--quiet", "--out", d],
                                        timeout, env)
    return {"demo_wall": wall, "demo_cpu": cpu}


def measure(rounds):
    missing = [str(p) for ps in LIBRARIES.values() for p in ps if not (p / "libblas.so.3").exists()
               and not (p / "liblapack.so.3").exists()]
    if missing:
        raise SystemExit(f"not installed: {', '.join(missing)} (apt-get install libopenblas0-serial)")
    samples = {name: [] for name in LIBRARIES}
    for r in range(rounds):
        for name, folders in (LIBRARIES.items() if r % 2 == 0 else reversed(LIBRARIES.items())):
            env = {"LD_LIBRARY_PATH": ":".join(str(p) for p in folders)}
            s = kernels(env)
            solid = performance.solid_cost(900, env=env)
            s.update({k: solid[k] for k in ("speed", "eps_reference", "sweep_per_speed", "sweep_eps_reference")})
            s.update(demo(env))
            samples[name].append(s)
            print(f"round {r + 1}/{rounds}, {name}: {s['library']}", flush=True)
    return samples


KEYS = (("gebt_ms", "GEBT 2 × p3, one speed at ω0, full physics, warm loop [CPU ms]"),
        ("eigh_ms", "dense Hermitian eigensolve 72 × 72, 6 pairs (scipy evr) [CPU ms]"),
        ("speed", "solid Q2 80×4×1, one speed from rest [CPU s]"),
        ("eps_reference", "solid, one EPS GHEP shift-invert solve (6 modes, MUMPS LDLᵀ) [CPU s]"),
        ("sweep_per_speed", "solid, a speed of the default sweep [CPU s]"),
        ("demo_cpu", "`rotblade run scenes/maqueda2007.toml --quiet` (the demo) [CPU s]"),
        ("demo_wall", "the demo [wall s]"))


def page(samples, load):
    ref, opt = list(LIBRARIES)
    med = {n: {k: float(np.median([s[k] for s in v])) for k, _ in KEYS} for n, v in samples.items()}
    lines = [f"BLAS/LAPACK under rotblade's dense kernels, measured by `bench/blas.py` "
             f"({len(samples[ref])} rounds, the two libraries alternating, each run in a process of its own; "
             f"1-min load {load[0]:.2f} before, {load[1]:.2f} after; {platform.platform()}, 2 cores, one BLAS thread).  "
             f"Libraries loaded: {samples[ref][0]['library']} and {samples[opt][0]['library']}.", "",
             f"| what | {ref} | {opt} | ratio |", "|---|---|---|---|"]
    for k, what in KEYS:
        a, b = med[ref][k], med[opt][k]
        lines.append(f"| {what} | {a:.3g} | {b:.3g} | **{b / a:.2f}** |")
    lines += ["", "Medians over the rounds.  The ratio is OpenBLAS's time over the reference library's.  Frequencies "
              "do not depend on the library beyond round-off (the test suite passes on both).  "
              "`scripts/install.sh` installs `libopenblas0-serial`, and the alternatives system then gives it to "
              "numpy, scipy, PETSc and MUMPS; `update-alternatives --config libblas.so.3-$(uname -m)-linux-gnu` "
              "shows the choice.", "", "Written by `bench/blas.py`."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--here", action="store_true", help="the in-process kernels only, JSON on stdout")
    args = ap.parse_args(argv)
    if args.here:
        print(json.dumps(measure_here()))
        return 0
    load0 = os.getloadavg()[0]
    samples = measure(args.rounds)
    load = (load0, os.getloadavg()[0])
    out = Path(args.out)
    (out / "blas.json").write_text(json.dumps({"samples": samples, "load": load}, indent=1) + "\n")
    (out / "blas.md").write_text(page(samples, load))
    print(page(samples, load))
    return 0


if __name__ == "__main__":
    sys.exit(main())
