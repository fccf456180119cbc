"""Side by side with a peer code: pyBModes and rotblade's GEBT on the paper's blade, one speed, in one run.

pyBModes (a Euler–Bernoulli blade code from PyPI; no Coriolis, no shear) runs in the bench's own
venv (`sh bench/peers_venv.sh` creates bench/.venv-peers), as a worker process of this script
(bench/peers_pybmodes.py) that times its own solves, so interpreter start-up and imports are not
counted.  rotblade runs in this process, through the library.

"One speed", the same for both: the model is built once; then each timed call solves the blade at
ω0 = 27.02 rad/s from rest.  pyBModes: `run_fem` on the parsed deck with `rot_rpm` set (what its
own Campbell sweep does per speed: assembly with the centrifugal tension, the eigen solve, the mode
shapes), 6 modes, the section file read once; beside it pyBModes' documented call with its
defaults, `RotatingBlade.run()` (20 modes, input checks, the section file re-read).  rotblade: `rotblade.study.SpeedSolver.solve(ω0)` after `model.reset()` (not timed) —
the Newton equilibrium, the operators K, G, M, the eigen solve, and the labels, which are
reported apart.  A dense LAPACK solve of the same linearisation is the floor: scipy.linalg.eig of
the 2N × 2N companion pencil of (K + λG + λ²M) with eigenvectors (Coriolis on), scipy.linalg.eigh
of (K, M) (Coriolis off), on the matrices of the GEBT case at ω0.

The items are timed in turn, round after round (A B C … A B C …), after two rounds not counted;
each item's ratio to pyBModes (10 elements) is taken within its round and the median of those
ratios is quoted, so a comparison holds while the load of the machine drifts.  BLAS and OpenMP run
one thread in both processes.

Errors at ω0 are against each code's own converged solution (pyBModes 320 elements; GEBT 64 elements
of degree 4, Coriolis on and off), worst of flap 1, flap 2 (and lag 1 apart); the difference of
the converged solutions from each other and from the paper's Tables 2 and 4 is in the page.

    python bench/peers.py [--out docs/results] [--repeats 21]
    python bench/peers.py --page-only          # peers.md and peers.png again from peers.json

Writes peers.md, peers.json and peers.png.
"""
import os

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_k] = "1"            # before numpy is imported; the worker gets the same

import argparse                                                      # noqa: E402
import json                                                          # noqa: E402
import re                                                            # noqa: E402
import subprocess                                                    # noqa: E402
import sys                                                           # noqa: E402
import tempfile                                                      # noqa: E402
import time                                                          # noqa: E402
from pathlib import Path                                             # noqa: E402

import numpy as np                                                   # noqa: E402

from machine import busy_since_boot, conditions, others_share, quiet  # noqa: E402  (bench/machine.py)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
VENV = Path(os.environ.get("PEERS_VENV", HERE / ".venv-peers"))
FAMILIES = ("flap1", "flap2", "lag1")
OMEGA0 = 27.02
NMODES = 6                       # the scene's default [output] modes, for both codes
PYBMODES_MAIN = 10               # the pyBModes case: the reference of every ratio
WARM_CALLS = 20                  # speeds in a row per block of the warm (sweep-like) comparison
PYBMODES_SWEEP = (5, 10, 20, 40)
PYBMODES_CONVERGED = 320
GEBT_CASES = ((2, 3), (3, 3), (2, 4), (4, 3))      # (elements, degree); (4, 3) is the paper's 72 DOFs
GEBT_CONVERGED = (64, 4)

#: the NREL 5-MW blade: the BModes deck pyBModes ships (peers_pybmodes.EXAMPLES), read by both codes
#: (rotblade: rotblade.readers.bmodes), one speed at rated, 12.1 rpm, from rest
OMEGA_5MW = 12.1 * np.pi / 30.0
PYBMODES_5MW = (10, 20, 40, 80)        # equispaced elements (pyBModes' refine_deck_mesh)
PYBMODES_5MW_MAIN = 20                 # the deck's own element count: the reference of this blade's ratios
GEBT_5MW = ((5, 3), (10, 3), (20, 3))
GEBT_5MW_CONVERGED = (64, 4)


# -- pyBModes worker ---------------------------------------------------------------------------
class PyBModes:
    """bench/peers_pybmodes.py in the bench venv, kept alive; one JSON request and answer a line."""

    def __init__(self, venv=VENV):
        python = Path(venv) / "bin" / "python"
        if not python.exists():
            raise SystemExit(f"{python} not found: create the bench venv with `sh bench/peers_venv.sh`")
        self.proc = subprocess.Popen([str(python), str(HERE / "peers_pybmodes.py")], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, text=True, env=dict(os.environ))
        hello = self._read()
        self.version, self.numpy = hello["pybmodes"], hello["numpy"]

    def _read(self):
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError("the pyBModes worker ended (see its messages above)")
        ans = json.loads(line)
        if "error" in ans:
            raise RuntimeError(ans["error"])
        return ans

    def ask(self, **req):
        self.proc.stdin.write(json.dumps(req) + "\n")
        self.proc.stdin.flush()
        return self._read()

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.write(json.dumps({"cmd": "quit"}) + "\n")
            self.proc.stdin.close()
            self.proc.wait(timeout=30)


def pybmodes_families(modes):
    """(flap 1, flap 2, lag 1) [rad/s] of pyBModes' modes, by dominant participation."""
    flap = [m["frequency_rad_s"] for m in modes if m["flap"] >= max(m["edge"], m["torsion"])]
    edge = [m["frequency_rad_s"] for m in modes if m["edge"] > max(m["flap"], m["torsion"])]
    return np.array([flap[0], flap[1], edge[0]])


# -- the items timed ---------------------------------------------------------------------------
class PyBModesItem:
    """pyBModes on `elements` elements: the paper blade's deck written from `blade`, or (`deck`, a .bmi
    pyBModes ships) that deck re-gridded; one speed at `omega`."""

    def __init__(self, worker, folder, blade, elements, api=False, deck=None, omega=OMEGA0):
        self.worker, self.elements, self.api, self.omega = worker, elements, api, omega
        if deck is None:
            ans = worker.ask(cmd="deck", dir=str(folder), blade=blade, elements=elements)
        else:
            ans = worker.ask(cmd="refined", bmi=deck, elements=elements)
        self.bmi, self.ndofs = ans["bmi"], ans["ndofs"]
        self.name = f"pyBModes {elements} el." + (", `RotatingBlade.run()` defaults" if api else "")
        self.kind, self.coriolis = "pybmodes", False
        self.reference = ("pybmodes", False)

    def once(self):
        ans = self.worker.ask(cmd="solve", bmi=self.bmi, omega=self.omega, modes=NMODES, repeats=1, api=self.api)
        self.freqs = pybmodes_families(ans["modes"])
        return {"total": ans["seconds"][0], "cpu": ans["cpu_seconds"][0]}

    def warm(self, calls):
        """CPU seconds of `calls` consecutive speeds, each timed (pyBModes' worker loops)."""
        ans = self.worker.ask(cmd="solve", bmi=self.bmi, omega=self.omega, modes=NMODES, repeats=calls, api=self.api)
        return ans["cpu_seconds"]


#: the name of the GEBT row with pyBModes' physics: no Coriolis, the centrifugal tension of the undeformed
#: blade (BModes' axial force), i.e. rotblade's `equilibrium = "linear_prestress"`
PYBMODES_PHYSICS = "GEBT 2 × p3, Coriolis off, linear prestress (pyBModes' physics)"


def gebt_model(elements, degree, coriolis, equilibrium="nonlinear", deck=None):
    """rotblade's GEBT on the paper blade, or on the blade of a BModes `deck` as `rotblade run deck.bmi`
    reads it (hub radius, precone, pitch from the file)."""
    if deck is None:
        from rotblade.examples import paper_model
        from rotblade.models.spec import Effects
        return paper_model("gebt", effects=Effects(coriolis=coriolis, equilibrium=equilibrium),
                           resolution=elements, degree=degree)
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import blade_file_scene, parse
    raw = blade_file_scene(deck)
    raw["model"] = [{"name": "gebt", "type": "gebt", "resolution": elements, "degree": degree}]
    raw["effects"] = {"coriolis": coriolis, "equilibrium": equilibrium}
    scene = parse(raw, path=str(deck))
    return registry.build(scene.models[0], scene, MPI.COMM_WORLD)


class GEBTItem:
    def __init__(self, elements, degree, coriolis, equilibrium="nonlinear", deck=None, omega=OMEGA0):
        from rotblade.study import SpeedSolver
        self.model = gebt_model(elements, degree, coriolis, equilibrium, deck)
        self.omega = omega
        self.solver = SpeedSolver(self.model, NMODES)
        self.ndofs, self.coriolis, self.kind = self.model.ndofs, coriolis, "gebt"
        self.reference = ("gebt" if equilibrium == "nonlinear" else "gebt " + equilibrium, coriolis)
        self.name = f"GEBT {elements} × p{degree}, Coriolis {'on' if coriolis else 'off'}"
        if equilibrium != "nonlinear":
            self.name = PYBMODES_PHYSICS if (elements, degree, coriolis) == (2, 3, False) else \
                f"{self.name}, {equilibrium.replace('_', ' ')}"
        self.elements, self.degree = elements, degree

    def once(self):
        from rotblade.study import pick_families
        self.model.reset()
        c0, t0 = time.process_time(), time.perf_counter()
        res = self.solver.solve(self.omega, None)
        total, cpu = time.perf_counter() - t0, time.process_time() - c0
        p = pick_families(res.modes)
        self.freqs = np.array([p[k].frequency_rad_s for k in FAMILIES])
        s = dict(res.seconds)
        s["total"], s["cpu"] = total, cpu
        s["newton_iterations"] = (res.equilibrium or {}).get("iterations")
        s["continuation_steps"] = len((res.equilibrium or {}).get("continuation_steps") or [])
        return s

    def warm(self, calls):
        return [self.once()["cpu"] for _ in range(calls)]

    def operators(self):
        """K, G, M at the equilibrium at ω0 (the model is left there)."""
        self.model.reset()
        self.solver.solve(self.omega, None)
        return self.model.operators(self.omega)


class DenseItem:
    """One dense LAPACK solve of the linearisation of a GEBT case's K, G, M at ω0."""

    def __init__(self, gebt):
        import scipy.linalg
        self.la = scipy.linalg
        K, G, M = gebt.operators()
        n = K.shape[0]
        self.coriolis, self.kind, self.ndofs = G is not None, "dense", n
        if self.coriolis:
            I, Z = np.eye(n), np.zeros((n, n))
            self.A = np.block([[Z, I], [-K, -G]])
            self.B = np.block([[I, Z], [Z, M]])
            self.name = f"dense eig of the {2 * n}×{2 * n} linearisation (GEBT {gebt.elements} × p{gebt.degree})"
        else:
            self.K, self.M = np.array(K), np.array(M)
            self.name = f"dense eigh of K, M {n}×{n} (GEBT {gebt.elements} × p{gebt.degree}, Coriolis off)"
        self.freqs = None

    def once(self):
        c0, t0 = time.process_time(), time.perf_counter()
        if self.coriolis:
            self.la.eig(self.A, self.B)
        else:
            self.la.eigh(self.K, self.M)
        return {"total": time.perf_counter() - t0, "cpu": time.process_time() - c0}


def converged_references(worker, folder, blade):
    """Each code's own converged (flap 1, flap 2, lag 1) at ω0 and at rest."""
    from rotblade.examples import paper_model
    from rotblade.models.spec import Effects
    from rotblade.study import modes_at, pick_families
    ref = {}
    deck = worker.ask(cmd="deck", dir=str(folder), blade=blade, elements=PYBMODES_CONVERGED)
    for omega in (0.0, OMEGA0):
        ans = worker.ask(cmd="solve", bmi=deck["bmi"], omega=omega, modes=NMODES, repeats=1)
        ref[("pybmodes", False, omega)] = pybmodes_families(ans["modes"])
    for kind, coriolis, equilibrium in (("gebt", True, "nonlinear"), ("gebt", False, "nonlinear"),
                                        ("gebt linear_prestress", False, "linear_prestress")):
        m = paper_model("gebt", effects=Effects(coriolis=coriolis, equilibrium=equilibrium),
                        resolution=GEBT_CONVERGED[0], degree=GEBT_CONVERGED[1])
        for omega, modes in zip((0.0, OMEGA0), modes_at(m, [0.0, OMEGA0], NMODES)):
            p = pick_families(modes)
            ref[(kind, coriolis, omega)] = np.array([p[k].frequency_rad_s for k in FAMILIES])
    return ref


def interleaved(main, others, repeats, warmup, log, label):
    """Rounds of main, X1, main, X2, …, Xn, main: each item between two readings of the reference `main`.
    ({id: [samples]}, {id: {"total": [ratios], "cpu": [ratios]}}) of the counted rounds."""
    items = [main, *others]
    samples = {id(i): [] for i in items}
    ratios = {id(i): {"total": [], "cpu": []} for i in items}
    for r in range(warmup + repeats):
        ref_s = [main.once()]
        for i in others:
            s = i.once()
            ref_s.append(main.once())
            if r >= warmup:
                samples[id(i)].append(s)
                for key in ("total", "cpu"):
                    ratios[id(i)][key].append(s[key] / np.sqrt(ref_s[-2][key] * ref_s[-1][key]))
        if r >= warmup:
            samples[id(main)].extend(ref_s)
            for key in ("total", "cpu"):
                ratios[id(main)][key].extend([1.0] * len(ref_s))
        if r == warmup or (r + 1) % 5 == 0:
            log(f"{label} round {r + 1}/{warmup + repeats}: {main.name} "
                f"{1e3 * np.median([x['total'] for x in ref_s]):.2f} ms", flush=True)
    return samples, ratios


def table_rows(items, samples, ratios, ref, omega, warm=None):
    """One row per item: DOFs, times and ratios (median, min, max over the rounds), the GEBT parts, and
    the errors against the item's own code's converged solution `ref[(kind, coriolis, omega)]`."""
    rows = []
    for i in items:
        ss = samples[id(i)]
        tot, cpu = np.array([s["total"] for s in ss]), np.array([s["cpu"] for s in ss])
        rw, rc = np.array(ratios[id(i)]["total"]), np.array(ratios[id(i)]["cpu"])
        row = {"what": i.name, "kind": i.kind, "coriolis": i.coriolis, "ndofs": i.ndofs,
               "ms_median": 1e3 * float(np.median(tot)), "ms_min": 1e3 * float(tot.min()),
               "ms_max": 1e3 * float(tot.max()), "cpu_ms_median": 1e3 * float(np.median(cpu)),
               "ratio_median": float(np.median(rw)), "ratio_min": float(rw.min()), "ratio_max": float(rw.max()),
               "cpu_ratio_median": float(np.median(rc)), "cpu_ratio_min": float(rc.min()),
               "cpu_ratio_max": float(rc.max()), "rounds_ratio": rw.tolist(), "rounds_cpu_ratio": rc.tolist(),
               "rounds_ms": (1e3 * tot).tolist()}
        if i.kind == "gebt":
            for part in ("equilibrium", "operators", "eigen", "labels"):
                row[f"{part}_ms"] = 1e3 * float(np.median([s[part] for s in ss]))
                # the part's share of the speed's wall time, of its CPU time: the part in CPU ms
                row[f"{part}_cpu_ms"] = 1e3 * float(np.median([s[part] / s["total"] * s["cpu"] for s in ss]))
            # the speed without the labels, its share of the speed's wall time applied to the CPU ratio
            share = np.array([(s["total"] - s["labels"]) / s["total"] for s in ss])
            row["ms_without_labels"] = 1e3 * float(np.median(tot * share))
            row["cpu_ratio_without_labels"] = float(np.median(rc * share))
            row["newton_iterations"] = ss[-1]["newton_iterations"]
            row["continuation_steps"] = ss[-1]["continuation_steps"]
            row["elements"], row["degree"] = i.elements, i.degree
        if i.kind == "pybmodes":
            row["elements"], row["api"] = i.elements, i.api
        if warm and id(i) in warm:
            row.update(warm[id(i)])
        if i.freqs is not None:
            own = ref[(*i.reference, omega)]
            err = i.freqs / own - 1.0
            row["frequencies"] = [float(f) for f in i.freqs]
            row["error_flap"] = float(np.max(np.abs(err[:2])))
            row["error_lag"] = float(abs(err[2]))
            row["errors"] = [float(e) for e in err]
        rows.append(row)
    return rows


def _reference_doc(ref):
    return {f"{k[0]}|coriolis={k[1]}|omega={k[2]}": [float(x) for x in v] for k, v in ref.items()}


def measure(repeats=21, warmup=2, log=print):
    """The whole comparison: a dict with the rows (per item: DOFs, errors, times, ratios), the
    references and the conditions.  bench/performance.py calls this for its same-run figures."""
    from rotblade.models.beams import paper
    blade = dict(paper.BLADE)
    load0, mark = os.getloadavg()[0], busy_since_boot()
    worker = PyBModes()
    try:
        with tempfile.TemporaryDirectory(prefix="rotblade-peers-") as d:
            ref = converged_references(worker, d, blade)
            items = [PyBModesItem(worker, d, blade, n) for n in PYBMODES_SWEEP]
            items.append(PyBModesItem(worker, d, blade, PYBMODES_MAIN, api=True))
            gebt = [GEBTItem(e, p, c) for e, p in GEBT_CASES for c in (True, False)]
            gebt.append(GEBTItem(*GEBT_CASES[0], False, equilibrium="linear_prestress"))
            items += gebt
            items += [DenseItem(g) for g in gebt if (g.elements, g.degree) == GEBT_CASES[0] and g.reference[0] == "gebt"]
            main = next(i for i in items if i.kind == "pybmodes" and i.elements == PYBMODES_MAIN and not i.api)
            others = [i for i in items if i is not main]
            samples, ratios = interleaved(main, others, repeats, warmup, log, "paper blade")
            warm = warm_blocks(main, [i for i in others if hasattr(i, "warm")])
    finally:
        worker.close()
    load1, others = os.getloadavg()[0], others_share(mark)       # the worker waited for: its CPU is ours
    rows = table_rows(items, samples, ratios, ref, OMEGA0, warm)
    return {"rows": rows, "reference": _reference_doc(ref),
            "pybmodes_version": worker.version, "pybmodes_numpy": worker.numpy,
            "repeats": repeats, "warmup": warmup, "conditions": conditions(load0, load1, others),
            "loaded": not quiet(load0, load1, others), "load": [load0, load1], "others_share": others, "main": main.name}


def deck_with(deck, path, **factors):
    """A copy of BModes `deck` at `path` (rotblade.readers.bmodes.write) with section columns scaled by `factors`."""
    from rotblade import readers
    from rotblade.readers import bmodes
    bf = readers.read(deck)
    text = Path(deck).read_text()
    sec = Path(deck).parent / re.search(r"'([^']+)'\s+sec_props_file", text).group(1)
    _, cols, _ = bmodes.read_section_file(sec)
    cols = {k: v * factors.get(k, 1.0) for k, v in cols.items()}
    bmodes.write(path, cols, radius=bf.length + bf.hub_radius, hub_rad=bf.hub_radius,
                 rot_rpm=bf.rotor_speed * 30.0 / np.pi, precone=np.degrees(bf.precone), title="EA / 1e4")
    if bf.pitch:
        raise ValueError("deck_with: a deck with a pitch setting is not copied")
    return path


def measure_nrel5mw(repeats=21, warmup=2, log=print):
    """The NREL 5-MW blade, pyBModes' own deck in both codes, one speed at 12.1 rpm from rest: pyBModes
    at PYBMODES_5MW elements (the reference of the ratios: PYBMODES_5MW_MAIN, the deck's own count), GEBT
    at GEBT_5MW with the full physics (nonlinear equilibrium, Coriolis) and with pyBModes' (linear
    prestress, no Coriolis); errors against each code's converged solution (pyBModes 320 elements, GEBT
    GEBT_5MW_CONVERGED with the same physics)."""
    from rotblade.study import modes_at, pick_families
    load0, mark = os.getloadavg()[0], busy_since_boot()
    worker = PyBModes()
    try:
        deck = worker.ask(cmd="example", name="nrel5mw")["bmi"]
        ref = {}
        conv = worker.ask(cmd="refined", bmi=deck, elements=PYBMODES_CONVERGED)
        ans = worker.ask(cmd="solve", bmi=conv["bmi"], omega=OMEGA_5MW, modes=NMODES, repeats=1)
        ref[("pybmodes", False, OMEGA_5MW)] = pybmodes_families(ans["modes"])
        for kind, coriolis, equilibrium in (("gebt", True, "nonlinear"), ("gebt linear_prestress", False,
                                                                          "linear_prestress")):
            m = gebt_model(*GEBT_5MW_CONVERGED, coriolis, equilibrium, deck)
            p = pick_families(modes_at(m, OMEGA_5MW, NMODES))
            ref[(kind, coriolis, OMEGA_5MW)] = np.array([p[k].frequency_rad_s for k in FAMILIES])
        items = [PyBModesItem(worker, None, None, n, deck=deck, omega=OMEGA_5MW) for n in PYBMODES_5MW]
        for e, p in GEBT_5MW:
            items.append(GEBTItem(e, p, True, deck=deck, omega=OMEGA_5MW))
            items.append(GEBTItem(e, p, False, equilibrium="linear_prestress", deck=deck, omega=OMEGA_5MW))
        for i in items:
            if i.kind == "gebt" and i.reference[0] != "gebt":
                i.name = f"GEBT {i.elements} × p{i.degree}, pyBModes' physics (linear prestress, no Coriolis)"
        # the same deck with EA / 1e4 (EA L²/EI 3.8e5 instead of 3.8e9): what the rigid placeholder costs the
        # nonlinear equilibrium; errors against the deck's own reference
        with tempfile.TemporaryDirectory(prefix="rotblade-peers-") as d:
            softer = deck_with(deck, Path(d) / "ea_over_1e4.bmi", axial_stff=1e-4)
            item = GEBTItem(*GEBT_5MW[1], True, deck=softer, omega=OMEGA_5MW)
        item.name += ", the deck's EA / 1e4"
        items.append(item)
        main = next(i for i in items if i.kind == "pybmodes" and i.elements == PYBMODES_5MW_MAIN)
        others = [i for i in items if i is not main]
        samples, ratios = interleaved(main, others, repeats, warmup, log, "NREL 5-MW")
    finally:
        worker.close()
    load1, others = os.getloadavg()[0], others_share(mark)
    return {"rows": table_rows(items, samples, ratios, ref, OMEGA_5MW), "reference": _reference_doc(ref),
            "deck": "pybmodes/" + "/".join(Path(deck).parts[-5:]), "repeats": repeats, "warmup": warmup,
            "conditions": conditions(load0, load1, others), "loaded": not quiet(load0, load1, others),
            "main": main.name, "omega": OMEGA_5MW}


def warm_blocks(main, items, rounds=5, calls=WARM_CALLS):
    """Each item (and the reference `main`) as a sweep makes it, speed after speed in one loop: blocks of
    `calls` consecutive speeds, each timed, alternating main, X1, main, X2, …, main in each of `rounds`
    rounds.  A block's figure is the median CPU time of its speeds after the first two; its ratio is that
    over the geometric mean of the neighbouring main blocks.  {id(item): {"warm_cpu_ms", "warm_cpu_ratio_*"}}."""
    block = lambda item: float(np.median(item.warm(calls)[2:]))      # noqa: E731
    times = {id(i): [] for i in [main, *items]}
    ratios = {id(i): [] for i in [main, *items]}
    for _ in range(rounds):
        before = block(main)
        times[id(main)].append(before)
        for i in items:
            t = block(i)
            after = block(main)
            times[id(i)].append(t)
            times[id(main)].append(after)
            ratios[id(i)].append(t / np.sqrt(before * after))
            before = after
    ratios[id(main)] = [1.0]
    return {k: {"warm_cpu_ms": 1e3 * float(np.median(times[k])), "warm_cpu_ratio_median": float(np.median(v)),
                "warm_cpu_ratio_min": float(np.min(v)), "warm_cpu_ratio_max": float(np.max(v))}
            for k, v in ratios.items()}


# -- the page ------------------------------------------------------------------------------------
def pct(x):
    return f"{100 * x:.3f}"


def page(doc):
    from rotblade.models.beams import paper
    rows, ref = doc["rows"], doc["reference"]
    R = {k: np.array(v) for k, v in ref.items()}
    pyb0, pybw = R["pybmodes|coriolis=False|omega=0.0"], R[f"pybmodes|coriolis=False|omega={OMEGA0}"]
    g0, gw = R["gebt|coriolis=False|omega=0.0"], R[f"gebt|coriolis=False|omega={OMEGA0}"]
    gwc = R[f"gebt|coriolis=True|omega={OMEGA0}"]
    tab = [np.array([paper.TABLE2[i][0], paper.TABLE3[i][0], paper.TABLE4[i][0]]) for i in (0, 10)]
    lines = [
        f"pyBModes {doc['pybmodes_version']} (numpy {doc['pybmodes_numpy']}, its own venv) and rotblade's GEBT, "
        f"the paper's blade at ω0 = {OMEGA0} rad/s, one speed from rest, {NMODES} modes; median of "
        f"{doc['repeats']} rounds after {doc['warmup']} not counted.  In each round every item is timed between "
        f"two readings of the reference, {doc['main']} (ref, A, ref, B, ref, …); its *ratio* is its time over the "
        "geometric mean of those two readings, and the median (min–max) of the ratios over the rounds is quoted.  "
        "Times are the process's CPU time (time.process_time: one BLAS thread, so it is the work done, and other "
        "jobs' use of the cores does not enter it) and the wall time (perf_counter, which on a loaded machine "
        "also counts the waits for a core).  Error: worst of flap 1 and flap 2 (lag 1 apart) against the same "
        f"code's converged solution (pyBModes {PYBMODES_CONVERGED} el.; GEBT {GEBT_CONVERGED[0]} × "
        f"p{GEBT_CONVERGED[1]} with the same Coriolis setting).", "",
        f"Conditions: {doc['conditions']}", "",
        "| what | DOFs | error flap 1/2 [%] | error lag 1 [%] | CPU ms per speed | ratio, CPU time | "
        "wall ms per speed, median (min–max) | ratio, wall time | warm loop: CPU ms per speed | warm loop: ratio |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        err = (pct(r["error_flap"]), pct(r["error_lag"])) if "error_flap" in r else ("—", "—")
        warm = (f"{r['warm_cpu_ms']:.2f} | {r['warm_cpu_ratio_median']:.2f} ({r['warm_cpu_ratio_min']:.2f}–"
                f"{r['warm_cpu_ratio_max']:.2f})") if "warm_cpu_ms" in r else "— | —"
        lines.append(f"| {r['what']} | {r['ndofs']} | {err[0]} | {err[1]} | {r['cpu_ms_median']:.2f} | "
                     f"**{r['cpu_ratio_median']:.2f}** ({r['cpu_ratio_min']:.2f}–{r['cpu_ratio_max']:.2f}) | "
                     f"{r['ms_median']:.2f} ({r['ms_min']:.2f}–{r['ms_max']:.2f}) | {r['ratio_median']:.2f} "
                     f"({r['ratio_min']:.2f}–{r['ratio_max']:.2f}) | {warm} |")
    lines += ["", f"*Warm loop*: each code as a Campbell sweep runs it, speed after speed in one loop — blocks of "
              f"{WARM_CALLS} consecutive speeds, alternating the reference and each item, 5 rounds; the median "
              "CPU time of a block's speeds after its first two, and its ratio to the neighbouring reference "
              "blocks.  The columns before time every item as a single call between two single calls of the "
              "reference in the other process, so each call starts with the caches and the interpreter's state "
              "left by the other: that costs rotblade's many small numpy calls more than pyBModes' few large ones."]
    lines += ["", "GEBT per speed, the parts: rotblade's own `seconds` of each speed as shares of the speed's CPU "
              "time (CPU ms, medians), and the ratio to pyBModes without the labels (CPU time):", "",
              "| GEBT | DOFs | Newton it. | equilibrium | operators | eigen | labels | total | "
              "ratio without labels, CPU |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["kind"] == "gebt":
            lines.append(f"| {r['what']} | {r['ndofs']} | {r['newton_iterations']} | {r['equilibrium_cpu_ms']:.2f} | "
                         f"{r['operators_cpu_ms']:.2f} | {r['eigen_cpu_ms']:.2f} | {r['labels_cpu_ms']:.2f} | "
                         f"{r['cpu_ms_median']:.2f} | {r['cpu_ratio_without_labels']:.2f} |")
    lines += ["", "The same blade in both codes (converged solutions, rad/s; the paper's GEBT column of Tables 2–4 "
              "beside them):", "",
              "| | flap 1, Ω = 0 | flap 2, Ω = 0 | lag 1, Ω = 0 | flap 1, ω0 | flap 2, ω0 | lag 1, ω0 |",
              "|---|---|---|---|---|---|---|",
              "| pyBModes | " + " | ".join(f"{x:.4f}" for x in np.r_[pyb0, pybw]) + " |",
              "| GEBT, Coriolis off | " + " | ".join(f"{x:.4f}" for x in np.r_[g0, gw]) + " |",
              "| GEBT, Coriolis on | " + " | ".join(f"{x:.4f}" for x in np.r_[g0, gwc]) + " |",
              "| paper, GEBT column | " + " | ".join(f"{x:.2f}" for x in np.r_[tab[0], tab[1]]) + " |",
              "| pyBModes / GEBT (Coriolis off) − 1 [%] | "
              + " | ".join(f"{100 * x:+.3f}" for x in np.r_[pyb0 / g0 - 1, pybw / gw - 1]) + " |",
              "| pyBModes / paper − 1 [%] | "
              + " | ".join(f"{100 * x:+.2f}" for x in np.r_[pyb0 / tab[0] - 1, pybw / tab[1] - 1]) + " |",
              "",
              f"The flap modes agree within {100 * np.max(np.abs(np.r_[pyb0[:2] / g0[:2], pybw[:2] / gw[:2]] - 1)):.3f} %: "
              "the same blade.  pyBModes' lag 1 is higher, by "
              f"{100 * (pyb0[2] / g0[2] - 1):.2f} % at rest and {100 * (pybw[2] / gw[2] - 1):.2f} % at ω0 (against GEBT "
              "with the Coriolis term off), because its element is Euler–Bernoulli (no shear deformation and no "
              "rotary inertia of bending: the deck's mass moments of inertia enter only its torsional inertia): "
              "the shear flexibility of the 0.335 m wide section, which GEBT has (as the 3D solid does), lowers "
              "lag 1.  The Coriolis term lowers "
              f"GEBT's lag 1 at ω0 by a further {100 * (1 - gwc[2] / gw[2]):.2f} %; pyBModes has no such term, so "
              "only GEBT with Coriolis off solves the same problem.  (The paper's own GEBT lag at rest, 26.34, is "
              f"{100 * (1 - tab[0][2] / g0[2]):.2f} % below rotblade's converged GEBT; its largest difference, "
              "docs/tables.md.)",
              "",
              "The deck pyBModes reads (a `.bmi` and its section file, written by bench/peers_pybmodes.py "
              "into a temporary folder): uniform section, ρA, ρI as the flap/edge mass moments of inertia, "
              "EI flap/edge, GJ with the Saint-Venant J of the rectangle, EA, no offsets, cantilevered root, "
              "equispaced elements.  Written by `bench/peers.py`; the figure is `peers.png`."]
    if "nrel5mw" in doc:
        lines += ["", *page_nrel5mw(doc["nrel5mw"], doc["pybmodes_version"])]
    return "\n".join(lines)


def page_nrel5mw(d, version):
    R = {k: np.array(v) for k, v in d["reference"].items()}
    w = d["omega"]
    pyb, gl, gn = (R[f"{k}|omega={w}"] for k in ("pybmodes|coriolis=False", "gebt linear_prestress|coriolis=False",
                                                  "gebt|coriolis=True"))
    hz = lambda v: " | ".join(f"{x / (2 * np.pi):.4f}" for x in v)            # noqa: E731
    rows = d["rows"]
    lines = ["## The NREL 5-MW blade", "",
             f"The deck pyBModes {version} ships ({d['deck']}: the BModes .bmi and its 49-station section file, "
             "Table 2-1 of Jonkman et al. 2009 without AdjBlMs, 61.5 m, hub radius 1.5 m, precone 2.5° upwind), read "
             "by both codes — rotblade through `rotblade.readers.bmodes`, as `rotblade run` reads a .bmi; pyBModes "
             f"re-gridded onto N equispaced elements by its own `refine_deck_mesh`.  One speed at 12.1 rpm "
             f"({w:.4f} rad/s) from rest, {NMODES} modes; median of {d['repeats']} rounds after {d['warmup']}, each "
             f"item between two readings of {d['main']} (the deck's own element count), as above; single calls "
             f"only.  Errors against each code's own converged solution: pyBModes {PYBMODES_CONVERGED} el., GEBT "
             f"{GEBT_5MW_CONVERGED[0]} × p{GEBT_5MW_CONVERGED[1]} with the same physics.", "",
             f"Conditions: {d['conditions']}", "",
             "| what | DOFs | error flap 1/2 [%] | error lag 1 [%] | CPU ms per speed | ratio, CPU time | "
             "wall ms per speed, median (min–max) | ratio, wall time | Newton it. (continuation steps) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        newton = (f"{r['newton_iterations']} ({r['continuation_steps']})" if r["kind"] == "gebt"
                  and r["newton_iterations"] is not None and "linear" not in r["what"] else "—")
        lines.append(f"| {r['what']} | {r['ndofs']} | {pct(r['error_flap'])} | {pct(r['error_lag'])} | "
                     f"{r['cpu_ms_median']:.2f} | **{r['cpu_ratio_median']:.2f}** ({r['cpu_ratio_min']:.2f}–"
                     f"{r['cpu_ratio_max']:.2f}) | {r['ms_median']:.2f} ({r['ms_min']:.2f}–{r['ms_max']:.2f}) | "
                     f"{r['ratio_median']:.2f} ({r['ratio_min']:.2f}–{r['ratio_max']:.2f}) | {newton} |")
    best = lambda kind, phys: min((r for r in rows if r["kind"] == kind and phys(r)),          # noqa: E731
                                  key=lambda r: r["error_flap"])
    pb = best("pybmodes", lambda r: True)
    same = [r for r in rows if r["kind"] == "gebt" and "linear" in r["what"] and r["error_flap"] <= pb["error_flap"]]
    g = min(same, key=lambda r: r["cpu_ms_median"]) if same else None
    lines += ["", "The converged solutions [Hz] (flap 1, flap 2, lag 1):", "",
              "| | flap 1 | flap 2 | lag 1 |", "|---|---|---|---|",
              f"| pyBModes, {PYBMODES_CONVERGED} el. | {hz(pyb)} |",
              f"| GEBT {GEBT_5MW_CONVERGED[0]} × p{GEBT_5MW_CONVERGED[1]}, pyBModes' physics | {hz(gl)} |",
              f"| GEBT {GEBT_5MW_CONVERGED[0]} × p{GEBT_5MW_CONVERGED[1]}, full physics | {hz(gn)} |",
              "| GEBT (pyBModes' physics) / pyBModes − 1 [%] | "
              + " | ".join(f"{100 * x:+.3f}" for x in gl / pyb - 1) + " |", ""]
    text = (f"pyBModes' error on this tabulated deck falls slowly and not steadily with its element count "
            f"(the table); its most accurate row here, {pb['what']}, is {pct(pb['error_flap'])} % off in flap at "
            f"{pb['cpu_ms_median']:.1f} CPU ms.  ")
    if g:
        text += (f"GEBT with the same physics is as accurate or better with {g['what'].split(',')[0]} "
                 f"({pct(g['error_flap'])} %) in {g['cpu_ms_median']:.2f} CPU ms: "
                 f"{pb['cpu_ratio_median'] / g['cpu_ratio_median']:.1f} × less time (the medians of the rounds' "
                 "ratios to the reference: the machine's speed drifts within a run).  ")
    full = [r for r in rows if r["kind"] == "gebt" and r["coriolis"] and "EA / 1e4" not in r["what"]
            and r["error_flap"] <= pb["error_flap"]]
    f = min(full, key=lambda r: r["cpu_ms_median"]) if full else None
    if f:
        text += (f"With its full physics (the nonlinear equilibrium from rest, Coriolis) GEBT is as accurate or "
                 f"better with {f['what'].split(',')[0]} ({pct(f['error_flap'])} %) in {f['cpu_ms_median']:.1f} CPU "
                 f"ms: {f['cpu_ratio_median'] / pb['cpu_ratio_median']:.2f} × pyBModes' time.  ")
    soft = next((r for r in rows if "EA / 1e4" in r["what"]), None)
    hard = next((r for r in rows if soft and r["kind"] == "gebt" and r["ndofs"] == soft["ndofs"]
                 and r["coriolis"] and r is not soft), None)
    text += ("The nonlinear equilibrium is solved from rest.  The deck's EA is a "
             "placeholder for an inextensible blade (1.8e16 N, EA L²/EI = 3.8e9, where real blades have 1e3–1e4): "
             "Newton's first step from rest raises the residual some 2e5-fold, the next brings it back, and "
             "Newton's divergence test waits for a second iteration above 1e4 times the load before it calls "
             "that divergence (docs/physics.md; PETSc's own test called it so at once, and the continuation in "
             "Ω² it started took 116–158 iterations in 32–44 steps).  ")
    if soft and hard:
        text += (f"The same deck with EA / 1e4: {soft['newton_iterations']} Newton iterations "
                 f"({soft['continuation_steps']} continuation steps) and {soft['cpu_ms_median']:.1f} CPU ms, against "
                 f"{hard['newton_iterations']} ({hard['continuation_steps']}) and {hard['cpu_ms_median']:.1f} ms.  ")
    text += ("In a sweep the predictor starts each speed from the last one's equilibrium.  (Before the shear "
             "stand-in was capped, docs/sections.md, this deck also lost its frequencies to round-off at 64 "
             "elements.)  Figure: `peers_nrel5mw.png`.")
    return lines + [text]


def figure(doc, path, title="paper blade, one speed at ω0", at="ω0"):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.add_subplot()
    styles = {("pybmodes", False): ("o-", "pyBModes (no Coriolis)"), ("gebt", True): ("s-", "GEBT, Coriolis on"),
              ("gebt", False): ("^--", "GEBT, Coriolis off")}
    for (kind, cor), (style, label) in styles.items():
        rs = [r for r in doc["rows"] if r["kind"] == kind and r["coriolis"] == cor and r.get("error_flap")
              and not r.get("api") and "linear prestress" not in r["what"] and "EA / 1e4" not in r["what"]]
        rs.sort(key=lambda r: r["cpu_ms_median"])
        if not rs:
            continue
        ax.loglog([r["cpu_ms_median"] for r in rs], [100 * r["error_flap"] for r in rs], style, label=label)
        for r in rs:
            tag = f"{r['elements']} el." if kind == "pybmodes" else f"{r['elements']}×p{r['degree']}"
            ax.annotate(tag, (r["cpu_ms_median"], 100 * r["error_flap"]), fontsize=7,
                        xytext=(-34, -3) if (kind, cor) == ("gebt", False) else (4, 2), textcoords="offset points")
    physics = [r for r in doc["rows"] if r["kind"] == "gebt" and "linear prestress" in r["what"] and r.get("error_flap")]
    if len(physics) > 1:
        physics.sort(key=lambda r: r["cpu_ms_median"])
        ax.loglog([r["cpu_ms_median"] for r in physics], [100 * r["error_flap"] for r in physics], "*-", ms=9,
                  label="GEBT, pyBModes' physics (linear prestress, no Coriolis)")
    for r in doc["rows"]:
        if "EA / 1e4" in r["what"] and r.get("error_flap"):
            ax.loglog([r["cpu_ms_median"]], [100 * r["error_flap"]], "x", ms=9, color="tab:red",
                      label=r["what"].split(", ", 1)[1].replace("the deck's", "deck's"))
        if r["what"] == PYBMODES_PHYSICS and r.get("error_flap"):
            ax.loglog([r["cpu_ms_median"]], [100 * r["error_flap"]], "*", ms=10,
                      label="GEBT 2×p3, pyBModes' physics (linear prestress, no Coriolis)")
        if r["kind"] == "dense":
            ax.axvline(r["cpu_ms_median"], color="grey", lw=0.8, ls=":")
            ax.annotate("dense LAPACK\n" + ("eig 2N" if r["coriolis"] else "eigh N"), (r["cpu_ms_median"], 1e-3),
                        fontsize=7, color="grey", rotation=90)
    ax.set_xlabel("CPU ms per speed (median" + (", loaded machine)" if doc["loaded"] else ")"))
    ax.set_ylabel(f"worst error flap 1/2 at {at} vs own converged [%]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--repeats", type=int, default=21, help="counted rounds (at least 15)")
    ap.add_argument("--page-only", action="store_true", help="rewrite peers.md and peers.png from peers.json")
    args = ap.parse_args(argv)
    out = Path(args.out)
    if args.page_only:
        doc = json.loads((out / "peers.json").read_text())
    else:
        doc = measure(max(args.repeats, 15))
        doc["nrel5mw"] = measure_nrel5mw(max(args.repeats, 15))
        out.mkdir(parents=True, exist_ok=True)
        (out / "peers.json").write_text(json.dumps(doc, indent=1) + "\n")
    text = page(doc)
    (out / "peers.md").write_text(text + "\n")
    figure(doc, out / "peers.png")
    if "nrel5mw" in doc:
        figure(doc["nrel5mw"], out / "peers_nrel5mw.png", "NREL 5-MW blade (pyBModes' deck), one speed at 12.1 rpm",
               "12.1 rpm")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
