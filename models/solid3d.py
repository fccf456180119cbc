"""The continuum 3D solid: a hexahedral box blade, clamped at its root, in a rotating frame.

The reference model of rotblade.  The blade is meshed in its own frame
(span × width × thickness), then placed in space by the blade's root and
directions, so a rotated scene gives a rotated mesh: frame invariance is tested,
not assumed.  Only the terms the scene's effects ask for are built; each form is
compiled on first use and its assemblies are counted (`self.assembled`).
"""
import time

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

from rotblade import compat
from rotblade.forms import (Lagrangian, RotatingFrameTerms, deformation_gradient, eigen_forms,
                            green_lagrange, kinetic_energy_density, lame_parameters, svk_energy_density)
from .labels import family_parts, label_from_shares, section_fit, shares_from_fit, signature_from_fit
from .spec import labelling_frame


class Solid3D:
    """St Venant–Kirchhoff solid on Q_p hexahedra; see rotblade.forms for the physics."""

    kind = "solid3d"

    def __init__(self, blade, material, rotation, effects, degree=2, resolution=(40, 4, 1),
                 quadrature_degree=None, comm=MPI.COMM_WORLD, name="solid3d", coriolis_factor=1.0):
        self.name = name
        self.blade, self.material, self.rotation, self.effects = blade, material, rotation, effects
        self.degree = int(degree)
        self.resolution = tuple(int(n) for n in resolution)
        # 2p integrates the linear stiffness and the mass exactly on these affine cells;
        # UFL's estimate for the quartic SVK energy would be several times higher.
        self.quadrature_degree = int(quadrature_degree or 2 * self.degree)
        self.comm = comm
        self.timings = {}
        self.compiled = []
        self.assembled = {}
        t0 = time.perf_counter()

        L, w, h = blade.length, blade.width, blade.thickness
        mesh = compat.box_mesh(comm, [(0.0, -w / 2, -h / 2), (L, w / 2, h / 2)], self.resolution)
        Q = blade.frame()
        x = mesh.geometry.x
        x[:, :3] = np.asarray(blade.root) + x[:, :3] @ Q.T
        self.mesh = mesh
        self.V = V = compat.vector_space(mesh, self.degree)
        root, span = np.asarray(blade.root), Q[:, 0]
        tol = 1e-8 * L
        dofs = compat.locate_boundary_dofs(V, lambda x: np.abs((x.T - root) @ span) < tol)
        self.bcs = [compat.zero_dirichlet(V, dofs)]

        # constants: changing the speed or ν never recompiles a form
        nu = material.poisson_ratio if effects.poisson else 0.0
        self.rho = compat.constant(mesh, material.density)
        self.E = compat.constant(mesh, material.youngs_modulus)
        self.nu = compat.constant(mesh, nu)
        self.Omega = compat.constant(mesh, np.zeros(3))
        self.axis_point = compat.constant(mesh, np.asarray(rotation.point, dtype=float))
        self.coriolis_factor = compat.constant(mesh, coriolis_factor)

        self.u = compat.function(V, "u")            # displacement (the SNES unknown)
        self.v = compat.function(V, "v")            # velocity placeholder: zero, only differentiated
        du, dw = ufl.TestFunction(V), ufl.TrialFunction(V)
        dx = ufl.dx(domain=mesh, metadata={"quadrature_degree": self.quadrature_degree})
        X = ufl.SpatialCoordinate(mesh)
        lmbda, mu = lame_parameters(self.E, self.nu)
        psi = svk_energy_density(green_lagrange(self.u), lmbda, mu)
        terms = RotatingFrameTerms(centrifugal_load=True, spin_softening=effects.spin_softening,
                                   coriolis=effects.coriolis)
        T = kinetic_energy_density(self.rho, self.v, self.u, X - self.axis_point, self.Omega, terms,
                                   coriolis_factor=self.coriolis_factor)
        self.lagrangian = Lagrangian(psi, T, self.u, self.v, dx)
        self._ufl = {"residual": self.lagrangian.residual(du)}
        K, G, M = eigen_forms(self.lagrangian, du, dw, coriolis=effects.coriolis)
        self._ufl.update(tangent=K, mass=M)
        if G is not None:
            self._ufl["gyroscopic"] = G
        self._forms = {}
        self._mats = {}
        self.x = compat.petsc_vec(self.u)           # SNES works on the displacement in place
        self.timings["setup"] = time.perf_counter() - t0

    # -- forms, compiled on first use -------------------------------------------------
    def form(self, name):
        if name not in self._forms:
            if name not in self._ufl:
                raise KeyError(f"{self.name}: the scene's effects do not include a '{name}' term")
            t0 = time.perf_counter()
            self._forms[name] = compat.form(self._ufl[name])
            self.compiled.append(name)
            self.timings["compile_" + name] = time.perf_counter() - t0
        return self._forms[name]

    def _count(self, name):
        self.assembled[name] = self.assembled.get(name, 0) + 1

    def _matrix(self, name, diagonal):
        a = self.form(name)
        if name not in self._mats:
            self._mats[name] = compat.create_matrix(a)
        self._count(name)
        return compat.assemble_matrix(self._mats[name], a, self.bcs, diagonal)

    @property
    def ndofs(self):
        return compat.global_size(self.V)

    # -- the equilibrium problem (see solvers.equilibrium) --------------------------
    def set_speed(self, omega):
        self.omega = float(omega)
        self.Omega.value[:] = self.rotation.omega_vector(self.omega)

    def create_vector(self):
        return compat.create_vector(self.form("residual"))

    def create_matrix(self):
        return compat.create_matrix(self.form("tangent"))

    def _set_state(self, x):
        if x is not self.x:
            x.copy(self.x)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)

    def F(self, x, b):
        self._set_state(x)
        self._count("residual")
        compat.assemble_residual(b, self.form("residual"), self.bcs)

    def J(self, x, A):
        self._set_state(x)
        self._count("tangent")
        compat.assemble_matrix(A, self.form("tangent"), self.bcs, 1.0)

    def load_norm(self):
        """‖R(0; Ω)‖: the centrifugal load of the undeformed blade, the scale of every tolerance."""
        saved = self.x.copy()
        self.x.set(0.0)
        b = self.create_vector()
        self.F(self.x, b)
        saved.copy(self.x)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        n = b.norm()
        b.destroy()
        return n

    def reset(self):
        """Back to the undeformed state."""
        self.x.set(0.0)
        compat.scatter_forward(self.u)

    def save_state(self):
        return self.x.copy()

    def scale_state(self, factor):
        self.x.scale(factor)
        compat.scatter_forward(self.u)

    def restore_state(self, state):
        if state is None:
            self.reset()
        else:
            state.copy(self.x)
            compat.scatter_forward(self.u)

    # -- the eigenproblem ---------------------------------------------------------------
    def operators(self, omega):
        """(K, G or None, M) of (K + λG + λ²M)φ = 0 about the current state u at speed omega."""
        self.set_speed(omega)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        K = self._matrix("tangent", 1.0)
        if "mass" not in self._mats:
            self._matrix("mass", 0.0)           # constant: assembled once
        M = self._mats["mass"]
        G = self._matrix("gyroscopic", 0.0) if self.effects.needs_gyroscopic(omega) else None
        return K, G, M

    def stiffness_quadratic(self, vec):
        """vᵀKv as ∫ (second variation of the potential)(v, v) dV: an integral of the local energy
        density of v, free of the cancellation in Σ K_ij v_i v_j (see solvers.eigen.rayleigh_refine)."""
        if "stiffness_quadratic" not in self._forms:
            self._phi = compat.function(self.V, "phi")
            du, dw = self._ufl["tangent"].arguments()
            self._ufl["stiffness_quadratic"] = ufl.replace(self._ufl["tangent"], {du: self._phi, dw: self._phi})
        a = self.form("stiffness_quadratic")
        vec.copy(compat.petsc_vec(self._phi))
        compat.scatter_forward(self._phi)
        self._count("stiffness_quadratic")
        return self.comm.allreduce(compat.assemble_scalar(a), op=MPI.SUM)

    # -- naming and following modes -------------------------------------------------------
    def lumped_mass(self):
        """Row sums of M on the owned dofs: nodal masses, per component (zero on the clamped rows)."""
        if not hasattr(self, "_lumped"):
            M = self._mats.get("mass") or self._matrix("mass", 0.0)
            ones, rowsum = M.createVecs()
            ones.set(1.0)
            M.mult(ones, rowsum)
            self._lumped = rowsum.getArray(readonly=True).copy()
            ones.destroy(), rowsum.destroy()
        return self._lumped

    def _labelling_data(self):
        if not hasattr(self, "_label_data"):
            pts = compat.owned_dof_coordinates(self.V)
            wts = self.lumped_mass().reshape(-1, 3)[:, 0]
            pts = np.concatenate(self.comm.allgather(pts))
            wts = np.concatenate(self.comm.allgather(wts))
            self._label_data = (pts, wts, labelling_frame(self.blade, self.rotation))
        return self._label_data

    def mode_data(self, vector):
        """Kinetic-energy shares {flap, lag, torsion, axial}, signature and family parts
        (models/labels.py) of a mode, from the owned part of its vector (collective)."""
        pts, wts, frame = self._labelling_data()
        U = np.concatenate(self.comm.allgather(np.asarray(vector).reshape(-1, 3)))
        total, fit = section_fit(pts, U, wts, frame)
        sig = signature_from_fit(fit)
        return shares_from_fit(total, fit), sig, family_parts(sig)

    def modal_energy_shares(self, vector):
        return self.mode_data(vector)[0]

    def label(self, vector):
        return label_from_shares(self.modal_energy_shares(vector))
