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

from rotblade import compat
from rotblade.forms import (RotatingFrameTerms, green_lagrange, kinetic_energy_density, lame_parameters,
                            svk_energy_density)
from .fem import FiniteElementModel
from .labels import describe_many, section_fit, stack_fits
from .spec import labelling_frame
from .tip import density, face_density, section_axes


# -- the profiled blade (models.spec.Profile): geometry only ---------------------------------
def profiled(x, blade):
    """Box-mesh points (s, y, z) in [0, L] × [−w₀/2, w₀/2] × [−h₀/2, h₀/2] (blade frame, root centre at 0)
    mapped onto the tapered, twisted blade: the section at η = s/L scaled to w(η) × h(η), then turned by
    the twist θ(η) about the span, right-handed (width e₂ → cos θ e₂ + sin θ e₃).  The root section
    (s = 0) stays in its plane; without a profile the points are returned unchanged.  The mesh keeps
    degree-1 (trilinear) geometry: a twisted face is approximated by bilinear patches."""
    x = np.asarray(x, dtype=float)
    if blade.profile is None:
        return x
    s = x[:, 0]
    w, h, theta = blade.profile.at(s / blade.length)
    y, z = x[:, 1] * w / blade.width, x[:, 2] * h / blade.thickness
    c, sn = np.cos(theta), np.sin(theta)
    return np.column_stack([s, c * y - sn * z, sn * y + c * z])


def thinnest(blade):
    """The smallest section thickness along the span (the root's for a uniform blade)."""
    return min(blade.profile.thickness) if blade.profile is not None else blade.thickness


class Solid3D(FiniteElementModel):
    """St Venant–Kirchhoff solid on Q_p hexahedra; see rotblade.forms for the physics."""

    type = "solid3d"

    def __init__(self, blade, material, rotation, effects, degree=2, resolution=(40, 4, 1),
                 quadrature_degree=None, comm=MPI.COMM_WORLD, name="solid3d", linear_solver="direct"):
        self.name = name
        self.linear_solver = linear_solver       # "direct" | "amg" (models.fem.FiniteElementModel)
        self.blade, self.material, self.rotation, self.effects = blade, material, rotation, effects
        self.degree = int(degree)
        self.resolution = tuple(int(n) for n in resolution)
        # 2p integrates the linear stiffness and the mass exactly on these affine cells;
        # UFL's estimate for the quartic SVK energy would be several times higher.
        self.quadrature_degree = int(quadrature_degree or 2 * self.degree)
        self.comm = comm
        self.timings = {}
        t0 = time.perf_counter()

        L, w, h = blade.length, blade.width, blade.thickness
        mesh = compat.box_mesh(comm, [(0.0, -w / 2, -h / 2), (L, w / 2, h / 2)], self.resolution)
        Q = blade.frame()
        x = mesh.geometry.x
        x[:, :3] = np.asarray(blade.root) + profiled(x[:, :3], blade) @ Q.T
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

        self.u = compat.function(V, "u")            # displacement (the SNES unknown)
        self.v = compat.function(V, "v")            # velocity placeholder: zero, only differentiated
        dx = ufl.dx(domain=mesh, metadata={"quadrature_degree": self.quadrature_degree})
        X = ufl.SpatialCoordinate(mesh)
        lmbda, mu = lame_parameters(self.E, self.nu)
        psi = svk_energy_density(green_lagrange(self.u), lmbda, mu)
        terms = RotatingFrameTerms(centrifugal_load=True, spin_softening=effects.spin_softening,
                                   coriolis=effects.coriolis)
        T = kinetic_energy_density(self.rho, self.v, self.u, X - self.axis_point, self.Omega, terms)
        T_tip = self._tip_kinetic_energy(X, terms) if blade.tip_mass is not None else None
        self._build_forms(psi, T, dx, strains=(lambda U: [(1.0, green_lagrange(U))], lmbda, mu),
                          boundary_kinetic_energy=T_tip)
        self.timings["setup"] = time.perf_counter() - t0

    def _tip_kinetic_energy(self, X, terms):
        """∫ T(ρ_s) ds(tip): the tip mass as the surface density ρ_s on the tip face that has the body's
        mass, centre and inertia (models/tip.py; docs/physics.md, "Tip mass")."""
        blade, Q = self.blade, self.blade.frame()
        tip_centre = np.asarray(blade.root) + blade.length * Q[:, 0]
        axes = [Q @ e for e in section_axes(blade)]
        self.tip_density = compat.constant(self.mesh, np.asarray(face_density(blade)))
        self.tip_centre = compat.constant(self.mesh, tip_centre)
        self.tip_axes = compat.constant(self.mesh, np.array(axes))
        span, tol = Q[:, 0], 1e-8 * blade.length
        ds_tip = compat.boundary_measure(self.mesh, lambda x: np.abs((x.T - tip_centre) @ span) < tol,
                                         {"quadrature_degree": self.quadrature_degree + 2})
        r = X - self.tip_centre
        eta = [ufl.dot(r, ufl.as_vector([self.tip_axes[k, i] for i in range(3)])) for k in range(2)]
        rho_s = density(self.tip_density, *eta)
        self._tip_face = rho_s, ds_tip
        return kinetic_energy_density(rho_s, self.v, self.u, X - self.axis_point, self.Omega, terms) * ds_tip

    def tip_body(self):
        """(mass, centre, inertia about the centre) of the tip face's mass distribution, assembled from its
        UFL density (global frame; collective): the [tip_mass] body's, to round-off (tests/test_tip_mass.py)."""
        rho_s, ds_tip = self._tip_face
        X = ufl.SpatialCoordinate(self.mesh)
        total = lambda f: self.comm.allreduce(compat.assemble_scalar(compat.form(f * ds_tip)), op=MPI.SUM)
        m = total(rho_s)
        c = np.array([total(rho_s * X[i]) for i in range(3)]) / m
        S = np.array([[total(rho_s * (X[i] - c[i]) * (X[j] - c[j])) for j in range(3)] for i in range(3)])
        return m, c, np.trace(S) * np.eye(3) - S

    def _strain_tensors(self):
        """E = ½(H + Hᵀ + HᵀH), H = ∇u (forms.green_lagrange): the strain max_strain evaluates."""
        return green_lagrange(self.u)

    def conditioning_advice(self):
        n = self.resolution[2]
        if n > 1:
            return f"use fewer elements through the thickness (resolution has {n}; 1 is enough for a thin blade)"
        return (f"with one element through the thickness the blade (h/L = {thinnest(self.blade) / self.blade.length:.1e}) "
                "is still too thin for a 3D solid in double precision: use the plate or a beam model")

    def _labelling_data(self):
        if not hasattr(self, "_label_data"):
            pts = compat.owned_dof_coordinates(self.V)
            wts = self.lumped_mass().reshape(-1, 3)[:, 0]
            pts = np.concatenate(self.comm.allgather(pts))
            wts = np.concatenate(self.comm.allgather(wts))
            self._label_data = (pts, wts, labelling_frame(self.blade, self.rotation))
        return self._label_data

    def modes_data(self, vectors):
        """[(kinetic-energy shares {flap, lag, torsion, axial}, signature, family parts)] (models/labels.py)
        of the modes, the columns of `vectors` (their owned parts; collective)."""
        pts, wts, frame = self._labelling_data()
        V = np.asarray(vectors)
        U = np.concatenate(self.comm.allgather(V.reshape(-1, 3, V.shape[1])))
        return describe_many(*stack_fits([section_fit(pts, U[:, :, j], wts, frame) for j in range(V.shape[1])]))


