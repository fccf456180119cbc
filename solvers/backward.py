"""The one backward error of an eigenpair (λ, x) of (K + λG + λ²M)x = 0, for both eigen paths:

    η(λ, x) = ‖(K + λG + λ²M)x‖₂ / ((‖K‖_F + |λ|‖G‖_F + |λ|²‖M‖_F) ‖x‖₂)

(Tisseur 2000, Linear Algebra Appl. 309, with Frobenius norms of the coefficients): the smallest
relative perturbation of the coefficients that makes (λ, x) an exact eigenpair.  The dense path
(numpy matrices, solvers/dense.py) and the SLEPc path (PETSc matrices, solvers/eigen.py) both
measure it here, so one limit (solvers.eigen.BACKWARD_ERROR_LIMIT) means the same for both.
"""
import numpy as np


def coefficient_norm(A):
    """‖A‖_F of a numpy, scipy.sparse or PETSc matrix; 0 for a missing coefficient (G = None)."""
    if A is None:
        return 0.0
    if hasattr(A, "getSize"):                        # petsc4py.PETSc.Mat
        from petsc4py import PETSc
        return A.norm(PETSc.NormType.NORM_FROBENIUS)
    if hasattr(A, "toarray"):                        # scipy.sparse
        import scipy.sparse.linalg
        return float(scipy.sparse.linalg.norm(A))
    return float(np.linalg.norm(A))


def backward_error(residual_norm, lam, x_norm, norms):
    """η from ‖P(λ)x‖₂, λ, ‖x‖₂ and the coefficient norms (‖K‖_F, ‖G‖_F, ‖M‖_F); of many pairs at once
    given arrays (an array back), else a float."""
    nK, nG, nM = norms
    lam = np.abs(lam)
    eta = residual_norm / ((nK + lam * nG + lam ** 2 * nM) * x_norm)
    return eta if np.ndim(eta) else float(eta)
