"""What every beam/plate model of Maqueda, Bauchau & Shabana (2007) shares.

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

A BeamModel is a rotblade model (models/interface.py): the study solves its equilibrium
with the same SNES, continuation and predictor as the 3D solid's, on the scaled
displacement x = D⁻¹(q − q_ref), D = diag(K_ref)^(-1/2) — every component of x and of
the residual D R then has the same physical dimension (√energy), so the SNES norms are
unit-system invariant although q mixes translations, rotations and gradients.  The
algebra stays numpy (dense, a few hundred DOFs); the eigen solve takes the dense path of
solvers.eigen.
"""
import abc

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc

from ..labels import describe_many, stack_fits
from ..spec import Blade, Effects, Rotation, labelling_frame
from ..strain import largest_principal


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
    `tangent`, `mass_matrix`, `gyroscopic_matrix`, `_section_motion`, `nodal_motion`);
    the model interface the study uses (state, SNES callbacks, operators, mode data) is
    implemented here once.
    """
    type = "abstract"
    #: the dense tangent is factored by PETSc's own LU (MUMPS takes sparse matrices only)
    equilibrium_options = {"pc_factor_mat_solver_type": "petsc"}
    #: no extra defaults for the eigen solver (the dense path)
    eigen_options = {}
    #: the dense eigen path measures vᵀKv from the matrix (no cancellation-free integral here)
    stiffness_quadratic = None

    def __init__(self, length, width, thickness, density, youngs_modulus, poisson_ratio,
                 omega_axis=(0.0, 0.0, 1.0), axis_point=(0.0, 0.0, 0.0), resolution=10,
                 effects=Effects(), name=None, blade=None, **model_options):
        self.length = float(length)
        self.width = float(width)
        self.thickness = float(thickness)
        self.density = float(density)
        self.youngs_modulus = float(youngs_modulus)
        self.effects = effects
        self.poisson_ratio = float(poisson_ratio) if effects.poisson else 0.0
        self.omega_axis = _unit(omega_axis)
        self.axis_point = np.asarray(axis_point, dtype=float).reshape(3)
        self.resolution = int(resolution)   # elements along the span
        if self.resolution < 1:
            raise ValueError("resolution (elements along the span) must be >= 1")
        self.name = name or self.type
        # where the blade stands in the scene (for mode shapes); the physics lives in its own frame
        self.blade = blade or Blade(self.length, self.width, self.thickness)
        self.comm = MPI.COMM_SELF             # numpy algebra: every MPI rank computes the same
        self._setup(**model_options)
        self._init_state()

    # -- to be provided by each model ----------------------------------------
    @abc.abstractmethod
    def _setup(self, **model_options):
        """Build mesh, quadrature tables and constant matrices."""

    # `_setup` sets self.nfull (all coordinates) and self.free (the independent ones q_i among them)
    @property
    def ndofs(self):
        """Number of independent coordinates q_i."""
        return self.free.size

    def reference_state(self):
        """q_i of the undeformed blade: the coordinates are changes from the reference."""
        return np.zeros(self.ndofs)

    def _expand(self, q, dtype=float):
        """All coordinates from the independent ones (the constrained ones stay at their reference)."""
        full = np.zeros(self.nfull, dtype=dtype)
        full[self.free] = q
        return full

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
        """G = B − Bᵀ, B = ∂²T/∂q̇∂q (skew), eq. (56) Ĉ."""

    def initial_stress_stiffness(self, dq):
        """K_σ of the linear prestress: the initial-stress stiffness of the linear stresses of the
        state q_ref + dq on the undeformed geometry (docs/effects.md); each model writes its own."""
        raise NotImplementedError(f"{self.type}: no linear prestress (initial-stress stiffness) written")

    @abc.abstractmethod
    def _section_fit(self, phi):
        """Rigid-body motion of the cross-sections in a (complex) mode phi about the current state:
        (φᴴMφ, per-section motion in the labelling frame) as models.labels.section_fit returns it."""

    @abc.abstractmethod
    def strain_tensors(self, q):
        """Green–Lagrange strain tensors (n, 3, 3) of state q at the model's evaluation points."""

    @abc.abstractmethod
    def nodal_motion(self, phi):
        """(nodes (n, 3) in the blade frame, complex displacement (n, 3)) of mode phi at the nodes of
        the reference line (the plate: both edge lines)."""

    # -- the state: x = D⁻¹(q − q_ref) in a PETSc vector the SNES works on --------------
    def _init_state(self):
        self.q_ref = np.asarray(self.reference_state(), dtype=float)
        d = np.abs(np.diag(self.tangent(self.q_ref, 0.0)))
        self.D = 1.0 / np.sqrt(np.where(d > 0, d, 1.0))
        self.x = PETSc.Vec().createSeq(self.ndofs, comm=self.comm)
        self._matrices = []                   # what create_matrix handed out (destroy)
        self.omega = 0.0
        self._prestress = None                # dq of the linear prestress (set_prestress), or None
        self._state_mass = None               # (q, M(q)) of the last state_mass() call
        self._residual_cache = {}             # (Ω, x) → D R of the last two F evaluations
        # (span, lag, flap) in the blade's own frame: the labels of every model (models/spec.py)
        self.label_frame = labelling_frame(Blade(self.length, self.width, self.thickness),
                                           Rotation(axis=tuple(self.omega_axis)))

    def _q(self, x):
        return self.q_ref + self.D * x.getArray(readonly=True)

    @property
    def q(self):
        """The current state in independent coordinates."""
        return self._q(self.x)

    def reset(self):
        self.x.set(0.0)
        self._prestress = None

    def save_state(self):
        return self.x.copy()

    def destroy(self):
        """Destroy the state vector and the matrices create_matrix handed out now (models/fem.py's destroy
        says why; a matrix its user destroyed already is passed over)."""
        for A in self._matrices:
            A.destroy()
        self._matrices.clear()
        self.x.destroy()

    def restore_state(self, state):
        if state is None:
            self.reset()
        else:
            state.copy(self.x)

    def scale_state(self, factor, other=None, other_factor=0.0):
        self.x.scale(factor)
        if other is not None:
            self.x.axpy(other_factor, other)

    # -- the equilibrium problem (solvers.equilibrium) -----------------------------------
    def set_speed(self, omega):
        self.omega = float(omega)

    def create_vector(self):
        return self.x.duplicate()

    def create_matrix(self):
        A = PETSc.Mat().createDense((self.ndofs, self.ndofs), comm=self.comm)
        A.setUp()
        self._matrices.append(A)             # the model's to destroy (the SNES does not destroy its P)
        return A

    def F(self, x, b):
        b.setArray(self._scaled_residual(x.getArray(readonly=True)))

    def _scaled_residual(self, xa):
        """D R(q_ref + D x) at the current speed; the last two evaluations are kept, so the SNES's first
        function evaluation reuses the predictor's (rotblade.study.predict evaluates the state it keeps)."""
        key = (self.omega, xa.tobytes())
        cache = self._residual_cache
        if key not in cache:
            if len(cache) >= 2:
                del cache[next(iter(cache))]
            cache[key] = self.D * self.residual(self.q_ref + self.D * xa, self.omega)
        return cache[key]

    def J(self, x, A):
        K = self.tangent(self._q(x), self.omega)
        A.getDenseArray()[:] = self.D[:, None] * K * self.D[None, :]
        A.assemble()

    def load_norm(self):
        # ‖D R(q_ref)‖ through the residual cache: from rest it is the SNES's first F, computed once
        return float(np.linalg.norm(self._scaled_residual(np.zeros(self.ndofs))))

    # -- the linear prestress (solvers.equilibrium.LinearEquilibrium) ---------------------------
    def linear_system(self, A=None, b=None):
        """(K(0), R(0)) at the current speed in the scaled variables, J and F at the reference, into
        A and b (new ones, owned by the caller, when not given)."""
        zero = self.create_vector()
        zero.set(0.0)
        A = self.create_matrix() if A is None else A
        b = self.create_vector() if b is None else b
        self.J(zero, A)
        self.F(zero, b)
        zero.destroy()
        return A, b

    def set_prestress(self, x_L):
        """The linear static state (scaled variables) whose stresses prestress K; None: none."""
        self._prestress = None if x_L is None else self.D * x_L.getArray(readonly=True)

    def max_strain(self):
        """The largest |principal Green–Lagrange strain| of the state whose stresses the modes see
        (models/strain.py): the current state, or under the linear prestress the linear static state."""
        q = self.q if self._prestress is None else self.q_ref + self._prestress
        return largest_principal(self.strain_tensors(q))

    # -- the eigenproblem ----------------------------------------------------------------
    def operators(self, omega):
        """(K, G or None, M) of the linearised problem (K + λG + λ²M)φ = 0 about the current state."""
        self.set_speed(omega)
        q = self.q
        K = self.tangent(q, self.omega)
        if self._prestress is not None:
            K = K + self.initial_stress_stiffness(self._prestress)
        M = self.state_mass()
        G = self.gyroscopic_matrix(self.omega, q) if self.effects.needs_gyroscopic(self.omega) else None
        return K, G, M

    def state_mass(self):
        """M at the current state (constant for ANCF; GEBT's depends on the rotations), kept while the
        state does not change: the operators and the labels of one speed share it."""
        q = self.q
        if self._state_mass is None or not np.array_equal(self._state_mass[0], q):
            self._state_mass = (q, self.mass_matrix(q))
        return self._state_mass[1]

    def modes_data(self, vectors):
        """[(energy shares, signature, family parts)] of the modes, the columns of `vectors`, from the
        rigid motion of their sections (models/labels.py), as for every model."""
        return describe_many(*self._section_fits(np.asarray(vectors)))

    def _section_fits(self, vectors):
        """(totals (k,), fit with motions (n, k)) of the columns of `vectors`: _section_fit of each (a model
        with a batched fit overrides this)."""
        return stack_fits([self._section_fit(v) for v in vectors.T])

    def conditioning_advice(self):
        return "use fewer elements"

    # -- mode shapes (rotblade/modeshapes.py) -----------------------------------------------
    def mode_output_space(self):
        """None: a beam's mode shapes are written as polylines of its reference-line nodes."""
        return None

    def mode_points(self):
        """(n, 3) global reference positions of the reference-line nodes."""
        nodes, _ = self.nodal_motion(np.zeros(self.ndofs))
        return np.asarray(self.blade.root) + nodes @ self.blade.frame().T

    def mode_displacement(self, vector):
        """(n, 3) complex displacement of the reference-line nodes, global components."""
        _, u = self.nodal_motion(vector)
        return u @ self.blade.frame().T
