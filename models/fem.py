"""dolfinx plumbing shared by the UFL models (the 3D solid and the director plate).

A subclass builds, in its __init__, the mesh, the space `V` with its Dirichlet conditions
`bcs`, the displacement `u` and velocity placeholder `v`, the angular-velocity constant
`Omega` and its energy densities, then calls `_build_forms(psi, T, dx)`, which derives the
UFL forms `_ufl` (residual, tangent, mass and — only if the scene asks for Coriolis —
gyroscopic) from one Lagrangian.  This class compiles each form on first
use and counts its assemblies, offers the SNES callbacks of solvers.equilibrium, the
operators (K, G, M) of the eigenproblem with the Dirichlet rows 1 in K and 0 in G and M,
the model states a sweep needs, and the cancellation-free vᵀKv of the Rayleigh refinement.
"""
import time

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

from rotblade import compat
from rotblade.forms import Lagrangian, eigen_forms, initial_stress_stiffness
from .strain import largest_principal, reference_cell_points


#: a scene of at least this many speeds has its stiffness inserted through PETSc's COO map
#: (compat.CellAssembler).  The map's set-up, PETSc's sort of every element entry, takes 0.12–0.13 s once
#: per matrix on the demo's solid (Q2 80×4×1) and saves 25 ms an assembly after it: it pays back from
#: about the fifth, and a sweep assembles its tangent about once a speed.  A run of one or two speeds
#: keeps dolfinx's insertion.
COO_MIN_SPEEDS = 6


class FiniteElementModel:
    #: how the linear systems of K are solved (the scene's `linear_solver`, docs/solvers.md): "direct" (MUMPS
    #: LU, one factorisation shared by the eigen solve and the next speed's Newton) or "amg" (Krylov with
    #: algebraic multigrid given the rigid-body near-nullspace, for meshes too large to factor)
    linear_solver = "direct"

    #: the equilibrium SNES's defaults per linear solver (solvers.equilibrium; the command line wins).
    #: direct: Newton's operator matrix-free, GMRES on the true residual, preconditioned by the MUMPS
    #: factorisation of the tangent matrix P, which is the eigen solver's K (create_matrix) and is
    #: refactored only when stale.  P is the Hessian of Π − T, symmetric: MUMPS's LDLᵀ ("cholesky": sym = 2,
    #: indefinite pivots allowed, so an unstable state still factors), from one triangle, at 0.7× the time
    #: of its LU at 317 295 DOFs (one speed from rest 170 → 123 s).  amg: the tangent assembled in every
    #: iteration, CG + GAMG.
    EQUILIBRIUM_OPTIONS = {
        "direct": {
            "snes_mf_operator": True,
            "pc_type": "cholesky",
            "ksp_type": "gmres",
            "ksp_pc_side": "right",
            "ksp_norm_type": "unpreconditioned",
            "ksp_rtol": 1e-6,      # inexact Newton: convergence is on ‖R‖ (solvers.equilibrium); 1e-10 cost 30 % more
            "ksp_atol": 0.0,
            "ksp_max_it": 60,
            "ksp_gmres_restart": 60,
            "snes_max_linear_solve_fail": 25,   # an unconverged inner solve is still a step; P is refreshed next
        },
        "amg": {
            "ksp_type": "cg",
            "ksp_rtol": 1e-9,
            "ksp_max_it": 5000,
            "pc_type": "gamg",
            "mg_levels_ksp_type": "chebyshev",
            "mg_levels_pc_type": "sor",
            "mg_levels_ksp_max_it": 4,
        },
    }
    #: the eigen solver's defaults per linear solver (solvers.eigen, unprefixed -st_*); direct: the
    #: shift-and-invert about 0 factors P(0) = K, symmetric, by LDLᵀ as the Newton does (the two share it);
    #: amg: the shift-and-invert's solves by CG + GAMG to a tight tolerance, so the Krylov–Schur/TOAR
    #: basis is that of the exact inverse to it
    EIGEN_OPTIONS = {
        "direct": {"st_pc_type": "cholesky"},
        "amg": {"st_ksp_type": "cg", "st_ksp_rtol": 1e-10, "st_ksp_atol": 0.0, "st_ksp_max_it": 20000,
                "st_pc_type": "gamg", "st_mg_levels_ksp_type": "chebyshev", "st_mg_levels_pc_type": "sor",
                "st_mg_levels_ksp_max_it": 4},
    }

    @property
    def equilibrium_options(self):
        return self.EQUILIBRIUM_OPTIONS[self.linear_solver]

    @property
    def eigen_options(self):
        return self.EIGEN_OPTIONS[self.linear_solver]

    def _build_forms(self, psi, T, dx, extra=None, strains=None, boundary_kinetic_energy=None):
        """The Lagrangian ∫T − ∫ψ (+ a boundary kinetic energy form, the tip mass) and its derived forms
        (residual, tangent, mass, and gyroscopic only when the scene asks for Coriolis) from the
        model's energy densities; then `_init_state()`.

        Without the nonlinear equilibrium the modes are those of the undeformed blade: `load` R(0)
        and `linear_tangent` K(0) (the tangent with u = 0).  With the linear prestress also
        `prestressed_tangent` K(0) + K_σ(u_L), K_σ from `strains = (U ↦ [(weight, E(U))], λ, μ)`,
        the model's strains and Lamé parameters (forms.prestress)."""
        self.lagrangian = Lagrangian(psi, T, self.u, self.v, dx, boundary_kinetic_energy)
        du, dw = ufl.TestFunction(self.V), ufl.TrialFunction(self.V)
        self._ufl = {"residual": self.lagrangian.residual(du), **(extra or {})}
        K, G, M = eigen_forms(self.lagrangian, du, dw, coriolis=self.effects.coriolis)
        self._ufl.update(tangent=K, mass=M)
        if G is not None:
            self._ufl["gyroscopic"] = G
        if self.effects.equilibrium != "nonlinear":
            at_rest = {self.u: ufl.zero(self.u.ufl_shape)}
            self._ufl.update(load=ufl.replace(self._ufl["residual"], at_rest), linear_tangent=ufl.replace(K, at_rest))
        if self.effects.equilibrium == "linear_prestress":
            self.u_L = compat.function(self.V, "u_L")       # the linear static state
            strain_list, lmbda, mu = strains
            K_sigma = initial_stress_stiffness(strain_list, self.u, self.u_L, lmbda, mu, du, dw, dx)
            self._ufl["prestressed_tangent"] = self._ufl["linear_tangent"] + K_sigma
        self._init_state()

    def _init_state(self):
        self.compiled, self.assembled = [], {}
        self._forms, self._mats, self._assemblers = {}, {}, {}
        self._gyroscopic_speed = None               # the ω of the kept G (operators)
        self.x = compat.petsc_vec(self.u)           # SNES works on the displacement in place
        self._prestressed = False                   # u_L set by set_prestress (linear prestress)

    def _stiffness(self):
        """The name of the form of K: the tangent at the state (nonlinear equilibrium), else K(0),
        plus K_σ(u_L) once a linear prestress is set."""
        if self.effects.equilibrium == "nonlinear":
            return "tangent"
        return "prestressed_tangent" if self._prestressed else "linear_tangent"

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

    def _new_matrix(self, name):
        """A matrix for form `name`; a stiffness under the AMG path carries the rigid-body near-nullspace."""
        A = compat.create_matrix(self.form(name))
        if self.linear_solver == "amg" and "tangent" in name:
            if not hasattr(self, "_near_nullspace"):
                self._near_nullspace = compat.rigid_body_nullspace(self.V, A)
            A.setNearNullSpace(self._near_nullspace)
        return A

    def _matrix(self, name, diagonal):
        if name not in self._mats:
            self._mats[name] = self._new_matrix(name)
        return self._assemble(name, self._mats[name], diagonal)

    def _assemble(self, name, A, diagonal):
        """Form `name` into A (bc rows set to `diagonal`), through one compat.matrix_assembler per form kept
        while A is its matrix: in a sweep of at least COO_MIN_SPEEDS speeds the forms assembled at every
        speed (the stiffness) are inserted through PETSc's COO map (compat.CellAssembler)."""
        self._count(name)
        assembler = self._assemblers.get(name)
        if assembler is None or not assembler.serves(A):
            many = len(self.rotation.speeds) >= COO_MIN_SPEEDS
            assembler = self._assemblers[name] = compat.matrix_assembler(A, self.form(name), self.bcs, diagonal,
                                                                         many)
        return assembler()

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
        """The tangent's matrix: one Mat, the Newton's preconditioner P and the eigenproblem's K under
        the nonlinear equilibrium (so one factorisation of it serves both; solvers.equilibrium)."""
        if "tangent" not in self._mats:
            self._mats["tangent"] = self._new_matrix("tangent")
        return self._mats["tangent"]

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
        self._assemble("tangent", A, 1.0)

    def load_norm(self):
        """‖R(0; Ω)‖: the centrifugal load of the undeformed blade, the scale of every tolerance."""
        saved = self.x.copy()
        self.x.set(0.0)
        b = self.create_vector()
        self.F(self.x, b)
        saved.copy(self.x)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        n = b.norm()
        b.destroy(), saved.destroy()
        return n

    def reset(self):
        """Back to the undeformed state, without prestress."""
        self.x.set(0.0)
        compat.scatter_forward(self.u)
        self._prestressed = False

    # -- the linear prestress (solvers.equilibrium.LinearEquilibrium) -------------------------
    def linear_system(self, A=None, b=None):
        """(K(0), R(0)) at the current speed, assembled into A and b (new PETSc objects, owned by the
        caller, when not given)."""
        A = self._new_matrix("linear_tangent") if A is None else A
        self._assemble("linear_tangent", A, 1.0)
        b = compat.create_vector(self.form("load")) if b is None else b
        self._count("load")
        compat.assemble_residual(b, self.form("load"), self.bcs)
        return A, b

    def set_prestress(self, x_L):
        """The linear static state whose stresses prestress K (None: no prestress)."""
        self._prestressed = x_L is not None
        if x_L is not None:
            x_L.copy(compat.petsc_vec(self.u_L))
            compat.scatter_forward(self.u_L)

    def save_state(self):
        return self.x.copy()

    def scale_state(self, factor, other=None, other_factor=0.0):
        self.x.scale(factor)
        if other is not None:
            self.x.axpy(other_factor, other)
        compat.scatter_forward(self.u)

    def restore_state(self, state):
        if state is None:
            self.reset()
        else:
            state.copy(self.x)
            compat.scatter_forward(self.u)

    def destroy(self):
        """Destroy the model's matrices now (the model is not used after).  petsc4py does not destroy an
        object Python drops but sets it aside on its communicator until a collective PETSc.garbage_cleanup,
        and dolfinx frees the mesh's communicator with the mesh: a batch of the demo's solid kept 60 MB a
        scene, the three matrices of each finished model."""
        for A in self._mats.values():
            A.destroy()
        self._mats.clear()
        self._assemblers.clear()
        if hasattr(self, "_near_nullspace"):
            self._near_nullspace.destroy()

    def max_strain(self):
        """The largest |principal Green–Lagrange strain| of the state whose stresses the modes see
        (models/strain.py) — the current state, or under the linear prestress the linear static state u_L: the
        model's strain tensors (`_strain_tensors`, UFL) at the vertices and the centre of every owned
        cell, the max over ranks (collective)."""
        if not hasattr(self, "_strain_expression"):
            t0 = time.perf_counter()
            self._strain_expression = compat.expression(self._strain_tensors(),
                                                        reference_cell_points(self.mesh.topology.dim))
            self.timings["compile_strain"] = time.perf_counter() - t0
        if self._prestressed:                  # the linear static state u_L; the model's own is u = 0
            compat.petsc_vec(self.u_L).copy(self.x)
        compat.scatter_forward(self.u)
        values = compat.evaluate(self._strain_expression, self.mesh, compat.owned_cells(self.mesh))
        if self._prestressed:
            self.x.set(0.0)
            compat.scatter_forward(self.u)
        return self.comm.allreduce(largest_principal(values), op=MPI.MAX)

    # -- the eigenproblem ---------------------------------------------------------------
    def operators(self, omega):
        """(K, G or None, M) of (K + λG + λ²M)φ = 0 about the current state u at speed omega."""
        self.set_speed(omega)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        K = self._matrix(self._stiffness(), 1.0)
        M = self._mass()
        G = self._gyroscopic() if self.effects.needs_gyroscopic(omega) else None
        return K, G, M

    def _gyroscopic(self):
        """G at the current speed.  G = B − Bᵀ, B = ∂²T/∂u̇∂u, is linear in Ω (T is quadratic in the
        velocity u̇ + Ω × x); where its form has no coefficient of the state (the solid; the plate, whose
        x is linear in its dofs; not a tip body that turns with the tip) it is also independent of u,
        so after its first assembly each speed only rescales it: G(ω) = (ω/ω₁) G(ω₁)."""
        name, omega, kept = "gyroscopic", self.omega, self._gyroscopic_speed
        if kept is not None and self._state_free(name):      # kept: G assembled at ω = kept ≠ 0
            if omega != kept:
                self._mats[name].scale(omega / kept)
                self._gyroscopic_speed = omega
            return self._mats[name]
        self._gyroscopic_speed = omega if omega != 0.0 else None
        return self._assembled_once(name) if self._state_free(name) else self._matrix(name, 0.0)

    def _mass(self):
        """M: constant, assembled at its first use."""
        return self._mats["mass"] if "mass" in self._mats else self._assembled_once("mass")

    def _assembled_once(self, name):
        """Form `name` assembled into a new matrix that keeps only the entries that are not exactly zero,
        for a matrix that is not assembled again (the mass; a state-free G, rescaled).

        dolfinx's pattern couples every component of a node with every other; the mass has no
        cross-component entries and a Coriolis matrix about z only the x–y ones (2/3 and 7/9 of the
        demo solid's entries are zeros).  PETSc skips the zeros an element adds (IGNORE_ZERO_ENTRIES,
        the diagonal always kept) and the final assembly squeezes the unused places out, in place: each
        product with the matrix, two per iteration of the gyroscopic eigensolver, then reads only its
        nonzeros, each row summed in the same order as before (bitwise the same products)."""
        old = self._mats.pop(name, None)
        if old is not None:
            old.destroy()
        self._mats[name] = self._new_matrix(name)
        self._mats[name].setOption(PETSc.Mat.Option.IGNORE_ZERO_ENTRIES, True)
        self._count(name)
        return compat.assemble_matrix(self._mats[name], self.form(name), self.bcs, 0.0)   # dolfinx's: skips the zeros

    def _state_free(self, name):
        """Whether form `name` does not depend on the state u (UFL: u is none of its coefficients)."""
        return self.u not in self._ufl[name].coefficients()

    def stiffness_quadratic(self, vec):
        """vᵀKv as ∫ (second variation of the potential)(v, v) dV: an integral of the local energy
        density of v, free of the cancellation in Σ K_ij v_i v_j (see solvers.eigen.rayleigh_refine)."""
        stiffness = self._stiffness()
        name = "stiffness_quadratic" if stiffness == "tangent" else stiffness + "_quadratic"
        if name not in self._forms:
            if not hasattr(self, "_phi"):
                self._phi = compat.function(self.V, "phi")
            du, dw = self._ufl[stiffness].arguments()
            self._ufl[name] = ufl.replace(self._ufl[stiffness], {du: self._phi, dw: self._phi})
        a = self.form(name)
        vec.copy(compat.petsc_vec(self._phi))
        compat.scatter_forward(self._phi)
        self._count(name)
        return self.comm.allreduce(compat.assemble_scalar(a), op=MPI.SUM)

    def lumped_mass(self):
        """Row sums of M on the owned dofs: nodal masses, per component (zero on the clamped rows)."""
        if not hasattr(self, "_lumped"):
            M = self._mass()
            ones, rowsum = M.createVecs()
            ones.set(1.0)
            M.mult(ones, rowsum)
            self._lumped = rowsum.getArray(readonly=True).copy()
            ones.destroy(), rowsum.destroy()
        return self._lumped

    def conditioning_advice(self):
        """What to change when ‖K‖/‖M‖ is too large against ω² (a blade too thin for the model)."""
        return (f"the blade (h/L = {self.blade.thickness / self.blade.length:.1e}) is too thin for this model "
                "in double precision: use a beam model")

    # -- mode shapes for output (rotblade/modeshapes.py) ------------------------------------
    def mode_output_space(self):
        """The space mode shapes are written in: a displacement field with 3 components."""
        return self.V

    def mode_displacement(self, vector):
        """(owned nodes, 3) displacement of a mode vector, global components."""
        return np.asarray(vector).reshape(-1, 3)

    def mode_points(self):
        """(owned nodes, 3) reference positions of the nodes of mode_output_space(), global."""
        return compat.owned_dof_coordinates(self.V)
