"""The interface every beam/plate model of Maqueda, Bauchau & Shabana (2007) implements.

Physics, common to all models (and to the 3D solid of rotblade):

    T = ½ ∫ ρ |u̇ + Ω × (X − p + u)|² dV,     Ω = ω a   (a unit axis, p a point of the axis)

in the frame rotating with the blade.  Expanded:
    ½ρ|u̇|²              → mass M
    ρ u̇·(Ω × u)        → gyroscopic (Coriolis) matrix G = B − Bᵀ, B = ∂²T/∂q̇∂q   [(56) Ĉ]
    ρ (Ω×(X−p))·(Ω×u)   → centrifugal load (the "X-part")
    ½ρ|Ω × u|²          → spin softening (the u-dependent part)
The static residual is R(q) = ∂(Π − T)/∂q at q̇ = 0, its derivative the tangent K;
linearising the Euler–Lagrange equations about the equilibrium R(q_s) = 0 gives

    (K + λ G + λ² M) φ = 0,    λ = iω                                      [(61)]

All coordinates are the independent ones q_i of (54), q = B q_i + γ.
"""
import abc
from dataclasses import dataclass

import numpy as np

from rotblade.models.spec import Effects    # the scene's effects, shared with the 3D solid

FAMILIES = ("axial", "lag", "flap", "torsion")


class EquilibriumNotConverged(RuntimeError):
    """Newton did not reach the requested relative residual."""


def gauss_legendre(n, a=0.0, b=1.0):
    """n-point Gauss–Legendre points and weights on [a, b] (exact for degree 2n − 1)."""
    x, w = np.polynomial.legendre.leggauss(int(n))
    return a + (b - a) * (x + 1.0) / 2.0, w * (b - a) / 2.0


def _unit(v):
    v = np.asarray(v, dtype=float).reshape(3)
    n = np.linalg.norm(v)
    if not n > 0:
        raise ValueError(f"omega_axis must be a non-zero vector, got {v}")
    return v / n


class BeamModel(abc.ABC):
    """A finite-element model of the rotating blade in independent coordinates q_i.

    Subclasses implement the element physics (`_setup`, `reference_state`, `residual`,
    `tangent`, `mass_matrix`, `gyroscopic_matrix`, `_section_motion`); Newton, the
    linearised operators and the mode labels are shared here.
    """
    name = "abstract"

    def __init__(self, length, width, thickness, density, youngs_modulus, poisson_ratio,
                 omega_axis=(0.0, 0.0, 1.0), axis_point=(0.0, 0.0, 0.0), elements=10,
                 effects=Effects(), **model_options):
        self.length = float(length)
        self.width = float(width)
        self.thickness = float(thickness)
        self.density = float(density)
        self.youngs_modulus = float(youngs_modulus)
        self.effects = effects
        self.poisson_ratio = float(poisson_ratio) if effects.poisson else 0.0
        self.omega_axis = _unit(omega_axis)
        self.axis_point = np.asarray(axis_point, dtype=float).reshape(3)
        self.elements = int(elements)
        if self.elements < 1:
            raise ValueError("elements must be >= 1")
        self.newton_iterations = None   # iterations of the last equilibrium() call
        self._setup(**model_options)

    # -- to be provided by each model ----------------------------------------
    @abc.abstractmethod
    def _setup(self, **model_options):
        """Build mesh, quadrature tables and constant matrices."""

    @property
    @abc.abstractmethod
    def ndofs(self):
        """Number of independent coordinates q_i."""

    @abc.abstractmethod
    def reference_state(self):
        """q_i of the undeformed blade."""

    @abc.abstractmethod
    def residual(self, q, omega):
        """Static residual ∂(Π − T)/∂q_i at q̇ = 0 in the rotating frame."""

    @abc.abstractmethod
    def tangent(self, q, omega):
        """Exact derivative of `residual` with respect to q_i."""

    @abc.abstractmethod
    def mass_matrix(self, q=None):
        """M = ∂²T/∂q̇² (constant for ANCF; GEBT evaluates it at q, default the reference)."""

    @abc.abstractmethod
    def gyroscopic_matrix(self, omega, q=None):
        """G = B − Bᵀ, B = ∂²T/∂q̇∂q (skew), eq. (56) Ĉ.  Returned even if Coriolis is off."""

    @abc.abstractmethod
    def _section_motion(self, phi, q=None):
        """Rigid-body motion of the cross-sections in a (complex) mode phi.

        Returns (weights [m] along the span, dict of kinetic-energy densities per unit
        length, one per family), so that ½ Σ w·density is each family's kinetic energy.
        """

    def nodal_motion(self, phi):
        """(nodes (n, 3) in the blade frame, complex displacement (n, 3)) of mode phi at the nodes of
        the reference line (the plate: both edge lines): for writing mode shapes."""
        raise NotImplementedError

    # -- shared ---------------------------------------------------------------
    @property
    def section_mass_per_length(self):
        return self.density * self.width * self.thickness

    def _scaling(self):
        """Jacobi scaling sqrt(diag K_ref): makes the residual norm dimensionally homogeneous."""
        if getattr(self, "_jacobi", None) is None:
            d = np.abs(np.diag(self.tangent(self.reference_state(), 0.0)))
            self._jacobi = 1.0 / np.sqrt(np.where(d > 0, d, 1.0))
        return self._jacobi

    def equilibrium(self, omega, q0=None, rtol=1e-10, max_iterations=25):
        """Static equilibrium q_s under the centrifugal load of speed omega (Newton–Raphson, (60)).

        Converged when |D R(q)| <= rtol |D R(q_ref)|, with D = diag(K_ref)^(-1/2): the
        residual relative to the centrifugal load, each component scaled to the same
        physical dimension (√energy), so the test is unit-system invariant.  No Newton
        at ω = 0 or when centrifugal stiffening is off; one linear solve when
        geometric nonlinearity is off.  If Newton from q0 (default: undeformed) fails —
        above the first lag frequency the unstressed tangent is indefinite — the load
        is ramped: ω_k = ω √(k/n), k = 1…n, n = 2, 4, 8, 16, each step starting from
        the previous one.  Raises EquilibriumNotConverged if all of that fails.
        """
        q_ref = self.reference_state()
        self.newton_iterations = 0
        omega = float(omega)
        if omega == 0.0 or not self.effects.centrifugal_stiffening:
            return q_ref.copy()
        if not self.effects.geometric_nonlinearity:
            r_load = self.residual(q_ref, omega)
            if not np.any(r_load):
                return q_ref.copy()
            self.newton_iterations = 1
            return q_ref - np.linalg.solve(self.tangent(q_ref, omega), r_load)
        start = q_ref if q0 is None else np.array(q0, dtype=float)
        try:
            return self._newton(omega, start, rtol, max_iterations)
        except EquilibriumNotConverged as exc:
            first_failure = exc
        for n in (2, 4, 8, 16):
            q = q_ref.copy()
            try:
                for k in range(1, n + 1):
                    q = self._newton(omega * np.sqrt(k / n), q, rtol, max_iterations,
                                     keep_count=True)
                return q
            except EquilibriumNotConverged:
                continue
        raise first_failure

    def _newton(self, omega, q, rtol, max_iterations, keep_count=False):
        if not keep_count:
            self.newton_iterations = 0
        D = self._scaling()
        load = np.linalg.norm(D * self.residual(self.reference_state(), omega))
        if load == 0.0:
            return q.copy()
        history = []
        for it in range(max_iterations + 1):
            r = self.residual(q, omega)
            history.append(np.linalg.norm(D * r) / load)
            if history[-1] <= rtol:
                return q
            stalled = it >= 10 and history[-1] > 1e-3       # quadratic convergence is long overdue
            if it == max_iterations or stalled or not np.isfinite(history[-1]) or history[-1] > 1e8:
                break
            try:
                dq = np.linalg.solve(self.tangent(q, omega), -r)
            except np.linalg.LinAlgError:
                break
            q = q + dq
            self.newton_iterations += 1
        raise EquilibriumNotConverged(
            f"{self.name}: Newton did not converge at omega={omega} in {len(history) - 1} "
            f"iterations; relative residuals {['%.2e' % h for h in history]}")

    def operators(self, omega, q_s):
        """(K, G or None, M) of the linearised problem (K + λG + λ²M)φ = 0 about q_s, (61)-(62)."""
        omega = float(omega)
        K = self.tangent(q_s, omega)
        M = self.mass_matrix(q_s)
        G = None
        if self.effects.coriolis and omega != 0.0:
            G = self.gyroscopic_matrix(omega, q_s)
        return K, G, M

    def modal_energy_shares(self, phi, q=None):
        """Kinetic-energy shares of the sections' rigid-body motion in mode phi.

        axial: u_x; lag: u_y and the section rotation about z; flap: u_z and the rotation
        about y; torsion: rotation about x.  Each relative to ½ φᴴMφ; they sum to <= 1
        (the rest is deformation of the section).
        """
        phi = np.asarray(phi)
        total = float(np.real(np.vdot(phi, self.mass_matrix(q) @ phi)))
        weights, dens = self._section_motion(phi, q)
        if total <= 0.0:
            return dict.fromkeys(FAMILIES, 0.0)
        return {f: float(np.dot(weights, dens[f]) / total) for f in FAMILIES}

    def label(self, phi, q=None):
        """(family, share) of the dominant family of mode phi."""
        shares = self.modal_energy_shares(phi, q)
        family = max(shares, key=shares.get)
        return family, shares[family]

    def modes(self, omega, n_modes=12, solver=None, q0=None):
        """Equilibrium, operators and the lowest n_modes modes at speed omega.

        `solver(K, G, M, n_modes)` returns an object with .frequencies, .vectors and
        .backward_errors (default: rotblade.solvers.eigen.solve_modes).  Returns a list of
        `Mode`s, ascending in frequency.
        """
        from rotblade.solvers.eigen import solve_modes
        solver = solver or (lambda K, G, M, n: solve_modes(K, M, G, nmodes=n))
        q_s = self.equilibrium(omega, q0=q0)
        K, G, M = self.operators(omega, q_s)
        sol = solver(K, G, M, n_modes)
        out = []
        for f, x, be in zip(sol.frequencies, sol.vectors.T, sol.backward_errors):
            shares = self.modal_energy_shares(x, q_s)
            fam = max(shares, key=shares.get)
            out.append(Mode(float(f), fam, shares[fam], shares, x, float(be)))
        self.last_state = q_s
        return out


@dataclass
class Mode:
    frequency: float        # rad/s
    family: str             # dominant family of the kinetic energy
    share: float            # its share
    shares: dict
    vector: np.ndarray      # complex mode in independent coordinates
    backward_error: float


def pick_families(modes, wanted=(("flap", 1), ("flap", 2), ("lag", 1))):
    """Frequencies of the k-th mode of each family, by label (not by index)."""
    out = {}
    for fam, k in wanted:
        hits = [m for m in modes if m.family == fam]
        if len(hits) < k:
            raise LookupError(f"only {len(hits)} '{fam}' modes among {len(modes)} computed; "
                              f"ask for more modes")
        out[f"{fam}{k}"] = hits[k - 1]
    return out
