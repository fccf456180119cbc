"""Eigen solves of (K + λG + λ²M)φ = 0, λ = iω, with SLEPc.

* G present (Coriolis): SLEPc PEP, TOAR, shift-and-invert about 0, LU (MUMPS).
* G absent: SLEPc EPS, generalized Hermitian Kφ = ω²Mφ, shift-and-invert about 0.

Both read the unprefixed SLEPc options (-pep_*, -eps_*, -st_*) so a user tunes
them from the command line; the defaults below apply only where the user is
silent.  Each returned mode carries its backward error.  Too few converged
pairs raise EigenSolveError: never a silently shorter list.

Dense (numpy) operators, e.g. from the beam models, take the same path after
conversion to sequential PETSc matrices.
"""
from dataclasses import dataclass, field
import time

import numpy as np
from petsc4py import PETSc
from slepc4py import SLEPc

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


@dataclass
class Mode:
    """One eigenpair: λ = σ + iω with ω ≥ 0, its vector and its backward error."""
    eigenvalue: complex
    vector: np.ndarray          # owned part of the (complex) eigenvector
    backward_error: float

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


@dataclass
class ModeSet:
    modes: list
    solver: str                      # "EPS" or "PEP"
    options: dict = field(default_factory=dict)
    iterations: int = 0
    nconv: int = 0
    seconds: float = 0.0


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


def solve_modes(K, M, G=None, nmodes=6, comm=None):
    """The `nmodes` eigenpairs of (K + λG + λ²M)φ = 0 nearest λ = 0 with Im λ ≥ 0.

    K, G, M: PETSc matrices (assembled, Dirichlet rows 1 in K and 0 in G, M) or
    dense/sparse numpy matrices.  G None selects EPS, else PEP.
    """
    K, M, G = as_petsc(K), as_petsc(M), as_petsc(G)
    t0 = time.perf_counter()
    if G is None:
        result = _solve_eps(K, M, nmodes)
    else:
        result = _solve_pep(K, G, M, nmodes)
    result.seconds = time.perf_counter() - t0
    return result


def _solve_eps(K, M, nmodes):
    eps = SLEPc.EPS().create(K.getComm())
    eps.setOperators(K, M)
    eps.setDimensions(nmodes)
    with petsc_options("", EPS_DEFAULTS) as effective:
        eps.setFromOptions()
    eps.solve()
    reason = eps.getConvergedReason()
    nconv = eps.getConverged()
    its = eps.getIterationNumber()
    if reason < 0 or nconv < nmodes:
        raise EigenSolveError(f"SLEPc EPS ({eps.getType()}) converged {nconv} of {nmodes} requested "
                              f"eigenpairs after {its} iterations (converged reason {reason})")
    xr, xi = K.createVecs()
    modes = []
    for i in range(nconv):
        mu = eps.getEigenpair(i, xr, xi)
        mu = complex(mu)
        err = eps.computeError(i, SLEPc.EPS.ErrorType.BACKWARD)
        # μ = ω² = −λ²:  λ = i√μ for μ > 0;  μ < 0 is a divergence (real λ)
        lam = 1j * np.sqrt(mu) if mu.real >= 0 else complex(np.sqrt(-mu.real), 0.0)
        modes.append(Mode(lam, _local(xr) + 1j * _local(xi), float(err)))
    modes.sort(key=lambda m: abs(m.eigenvalue))
    eps.destroy()
    _check_backward_errors(modes[:nmodes], "EPS")
    return ModeSet(modes[:nmodes], "EPS", dict(effective), its, nconv)


def _check_backward_errors(modes, solver):
    bad = [m for m in modes if not m.backward_error <= BACKWARD_ERROR_LIMIT]
    if bad:
        worst = max(m.backward_error for m in bad)
        raise EigenSolveError(f"SLEPc {solver}: {len(bad)} of {len(modes)} eigenpairs have a backward error "
                              f"above {BACKWARD_ERROR_LIMIT:g} (worst {worst:.2e}): not eigenpairs of the problem")


def _solve_pep(K, G, M, nmodes):
    pep = SLEPc.PEP().create(K.getComm())
    pep.setOperators([K, G, M])
    # eigenvalues come in pairs ±iω (and conjugates): ask for both members of each pair
    nev = 2 * nmodes + 2
    # TOAR restarts stall on the gyroscopic problem with SLEPc's default basis size
    # (≈ 2 nev): 174 restarts at 0.1 ω0 on the paper blade; 2 nev + 12 needs one.
    pep.setDimensions(nev, 2 * nev + 12)
    with petsc_options("", PEP_DEFAULTS) as effective:
        pep.setFromOptions()
    pep.solve()
    reason = pep.getConvergedReason()
    nconv = pep.getConverged()
    its = pep.getIterationNumber()
    xr, xi = K.createVecs()
    modes = []
    for i in range(nconv):
        lam = complex(pep.getEigenpair(i, xr, xi))
        if lam.imag < 0:                 # the conjugate/negative partner of a kept pair
            continue
        err = pep.computeError(i, SLEPc.PEP.ErrorType.BACKWARD)
        modes.append(Mode(lam, _local(xr) + 1j * _local(xi), float(err)))
    modes.sort(key=lambda m: (abs(m.eigenvalue.imag), abs(m.eigenvalue.real)))
    pep.destroy()
    if reason < 0 or len(modes) < nmodes:
        raise EigenSolveError(f"SLEPc PEP ({effective.get('pep_type', 'toar')}) delivered {len(modes)} of "
                              f"{nmodes} requested eigenpairs ({nconv} converged eigenvalues) after {its} "
                              f"iterations (converged reason {reason})")
    _check_backward_errors(modes[:nmodes], "PEP")
    return ModeSet(modes[:nmodes], "PEP", dict(effective), its, nconv)


def _matrix_norm(A):
    return 0.0 if A is None else A.norm(PETSc.NormType.NORM_INFINITY)


def backward_error(K, G, M, lam, a, b, norms=None):
    """η = ‖(K + λG + λ²M)x‖ / ((‖K‖ + |λ|‖G‖ + |λ|²‖M‖)‖x‖) for x = a + ib (PETSc Vecs), ∞-norms of the
    matrices, 2-norms of vectors (the normwise backward error of Tisseur, 2000)."""
    nK, nG, nM = norms or (_matrix_norm(K), _matrix_norm(G), _matrix_norm(M))
    al, be = lam.real, lam.imag
    re, im, t = a.duplicate(), a.duplicate(), a.duplicate()
    K.mult(a, re)
    K.mult(b, im)
    M.mult(a, t)
    re.axpy(al * al - be * be, t)
    im.axpy(2 * al * be, t)
    M.mult(b, t)
    re.axpy(-2 * al * be, t)
    im.axpy(al * al - be * be, t)
    if G is not None:
        G.mult(a, t)
        re.axpy(al, t)
        im.axpy(be, t)
        G.mult(b, t)
        re.axpy(-be, t)
        im.axpy(al, t)
    num = np.hypot(re.norm(), im.norm())
    den = (nK + abs(lam) * nG + abs(lam) ** 2 * nM) * np.hypot(a.norm(), b.norm())
    for v in (re, im, t):
        v.destroy()
    return float(num / den)


def rayleigh_refine(modeset, K, G, M, stiffness_quadratic=None):
    """Replace each eigenvalue by the Rayleigh functional of its eigenvector, then re-measure its backward error.

    For x = a + ib and λ = iω, xᴴ(K + λG + λ²M)x = 0 reads  k − 2ω g − ω² m = 0  with
    k = aᵀKa + bᵀKb, m = aᵀMa + bᵀMb, g = aᵀGb.  The root is stationary in x (Q(iω) is
    Hermitian for real ω), so its error is quadratic in the eigenvector's.  More to the
    point, `stiffness_quadratic(v)` may evaluate vᵀKv as an integral of the strain energy
    density of v, free of the cancellation in Σ K_ij v_i v_j: for a thin blade K's
    entries are ~‖K‖/‖M‖ ≈ 1e11 times the first flap eigenvalue, so any round-off in
    assembling K (another MPI partition, a rotated frame, other units) moves the
    solver's eigenvalue by ~1e-6; the functional is invariant to ~1e-12.
    Flagged modes (real parts: unstable or not converged) keep the solver's value.
    """
    quad = stiffness_quadratic or (lambda v: _quadratic(K, v))
    norms = (_matrix_norm(K), _matrix_norm(G), _matrix_norm(M))
    a, b = K.createVecs()
    for mode in modeset.modes:
        a.setArray(mode.vector.real.copy())
        b.setArray(mode.vector.imag.copy())
        if not mode.flagged:
            k = quad(a) + quad(b)
            m = _quadratic(M, a) + _quadratic(M, b)
            g = 0.0
            if G is not None:
                t = b.duplicate()
                G.mult(b, t)
                g = a.dot(t)
                t.destroy()
            disc = g * g + m * k
            if disc >= 0 and m > 0:
                roots = [(-g + s * np.sqrt(disc)) / m for s in (1.0, -1.0)]
                w = min(roots, key=lambda r: abs(r - mode.eigenvalue.imag))
                if w > 0:
                    mode.eigenvalue = complex(0.0, w)
        mode.backward_error = backward_error(K, G, M, mode.eigenvalue, a, b, norms)
    a.destroy(), b.destroy()
    modeset.modes.sort(key=lambda m: (abs(m.eigenvalue.imag), abs(m.eigenvalue.real)))
    return modeset


def _quadratic(A, v):
    t = v.duplicate()
    A.mult(v, t)
    r = v.dot(t)
    t.destroy()
    return r
