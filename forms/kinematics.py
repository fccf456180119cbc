"""Kinematics of the continuum: F = I + ∇u and the Green–Lagrange strain."""
import ufl


def deformation_gradient(u):
    """F = I + ∇u (reference coordinates X, displacement u)."""
    d = len(u)
    return ufl.Identity(d) + ufl.grad(u)


def green_lagrange(u):
    """E = ½(FᵀF − I), eq. (33) of Maqueda et al. (2007), evaluated as ½(H + Hᵀ + HᵀH), H = ∇u.

    The two are equal algebraically; the second avoids subtracting I from FᵀF, which
    in floating point loses every digit of a strain near 1e-16 relative to 1 and
    leaves the residual of a slowly spinning blade (Ω → 0) at round-off noise.
    """
    H = ufl.grad(u)
    return 0.5 * (H + H.T + H.T * H)


def small_strain(u):
    """ε = sym ∇u: the linearisation of E about u = 0."""
    return ufl.sym(ufl.grad(u))
