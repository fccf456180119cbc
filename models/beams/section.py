"""Properties of the solid rectangular cross-section (width w along y, thickness h along z).

Blade frame: x along the span, y across the width (lag), z through the thickness (flap).
"""
from dataclasses import dataclass

import numpy as np


def torsion_constant(width, thickness, terms=50):
    """Saint-Venant torsion constant of a solid rectangle (series of the Prandtl stress function).

    J = a³b/3 [1 − (192/π⁵)(a/b) Σ_{n odd} tanh(nπb/(2a))/n⁵],  a = short side, b = long side
    (Timoshenko & Goodier, Theory of Elasticity, §109).  Exact to rounding with 50 odd terms.
    """
    a, b = sorted((float(width), float(thickness)))
    n = 2.0 * np.arange(terms) + 1.0
    s = np.sum(np.tanh(n * np.pi * b / (2.0 * a)) / n ** 5)
    return a ** 3 * b / 3.0 * (1.0 - 192.0 / np.pi ** 5 * (a / b) * s)


def cowper_shear_factor(poisson_ratio):
    """Cowper's shear coefficient of a rectangle, k = 10(1+ν)/(12+11ν) (Cowper 1966, J. Appl. Mech. 33).

    Chosen over the constant 5/6 because it is derived from 3D elasticity with ν, the
    same elasticity the 3D solid solves; with ν = 0 it is exactly 5/6, so the
    `poisson=False` blade and a ν = 0 blade agree.  For this slender blade the
    choice moves the first lag frequency by ~1e-4 relative.
    """
    nu = float(poisson_ratio)
    return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)


@dataclass(frozen=True)
class RectangularSection:
    """Sectional constants of a homogeneous rectangle w × h, centroid on the reference line."""
    width: float
    thickness: float
    density: float
    youngs_modulus: float
    poisson_ratio: float

    @property
    def shear_modulus(self):
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def area(self):
        return self.width * self.thickness

    @property
    def I_flap(self):
        """∫ z² dA = w h³/12: bending about y (flap, displacement along z)."""
        return self.width * self.thickness ** 3 / 12.0

    @property
    def I_lag(self):
        """∫ y² dA = h w³/12: bending about z (lag, displacement along y)."""
        return self.thickness * self.width ** 3 / 12.0

    @property
    def I_polar(self):
        return self.I_flap + self.I_lag

    @property
    def J(self):
        return torsion_constant(self.width, self.thickness)

    @property
    def shear_factor(self):
        return cowper_shear_factor(self.poisson_ratio)

    def stiffness_matrix(self):
        """6×6 sectional stiffness C* in the material frame, (27), ordered (Γ1, Γ2, Γ3, κ1, κ2, κ3).

        Γ1 extension, Γ2/Γ3 shear along y/z, κ1 twist, κ2 bending about y (flap), κ3 about z (lag).
        Uncoupled because the section is doubly symmetric and homogeneous.
        """
        E, G, k = self.youngs_modulus, self.shear_modulus, self.shear_factor
        A = self.area
        return np.diag([E * A, k * G * A, k * G * A, G * self.J, E * self.I_flap, E * self.I_lag])

    def mass_per_length(self):
        return self.density * self.area

    def second_moments_of_mass(self):
        """J_A = ∫ρ ΔX ΔXᵀ dA with ΔX = (0, y, z): diag(0, ρ I_lag, ρ I_flap)."""
        return np.diag([0.0, self.density * self.I_lag, self.density * self.I_flap])

    def inertia_tensor(self):
        """Sectional mass moments of inertia I0* of (29): tr(J_A) 1 − J_A = ρ diag(I_p, I_flap, I_lag)."""
        JA = self.second_moments_of_mass()
        return np.trace(JA) * np.eye(3) - JA
