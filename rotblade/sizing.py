"""How large a scene's models are, from the scene alone: DOFs, the modes their eigen solvers can
deliver, and the memory a run takes — so that a scene asking for more modes than a model has, or
more memory than the machine has, is refused (exit 2) before anything is allocated.

DOFs (each formula is checked against the built model's `ndofs` in tests/test_validation.py),
p the degree, n the resolution:

    solid3d           3 (p nx + 1)(p ny + 1)(p nz + 1)       root section held: 3 (p ny + 1)(p nz + 1)
    plate             6 (p nx + 1)(p ny + 1)                 root edge held:    6 (p ny + 1)
    gebt              6 p n                                  (independent coordinates: none held)
    ancf beams        12 (n + 1) − 6   ("clamped" root: − 8)
    ancf_plate        24 (n + 1) − 12  ("clamped" root: − 16)

Modes (measured, see MODE_LIMITS): the dense path (beams up to solvers.eigen.DENSE_MAX DOFs)
delivers every one of the n modes; SLEPc's EPS (no Coriolis, or Ω = 0) every free one; SLEPc's
PEP (Coriolis at Ω ≠ 0) asks for 2m + 2 eigenvalues in a basis of 2(2m + 2) + 12 vectors, and
once that basis is larger than the 2·free finite eigenvalues of its linearisation, the
infinite eigenvalues of the held DOFs come out as spurious real ones: at most (free − 8)/2.

Memory: the peak resident memory of `rotblade run` (speeds 0 and ω0, every effect) measured
over 32 meshes of every model type and fitted (bench/sizing.py measures and fits; MEMORY_FIT
holds its fit, docs/results/sizing.md its table):

    FE models   base + per nnz · nnz + per factor entry · F · factors + 8 B · N · Krylov vectors
    beams       base + per dense entry · N² (+ the companion QZ when modes ≥ N/4) + per DOF · N

Per DOF that is ~18 kB for the paper's solid mesh ([80, 4, 1], Q2) and ~27 kB at [160, 16, 2],
~46 kB for a cube of Q2 cells (the fill grows with the section), 14–18 kB for the plate, and
75–110 B · N for a beam (N² dense matrices: GEBT with 6000 DOFs takes 2.8 GB).

nnz is the exact sparsity of the Q_p tensor-product pattern; F, the entries of MUMPS' LU factor,
is estimated by nested dissection of the structured mesh (`nested_dissection_entries`, within a
factor of 2 of MUMPS' own count INFOG(20) from bars to cubes); `factors` is 2 when the SNES
keeps its factorisation of the tangent beside the eigen solver's.

The limit is the memory available to this run: the least of /proc/meminfo MemAvailable (or
os.sysconf), the cgroup's memory.max less its usage, the process's RLIMIT_AS/RLIMIT_DATA (the
`ulimit -v` of a batch system) and ROTBLADE_MEMORY_LIMIT (e.g. "8G", the documented way to set
a lower one).  Under mpirun the FE models' memory is shared by the ranks and the beams' is
repeated on each (numpy: every rank computes the same); the ranks on this node are read from
the launcher's environment (OMPI_COMM_WORLD_LOCAL_SIZE, MPI_LOCALNRANKS, PMI_SIZE).
"""
from dataclasses import dataclass
from functools import lru_cache
import math
import os
import re

#: model options the constructors default to (tests/test_validation.py checks them against the
#: constructors' signatures)
DEFAULTS = {
    "solid3d": {"degree": 2, "resolution": (40, 4, 1)},
    "plate": {"degree": 2, "resolution": (80, 4)},
    "gebt": {"degree": 2, "resolution": 10},
    "ancf_continuum": {"resolution": 10, "root_constraints": "clamped"},
    "ancf_elastic_line": {"resolution": 10, "root_constraints": "clamped"},
    "ancf_elastic_line_hr": {"resolution": 10, "root_constraints": "clamped"},
    "ancf_plate": {"resolution": 10, "root_constraints": "clamped"},
}
FE_MODELS = {"solid3d": 3, "plate": 6}          # type: DOFs per node
DENSE_MAX = 2000                                 # solvers.eigen.DENSE_MAX (not imported: no PETSc here)

#: the constants of the memory estimate (bytes), fitted by bench/sizing.py to the peak RSS of 32
#: runs (docs/results/sizing.csv, Debian 12, one process); estimate / peak from 0.79 (a cube of
#: Q2 cells: MUMPS fills more than nested dissection) to 1.13 (docs/results/sizing.md)
MEMORY_FIT = {
    "base": 121e6,                      # one process: Python, numpy, PETSc, dolfinx, MPI
    "solid3d.per_nnz": 65.6,            # per nonzero of the pattern: K, M, G, the SNES Jacobian, assembly
    "solid3d.per_factor_entry": 11.6,   # per LU entry (nested dissection count) of a MUMPS factor
    "plate.per_nnz": 78.0,
    "plate.per_factor_entry": 5.9,      # (the 2D count overestimates MUMPS' fill about twice)
    "per_dense_entry": 109.3,           # a beam, per N²: ~14 dense N × N arrays (tangent, mass, gyroscopic,
                                        # equilibration copies, the SNES Jacobian and its LU, ...)
    "per_dense_entry_slepc": 74.0,      # the same beyond DENSE_MAX, where SLEPc takes the eigen solve
    "per_qz_entry": 234.0,              # the dense QZ of the 2N companion pencil (modes ≥ N/4), per N²
    "per_beam_dof": 36.9e3,             # a beam's quadrature tables and jets, per DOF
}

#: address space beyond the resident memory: VmPeak − VmHWM of `rotblade run` on the paper's
#: solid at [40, 4, 1] (544 MB − 249 MB; shared libraries, MPI's and the allocator's reservations)
VIRTUAL_EXTRA = 0.3e9


@dataclass(frozen=True)
class Size:
    """What a model of a scene will be: DOFs, the eigen solver it takes, how many modes it can
    deliver and the peak memory of the run (bytes, on this node)."""
    ndofs: int
    held: int                # DOFs held by the root's Dirichlet condition (rows 1 in K, 0 in M)
    solver: str              # "dense", "EPS" or "PEP": the most demanding the scene's speeds need
    max_modes: int
    memory: float
    per_process: float       # the memory of the largest process
    address_space: float     # its virtual address space (what `ulimit -v` limits)

    @property
    def free(self):
        return self.ndofs - self.held


def options(mtype, given):
    """The model's options with the constructor's defaults filled in."""
    return {**DEFAULTS[mtype], **given}


def dofs(mtype, opts):
    """(ndofs, held): the model's `ndofs` and how many of them the root condition holds."""
    o = options(mtype, opts)
    if mtype in FE_MODELS:
        d, p = FE_MODELS[mtype], o["degree"]
        nodes = [p * n + 1 for n in o["resolution"]]
        return d * math.prod(nodes), d * math.prod(nodes[1:])
    n = o["resolution"]
    if mtype == "gebt":
        return 6 * o["degree"] * n, 0
    clamped = o["root_constraints"] == "clamped"
    if mtype == "ancf_plate":
        return 24 * (n + 1) - (16 if clamped else 12), 0
    return 12 * (n + 1) - (8 if clamped else 6), 0


def sparsity(mtype, opts):
    """Exact nonzeros of the FE model's matrices in dolfinx's pattern: nodes couple when an element holds
    both, which for tensor-product elements is a product over the directions of the 1D couplings.  (In a
    sweep of at least fem.COO_MIN_SPEEDS speeds and below compat.COO_MAX_ENTRIES element values the stiffness
    is inserted through PETSc's COO map and keeps fewer: no bc rows and columns but their diagonal.  The runs
    sizing is for are above that bound.)"""
    o = options(mtype, opts)
    d, p = FE_MODELS[mtype], o["degree"]

    def pairs(c):     # 1D: shared element nodes couple 2p + 1, ends p + 1, element interiors p + 1
        return (c - 1) * (2 * p + 1) + 2 * (p + 1) + c * (p - 1) * (p + 1)
    return d * d * math.prod(pairs(c) for c in o["resolution"])


LEAF_NODES = 64


def nested_dissection_entries(nodes, d):
    """Entries of the LU factors of a structured grid's matrix (node counts `nodes` per direction,
    d DOFs per node) under nested dissection: cut the longest direction through a plane of nodes,
    recurse on both halves; a separator of S DOFs whose box borders B DOFs of earlier separators
    costs S² + 2SB entries (its dense front, L and U).  Memoised: a mesh of 10⁶ cells costs a
    few hundred calls."""
    dim = len(nodes)

    @lru_cache(maxsize=None)
    def entries(dims, near):        # near[j] = (lo, hi): the box's faces that are separators
        total = math.prod(dims)
        if total == 0:
            return 0.0
        border = sum(math.prod(dims[l] for l in range(dim) if l != j) * (near[j][0] + near[j][1])
                     for j in range(dim)) * d
        if total <= LEAF_NODES:
            t = d * total
            return float(t * t + 2 * t * border)
        k = max(range(dim), key=lambda j: dims[j])
        s = d * (total // dims[k])
        m = (dims[k] - 1) // 2
        left = dims[:k] + (m,) + dims[k + 1:]
        right = dims[:k] + (dims[k] - 1 - m,) + dims[k + 1:]
        return (entries(left, near[:k] + ((near[k][0], 1),) + near[k + 1:])
                + entries(right, near[:k] + ((1, near[k][1]),) + near[k + 1:])
                + float(s) * s + 2.0 * s * border)

    result = entries(tuple(int(n) for n in nodes), tuple((0, 0) for _ in nodes))
    entries.cache_clear()
    return result


def factor_entries(mtype, opts):
    o = options(mtype, opts)
    p = o["degree"]
    return nested_dissection_entries([p * n + 1 for n in o["resolution"]], FE_MODELS[mtype])


# -- the eigen solver and its modes ------------------------------------------------------------
def eigen_solver(mtype, ndofs, effects, speeds):
    """The eigen path solvers.eigen.solve_modes takes at the most demanding of the scene's speeds."""
    if mtype not in FE_MODELS and ndofs <= DENSE_MAX:
        return "dense"
    return "PEP" if any(effects.needs_gyroscopic(w) for w in speeds) else "EPS"


SOLVER_NAMES = {"dense": "dense eigen solver: one per DOF",
                "EPS": "SLEPc EPS: one per free DOF",
                "PEP": "SLEPc PEP with Coriolis: (free DOFs − 8)/2"}


def mode_limit(solver, ndofs, held):
    """The most modes the solver delivers (measured: see the module doc)."""
    free = ndofs - held
    if solver == "PEP":
        return max((free - 8) // 2, 0)
    return free


def krylov_vectors(solver, modes):
    """Vectors of N doubles in the eigen solver's basis (SLEPc's defaults as solvers.eigen sets them)."""
    if solver == "PEP":
        nev = 2 * modes + 2
        return 2 * nev + 12 + 4
    if solver == "EPS":
        return max(2 * modes, modes + 15) + 4
    return 0


def factors_alive(effects, speeds):
    """MUMPS factorisations alive at the peak: the eigen solver's, and the SNES's (kept for the next
    speed) where a nonlinear equilibrium is solved."""
    return 1 + any(effects.needs_equilibrium(w) and effects.equilibrium == "nonlinear" for w in speeds)


# -- memory ------------------------------------------------------------------------------------
def ranks():
    """(MPI ranks in the job, ranks on this node) from the launcher's environment (1, 1 if none)."""
    env = os.environ
    world = next((int(env[k]) for k in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_NRANKS")
                  if env.get(k, "").isdigit()), 1)
    local = next((int(env[k]) for k in ("OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS")
                  if env.get(k, "").isdigit()), world)
    return max(world, 1), max(min(local, world), 1)


def memory(mtype, opts, effects, speeds, modes, fit=MEMORY_FIT):
    """(bytes on this node, bytes of the largest process) of a run of this model."""
    n, held = dofs(mtype, opts)
    solver = eigen_solver(mtype, n, effects, speeds)
    world, local = ranks()
    base = fit["base"]
    if mtype in FE_MODELS:
        total = (fit[mtype + ".per_nnz"] * sparsity(mtype, opts)
                 + fit[mtype + ".per_factor_entry"] * factor_entries(mtype, opts) * factors_alive(effects, speeds)
                 + 8.0 * n * krylov_vectors(solver, modes))
        return base * local + total * local / world, base + total / world
    one = fit["per_beam_dof"] * n
    if solver == "dense":
        one += fit["per_dense_entry"] * float(n) ** 2
        if 4 * modes >= n:                       # solvers.eigen: the QZ of the companion pencil
            one += fit["per_qz_entry"] * float(n) ** 2
    else:
        one += fit["per_dense_entry_slepc"] * float(n) ** 2 + 8.0 * n * krylov_vectors(solver, modes)
    return (base + one) * local, base + one


def estimate(mtype, opts, effects, speeds, modes, fit=MEMORY_FIT):
    """The Size of a model of a scene (nothing is built); None for a model type this module has no
    formula for (a type registered later: its sizes are not checked up front)."""
    if mtype not in DEFAULTS:
        return None
    n, held = dofs(mtype, opts)
    solver = eigen_solver(mtype, n, effects, speeds)
    node, proc = memory(mtype, opts, effects, speeds, modes, fit)
    return Size(n, held, solver, mode_limit(solver, n, held), node, proc, proc + VIRTUAL_EXTRA)


_UNITS = {"": 1, "K": 2 ** 10, "M": 2 ** 20, "G": 2 ** 30, "T": 2 ** 40}


def parse_bytes(text):
    """"8G", "512M", "123456" (bytes; K, M, G, T binary, optional B or iB) → bytes, or None."""
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*([KMGT]?)(i?B)?\s*", str(text), re.IGNORECASE)
    return float(m.group(1)) * _UNITS[m.group(2).upper()] if m else None


def _meminfo_available():
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def _cgroup_available():
    """memory.max − memory.current of this process's cgroup (v2), or the v1 limit − usage."""
    try:
        with open("/proc/self/cgroup") as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    found = []
    for line in lines:
        _, controllers, path = line.split(":", 2)
        if controllers == "":
            pairs = [("/sys/fs/cgroup" + path, "memory.max", "memory.current"),
                     ("/sys/fs/cgroup", "memory.max", "memory.current")]
        elif "memory" in controllers.split(","):
            pairs = [("/sys/fs/cgroup/memory" + path, "memory.limit_in_bytes", "memory.usage_in_bytes"),
                     ("/sys/fs/cgroup/memory", "memory.limit_in_bytes", "memory.usage_in_bytes")]
        else:
            continue
        for folder, limit, usage in pairs:
            try:
                with open(os.path.join(folder, limit)) as f:
                    lim = f.read().strip()
                with open(os.path.join(folder, usage)) as f:
                    used = float(f.read().strip())
            except (OSError, ValueError):
                continue
            if lim.isdigit() and float(lim) < 2 ** 60:
                found.append(float(lim) - used)
            break
    return min(found) if found else None


def _rlimit():
    try:
        import resource
    except ImportError:
        return None
    limits = []
    for name in ("RLIMIT_AS", "RLIMIT_DATA"):
        soft = resource.getrlimit(getattr(resource, name))[0] if hasattr(resource, name) else -1
        if soft not in (-1, resource.RLIM_INFINITY):
            limits.append(float(soft))
    return min(limits) if limits else None


@dataclass(frozen=True)
class Available:
    node: float          # bytes this run may use on this node (inf if unknown)
    process: float       # bytes one process may address (inf if unlimited)
    source: str          # where the binding limit comes from


def available():
    """The memory a run may use: see the module doc."""
    node = [(v, s) for v, s in ((_meminfo_available(), "available"),
                                (_cgroup_available(), "left in this cgroup")) if v is not None]
    env = os.environ.get("ROTBLADE_MEMORY_LIMIT")
    if env:
        limit = parse_bytes(env)
        if limit is not None:
            node.append((limit, "allowed by ROTBLADE_MEMORY_LIMIT"))
    value, source = min(node) if node else (math.inf, "")
    proc = _rlimit()
    return Available(value, math.inf if proc is None else proc, source)


def human_bytes(b):
    for unit, size in (("EB", 1e18), ("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{b / 1e6:.2g} MB"


def human_count(n):
    """27000000 → "27 000 000" (thin spaces would not survive every terminal)."""
    return f"{n:,}".replace(",", " ")
