"""St Venant–Kirchhoff material: ψ(E) = ½λ (tr E)² + μ E:E."""
import ufl


def lame_parameters(E, nu):
    """Return (λ, μ) from Young's modulus E and Poisson's ratio ν."""
    lmbda = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    return lmbda, mu


def svk_energy_density(strain, lmbda, mu):
    """Stored energy per unit reference volume of a St Venant–Kirchhoff solid."""
    return 0.5 * lmbda * ufl.tr(strain) ** 2 + mu * ufl.inner(strain, strain)
