"""The dense path of solvers.eigen.solve_modes: small (K + λG + λ²M)φ = 0 with numpy/scipy (no PETSc).

`solve_quadratic(K, G, M)`:
  G is None → generalised symmetric problem Kφ = ω²Mφ (scipy.linalg.eigh; solved as
              Mφ = ω⁻²Kφ when K > 0, see below), λ = ±iω;
  otherwise  → first companion linearisation of the quadratic problem,

      [ 0   1 ] [φ ]     [1  0] [φ ]
      [-K  −G ] [λφ] = λ [0  M] [λφ]        (scipy.linalg.eig),

  after a symmetric diagonal equilibration of the pencil (every coordinate made
  dimensionally alike, see `equilibration`) and the Fan–Lin–Van Dooren scaling λ = γμ,
  γ = √(‖K‖/‖M‖), which balances the coefficient norms and keeps the linearisation
  backward stable.

When K is positive definite (a stable equilibrium) the reversed problems, in 1/λ, are
solved instead: dense methods deliver eigenvalues to ε times the largest one, so the
lowest frequencies — the ones wanted — come out to relative accuracy only that way.

Only eigenvalues with a positive imaginary part are returned (one per ± pair of an
undamped gyroscopic system; a real pair ±a, a divergence, is returned once as a > 0
with frequency 0), sorted by frequency.  Each pair carries its backward error, the one
definition of solvers/backward.py.  `method="shift_invert"` computes only the
n_modes pairs nearest to σ with ARPACK on the same linearisation — the same problem,
used where the dense QZ would be too slow; tests check both agree.

`method="gyroscopic"` uses the structure of the undamped rotating system, K and M symmetric
positive definite and G skew (Gᵀ = −G, the Coriolis term): in first-order form

    λ [K 0; 0 M] y = [0 K; −K −G] y,   y = [φ; λφ],

the left matrix is symmetric positive definite (Cholesky L Lᵀ, L = diag(L_K, L_M)) and the
right one skew, so with z = Lᵀy the reversed problem μ z = T z, μ = 1/λ, has the real skew

    T = [−Ĝ  −C; Cᵀ  0],   Ĝ = L_K⁻¹ G L_K⁻ᵀ,  C = L_K⁻¹ L_M,

and iT is Hermitian: its eigenvalues are ±1/ω, real, the system is gyroscopically stable
(λ = ±iω; the theorem that K > 0 makes it so), and the largest n_modes of them — the lowest
frequencies, to relative accuracy — come from the real skew T alone (Ward & Gray 1978): LAPACK's
Householder reduction ?gehrd, T = Q H Qᵀ, leaves H skew-tridiagonal (an orthogonal similarity keeps T
skew), and H's odd–even permutation is [0 A; −Aᵀ 0] with A an n × n bidiagonal of H's subdiagonal, so
θ = 1/ω are A's singular values: the largest from the tridiagonal AᵀA (?stev)
and their vectors with Q.  Every step is an orthogonal transformation or a symmetric tridiagonal
eigensolve: equal frequencies too, with no subspace to check.  Its cost
grows as (2n)³: at 54 DOFs it takes 0.56× the time of ARPACK's shift-invert on the same pencil, at
90 DOFs 1.02× (solvers.eigen.GYROSCOPIC_DENSE_MAX).  Where K or M is not
positive definite (a divergent or unstable state) or G is not skew, the call says so
(`NotGyroscopic`) and solvers.eigen falls back to the general linearisation.
"""
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg
from scipy.linalg import lapack

from . import backward
from .backward import coefficient_norm


@dataclass
class QuadraticEigenSolution:
    frequencies: np.ndarray       # Im λ, ascending [rad/s]
    eigenvalues: np.ndarray       # λ
    vectors: np.ndarray           # columns φ, unit 2-norm (complex)
    backward_errors: np.ndarray
    conditions: np.ndarray = None  # ε |x|ᵀ|K||x| / |xᴴKx| per pair (`cancellation`)


class NotGyroscopic(ValueError):
    """method="gyroscopic" asked of a pencil without its structure (K or M not positive definite,
    or G not skew)."""


def backward_errors(K, G, M, lams, X, KX=None):
    """η(λ_i, X[:, i]) of every quadratic eigenpair at once (solvers/backward.py); `KX`: K @ X if at hand."""
    lams = np.asarray(lams)
    R = (K @ X if KX is None else KX) + (M @ X) * lams ** 2
    if G is not None:
        R = R + (G @ X) * lams
    norms = tuple(coefficient_norm(A) for A in (K, G, M))
    return backward.backward_error(np.linalg.norm(R, axis=0), lams, np.linalg.norm(X, axis=0), norms)


def cancellation(K, X, KX=None):
    """ε κ of every column x of X, κ = |x|ᵀ|K||x| / |xᴴKx| (inf where xᴴKx = 0): how far the rounding of K's
    entries alone can move the pair's ω² when its stiffness xᴴKx is a cancellation of much larger terms
    (solvers.eigen.CONDITION_LIMIT judges it); `KX`: K @ X if at hand."""
    absolute = np.abs(X)
    bound = np.einsum("ij,ij->j", absolute, np.abs(K) @ absolute)
    k = np.abs(np.einsum("ij,ij->j", X.conj(), K @ X if KX is None else KX))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(k > 0, np.finfo(float).eps * bound / np.where(k > 0, k, 1.0), np.inf)


def _select(lams, X, n_modes):
    lams = np.asarray(lams)
    scale = np.max(np.abs(lams)) if lams.size else 1.0
    tol = 1e-12 * scale
    keep = (lams.imag > tol) | ((np.abs(lams.imag) <= tol) & (lams.real > 0))
    lams, X = lams[keep], X[:, keep]
    freq = np.where(lams.imag > tol, lams.imag, 0.0)
    order = np.lexsort((np.abs(lams), freq))
    if n_modes is not None:
        order = order[:n_modes]
    lams, X, freq = lams[order], X[:, order], freq[order]
    return QuadraticEigenSolution(freq, lams, X, None)          # backward errors: solve_quadratic's


def equilibration(K, M):
    """D = diag(|K_ii|)^(-1/2) (M_ii where K_ii = 0): with x = D y every coordinate of the
    scaled pencil has the same physical dimension, so its spectrum is computed identically
    in any unit system (translations and rotations/gradients otherwise differ by L²)."""
    d = np.abs(np.diag(K))
    d = np.where(d > 0, d, np.abs(np.diag(M)))
    return 1.0 / np.sqrt(np.where(d > 0, d, 1.0))


def solve_quadratic(K, G, M, n_modes=None, method="dense", sigma=0.0):
    """Eigenpairs of (K + λG + λ²M)φ = 0 (see module doc); n_modes lowest if given.

    The pencil is first equilibrated (D K D, D G D, D M D, see `equilibration`); vectors
    and backward errors are returned for the original problem."""
    K = np.asarray(K, dtype=float)
    M = np.asarray(M, dtype=float)
    D = equilibration(K, M)
    Ks, Ms = D[:, None] * K * D[None, :], D[:, None] * M * D[None, :]
    Gs = None if G is None else D[:, None] * np.asarray(G, dtype=float) * D[None, :]
    sol = _solve_scaled(Ks, Gs, Ms, n_modes, method, sigma)
    X = D[:, None] * sol.vectors
    X = X / np.linalg.norm(X, axis=0)
    KX = K @ X                                  # the backward errors' and the cancellation's
    be = backward_errors(K, G, M, sol.eigenvalues, X, KX)
    return QuadraticEigenSolution(sol.frequencies, sol.eigenvalues, X, be, cancellation(K, X, KX))


def skew_form(K, G, M):
    """(L_K, T): the Cholesky factor of K and the real skew T of the Hermitian form iT (module doc) of a
    gyroscopic pencil; NotGyroscopic where G is not skew or K or M is not positive definite."""
    n = K.shape[0]
    if G is None or np.linalg.norm(G + G.T) > 1e-13 * np.linalg.norm(G):
        raise NotGyroscopic("G is not skew-symmetric")
    LK, info_k = lapack.dpotrf(K, lower=1, clean=1)
    LM, info_m = lapack.dpotrf(M, lower=1, clean=1)
    if info_k or info_m:
        raise NotGyroscopic("K or M is not positive definite")
    C, _ = lapack.dtrtrs(LK, LM, lower=1)
    Gh, _ = lapack.dtrtrs(LK, np.ascontiguousarray(lapack.dtrtrs(LK, G, lower=1)[0].T), lower=1)
    T = np.zeros((2 * n, 2 * n))
    T[:n, :n], T[:n, n:], T[n:, :n] = -Gh.T, -C, C.T
    return LK, 0.5 * (T - T.T)                               # skew to the last bit


def _solve_gyroscopic(K, G, M, n_modes):
    """The n_modes lowest pairs of the scaled gyroscopic pencil through the Hermitian iT (module doc)."""
    n = K.shape[0]
    n_modes = n if n_modes is None else min(n_modes, n)      # n pairs at most: solvers.eigen says if short
    LK, T = skew_form(K, G, M)
    theta, Z = skew_pairs(T, n_modes)
    if not np.all(theta > 0):
        raise NotGyroscopic("a non-positive 1/ω")
    Xr, _ = lapack.dtrtrs(LK, np.hstack([Z[:n].real, Z[:n].imag]), lower=1, trans=1)   # φ = L_K⁻ᵀ z₁
    X = Xr[:, :n_modes] + 1j * Xr[:, n_modes:]
    freq = 1.0 / theta
    return QuadraticEigenSolution(freq, 1j * freq, X / np.linalg.norm(X, axis=0), None)


_GEHRD_LWORK = {}


def skew_pairs(T, k):
    """(θ, Z): the k largest eigenvalues θ of the Hermitian iT, T real skew-symmetric of even order 2n, in
    descending order, and orthonormal eigenvectors (iT z = θ z), by Ward & Gray's route (module doc).

    ?gehrd: T = Q H Qᵀ, H skew-tridiagonal with subdiagonal e (the skew part of H's two off-diagonals;
    the rest of H is round-off of T's size, dropped: an exact orthogonal similarity of a T perturbed by
    ε‖T‖).  H's rows and columns in the order 0, 2, 4, … then 1, 3, 5, … form [0 A; −Aᵀ 0], A lower
    bidiagonal with diagonal a = −e₀, −e₂, … and subdiagonal b = e₁, e₃, …; with A v = σ u, Aᵀ u = σ v,
    iT has θ = σ with the vector Q [u; −iv]/√2 (the order undone).  σ² and v come from the symmetric
    tridiagonal AᵀA (n × n) by LAPACK's implicit QL/QR ?stev (orthogonal vectors for a cluster too; at
    n = 36 in 0.6 × the time of MRRR's ?stemr for the wanted values only), u = A v / σ.  Squaring costs
    relative accuracy towards the far end of the k only: θ_k to ε (θ₁/θ_k)², as with any route through
    −T²."""
    N = T.shape[0]
    if N not in _GEHRD_LWORK:
        _GEHRD_LWORK[N] = max(int(lapack.dgehrd_lwork(N)[0]), N)
    H, tau, info = lapack.dgehrd(T, lwork=_GEHRD_LWORK[N])
    if info != 0:
        raise NotGyroscopic(f"LAPACK ?gehrd failed (info {info})")
    e = 0.5 * (np.diagonal(H, -1) - np.diagonal(H, 1))
    a, b = -e[0::2], e[1::2]
    d = a * a
    d[:-1] += b * b
    if d.size == 1:                                           # one DOF: AᵀA = d, no off-diagonal for ?stev
        s2, V, info = d, np.ones((1, 1)), 0
    else:
        s2, V, info = lapack.dstev(d, b * a[1:], compute_v=1)  # AᵀA: diagonal d, off-diagonal b a₊
    if info != 0:
        raise NotGyroscopic(f"LAPACK ?stev failed (info {info})")
    sigma = np.sqrt(np.maximum(s2[::-1][:k], 0.0))
    V = V[:, ::-1][:, :k]
    U = a[:, None] * V
    U[1:] += b[:, None] * V[:-1]
    U /= np.where(sigma > 0, sigma, 1.0)
    # Q [u; −iv] without forming Q: its reflectors, stored below H's subdiagonal, applied to the 2k real
    # columns by ?ormqr as ?ormhr does (Q's first row and column are e₀)
    Y = np.zeros((N, 2 * k))
    Y[0::2, :k], Y[1::2, k:] = U, -V
    Y[1:], _, info = lapack.dormqr("L", "N", H[1:, :-1], tau, Y[1:], lwork=max(64 * 2 * k, 1))
    if info != 0:
        raise NotGyroscopic(f"LAPACK ?ormqr failed (info {info})")
    return sigma, (Y[:, :k] + 1j * Y[:, k:]) / np.sqrt(2.0)


_SYGVX_LWORK = {}


def _largest_reversed(K, M, n_modes):
    """(ω² = 1/μ, x) of the n_modes largest μ of M x = μ K x by LAPACK's ?sygvx, the driver
    scipy.linalg.eigh calls for a subset, called straight (its argument checks were 30 µs of a 36-DOF
    solve; the same call, so the same numbers); None where K is not positive definite (?sygvx's
    Cholesky of K stops: info > n) or the driver fails (scipy.linalg.eigh then decides)."""
    n = K.shape[0]
    if n not in _SYGVX_LWORK:
        work, info = lapack.dsygvx_lwork(n, uplo="L")
        _SYGVX_LWORK[n] = int(work.real) if info == 0 else None
    if _SYGVX_LWORK[n] is None or not 0 < n_modes:
        return None
    mu, X, m, _, info = lapack.dsygvx(M, K, itype=1, jobz="V", range="I", il=max(n - n_modes, 0) + 1, iu=n,
                                      uplo="L", lwork=_SYGVX_LWORK[n])
    return (1.0 / mu[:m], X[:, :m]) if info == 0 else None


def _solve_scaled(K, G, M, n_modes, method, sigma):
    if method == "gyroscopic":
        return _solve_gyroscopic(K, G, M, n_modes)
    n = K.shape[0]
    if G is None:
        # reversed problem M x = μ K x, μ = 1/ω², where K > 0 (a stable state): the wanted (small) ω² are
        # the largest μ, which Householder/QR methods deliver to relative accuracy (the direct K x = ω² M x
        # only to ε·ω²_max, and ω²_max/ω²_min ~ 1e10 for these elements)
        subset = method != "dense" and n_modes is not None
        found = _largest_reversed(K, M, n_modes) if subset else None
        if found is None and lapack.dpotrf(K, lower=1, clean=0)[1] == 0:
            mu, X = scipy.linalg.eigh(M, K, subset_by_index=[max(n - n_modes, 0), n - 1] if subset else None)
            found = 1.0 / mu, X
        w2, X = found if found is not None else scipy.linalg.eigh(K, M)
        lams = np.where(w2 >= 0, 1j * np.sqrt(np.abs(w2)), np.sqrt(np.abs(w2)) + 0j)
        return _select(lams, X.astype(complex), n_modes)
    # stable state: K positive definite (LAPACK's Cholesky as the test: scipy's cho_factor checks its input
    # for NaN first, 30 µs of the 36-DOF solve)
    positive = lapack.dpotrf(K, lower=1, clean=0)[1] == 0
    if method == "dense":
        nK, nM, nG = np.linalg.norm(K), np.linalg.norm(M), np.linalg.norm(G)
        gamma = np.sqrt(nK / nM)
        delta = 2.0 / (nK + nG * gamma)
        Ks, Gs, Ms = delta * K, delta * gamma * G, delta * gamma ** 2 * M
        I, Z = np.eye(n), np.zeros((n, n))
        A = np.block([[Z, I], [-Ks, -Gs]])
        B = np.block([[I, Z], [Z, Ms]])
        if positive:
            # reversed pencil B z = μ A z, μ = 1/λ, for the same reason as above
            mu, Zv = scipy.linalg.eig(B, A)
            ok = np.isfinite(mu) & (mu != 0)
            lams = gamma / mu[ok]
        else:
            mu, Zv = scipy.linalg.eig(A, B)
            ok = np.isfinite(mu)
            lams = gamma * mu[ok]
        return _select(lams, Zv[:n, ok], n_modes)
    if method == "shift_invert":
        if n_modes is None:
            raise ValueError("shift_invert needs n_modes")
        k = min(2 * n_modes + 2, 2 * n - 2)
        Qs = K + sigma * G + sigma ** 2 * M
        lu, piv = scipy.linalg.lu_factor(Qs)
        GsM = G + sigma * M
        getrs = lapack.get_lapack_funcs("getrs", (lu,))

        def matvec(z):
            # (A − σB)⁻¹ B z for the companion pencil; z = [x; y].  LAPACK's ?getrs straight (ARPACK
            # calls this some 50 times a solve: scipy's lu_solve checks its input for NaN each time)
            x, y = z[:n], z[n:]
            a, _ = getrs(lu, piv, M @ y + GsM @ x)
            out = np.empty(2 * n)
            out[:n] = -a
            out[n:] = x - sigma * a
            return out

        op = scipy.sparse.linalg.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=float)
        v0 = np.ones(2 * n)                                  # deterministic start
        ncv = min(2 * n, max(2 * k + 1, 40))
        try:
            theta, Zv = scipy.sparse.linalg.eigs(op, k=k, which="LM", tol=1e-14, v0=v0, ncv=ncv,
                                                 maxiter=2000)
        except scipy.sparse.linalg.ArpackNoConvergence as exc:
            # ARPACK may report "no convergence" with all k pairs converged (a conjugate pair
            # split at the k-th value); accept converged pairs, else solve densely
            theta, Zv = exc.eigenvalues, exc.eigenvectors
            if theta.size < 2 * n_modes:
                return _solve_scaled(K, G, M, n_modes, "dense", sigma)
        except scipy.sparse.linalg.ArpackError:
            # e.g. error 3, "no shifts could be applied" (a restart that finds no unwanted Ritz values
            # to shift away: seen on a very thin GEBT blade): the full QZ of the same pencil
            return _solve_scaled(K, G, M, n_modes, "dense", sigma)
        lams = sigma + 1.0 / theta
        return _select(lams, Zv[:n], n_modes)
    raise ValueError(f"unknown method {method!r}")
