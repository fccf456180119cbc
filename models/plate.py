"""The director plate in UFL: the ANCF plate's kinematics on a quadrilateral mid-surface mesh.

A 2D mesh of the blade's mid-surface (span × width, Q_p quadrilaterals, in the blade's own
coordinates) carries one 6-vector Lagrange field U = (u₀, δd) in global components: the
mid-surface displacement and the change of the director d = ∂r/∂z.  The reference mid-surface
is placed in space by the blade's root and directions (X₀ = o + x e₁ + y e₂, constants of the
forms, see forms/plate.py), so a rotated scene rotates the physics as the solid's rotated mesh
does.  A twisted blade's reference is the helicoid of its twist over the same parameter mesh, its
director the surface normal (forms/plate.py, "Curved reference"), built only when the blade twists.
Energies and rotating-frame terms are the solid's, integrated exactly through the thickness; the
same Lagrangian, SNES equilibrium and SLEPc modes follow.  Root: u₀ = δd = 0.

The model offers rotblade.study the interface of the solid through their common base
(models/fem.py: forms compiled on first use and counted, SNES callbacks, operators with the
Dirichlet rows 1 in K and 0 in G, M, states, stiffness_quadratic); modes are named from the
mid-surface and its director.
"""
import math
import time

import numpy as np
import ufl
from mpi4py import MPI

from rotblade import compat
from rotblade.forms import RotatingFrameTerms, lame_parameters
from rotblade.forms.plate import (mid_surface_position, plate_edge_kinetic_energy_density, plate_energy_density,
                                  plate_kinetic_energy_density, station_interpolant, strain_through_thickness,
                                  thickness_strains, twisted_reference)
from .fem import FiniteElementModel
from .labels import describe_many, section_fit, stack_fits
from .solid3d import thinnest
from .spec import labelling_frame
from .tip import density, face_density


def _twist_rate(profile, eta):
    """dθ/dη [rad] of the piecewise linear twist at fractions eta (the right segment's at a station)."""
    st, tw = np.asarray(profile.stations), np.radians(profile.twist)
    k = np.clip(np.searchsorted(st, eta, side="right") - 1, 0, len(st) - 2)
    return (tw[k + 1] - tw[k]) / (st[k + 1] - st[k])


class PlateDirector(FiniteElementModel):
    """St Venant–Kirchhoff director plate r = r₀ + z d on Q_p quadrilaterals; see forms/plate.py."""

    type = "plate"

    def __init__(self, blade, material, rotation, effects, degree=2, resolution=(80, 4),
                 quadrature_degree=None, thickness_law="plane_stress", comm=MPI.COMM_WORLD, name="plate",
                 curved_reference=None, shifter=True):
        self.name = name
        self.blade, self.material, self.rotation, self.effects = blade, material, rotation, effects
        self.degree = int(degree)
        self.resolution = tuple(int(n) for n in resolution)
        self.thickness_law = thickness_law
        # 2p integrates the linear stiffness and the mass exactly on these affine cells (as the solid)
        self.quadrature_degree = int(quadrature_degree or 2 * self.degree)
        self.comm = comm
        self.timings = {}
        t0 = time.perf_counter()

        L, w, h = blade.length, blade.width, blade.thickness
        self.mesh = mesh = compat.rectangle_mesh(comm, [(0.0, -w / 2), (L, w / 2)], self.resolution)
        tapered = blade.profile is not None
        # the curved (twisted) reference only when the blade twists; `curved_reference=True` forces its
        # general path on any blade (tests: with θ ≡ 0 it reduces to the flat one)
        self.curved = bool(tapered and "twist" in blade.profile.features()) if curved_reference is None \
            else bool(curved_reference)
        if tapered:                        # the parameter mesh mapped onto the width taper (span x, width y)
            x = mesh.geometry.x
            x[:, 1] *= blade.profile.at(x[:, 0] / L)[0] / w
            if len(set(blade.profile.thickness)) > 1:
                self.quadrature_degree += 3    # h(x)³ of the bending energy (exact through the thickness anyway)
        if self.curved and quadrature_degree is None:
            self.quadrature_degree += 2    # the reference's metric and curvature: smooth, not polynomial
        self.V = V = compat.vector_space(mesh, self.degree, dim=6)
        tol = 1e-8 * L
        dofs = compat.locate_boundary_dofs(V, lambda x: np.abs(x[0]) < tol)   # root edge x = 0
        self.bcs = [compat.zero_dirichlet(V, dofs)]

        nu = material.poisson_ratio if effects.poisson else 0.0
        self.rho = compat.constant(mesh, material.density)
        self.E = compat.constant(mesh, material.youngs_modulus)
        self.nu = compat.constant(mesh, nu)
        self.h = compat.constant(mesh, h)
        x_ref = ufl.SpatialCoordinate(mesh)
        thickness = (station_interpolant(x_ref[0], [L * e for e in blade.profile.stations], blade.profile.thickness)
                     if tapered and len(set(blade.profile.thickness)) > 1 else self.h)
        self.Q = compat.constant(mesh, blade.frame())
        self.root = compat.constant(mesh, np.asarray(blade.root, dtype=float))
        self.Omega = compat.constant(mesh, np.zeros(3))
        self.axis_point = compat.constant(mesh, np.asarray(rotation.point, dtype=float))

        self.u = compat.function(V, "U")            # (u₀, δd): the SNES unknown
        self.v = compat.function(V, "V")            # velocity placeholder (u̇₀, δḋ): only differentiated
        dx = ufl.dx(domain=mesh, metadata={"quadrature_degree": self.quadrature_degree})
        if self.curved:                    # the twisted mid-surface, its normal the reference director
            theta = station_interpolant(x_ref[0], [L * e for e in blade.profile.stations],
                                        list(np.radians(blade.profile.twist))) if tapered else 0.0 * x_ref[0]
            self.reference = ref = twisted_reference(x_ref, self.root, self.Q, theta, shifter)
            X0, director, j0 = ref.position, ref.director, ref.jacobian
        else:
            self.reference = ref = None
            X0, director = mid_surface_position(x_ref, self.root, self.Q), None
        lmbda, mu = lame_parameters(self.E, self.nu)
        psi = plate_energy_density(self.u, self.Q, thickness, lmbda, mu, thickness_law, ref)
        terms = RotatingFrameTerms(centrifugal_load=True, spin_softening=effects.spin_softening,
                                   coriolis=effects.coriolis)
        self.thickness = thickness         # h, or h(x) on a tapered blade (UFL)
        T = plate_kinetic_energy_density(self.rho, thickness, self.v, self.u, X0 - self.axis_point, self.Q,
                                         self.Omega, terms, director)
        # the law's strain at the thickness points, whose SVK energy integrates to ψ_A exactly
        strains = lambda U: thickness_strains(U, self.Q, thickness, lmbda, mu, thickness_law, ref)
        if self.curved:                    # per unit parameter area: the surface's area element j₀
            psi, T = j0 * psi, j0 * T
            flat_strains = strains
            strains = lambda U: [(j0 * wk, E) for wk, E in flat_strains(U)]
        T_tip = self._tip_kinetic_energy(x_ref, X0, thickness, terms) if blade.tip_mass is not None else None
        self._build_forms(psi, T, dx, extra={"strain_energy": psi * dx}, strains=(strains, lmbda, mu),
                          boundary_kinetic_energy=T_tip)
        self.timings["setup"] = time.perf_counter() - t0

    def _tip_kinetic_energy(self, x, X0, thickness, terms):
        """∫ T_A(ρ_s) ds(tip edge): the tip mass as the surface density ρ_s(y, z) on the tip section with
        the body's mass, centre and inertia (models/tip.py; docs/physics.md, "Tip mass"), integrated
        exactly through the thickness."""
        blade, L = self.blade, self.blade.length
        self.tip_density = compat.constant(self.mesh, np.asarray(face_density(blade)))
        ds_tip = compat.boundary_measure(self.mesh, lambda p: np.abs(p[0] - L) < 1e-8 * L,
                                         {"quadrature_degree": self.quadrature_degree + 2})
        self._tip_face = (lambda z: density(self.tip_density, x[1], z)), ds_tip
        # on the twisted reference the tip section's points are X₀ + z D, D the reference normal
        # (per unit parameter length along the tip edge: |∂X₀/∂y| = 1 there)
        director = self.reference.director if self.curved else None
        return plate_edge_kinetic_energy_density(self._tip_face[0], thickness, self.v, self.u, X0 - self.axis_point,
                                                 self.Q, self.Omega, terms, director) * ds_tip

    def conditioning_advice(self):
        return (f"the blade (h/L = {thinnest(self.blade) / self.blade.length:.1e}) is too thin for this model "
                "in double precision: use a beam model")

    def _strain_tensors(self):
        """The law's strain Ẽ(z) at z = −h/2, 0, h/2 (forms.plate.strain_through_thickness), (3, 3, 3)."""
        lmbda, mu = lame_parameters(self.E, self.nu)
        return strain_through_thickness(self.u, self.Q, self.thickness, lmbda, mu, self.thickness_law, self.reference)

    def strain_energy(self):
        """Π = ∫ψ_A dA of the current state (collective)."""
        self._count("strain_energy")
        return self.comm.allreduce(compat.assemble_scalar(self.form("strain_energy")), op=MPI.SUM)

    # -- naming and following modes -------------------------------------------------------
    def _labelling_data(self):
        """Points, weights and frame of the labels: each mid-surface node doubled at z = ±h/(2√3).

        Two points with half the node's mass at ±a, a² = h²/12, carry u₀ ± a δd: their kinetic
        energy is m(|u₀|² + h²/12 |δd|²), the plate's (lumped) one, director rotary inertia
        included, and the section fit of labels.py sees the section rotations and the twist."""
        if not hasattr(self, "_label_data"):
            xy = compat.owned_dof_coordinates(self.V)[:, :2]
            X0, D = self._reference_points(xy)
            h = (self.blade.profile.at(xy[:, 0] / self.blade.length)[1] if self.blade.profile is not None
                 else self.blade.thickness)
            a = (np.asarray(h) / (2 * math.sqrt(3.0))).reshape(-1, 1)
            pts = np.concatenate([X0 - a * D, X0 + a * D])
            m = self.lumped_mass().reshape(-1, 6)[:, 0]
            wts = np.concatenate([m, m]) / 2
            gather = lambda A: np.concatenate(self.comm.allgather(A))
            self._label_data = (gather(pts), gather(wts), labelling_frame(self.blade, self.rotation), a)
        return self._label_data

    def mode_output_space(self):
        """The mid-surface displacement u₀ (3 components, the same degree and nodes as U)."""
        if not hasattr(self, "_V3"):
            self._V3 = compat.vector_space(self.mesh, self.degree, dim=3)
        return self._V3

    def mode_displacement(self, vector):
        return np.asarray(vector).reshape(-1, 6)[:, :3]

    def _reference_points(self, xy):
        """(X₀, D) at parameter points xy (n, 2), global components: the flat mid-surface and e₃, or on
        the twisted reference the helicoid and its unit normal (forms.plate.twisted_mid_surface)."""
        Qm = self.blade.frame()
        e1, e2, e3 = Qm[:, 0], Qm[:, 1], Qm[:, 2]
        if not self.curved or self.blade.profile is None:       # (a forced curved path without a profile: θ ≡ 0)
            return np.asarray(self.blade.root) + xy @ Qm[:, :2].T, np.tile(e3, (len(xy), 1))
        prof, L = self.blade.profile, self.blade.length
        eta = xy[:, 0] / L
        theta = prof.at(eta)[2]
        dtheta = _twist_rate(prof, eta) / L
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        wdir, ndir = c * e2 + s * e3, -s * e2 + c * e3
        y = xy[:, 1:2]
        X0 = np.asarray(self.blade.root) + xy[:, :1] * e1 + y * wdir
        n = ndir - y * dtheta[:, None] * e1              # ∂X₀/∂x × ∂X₀/∂y
        return X0, n / np.linalg.norm(n, axis=1, keepdims=True)

    def mode_points(self):
        return self._reference_points(compat.owned_dof_coordinates(self.V)[:, :2])[0]

    def _label_displacements(self, vector):
        """u₀ ∓ a δd at the two points of each owned node (the order of _labelling_data), gathered."""
        a = self._labelling_data()[3]
        Uv = np.asarray(vector).reshape(-1, 6)
        u0, dd = Uv[:, :3], Uv[:, 3:]
        return np.concatenate(self.comm.allgather(np.concatenate([u0 - a * dd, u0 + a * dd])))

    def modes_data(self, vectors):
        """[(kinetic-energy shares {flap, lag, torsion, axial}, signature, family parts)] (models/labels.py)
        of the modes, the columns of `vectors` (their owned parts; collective)."""
        pts, wts, frame, _ = self._labelling_data()
        return describe_many(*stack_fits([section_fit(pts, self._label_displacements(v), wts, frame)
                                          for v in np.asarray(vectors).T]))



