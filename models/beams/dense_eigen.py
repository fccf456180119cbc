"""Small eigen-solvers for (K + λG + λ²M)φ = 0 with numpy/scipy (no PETSc).

`solve_quadratic(K, G, M)`:
  G is None → generalised symmetric problem Kφ = ω²Mφ (scipy.linalg.eigh), λ = ±iω;
  otherwise  → first companion linearisation of the quadratic problem,

      [ 0   1 ] [φ ]     [1  0] [φ ]
      [-K  −G ] [λφ] = λ [0  M] [λφ]        (scipy.linalg.eig),

  after the Fan–Lin–Van Dooren scaling λ = γμ, γ = √(‖K‖/‖M‖), which balances the
  coefficient norms (K ~ 1e8 and M ~ 1e1 here) and keeps the linearisation backward stable.

Only eigenvalues with a positive imaginary part are returned (one per ± pair of an
undamped gyroscopic system; a real pair ±a, a divergence, is returned once as a > 0
with frequency 0), sorted by frequency.  Each pair carries its backward error

    η(λ, x) = ‖(K + λG + λ²M)x‖ / ((‖K‖ + |λ|‖G‖ + |λ|²‖M‖) ‖x‖)    (Frobenius norms)

(Tisseur 2000, Linear Algebra Appl. 309).  `method="shift_invert"` computes only the
n_modes pairs nearest to σ with ARPACK on the same linearisation — the same problem,
used where the dense QZ would be too slow; tests check both agree.
"""
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg


@dataclass
class QuadraticEigenSolution:
    frequencies: np.ndarray       # Im λ, ascending [rad/s]
    eigenvalues: np.ndarray       # λ
    vectors: np.ndarray           # columns φ, unit 2-norm (complex)
    backward_errors: np.ndarray


def backward_error(K, G, M, lam, x):
    """η(λ, x) of the quadratic eigenpair (Frobenius norms of the coefficients)."""
    nK, nM = np.linalg.norm(K), np.linalg.norm(M)
    nG = 0.0 if G is None else np.linalg.norm(G)
    r = K @ x + lam ** 2 * (M @ x)
    if G is not None:
        r = r + lam * (G @ x)
    return np.linalg.norm(r) / ((nK + abs(lam) * nG + abs(lam) ** 2 * nM) * np.linalg.norm(x))


def _select(lams, X, K, G, M, n_modes):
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
    X = X / np.linalg.norm(X, axis=0)
    be = np.array([backward_error(K, G, M, l, X[:, i]) for i, l in enumerate(lams)])
    return QuadraticEigenSolution(freq, lams, X, be)


def solve_quadratic(K, G, M, n_modes=None, method="dense", sigma=0.0):
    """Eigenpairs of (K + λG + λ²M)φ = 0 (see module doc); n_modes lowest if given."""
    K = np.asarray(K, dtype=float)
    M = np.asarray(M, dtype=float)
    n = K.shape[0]
    if G is None:
        if method == "dense" or n_modes is None:
            w2, X = scipy.linalg.eigh(K, M)
        else:
            w2, X = scipy.linalg.eigh(K, M, subset_by_index=[0, min(n_modes, n) - 1])
        lams = np.where(w2 >= 0, 1j * np.sqrt(np.abs(w2)), np.sqrt(np.abs(w2)) + 0j)
        return _select(lams, X.astype(complex), K, None, M, n_modes)
    G = np.asarray(G, dtype=float)
    if method == "dense":
        nK, nM, nG = np.linalg.norm(K), np.linalg.norm(M), np.linalg.norm(G)
        gamma = np.sqrt(nK / nM)
        delta = 2.0 / (nK + nG * gamma)
        Ks, Gs, Ms = delta * K, delta * gamma * G, delta * gamma ** 2 * M
        I, Z = np.eye(n), np.zeros((n, n))
        A = np.block([[Z, I], [-Ks, -Gs]])
        B = np.block([[I, Z], [Z, Ms]])
        mu, Zv = scipy.linalg.eig(A, B)
        ok = np.isfinite(mu)
        lams = gamma * mu[ok]
        return _select(lams, Zv[:n, ok], K, G, M, n_modes)
    if method == "shift_invert":
        if n_modes is None:
            raise ValueError("shift_invert needs n_modes")
        k = min(2 * n_modes + 2, 2 * n - 2)
        Qs = K + sigma * G + sigma ** 2 * M
        lu = scipy.linalg.lu_factor(Qs)
        GsM = G + sigma * M

        def matvec(z):
            # (A − σB)⁻¹ B z for the companion pencil; z = [x; y]
            x, y = z[:n], z[n:]
            a = -scipy.linalg.lu_solve(lu, M @ y + GsM @ x)
            return np.concatenate([a, x + sigma * a])

        op = scipy.sparse.linalg.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=float)
        v0 = np.ones(2 * n)
        theta, Zv = scipy.sparse.linalg.eigs(op, k=k, which="LM", tol=0.0, v0=v0, maxiter=100 * n)
        lams = sigma + 1.0 / theta
        return _select(lams, Zv[:n], K, G, M, n_modes)
    raise ValueError(f"unknown method {method!r}")
