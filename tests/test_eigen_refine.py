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
