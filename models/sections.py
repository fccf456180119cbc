"""Sectional properties of a beam along its span: 6×6 stiffness and mass matrices at stations.

One convention everywhere in rotblade (docs/sections.md has the derivations and sources):

* blade frame: x along the span (root → tip), y across the width (lag, edgewise: in the plane
  of rotation), z through the thickness (flap: out of the plane of rotation), right-handed;
* order of the sectional strains (GEBT, models/beams/gebt.py): (Γ1, Γ2, Γ3, κ1, κ2, κ3) —
  extension, shear along y, shear along z, twist, bending about y (flap), bending about z (lag);
  the stiffness K maps them to (N1, N2, N3, M1, M2, M3) at the reference line;
* order of the sectional velocities for the mass matrix M: (v1, v2, v3, ω1, ω2, ω3), the
  reference point's velocity and the section's angular velocity, T = ½ [v; ω]ᵀ M [v; ω], so

      M = [[m 1, m η̃ᵀ], [m η̃, I]],   η = (0, y_cg, z_cg),   I = ∫ρ(|ΔX|² 1 − ΔX ΔXᵀ) dA

  with I about the reference line (Bauchau, Flexible Multibody Dynamics, 2011, beam chapter; the
  same form as BeamDyn's mass matrix).  For a centred section I is GEBT's I₀* of (29).

Stations are fractions η ∈ [0, 1] of the blade length: strictly increasing, first 0, last 1.
BeamDyn's convention (z along the span, x flap, y edge toward the trailing edge) maps to this one
by the proper rotation BEAMDYN_TO_BLADE (x = z_BD, y = −y_BD, z = x_BD): see `from_beamdyn`.

numpy only: the models layer.
"""
from dataclasses import dataclass

import numpy as np

#: names of the six sectional strains, in the order of every 6×6 matrix here
STRAINS = ("Γ1 extension", "Γ2 shear y (lag)", "Γ3 shear z (flap)", "κ1 twist",
           "κ2 bending about y (flap)", "κ3 bending about z (lag)")

#: components in the blade frame of BeamDyn's local axes: v_blade = BEAMDYN_TO_BLADE @ v_beamdyn.
#: x_blade = z_BD (span), y_blade = −y_BD (BeamDyn's y points to the trailing edge; rotblade's
#: width direction to the leading edge when the blade spins about +z), z_blade = x_BD (flap,
#: downwind).  det = +1: a rotation, so strains and curvatures transform alike.
BEAMDYN_TO_BLADE = np.array([[0.0, 0.0, 1.0],
                             [0.0, -1.0, 0.0],
                             [1.0, 0.0, 0.0]])

#: default shear stiffness of a section given without one (Euler–Bernoulli data: BModes,
#: ElastoDyn): SHEAR_RIGID_FACTOR × EA.  The shear correction to a bending frequency is
#: ~ EI/(kGA L²) = (r/L)²/SHEAR_RIGID_FACTOR (r the radius of gyration): below 1e-5 for any blade
#: slenderness; a stiffer stand-in only worsens the conditioning — on the paper's blade (L/h = 244)
#: the dense eigen solve loses 1e-5 at 1e3 × EA and 1e-4 at 1e4 × EA (tests/test_sections.py).
SHEAR_RIGID_FACTOR = 1.0e2

#: EA L²/EI of an axially rigid beam: ElastoDyn's EA stand-in (rotblade/readers/elastodyn.py) and the
#: ceiling of the shear stand-in.  A file's EA can itself be a placeholder for "inextensible" — BModes'
#: NREL 5-MW deck has EA L²/EI = 3.8e9 (1.8e16 N) — and SHEAR_RIGID_FACTOR × that EA put a stiffness
#: contrast into K beyond double precision: GEBT's flap 1 came out 3.5 % high at 64 elements of degree 4,
#: with no warning.  So a blade's stand-in is kGA = SHEAR_RIGID_FACTOR × min(EA, AXIAL_RIGID_FACTOR ×
#: max(EI)/L²): the shear correction to the n-th bending frequency stays ~ (k_n L)²/1e6 (k_n L = 1.9,
#: 4.7, 7.9 for a cantilever's first three) and K's contrast that of a real blade.
AXIAL_RIGID_FACTOR = 1.0e4


def shear_stand_in(EA, EI_flap, EI_edge, length=None):
    """kGA of a section given without one (Euler–Bernoulli data): SHEAR_RIGID_FACTOR × EA, for a blade of
    `length` at most SHEAR_RIGID_FACTOR × AXIAL_RIGID_FACTOR × max(EI)/L² (AXIAL_RIGID_FACTOR)."""
    if length is None:
        return SHEAR_RIGID_FACTOR * EA
    return SHEAR_RIGID_FACTOR * min(EA, AXIAL_RIGID_FACTOR * max(EI_flap, EI_edge) / length ** 2)


#: relative asymmetry |A − Aᵀ| / max|diag A| a matrix read from a file may have (printed digits)
SYMMETRY_TOLERANCE = 1.0e-6


# -- the homogeneous rectangle (also models/beams/section.py's, which re-exports it) -------------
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

    def mass_matrix(self):
        """6×6 sectional mass matrix [[m 1, 0], [0, I0*]] (centroid on the reference line)."""
        return mass_matrix(self.mass_per_length(), (0.0, 0.0), self.inertia_tensor())


# -- small pieces ----------------------------------------------------------------------------------
def skew(v):
    """ṽ with ṽ a = v × a."""
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def span_rotation(angle):
    """Rotation by `angle` [rad] about the span axis x (right-handed: y turns toward z)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotate6(A, R):
    """P A Pᵀ, P = diag(R, R): a 6×6 sectional matrix whose axes are turned by R (components
    in the turned axes → components in the original ones)."""
    P = np.zeros((6, 6))
    P[:3, :3] = R
    P[3:, 3:] = R
    return P @ A @ P.T


def offset_transformation(tension_centre=(0.0, 0.0), shear_centre=(0.0, 0.0)):
    """T with ε_c = T ε: the sectional strains at the centres from those at the reference line.

    The axial strain at the tension (elastic) centre (y_t, z_t) of a rigid section is
    Γ1 + z_t κ2 − y_t κ3, the shear strains at the shear centre (y_s, z_s) are Γ2 − z_s κ1 and
    Γ3 + y_s κ1 (the rigid-section strain field of gebt.py: e = Γ1 + κ2 z − κ3 y,
    γ = (Γ2 − κ1 z, Γ3 + κ1 y)); twist and curvatures are the same at every point.
    """
    yt, zt = tension_centre
    ys, zs = shear_centre
    T = np.eye(6)
    T[0, 4], T[0, 5] = zt, -yt
    T[1, 3] = -zs
    T[2, 3] = ys
    return T


def mass_matrix(mass, cg, inertia):
    """[[m 1, m η̃ᵀ], [m η̃, I]] with η = (0, y_cg, z_cg) and I (3×3) about the reference line."""
    eta = np.array([0.0, float(cg[0]), float(cg[1])])
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = mass * skew(eta).T
    M[3:, :3] = mass * skew(eta)
    M[3:, 3:] = inertia
    return M


def parallel_axis(mass, cg, inertia_cg):
    """I about the reference line from I about the centre of mass: I_cg + m(|η|² 1 − η ηᵀ)."""
    eta = np.array([0.0, float(cg[0]), float(cg[1])])
    return np.asarray(inertia_cg, dtype=float) + mass * (eta @ eta * np.eye(3) - np.outer(eta, eta))


#: BeamDyn's names of the same six (its order: models the BeamDyn file's indices in messages)
STRAINS_BEAMDYN = ("shear x (flap)", "shear y (edge)", "extension z", "bending about x (edge)",
                   "bending about y (flap)", "torsion z")


def station_problem(K, M, names=STRAINS):
    """None if the 6×6 stiffness K and mass M are symmetric (to SYMMETRY_TOLERANCE) and positive
    definite, else what is wrong, in words (one line; indices 1-based, named by `names`)."""
    for name, A in (("stiffness", K), ("mass", M)):
        A = np.asarray(A, dtype=float)
        if A.shape != (6, 6):
            return f"{name} matrix must be 6×6, got shape {A.shape}"
        if not np.all(np.isfinite(A)):
            return f"{name} matrix must hold finite numbers"
        d = np.diag(A)
        if np.any(d <= 0.0):
            i = int(np.argmin(d))
            return f"{name} matrix diagonal must be > 0 ({name}[{i + 1},{i + 1}] = {d[i]:.6g}, {names[i]})"
        gap = np.abs(A - A.T)
        i, j = np.unravel_index(np.argmax(gap), gap.shape)
        if gap[i, j] > SYMMETRY_TOLERANCE * np.max(d):
            return (f"{name} matrix must be symmetric ({name}[{i + 1},{j + 1}] = {A[i, j]:.6g}, "
                    f"{name}[{j + 1},{i + 1}] = {A[j, i]:.6g})")
        s = 1.0 / np.sqrt(d)
        try:
            np.linalg.cholesky(0.5 * (A + A.T) * np.outer(s, s))
        except np.linalg.LinAlgError:
            return f"{name} matrix must be positive definite"
    return None


def _as_stack(A, n, what):
    A = np.asarray(A, dtype=float)
    if A.shape == (6, 6):
        A = np.broadcast_to(A, (n, 6, 6))
    if A.shape != (n, 6, 6):
        raise ValueError(f"{what}: need {n} 6×6 matrices, got shape {A.shape}")
    return A


def _readonly(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _pchip_slopes(x, y):
    """Fritsch–Carlson monotone slopes of y (n, …) on x (n,) (Fritsch & Carlson 1980, SIAM J. Numer.
    Anal. 17; the three-point end formula of Moler, Numerical Computing with MATLAB, §3.4)."""
    h = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    delta = np.diff(y, axis=0) / h
    d = np.zeros_like(y)
    if len(x) == 2:
        d[:] = delta[0]
        return d
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    same = np.sign(delta[1:]) * np.sign(delta[:-1]) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harm = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    d[1:-1] = np.where(same, harm, 0.0)

    def end(h0, h1, d0, d1):
        s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        s = np.where(np.sign(s) != np.sign(d0), 0.0, s)
        return np.where((np.sign(d0) != np.sign(d1)) & (np.abs(s) > np.abs(3.0 * d0)), 3.0 * d0, s)

    d[0] = end(h[0], h[1], delta[0], delta[1])
    d[-1] = end(h[-1], h[-2], delta[-1], delta[-2])
    return d


@dataclass(frozen=True, eq=False)
class SectionTable:
    """6×6 sectional stiffness and mass matrices at span stations η (fractions of the length).

    `stiffness[i]` and `mass[i]` are in the blade frame and order of this module's docstring.
    Construction checks every station (ValueError naming the station otherwise); the arrays are
    read-only.  Between stations `at` interpolates each entry linearly (a convex combination of
    positive definite matrices is positive definite) or, with interpolation="smooth", by monotone
    piecewise cubics (PCHIP), whose result is checked again.
    """
    eta: np.ndarray
    stiffness: np.ndarray
    mass: np.ndarray

    def __post_init__(self):
        eta = np.asarray(self.eta, dtype=float).ravel()
        n = eta.size
        if n < 2:
            raise ValueError(f"stations: need at least 2 (η = 0 and η = 1), got {n}")
        if not np.all(np.isfinite(eta)):
            raise ValueError("stations: η must be finite numbers")
        if eta[0] != 0.0 or eta[-1] != 1.0:
            raise ValueError(f"stations: the first η must be 0 and the last 1, got {eta[0]:g} and {eta[-1]:g}")
        bad = np.nonzero(np.diff(eta) <= 0.0)[0]
        if bad.size:
            i = int(bad[0]) + 1
            raise ValueError(f"stations: η must be strictly increasing (station {i + 1}: η = {eta[i]:g} "
                             f"after {eta[i - 1]:g})")
        K = _as_stack(self.stiffness, n, "stiffness")
        M = _as_stack(self.mass, n, "mass")
        for i in range(n):
            why = station_problem(K[i], M[i])
            if why:
                raise ValueError(f"station {i + 1} (η = {eta[i]:g}): {why}")
        sym = lambda A: 0.5 * (A + np.swapaxes(A, 1, 2))
        object.__setattr__(self, "eta", _readonly(eta))
        object.__setattr__(self, "stiffness", _readonly(sym(K)))
        object.__setattr__(self, "mass", _readonly(sym(M)))

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def uniform(cls, stiffness, mass):
        """The same K and M at η = 0 and η = 1."""
        return cls(np.array([0.0, 1.0]), stiffness, mass)

    @classmethod
    def from_beamdyn(cls, eta, stiffness, mass):
        """From BeamDyn's matrices (order: shear x, shear y, extension z, bending about x, about y,
        torsion about z; z along the span, x flap, y edge): A = P A_BD Pᵀ, P = diag(Q, Q),
        Q = BEAMDYN_TO_BLADE."""
        n = np.asarray(eta).size
        Q = BEAMDYN_TO_BLADE
        K = np.array([rotate6(k, Q) for k in _as_stack(stiffness, n, "stiffness")])
        M = np.array([rotate6(m, Q) for m in _as_stack(mass, n, "mass")])
        return cls(eta, K, M)

    def to_beamdyn(self):
        """(η, K_BD, M_BD): the inverse of from_beamdyn (Pᵀ A P)."""
        Q = BEAMDYN_TO_BLADE.T
        return (self.eta.copy(), np.array([rotate6(k, Q) for k in self.stiffness]),
                np.array([rotate6(m, Q) for m in self.mass]))

    # -- evaluation ---------------------------------------------------------------------------
    def at(self, eta, interpolation="linear"):
        """(K, M) at span fraction(s) eta ∈ [0, 1]: arrays (6, 6) for a scalar, (n, 6, 6) otherwise."""
        x = np.asarray(eta, dtype=float)
        scalar = x.ndim == 0
        x = np.atleast_1d(x).ravel()
        if np.any(~np.isfinite(x)) or np.any(x < 0.0) or np.any(x > 1.0):
            raise ValueError(f"η must be in [0, 1], got {x[(x < 0) | (x > 1) | ~np.isfinite(x)][0]!r}")
        if interpolation == "linear":
            K, M = (self._linear(A, x) for A in (self.stiffness, self.mass))
        elif interpolation == "smooth":
            K, M = (self._pchip(A, x) for A in (self.stiffness, self.mass))
            for i in range(x.size):
                why = station_problem(K[i], M[i])
                if why:
                    raise ValueError(f"smooth interpolation at η = {x[i]:g}: {why}; use \"linear\"")
        else:
            raise ValueError(f'interpolation must be "linear" or "smooth", got {interpolation!r}')
        return (K[0], M[0]) if scalar else (K, M)

    def _locate(self, x):
        i = np.clip(np.searchsorted(self.eta, x, side="right") - 1, 0, self.eta.size - 2)
        t = (x - self.eta[i]) / (self.eta[i + 1] - self.eta[i])
        return i, t[:, None, None]

    def _linear(self, A, x):
        i, t = self._locate(x)
        # A_i + t (A_i+1 − A_i): exact at the stations and wherever neighbours are equal (uniform)
        return np.where(t == 1.0, A[i + 1], A[i] + t * (A[i + 1] - A[i]))

    def _pchip(self, A, x):
        i, t = self._locate(x)
        d = _pchip_slopes(self.eta, A)
        h = (self.eta[i + 1] - self.eta[i])[:, None, None]
        h00, h10 = 2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t
        h01, h11 = -2 * t ** 3 + 3 * t ** 2, t ** 3 - t ** 2
        return h00 * A[i] + h10 * h * d[i] + h01 * A[i + 1] + h11 * h * d[i + 1]

    def stiffness_at(self, eta, interpolation="linear"):
        return self.at(eta, interpolation)[0]

    def mass_at(self, eta, interpolation="linear"):
        return self.at(eta, interpolation)[1]

    # -- what GEBT's kinetic energy needs (models/beams/gebt.py: m, I0, JA) ----------------------
    def mass_per_length(self, eta):
        return self.mass_at(eta)[..., 0, 0]

    def centre_of_mass(self, eta):
        """(y_cg, z_cg) of the section(s): m η̃ = M[3:, :3]."""
        M = self.mass_at(eta)
        m = M[..., 0, 0]
        return np.stack([M[..., 3, 2] / m, -M[..., 3, 1] / m], axis=-1)

    def inertia_tensor(self, eta):
        """I = ∫ρ(|ΔX|² 1 − ΔX ΔXᵀ) about the reference line (GEBT's I₀*)."""
        return self.mass_at(eta)[..., 3:, 3:]

    def second_moments_of_mass(self, eta):
        """J_A = ∫ρ ΔX ΔXᵀ = ½ tr(I) 1 − I (GEBT's J_A)."""
        I = self.inertia_tensor(eta)
        return 0.5 * np.trace(I, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - I

    # -- totals (the piecewise-linear m integrates exactly by the trapezoidal rule) ----------------
    def total_mass(self, length):
        """∫₀ᴸ m ds [kg]."""
        m = self.mass[:, 0, 0]
        return float(length * np.sum(0.5 * (m[1:] + m[:-1]) * np.diff(self.eta)))

    def first_mass_moment(self, length, about=0.0):
        """∫₀ᴸ m (s + about) ds [kg m]: `about` = the root's distance from the point (e.g. the hub
        radius for the moment about the rotor axis); exact for the piecewise-linear m."""
        m, e = self.mass[:, 0, 0], self.eta
        a, b = e[:-1], e[1:]
        ma, mb = m[:-1], m[1:]
        # ∫_a^b m(η) η dη for linear m: (b − a)(ma(2a + b) + mb(a + 2b))/6
        moment = np.sum((b - a) * (ma * (2 * a + b) + mb * (a + 2 * b)) / 6.0)
        return float(length ** 2 * moment + about * self.total_mass(length))

    def allclose(self, other, rtol=1e-12):
        """Same stations, and every K and M entry within rtol of the matrix's largest entry."""
        if self.eta.shape != other.eta.shape or not np.allclose(self.eta, other.eta, rtol=0, atol=rtol):
            return False
        for A, B in ((self.stiffness, other.stiffness), (self.mass, other.mass)):
            scale = np.max(np.abs(A), axis=(1, 2))[:, None, None]
            if np.any(np.abs(A - B) > rtol * scale):
                return False
        return True


def _per_station(value, n, what):
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape != (n,):
        raise ValueError(f"{what}: need one value per station ({n}), got shape {v.shape}")
    return v


def _pairs(value, n, what):
    v = np.asarray(value, dtype=float)
    if v.shape == (2,):
        v = np.broadcast_to(v, (n, 2))
    if v.shape != (n, 2):
        raise ValueError(f"{what}: need (y, z) per station ({n}), got shape {v.shape}")
    return v


def scalar_section(mass, flap_inertia, edge_inertia, EI_flap, EI_edge, GJ, EA, shear_flap=None,
                   shear_edge=None, twist=0.0, inertia_twist=None, cg=(0.0, 0.0),
                   shear_centre=(0.0, 0.0), tension_centre=(0.0, 0.0), length=None):
    """(K, M) of one section from the scalar description (docs/sections.md, "The scalar description").

    Stiffnesses are about the section's principal axes, which are turned by `twist` [rad] about the
    span (right-handed about +x) from the blade's y, z axes: EI_flap about the principal y (κ2),
    EI_edge about the principal z (κ3), EA at the tension centre, shear_edge (Γ2) and shear_flap (Γ3)
    at the shear centre, GJ about it; shear stiffnesses default to `shear_stand_in` (SHEAR_RIGID_FACTOR × EA,
    capped for a blade of `length` [m]).
    Mass moments of inertia per length are about the centre of mass, principal axes turned by
    `inertia_twist` (default: twist): flap_inertia = ∫ρ z'² (about y'), edge_inertia = ∫ρ y'²
    (about z').  cg, shear_centre, tension_centre: (y, z) in the blade frame [m].

        K = Tᵀ P(θ) diag(EA, kGA_edge, kGA_flap, GJ, EI_flap, EI_edge) P(θ)ᵀ T      (T: offset_transformation)
        M = [[m 1, m η̃ᵀ], [m η̃, I_cg + m(|η|² 1 − ηηᵀ)]],  I_cg = R(θ_i) diag(i_f + i_e, i_f, i_e) R(θ_i)ᵀ
    """
    if shear_flap is None or shear_edge is None:
        rigid = shear_stand_in(EA, EI_flap, EI_edge, length)
        shear_flap = rigid if shear_flap is None else shear_flap
        shear_edge = rigid if shear_edge is None else shear_edge
    Kp = np.diag([EA, shear_edge, shear_flap, GJ, EI_flap, EI_edge]).astype(float)
    K = rotate6(Kp, span_rotation(twist)) if twist else Kp
    if any(tension_centre) or any(shear_centre):
        T = offset_transformation(tension_centre, shear_centre)
        K = T.T @ K @ T
    R = span_rotation(twist if inertia_twist is None else inertia_twist)
    Icg = np.diag([flap_inertia + edge_inertia, flap_inertia, edge_inertia]).astype(float)
    if R[1, 2] != 0.0:
        Icg = R @ Icg @ R.T
    return K, mass_matrix(mass, cg, parallel_axis(mass, cg, Icg) if any(cg) else Icg)


def from_scalar(eta, mass, flap_inertia, edge_inertia, EI_flap, EI_edge, GJ, EA, shear_flap=None,
                shear_edge=None, twist=0.0, inertia_twist=None, cg=(0.0, 0.0), shear_centre=(0.0, 0.0),
                tension_centre=(0.0, 0.0)):
    """SectionTable from the scalar description at stations eta: each argument one value per station
    or one for all (offsets: (y, z) or (n, 2)); see scalar_section for the meaning of each."""
    eta = np.asarray(eta, dtype=float).ravel()
    n = eta.size
    col = lambda v, w: None if v is None else _per_station(v, n, w)
    args = dict(mass=col(mass, "mass"), flap_inertia=col(flap_inertia, "flap_inertia"),
                edge_inertia=col(edge_inertia, "edge_inertia"), EI_flap=col(EI_flap, "EI_flap"),
                EI_edge=col(EI_edge, "EI_edge"), GJ=col(GJ, "GJ"), EA=col(EA, "EA"),
                shear_flap=col(shear_flap, "shear_flap"), shear_edge=col(shear_edge, "shear_edge"),
                twist=col(twist, "twist"), inertia_twist=col(inertia_twist, "inertia_twist"),
                cg=_pairs(cg, n, "cg"), shear_centre=_pairs(shear_centre, n, "shear_centre"),
                tension_centre=_pairs(tension_centre, n, "tension_centre"))
    Ks, Ms = [], []
    for i in range(n):
        K, M = scalar_section(**{k: (None if v is None else v[i]) for k, v in args.items()})
        Ks.append(K)
        Ms.append(M)
    return SectionTable(eta, np.array(Ks), np.array(Ms))


def rectangle(width, thickness, density, youngs_modulus, poisson_ratio):
    """Uniform SectionTable of a homogeneous rectangle: RectangularSection's C* and [[m 1, 0], [0, I0*]]."""
    s = RectangularSection(width, thickness, density, youngs_modulus, poisson_ratio)
    return SectionTable.uniform(s.stiffness_matrix(), s.mass_matrix())


# -- the pretwisted rectangle (models/beams/gebt.py, docs/physics.md "Pretwist") ---------------------
def warping_twist_moments(width, thickness, degree=19, points=40):
    """(∫Q dA, ∫Q² dA), Q = z ψ,y − y ψ,z, of the Saint-Venant warping function ψ of the centred rectangle
    width × thickness (u_x = κ₁ψ; ∇²ψ = 0, ∂ψ/∂n = z n_y − y n_z), by a Ritz solution in the odd-odd
    monomials y^i z^j, i + j ≤ degree + 1, integrated by Gauss–Legendre (J from it matches
    torsion_constant to 2.5e-7 at degree 19 for w/h = 1, 3, 10).

    In a section turned by the pretwist θ(s), the warping of a twist rate κ₁ stretches the span fibres:
    at a fixed point of space the section coordinates turn as dη/ds = θ′(η₃, −η₂), so u_x = κ₁ψ(η) adds
    the axial strain κ₁θ′Q — the extension–twist coupling of a pretwisted isotropic beam (C₁₄ = Eθ′∫Q,
    C₄₄ += Eθ′²∫Q²; a thin strip: ψ = −yz, Q = y² − z², ∫Q = I_lag − I_flap)."""
    from numpy.polynomial import legendre
    a, b = 0.5 * float(width), 0.5 * float(thickness)
    x, wt = legendre.leggauss(points)
    Y, Z = np.meshgrid(a * x, b * x, indexing="ij")
    W = np.outer(wt, wt) * a * b
    Yn, Zn = Y / a, Z / b
    idx = [(i, j) for i in range(1, degree + 1, 2) for j in range(1, degree + 1, 2) if i + j <= degree + 1]
    gy = np.array([i * Yn ** (i - 1) * Zn ** j / a for i, j in idx])
    gz = np.array([j * Yn ** i * Zn ** (j - 1) / b for i, j in idx])
    A = np.einsum("kab,lab,ab->kl", gy, gy, W) + np.einsum("kab,lab,ab->kl", gz, gz, W)
    c = np.linalg.lstsq(A, np.einsum("kab,ab->k", gy * Z - gz * Y, W), rcond=1e-14)[0]
    Q = Z * np.einsum("k,kab->ab", c, gy) - Y * np.einsum("k,kab->ab", c, gz)
    return float(np.sum(W * Q)), float(np.sum(W * Q * Q))


def pretwist_stiffness(width, thickness, youngs_modulus, twist_rate):
    """The 6×6 the pretwist rate θ′ [rad/m] adds to a rectangle's stiffness in its principal axes:
    C₁₄ = C₄₁ = Eθ′∫Q, C₄₄ = Eθ′²∫Q² (warping_twist_moments)."""
    q1, q2 = warping_twist_moments(width, thickness)
    dC = np.zeros((6, 6))
    dC[0, 3] = dC[3, 0] = youngs_modulus * twist_rate * q1
    dC[3, 3] = youngs_modulus * twist_rate ** 2 * q2
    return dC
