"""Eigen solves of (K + λG + λ²M)φ = 0, λ = iω, with SLEPc.

* G present (Coriolis): SLEPc PEP, TOAR, shift-and-invert about 0, LU (MUMPS).
* G absent: SLEPc EPS, generalized Hermitian Kφ = ω²Mφ, shift-and-invert about 0.

Both read the unprefixed SLEPc options (-pep_*, -eps_*, -st_*) so a user tunes
them from the command line; the defaults below apply only where the user is
silent.  Each returned mode carries its backward error (solvers/backward.py, the
same definition on every path).  Too few converged pairs raise EigenSolveError:
never a silently shorter list.

Dense (numpy) operators of at most DENSE_MAX rows, i.e. the beam models, take the
dense path instead (solvers/dense.py: with Coriolis the Hermitian form of the gyroscopic
problem where K, M > 0 and G is skew, else LAPACK's QZ or ARPACK shift-and-invert for the
lowest pairs); larger numpy operators are converted to PETSc matrices and go to SLEPc.
"""
from dataclasses import dataclass, field
import time
from typing import Optional

import numpy as np
from petsc4py import PETSc
from slepc4py import SLEPc

from .backward import backward_error, coefficient_norm
from .options import frozen, petsc_options

EPS_DEFAULTS = frozen({
    "eps_type": "krylovschur",
    "eps_gen_hermitian": True,
    "eps_target": 0.0,
    "eps_target_magnitude": True,
    "eps_tol": 1e-10,
    "eps_max_it": 500,
    "st_type": "sinvert",
    "st_ksp_type": "preonly",
    "st_pc_type": "lu",
    "st_pc_factor_mat_solver_type": "mumps",
})

PEP_DEFAULTS = frozen({
    "pep_type": "toar",
    "pep_general": True,
    "pep_target": 0.0,
    "pep_target_magnitude": True,
    "pep_tol": 1e-10,
    "pep_max_it": 500,
    "st_type": "sinvert",
    "st_ksp_type": "preonly",
    "st_pc_type": "lu",
    "st_pc_factor_mat_solver_type": "mumps",
})

#: |Re λ| / |λ| above this is reported as a warning: a conservative gyroscopic
#: system has purely imaginary eigenvalues, so a real part means instability
#: (divergence/flutter) or a solver error.
REAL_PART_FLAG = 1e-6

#: a converged pair whose backward error exceeds this is not an eigenpair of the
#: problem (e.g. a spurious value accepted by a loose user convergence test)
BACKWARD_ERROR_LIMIT = 1e-6


class EigenSolveError(RuntimeError):
    """The eigen solver did not deliver the requested eigenpairs."""


class IllConditioned(EigenSolveError):
    """The eigenproblem is too ill-conditioned for double precision; the model knows what to change
    (the study appends its `conditioning_advice()`)."""


@dataclass
class Mode:
    """One eigenpair: λ = σ + iω with ω ≥ 0, its vector and its backward error — and, once the study
    has named it, its number at its speed, label, energy shares and signature.  The one result type
    from the eigen solver to the report (serialised only there, rotblade/report.py)."""
    eigenvalue: complex
    vector: Optional[np.ndarray]  # owned part of the (complex) eigenvector; None once no longer needed
    backward_error: float
    condition: float = 0.0      # SLEPc: ε‖K‖/(|λ|²‖M‖), the eigenvector's estimated error; dense: ε|x|ᵀ|K||x|/|xᴴKx|
    number: int = 0             # 1, 2, … in ascending frequency at its speed
    label: str = ""             # the Family with the largest energy share (models/labels.py)
    label_share: float = 0.0
    energy_shares: dict = field(default_factory=dict)
    signature: Optional[np.ndarray] = field(default=None, repr=False)   # for tracking (solvers/sweep.py)
    error_bound: float = 0.0    # η κ(λ): first-order bound on |δλ|/|λ| from the backward error (rayleigh_refine)

    @property
    def frequency_rad_s(self):
        return abs(self.eigenvalue.imag)

    @property
    def frequency_hz(self):
        return self.frequency_rad_s / (2 * np.pi)

    @property
    def real_part(self):
        return self.eigenvalue.real

    @property
    def flagged(self):
        """True for a real part that a conservative system cannot have (instability or solver error)."""
        lam = abs(self.eigenvalue)
        return lam > 0 and abs(self.eigenvalue.real) > REAL_PART_FLAG * lam

    @property
    def growth_rate(self):
        """Re λ [1/s]: the rate e^(Re λ t) at which the mode grows (round-off for a stable mode)."""
        return self.eigenvalue.real

    @property
    def stability(self):
        """"stable" (λ on the imaginary axis, to REAL_PART_FLAG), "divergent" (λ real: a static
        instability, frequency 0, listed once with Re λ > 0) or "flutter" (λ complex off the axis: a
        flutter pair is listed as its two members with Im λ > 0, λ growing and −λ̄ decaying)."""
        if not self.flagged:
            return "stable"
        lam = self.eigenvalue
        return "divergent" if abs(lam.imag) <= REAL_PART_FLAG * abs(lam) else "flutter"


@dataclass
class ModeSet:
    modes: list
    solver: str                      # "EPS", "PEP" or "dense"
    options: dict = field(default_factory=dict)
    iterations: int = 0
    nconv: int = 0
    seconds: float = 0.0

    @property
    def frequencies(self):
        return np.array([m.frequency_rad_s for m in self.modes])

    @property
    def vectors(self):
        """Mode vectors as columns."""
        return np.column_stack([m.vector for m in self.modes])

    @property
    def backward_errors(self):
        return np.array([m.backward_error for m in self.modes])


#: up to this many DOFs the dense path solves a gyroscopic problem as the Hermitian iT (solvers/dense.py):
#: by Ward & Gray's skew-tridiagonal route it costs 0.56× ARPACK's shift-invert at 54 DOFs, 0.71× at 72,
#: 1.02× at 90 and 2.5× at 144 (CPU time, GEBT p = 3 on the paper blade at ω0, 6 modes, one BLAS thread,
#: quiet machine, AMD EPYC)
GYROSCOPIC_DENSE_MAX = 80

#: numpy operators up to this size take the dense path (scipy), larger ones go to SLEPc
DENSE_MAX = 2000

#: a mode whose eigenvector is determined by double precision only to this relative accuracy
#: (ε‖K‖/(|λ|²‖M‖): any rounding in K, of relative size ε, moves the vector that much) is
#: refused: its Rayleigh-refined frequency could be off by the square of it, and unrefined
#: by the number itself.  It happens to a 3D solid much thinner than the paper's blade.
CONDITION_LIMIT = 1e-2


def as_petsc(A, comm=PETSc.COMM_SELF):
    """A numpy/scipy matrix as a sequential PETSc AIJ matrix (PETSc matrices pass through)."""
    if A is None or isinstance(A, PETSc.Mat):
        return A
    import scipy.sparse as sp
    A = sp.csr_matrix(A)
    return PETSc.Mat().createAIJ(size=A.shape, csr=(A.indptr.astype(PETSc.IntType),
                                                    A.indices.astype(PETSc.IntType),
                                                    A.data.astype(PETSc.ScalarType)), comm=comm)


def _local(v):
    return v.getArray(readonly=True).copy()


def solve_modes(K, M, G=None, nmodes=6, stiffness_quadratic=None, refine=True, method="auto", st_ksp=None,
                options=None):
    """The `nmodes` eigenpairs of (K + λG + λ²M)φ = 0 nearest λ = 0 with Im λ ≥ 0.

    K, G, M: PETSc matrices (assembled, Dirichlet rows 1 in K and 0 in G, M) or
    dense/sparse numpy matrices.  G None selects EPS, else PEP.  numpy operators of at
    most DENSE_MAX rows take the dense path (solvers.dense, scipy) unless method="slepc";
    method="dense" forces it.  With `refine`, each
    eigenvalue is replaced by the Rayleigh functional of its vector (see rayleigh_refine;
    `stiffness_quadratic(v)` evaluates vᵀKv without cancellation when the model can)
    and its backward error is measured here; otherwise SLEPc's backward error is kept.
    A pair whose backward error exceeds BACKWARD_ERROR_LIMIT raises EigenSolveError.

    `st_ksp`: a KSP (preonly) whose PC factors K's own Mat — the equilibrium Newton's
    (solvers.equilibrium.EquilibriumSolver.factor_ksp) — for the shift-and-invert about 0, whose
    matrix P(0) is K: the one factorisation of K at the converged state is then computed there and
    serves this solve and the next speed's Newton.  Taken only where the options ask for
    shift-and-invert about 0 with a direct preonly solve (the defaults); otherwise the ST keeps its own.
    `options`: the model's own defaults over EPS_DEFAULTS / PEP_DEFAULTS (e.g. an iterative ST for the
    AMG path); the command line still wins.
    """
    t0 = time.perf_counter()
    numpy_input = not isinstance(K, PETSc.Mat)
    if method == "dense" or (method == "auto" and numpy_input and K.shape[0] <= DENSE_MAX):
        return _solve_dense(K, M, G, nmodes, t0)
    K, M, G = as_petsc(K), as_petsc(M), as_petsc(G)
    solve = _solve_eps if G is None else _solve_pep
    result = solve(K, G, M, nmodes, slepc_errors=not refine, st_ksp=st_ksp, options=options or {})
    if refine:
        rayleigh_refine(result, K, G, M, stiffness_quadratic)
    _check(result.modes, "SLEPc " + result.solver)
    _check_condition(result.modes, K, M, "SLEPc " + result.solver)        # the more specific diagnosis first
    _check_instability_resolved(result.modes, "SLEPc " + result.solver)
    result.seconds = time.perf_counter() - t0
    return result


def _solve_dense(K, M, G, nmodes, t0):
    from .dense import NotGyroscopic, solve_quadratic
    toarray = lambda A: None if A is None else (A.toarray() if hasattr(A, "toarray") else np.asarray(A))
    K, M, G = toarray(K), toarray(M), toarray(G)
    general = "shift_invert" if 4 * nmodes < K.shape[0] else "dense"
    # the gyroscopic structure (K, M > 0, G skew) first where its full Hermitian solve is the cheaper;
    # the general linearisation where it is absent or larger
    method = "gyroscopic" if G is not None and K.shape[0] <= GYROSCOPIC_DENSE_MAX else general
    try:
        sol = solve_quadratic(K, G, M, nmodes, method=method)
    except NotGyroscopic:
        method = general
        sol = solve_quadratic(K, G, M, nmodes, method=method)
    if len(sol.frequencies) < nmodes:
        raise EigenSolveError(f"dense solver ({method}) delivered {len(sol.frequencies)} of {nmodes} eigenpairs")
    modes = _sort([Mode(complex(l), sol.vectors[:, i], float(sol.backward_errors[i]), float(sol.conditions[i]))
                   for i, l in enumerate(sol.eigenvalues)])
    _check(modes, "dense")
    _check_cancellation(modes, "dense")
    return ModeSet(modes, "dense", {"method": method}, 1, len(modes), time.perf_counter() - t0)


def _check_cancellation(modes, solver):
    """The dense path's conditioning check (CONDITION_LIMIT, as _check_condition's for SLEPc), on each mode's
    `condition` ε κ, κ = |x|ᵀ|K||x| / |xᴴKx| (solvers.dense.cancellation): a mode whose stiffness xᴴKx is a
    cancellation of much larger terms has its ω² moved by up to ε κ by the rounding of K's entries — what a
    shear stand-in 1e8 times the bending stiffness did to a BModes deck (docs/sections.md: ε κ = 1.2 for
    flap 1 at 64 × p4, the frequency 3.5 % off; with the capped stand-in 3.3e-6).  The backward error cannot
    see it: the pair is exact for the K that was assembled."""
    eps = np.finfo(float).eps
    bad = [m for m in modes if m.condition > CONDITION_LIMIT]
    if bad:
        worst = max(bad, key=lambda m: m.condition)
        raise IllConditioned(
            f"{solver}: the mode at {worst.frequency_rad_s:.6g} rad/s draws its stiffness from a cancellation in K "
            f"(|x|ᵀ|K||x| / xᴴKx = {worst.condition / eps:.1e}): the rounding of K's entries alone moves its ω² "
            f"by up to {worst.condition:.0e}, beyond {CONDITION_LIMIT:g}")


def _check_condition(modes, K, M, solver):
    ratio = _infinity_norm(K) / _infinity_norm(M)    # the estimate's own norm, as measured for CONDITION_LIMIT
    for m in modes:
        lam2 = abs(m.eigenvalue) ** 2
        m.condition = float(np.finfo(float).eps * ratio / lam2) if lam2 > 0 else float("inf")
    bad = [m for m in modes if m.condition > CONDITION_LIMIT]
    if bad:
        raise IllConditioned(
            f"{solver}: the eigenproblem is too ill-conditioned for double precision: "
            f"‖K‖/‖M‖ = {ratio:.2e} is {max(m.condition for m in bad) / np.finfo(float).eps:.2e} times "
            f"ω² of the lowest mode, so its eigenvector is only known to ~{max(m.condition for m in bad):.0e}")


def _petsc_failure(solver, obj, error):
    """An EigenSolveError naming the solver, its spectral transformation and the PETSc message."""
    import traceback
    st = obj.getST()
    ksp = st.getKSP()
    lines = [l.strip() for l in "".join(traceback.format_exception(error)).splitlines() if l.strip()]
    petsc = [l.split("]", 1)[1].strip() for l in lines if l.startswith("[")]   # PETSc's "[rank] ..." stack
    detail = petsc[-1] if petsc else lines[-1]                                   # innermost: the message
    return EigenSolveError(f"SLEPc {solver} ({obj.getType()}; ST {st.getType()}, KSP {ksp.getType()}, "
                           f"PC {ksp.getPC().getType()}) failed: {detail}")


def _check(modes, solver):
    bad = [m for m in modes if not m.backward_error <= BACKWARD_ERROR_LIMIT]
    if bad:
        raise EigenSolveError(
            f"{solver}: {len(bad)} of {len(modes)} eigenpairs have a backward error above "
            f"{BACKWARD_ERROR_LIMIT:g} (worst {max(m.backward_error for m in bad):.2e}): not eigenpairs")


def _check_instability_resolved(modes, solver):
    """A mode reported unstable must have a real part above what the pair's own accuracy allows: the
    first-order bound η κ(λ) |λ| on the eigenvalue's error (rayleigh_refine).  Below it, the real part
    may be the solver's error alone — as when an LDLᵀ of the non-symmetric P(σ) returned lag 1 with
    Re λ = 2.5e-4 |λ| under a bound of ~0.3 |λ| (backward error 1e-11): flutter that was not there.  A
    correct solve's bound is ~1e-6 |λ| (the paper's solid), so a divergence or flutter of a blade passes."""
    bad = [m for m in modes if m.flagged and m.error_bound > 0 and abs(m.real_part) <= m.error_bound * abs(m.eigenvalue)]
    if bad:
        m = max(bad, key=lambda m: m.error_bound)
        raise EigenSolveError(
            f"{solver}: {len(bad)} eigenpair(s) with a real part within the solver's own error, so their "
            f"stability is not determined (worst: ω = {m.frequency_rad_s:.6g} rad/s, Re λ = {m.real_part:.3g} 1/s "
            f"= {abs(m.real_part) / abs(m.eigenvalue):.1e} |λ|, first-order error bound {m.error_bound:.1e} |λ| "
            f"from its backward error {m.backward_error:.1e})")


def _shares_factor(effective, st):
    """Whether the options ask for what a shared LU of K gives: shift-and-invert about 0, preonly, direct."""
    target = effective.get("eps_target", effective.get("pep_target", "0"))
    try:
        at_zero = float(target) == 0.0
    except ValueError:
        at_zero = False
    return (at_zero and st.getType() == "sinvert" and effective.get("st_ksp_type") == "preonly"
            and effective.get("st_pc_type") in ("lu", "cholesky"))


def _release(obj, effective):
    """Hand a shared KSP back before the solver is destroyed: SLEPc's ST reset would reset its PC,
    i.e. free the factorisation the next speed's Newton is to use."""
    if effective.get("st_pc_shared"):
        blank = PETSc.KSP().create(obj.getST().getComm())
        obj.getST().setKSP(blank)
        blank.destroy()


def _configure_and_solve(obj, name, defaults, st_ksp=None):
    """Set a SLEPc EPS/PEP up from the options database (`defaults` where the user is silent), solve,
    and return (effective options, converged reason, number converged, iterations).  `st_ksp`, where it
    can serve (_shares_factor), replaces the spectral transformation's own KSP."""
    with petsc_options("", defaults) as effective:
        obj.setFromOptions()
    if st_ksp is not None and _shares_factor(effective, obj.getST()):
        obj.getST().setKSP(st_ksp)
        effective["st_pc_shared"] = "equilibrium"
    try:
        obj.solve()
    except PETSc.Error as e:
        raise _petsc_failure(name, obj, e) from None
    return dict(effective), obj.getConvergedReason(), obj.getConverged(), obj.getIterationNumber()


def _solve_eps(K, G, M, nmodes, slepc_errors, st_ksp=None, options={}):
    eps = SLEPc.EPS().create(K.getComm())
    eps.setOperators(K, M)
    eps.setDimensions(nmodes)
    effective, reason, nconv, its = _configure_and_solve(eps, "EPS", {**EPS_DEFAULTS, **options}, st_ksp)
    if reason < 0 or nconv < nmodes:
        raise EigenSolveError(f"SLEPc EPS ({eps.getType()}) converged {nconv} of {nmodes} requested "
                              f"eigenpairs after {its} iterations (converged reason {reason})")
    xr, xi = K.createVecs()
    modes = []
    for i in range(nconv):
        mu = complex(eps.getEigenpair(i, xr, xi))
        err = eps.computeError(i, SLEPc.EPS.ErrorType.BACKWARD) if slepc_errors else np.nan
        # μ = ω² = −λ²:  λ = i√μ for μ > 0;  μ < 0 is a divergence (real λ)
        lam = 1j * np.sqrt(mu.real) if mu.real >= 0 else complex(np.sqrt(-mu.real), 0.0)
        modes.append(Mode(lam, _local(xr) + 1j * _local(xi), float(err)))
    modes.sort(key=lambda m: abs(m.eigenvalue))
    _release(eps, effective)
    eps.destroy(), xr.destroy(), xi.destroy()
    return ModeSet(modes[:nmodes], "EPS", effective, its, nconv)


def _upper(lam):
    """Whether λ is the member of its quadruple (λ, λ̄, −λ, −λ̄) that is kept: Im λ > 0, and of a
    real pair ±a (a divergence, |Im λ| ≤ REAL_PART_FLAG |λ|) only the growing +a.  Both members
    of a real pair have Im λ = 0: keeping Im λ ≥ 0 listed a divergent pair twice, the −a member
    under another label (its vector is the pair's left eigenvector)."""
    if abs(lam.imag) <= REAL_PART_FLAG * abs(lam):
        return lam.real >= 0 and lam.imag >= 0
    return lam.imag > 0


def _sort(modes):
    """Ascending frequency, then |Re λ|; of a flutter pair (λ, −λ̄), whose frequencies agree only to
    round-off, the growing member first."""
    modes.sort(key=lambda m: (abs(m.eigenvalue.imag), abs(m.eigenvalue.real)))
    for i in range(len(modes) - 1):
        a, b = modes[i].eigenvalue, modes[i + 1].eigenvalue
        close = 1e-8 * abs(a)
        if a.real < 0 < b.real and abs(a.imag - b.imag) <= close and abs(a.real + b.real) <= close:
            modes[i], modes[i + 1] = modes[i + 1], modes[i]
    return modes


#: solvers that need a symmetric matrix, and what replaces them where it is not: the PEP's
#: shift-and-invert factors P(σ) = K + σG + σ²M, which the skew Coriolis matrix G makes non-symmetric
#: for a target σ ≠ 0.  An LDLᵀ of it reads one triangle only (MUMPS sym = 2): the spectral transformation
#: inverts another matrix, and TOAR returned the solid's lag 1 6.5e-4 off with a real part of
#: 9.4e-4 |λ| (flutter that is not there) behind a backward error of 6e-11.  The LU replaces the LDLᵀ
#: exactly; a Krylov method has no such replacement (GMRES + GAMG, the AMG path's CG swapped, reached
#: no 1e-10 in 20 000 iterations on the paper's solid, Q2 20×2×1, σ = 10): that is refused.
SYMMETRIC_ONLY = {"st_pc_type": (("cholesky", "icc"), "lu"), "st_ksp_type": (("cg", "minres", "symmlq"), "gmres")}


def _nonzero_shift(value):
    try:
        return float(value) != 0.0
    except (TypeError, ValueError):
        return False


def _pep_shift_is_nonsymmetric(defaults):
    """Whether the PEP's options (the database over `defaults`) shift-and-invert about a σ ≠ 0."""
    opts = PETSc.Options()
    get = lambda key: opts.getString(key, None) if opts.hasName(key) else defaults.get(key)  # noqa: E731
    return _nonzero_shift(get("pep_target")) and get("st_type") == "sinvert"


def nonsymmetric_shift_conflicts(defaults=PEP_DEFAULTS):
    """(option, value, target) for each symmetric-only solver the options database itself asks for
    (-st_pc_type cholesky, -st_ksp_type cg) together with a PEP target σ ≠ 0 (the database over `defaults`),
    whose P(σ) is not symmetric: bad input, refused before anything is computed (rotblade/cli.py) and by
    _solve_pep for a library caller."""
    if not _pep_shift_is_nonsymmetric(defaults):
        return []
    opts = PETSc.Options()
    return [(key, opts.getString(key), opts.getString("pep_target")) for key, (symmetric, _) in SYMMETRIC_ONLY.items()
            if opts.hasName(key) and opts.getString(key) in symmetric]


def symmetric_krylov_shift_conflict(options):
    """Whether a model whose own eigen `options` solve the shift-and-invert by a symmetric-only Krylov method
    (the AMG path's CG) meets a PEP target σ ≠ 0 in the options database, which does not override that
    method: P(σ) is not symmetric and nothing replaces the CG exactly (SYMMETRIC_ONLY).
    rotblade.runner.amg_shift_conflicts refuses it before anything is computed (run and batch); _pep_defaults raises it for a library caller."""
    defaults = {**PEP_DEFAULTS, **options}
    return (_pep_shift_is_nonsymmetric(defaults) and defaults.get("st_ksp_type") in SYMMETRIC_ONLY["st_ksp_type"][0]
            and not PETSc.Options().hasName("st_ksp_type"))


def _pep_defaults(options):
    """PEP_DEFAULTS under the model's `options`; about a target σ ≠ 0 the UFL models' LDLᵀ (for the symmetric
    P(0) = K) gives way to the LU, and their AMG path's CG is an EigenSolveError (SYMMETRIC_ONLY)."""
    defaults = {**PEP_DEFAULTS, **options}
    if _pep_shift_is_nonsymmetric(defaults):
        if defaults.get("st_pc_type") in SYMMETRIC_ONLY["st_pc_type"][0]:
            defaults["st_pc_type"] = SYMMETRIC_ONLY["st_pc_type"][1]
        if symmetric_krylov_shift_conflict(options):
            raise EigenSolveError(
                f"SLEPc PEP: the model solves its shift-and-invert by {defaults['st_ksp_type'].upper()} (the AMG path), "
                "which needs the symmetric P(0) = K; about the target σ ≠ 0, P(σ) = K + σG + σ²M is not "
                "symmetric: use linear_solver = \"direct\" (LU) or -pep_target 0 (-st_ksp_type gmres tries "
                "GMRES, which reached no 1e-10 in 20 000 iterations on the paper's solid)")
    return defaults


def _solve_pep(K, G, M, nmodes, slepc_errors, st_ksp=None, options={}):
    defaults = _pep_defaults(options)
    asked = nonsymmetric_shift_conflicts(defaults)           # a library caller's options (the CLI refuses them)
    if asked:
        raise EigenSolveError(f"SLEPc PEP: {', '.join(f'-{k} {v}' for k, v, _ in asked)} needs a symmetric matrix, "
                              "and P(σ) = K + σG + σ²M is not symmetric about the target σ ≠ 0")
    pep = SLEPc.PEP().create(K.getComm())
    pep.setOperators([K, G, M])
    # eigenvalues come in pairs ±iω (and conjugates): ask for both members of each pair
    nev = 2 * nmodes + 2
    # TOAR restarts stall on the gyroscopic problem with SLEPc's default basis size
    # (≈ 2 nev): up to 221 restarts over the paper blade's speeds (docs/physics.md); 2 nev + 12 needs one.
    pep.setDimensions(nev, 2 * nev + 12)
    effective, reason, nconv, its = _configure_and_solve(pep, "PEP", defaults, st_ksp)
    xr, xi = K.createVecs()
    modes = []
    for i in range(nconv):
        lam = complex(pep.getEigenpair(i, xr, xi))
        if not _upper(lam):              # the conjugate/negative partner of a kept pair
            continue
        err = pep.computeError(i, SLEPc.PEP.ErrorType.BACKWARD) if slepc_errors else np.nan
        modes.append(Mode(lam, _local(xr) + 1j * _local(xi), float(err)))
    _sort(modes)
    _release(pep, effective)
    pep.destroy(), xr.destroy(), xi.destroy()
    if reason < 0 or len(modes) < nmodes:
        raise EigenSolveError(f"SLEPc PEP ({effective.get('pep_type', 'toar')}) delivered {len(modes)} of "
                              f"{nmodes} requested eigenpairs ({nconv} converged eigenvalues) after {its} "
                              f"iterations (converged reason {reason})")
    return ModeSet(modes[:nmodes], "PEP", effective, its, nconv)


def _infinity_norm(A):
    return A.norm(PETSc.NormType.NORM_INFINITY)


def _products(A, X):
    """A X for the owned rows X (n_local, k) of a multi-vector: one MatMatMult with a dense matrix."""
    n = A.getSize()[0]
    D = PETSc.Mat().createDense(((X.shape[0], n), (PETSc.DECIDE, X.shape[1])), array=X, comm=A.getComm())
    Y = A.matMult(D)
    out = np.array(Y.getDenseArray(), order="F")
    Y.destroy(), D.destroy()
    return out


def rayleigh_refine(modeset, K, G, M, stiffness_quadratic=None):
    """Replace each eigenvalue by the Rayleigh functional of its eigenvector and measure its backward error.

    For x = a + ib and λ = iω, xᴴ(K + λG + λ²M)x = 0 reads  k − 2ω g − ω² m = 0  with
    k = aᵀKa + bᵀKb, m = aᵀMa + bᵀMb, g = aᵀGb.  The root is stationary in x (Q(iω) is
    Hermitian for real ω), so its error is quadratic in the eigenvector's.  More to the
    point, `stiffness_quadratic(v)` may evaluate vᵀKv as an integral of the strain energy
    density of v, free of the cancellation in Σ K_ij v_i v_j: for a thin blade K's
    entries are ~‖K‖/‖M‖ ≈ 1e11 times the first flap eigenvalue, so any round-off in
    assembling K (another MPI partition, a rotated frame, other units) moves the
    solver's eigenvalue by ~1e-6; the functional is invariant to ~1e-12.
    Flagged modes (real parts: unstable or not converged) keep the solver's value.

    The backward error is measured for the refined pair (solvers/backward.py).  The products K X,
    G X, M X of all the vectors X = [a₁ b₁ a₂ b₂ …] are one sparse-times-dense product per operator
    (one pass over its entries: 4–5× the speed of a product per vector on the demo's solid).
    """
    modes = modeset.modes
    if not modes:
        return modeset
    norms = [coefficient_norm(A) for A in (K, G, M)]
    comm = K.getComm().tompi4py()
    X = np.empty((K.getLocalSize()[0], 2 * len(modes)), order="F")
    for i, mode in enumerate(modes):
        X[:, 2 * i], X[:, 2 * i + 1] = mode.vector.real, mode.vector.imag
    KX, GX, MX = (None if A is None else _products(A, X) for A in (K, G, M))
    total = lambda local: comm.allreduce(local)                                  # noqa: E731
    xx, xkx, xmx = (total(np.einsum("ij,ij->j", X, Y)) for Y in (X, KX, MX))
    if G is not None:
        xgx = total(np.einsum("ij,ij->j", X[:, 0::2], GX[:, 1::2]))              # aᵀGb
    if stiffness_quadratic is not None:
        v, left = K.createVecs()
        for c in range(X.shape[1]):
            if not modes[c // 2].flagged:
                v.setArray(X[:, c].copy())
                xkx[c] = stiffness_quadratic(v)
        v.destroy(), left.destroy()
    for i, mode in enumerate(modes):
        if not mode.flagged:
            k, m = xkx[2 * i] + xkx[2 * i + 1], xmx[2 * i] + xmx[2 * i + 1]
            g = xgx[i] if G is not None else 0.0
            disc = g * g + m * k
            if disc >= 0 and m > 0:
                roots = [(-g + s * np.sqrt(disc)) / m for s in (1.0, -1.0)]
                w = min(roots, key=lambda r: abs(r - mode.eigenvalue.imag))
                if w > 0:
                    mode.eigenvalue = complex(mode.eigenvalue.real, w)   # the solver's real part is reported
    # residuals P(λ)x = re + i im, with λ = α + iβ, x = a + ib
    res2 = np.zeros(len(modes))
    for i, mode in enumerate(modes):
        al, be = mode.eigenvalue.real, mode.eigenvalue.imag
        c2, s2 = al * al - be * be, 2 * al * be
        a, b = 2 * i, 2 * i + 1
        re = KX[:, a] + c2 * MX[:, a] - s2 * MX[:, b]
        im = KX[:, b] + c2 * MX[:, b] + s2 * MX[:, a]
        if G is not None:
            re += al * GX[:, a] - be * GX[:, b]
            im += al * GX[:, b] + be * GX[:, a]
        res2[i] = np.vdot(re, re) + np.vdot(im, im)
    res2 = total(res2)
    for i, mode in enumerate(modes):
        lam, x2 = mode.eigenvalue, xx[2 * i] + xx[2 * i + 1]
        mode.backward_error = backward_error(np.sqrt(res2[i]), lam, np.sqrt(x2), norms)
        # |δλ| ≤ η (‖K‖ + |λ|‖G‖ + |λ|²‖M‖) ‖x‖² / |xᴴP′(λ)x|, P′ = G + 2λM, the left eigenvector x
        # (Tisseur 2000; exact for λ on the imaginary axis, where Q(iω) is Hermitian): xᴴGx = 2i aᵀGb
        slope = abs(2j * (xgx[i] if G is not None else 0.0) + 2.0 * lam * (xmx[2 * i] + xmx[2 * i + 1]))
        weight = norms[0] + abs(lam) * norms[1] + abs(lam) ** 2 * norms[2]
        mode.error_bound = (float(mode.backward_error * weight * x2 / (slope * abs(lam)))
                            if slope > 0 and lam != 0 else float("inf"))
    _sort(modeset.modes)
    return modeset
