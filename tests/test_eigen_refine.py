"""solvers.eigen.rayleigh_refine on PETSc matrices: the refined frequency is the root of the Rayleigh
functional k − 2ωg − ω²m = 0 of each vector and its backward error is Tisseur's η (solvers/backward.py),
both computed here per vector with numpy; the refinement's block products (one MatMatMult per operator)
must give the same numbers."""
import numpy as np
import pytest
import scipy.linalg

from rotblade.solvers.eigen import Mode, ModeSet, as_petsc, rayleigh_refine


def _pencil(n, rng):
    A = rng.standard_normal((n, n))
    K = A @ A.T + n * np.eye(n)
    B = rng.standard_normal((n, n))
    M = B @ B.T / n + np.eye(n)
    C = rng.standard_normal((n, n))
    G = 0.3 * (C - C.T)
    return K, G, M


@pytest.mark.parametrize("coriolis", [True, False])
def test_refined_frequency_and_backward_error_are_those_of_each_vector(coriolis):
    rng = np.random.default_rng(7)
    n = 30
    K, G, M = _pencil(n, rng)
    G = G if coriolis else None
    # perturbed eigenvectors of the undamped pencil as complex "solver" vectors
    w2, V = scipy.linalg.eigh(K, M)
    modes = []
    for i in range(4):
        x = (V[:, i] + 1e-3 * rng.standard_normal(n)) * (1.0 + 0.5j) + 1e-3j * rng.standard_normal(n)
        modes.append(Mode(1j * np.sqrt(w2[i]) * (1 + 1e-4), x, np.nan))
    rayleigh_refine(ModeSet(modes, "test"), as_petsc(K), as_petsc(G), as_petsc(M))
    norms = [np.linalg.norm(A) if A is not None else 0.0 for A in (K, G, M)]
    for mode in modes:
        a, b = mode.vector.real, mode.vector.imag
        k, m = a @ K @ a + b @ K @ b, a @ M @ a + b @ M @ b
        g = a @ G @ b if coriolis else 0.0
        w = (-g + np.sqrt(g * g + m * k)) / m
        np.testing.assert_allclose(mode.eigenvalue.imag, w, rtol=1e-13)
        lam = mode.eigenvalue
        P = K + lam ** 2 * M + (lam * G if coriolis else 0.0)
        eta = np.linalg.norm(P @ mode.vector) / ((norms[0] + abs(lam) * norms[1] + abs(lam) ** 2 * norms[2])
                                                   * np.linalg.norm(mode.vector))
        np.testing.assert_allclose(mode.backward_error, eta, rtol=1e-10)
        assert eta > 1e-8            # the perturbed vectors are not eigenvectors: η measures that


def _quadratic_eigenpairs(K, G, M):
    """All eigenpairs of (K + λG + λ²M)x = 0 from the companion linearisation (scipy, dense)."""
    n = K.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -G]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam, V = scipy.linalg.eig(A, B)
    return lam, V[:n]


def test_a_real_part_within_the_pairs_own_error_bound_is_an_error_not_flutter():
    """A solver pair off an exact λ = iω of a stable gyroscopic pencil by 1e-4 |λ|, half of it real, its
    vector exact.  The pencil is stiff like a thin blade's (K's eigenvalues 1 … 1e10 against ω² ≈ 1), so
    the pair's backward error is ~1e-14 — far below BACKWARD_ERROR_LIMIT, as was the LDLᵀ-of-P(σ) pair
    (6e-11) — yet the first-order bound η κ(λ) (rayleigh_refine's error_bound) covers the true error, the
    real part — flagged as flutter — lies within it, and solvers.eigen refuses to call the mode unstable."""
    from rotblade.solvers.eigen import BACKWARD_ERROR_LIMIT, EigenSolveError, _check, _check_instability_resolved
    rng = np.random.default_rng(3)
    n = 30
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    K = Q @ np.diag(np.logspace(0.0, 10.0, n)) @ Q.T
    _, G, M = _pencil(n, rng)
    lam, X = _quadratic_eigenpairs(K, G, M)
    i = np.argmin(np.where(lam.imag > 0, abs(lam), np.inf))          # the lowest, on the imaginary axis
    exact, x = lam[i], X[:, i]
    assert not Mode(exact, x, np.nan).flagged                         # stable (Re λ: QZ's round-off, 9e-9 |λ|)
    off = exact + 1e-4 * abs(exact) * (1.0 + 1.0j) / np.sqrt(2)
    mode = Mode(off, x, np.nan)
    assert mode.flagged
    rayleigh_refine(ModeSet([mode], "test"), as_petsc(K), as_petsc(G), as_petsc(M))
    assert mode.eigenvalue == off                                     # a flagged mode keeps the solver's value
    assert mode.backward_error < 1e-3 * BACKWARD_ERROR_LIMIT
    _check([mode], "test")                                            # the backward error alone lets it pass
    assert abs(off - exact) <= mode.error_bound * abs(off) <= 10 * abs(off - exact)   # a bound, and a tight one
    with pytest.raises(EigenSolveError, match="stability is not determined"):
        _check_instability_resolved([mode], "test")


def test_an_exact_divergence_is_reported_with_a_bound_at_round_off():
    """The exact divergent pair (λ > 0 real: K with a negative eigenvalue) of a small pencil: its bound is
    at round-off and the check lets the instability through."""
    from rotblade.solvers.eigen import _check_instability_resolved
    rng = np.random.default_rng(5)
    K, G, M = _pencil(30, rng)
    w, V = scipy.linalg.eigh(K)
    K = K - 1.05 * w[0] * np.outer(V[:, 0], V[:, 0])                  # one negative eigenvalue
    lam, X = _quadratic_eigenpairs(K, 0.0 * G, M)
    i = np.argmax(np.where(abs(lam.imag) < 1e-12 * abs(lam), lam.real, -np.inf))
    mode = Mode(complex(lam[i].real, 0.0), X[:, i].real.astype(complex), np.nan)
    assert mode.flagged and mode.stability == "divergent"
    rayleigh_refine(ModeSet([mode], "test"), as_petsc(K), as_petsc(0.0 * G), as_petsc(M))
    assert mode.error_bound < 1e-12 and mode.backward_error < 1e-14
    _check_instability_resolved([mode], "test")
