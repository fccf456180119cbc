"""Kinematics of the continuum: F = I + ∇u and the Green–Lagrange strain."""
import ufl


def deformation_gradient(u):
    """F = I + ∇u (reference coordinates X, displacement u)."""
    d = len(u)
    return ufl.Identity(d) + ufl.grad(u)


def green_lagrange(F):
    """E = ½(FᵀF − I): the strain of eq. (33) of Maqueda et al. (2007)."""
    d = F.ufl_shape[0]
    return 0.5 * (F.T * F - ufl.Identity(d))


def small_strain(u):
    """ε = sym ∇u: the linearisation of E about u = 0."""
    return ufl.sym(ufl.grad(u))
