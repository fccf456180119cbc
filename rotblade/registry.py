"""Model types a scene can name, the keys each accepts, and how each is built."""
from dataclasses import dataclass
from typing import Callable

from rotblade.forms.plate import THICKNESS_LAWS
from rotblade.scene import integer, _fail


def cells3(section, key, value):
    """[n_span, n_width, n_thickness] element counts of a box mesh."""
    if (not isinstance(value, list) or len(value) != 3
            or any(isinstance(n, bool) or not isinstance(n, int) for n in value)):
        _fail(section, key, value, "must be a list of 3 integers >= 1 (span, width, thickness)")
    if min(value) < 1:
        _fail(section, key, value, "must be a list of 3 integers >= 1 (span, width, thickness)")
    return tuple(value)


def cells2(section, key, value):
    """[n_span, n_width] element counts of a rectangle mesh."""
    if (not isinstance(value, list) or len(value) != 2
            or any(isinstance(n, bool) or not isinstance(n, int) for n in value) or min(value) < 1):
        _fail(section, key, value, "must be a list of 2 integers >= 1 (span, width)")
    return tuple(value)


def one_of(*allowed):
    def check(section, key, value):
        if value not in allowed:
            _fail(section, key, value, "must be one of " + ", ".join(f'"{a}"' for a in allowed))
        return value
    return check


@dataclass(frozen=True)
class ModelType:
    options: dict
    build: Callable
    description: str


def _build_solid3d(spec, scene, comm):
    from rotblade.models.solid3d import Solid3D
    return Solid3D(scene.blade, scene.material, scene.rotation, scene.effects, comm=comm,
                   name=spec.name, **spec.options)


def _build_plate(spec, scene, comm):
    from rotblade.models.plate import PlateDirector
    return PlateDirector(scene.blade, scene.material, scene.rotation, scene.effects, comm=comm,
                         name=spec.name, **spec.options)


class BeamDriver:
    """A numpy beam model (rotblade.models.beams) seen through the study's model interface.

    The beam models live in the blade's own frame (x span, y width, z thickness); the
    scene's rotation axis and point are brought into that frame here.  Their equilibrium
    is their own Newton (numpy); their K, G, M go to the same SLEPc solve as the solid's.
    """

    def __init__(self, spec, scene):
        import numpy as np
        from rotblade.models import beams
        self.name, self.kind = spec.name, spec.type
        self.blade = blade = scene.blade
        rot = scene.rotation
        Q = blade.frame()
        opts = dict(spec.options)
        elements = opts.pop("resolution", 10)
        self.model = beams.MODELS[spec.type](
            blade.length, blade.width, blade.thickness, scene.material.density,
            scene.material.youngs_modulus, scene.material.poisson_ratio,
            omega_axis=Q.T @ np.asarray(rot.axis, dtype=float),
            axis_point=Q.T @ (np.asarray(rot.point, dtype=float) - np.asarray(blade.root, dtype=float)),
            elements=elements, effects=scene.effects, **opts)
        self.q_ref = self.model.reference_state()
        self.q = self.q_ref.copy()

    @property
    def ndofs(self):
        return self.model.ndofs

    def reset(self):
        self.q = self.q_ref.copy()

    def save_state(self):
        return self.q.copy()

    def restore_state(self, state):
        self.q = self.q_ref.copy() if state is None else state.copy()

    def scale_state(self, factor):
        self.q = self.q_ref + factor * (self.q - self.q_ref)

    def solve_equilibrium(self, omega):
        import time
        from types import SimpleNamespace
        t0 = time.perf_counter()
        try:
            self.q = self.model.equilibrium(omega, q0=self.q)
        except Exception as e:        # the model's own Newton: report it like SNES failures
            from rotblade.solvers.equilibrium import EquilibriumError
            raise EquilibriumError(str(e)) from None
        r = self.model.residual(self.q, omega)
        return SimpleNamespace(converged=True, reason="NEWTON_CONVERGED", method="newton (numpy)",
                               iterations=self.model.newton_iterations, residual_norm=float(abs(r).max()),
                               seconds=time.perf_counter() - t0)

    def operators(self, omega):
        return self.model.operators(omega, self.q)

    def mode_data(self, vector):
        """Energy shares of the mode, its signature Lᴴx with M = LLᴴ (signatures' inner products are
        the modes' mass inner products: the MAC of solvers/sweep.py) and its family parts (nodal
        displacements along span, width, thickness)."""
        import numpy as np
        M = self.model.mass_matrix(self.q)
        _, u = self.model.nodal_motion(vector)
        parts = {"axial": u[:, 0], "lag": u[:, 1], "flap": u[:, 2], "torsion": np.zeros(0, complex)}
        return self.model.modal_energy_shares(vector, self.q), np.linalg.cholesky(M).T @ vector, parts

    def modal_energy_shares(self, vector):
        return self.model.modal_energy_shares(vector, self.q)


def _build_beam(spec, scene, comm):
    return BeamDriver(spec, scene)


_BEAM_OPTIONS = {"resolution": integer(1)}
#: ANCF root: "paper" = eq. (63), r_x free (clamped through the shear energy only); "clamped" fixes r_x too
_ANCF_OPTIONS = {**_BEAM_OPTIONS, "root_constraints": one_of("paper", "clamped")}

MODEL_TYPES = {
    "solid3d": ModelType(
        options={"degree": integer(1), "resolution": cells3, "quadrature_degree": integer(1)},
        build=_build_solid3d,
        description="3D St Venant-Kirchhoff solid, Lagrange hexahedra (UFL/dolfinx)"),
    "plate": ModelType(
        options={"degree": integer(1), "resolution": cells2, "quadrature_degree": integer(1),
                 "thickness_law": one_of(*THICKNESS_LAWS)},
        build=_build_plate,
        description="director plate r0 + z d (the ANCF plate's kinematics), Lagrange quadrilaterals, "
                    "exact through the thickness; thickness_law plane_stress (default) or 3d (UFL/dolfinx)"),
    "gebt": ModelType(options={**_BEAM_OPTIONS, "order": integer(1)}, build=_build_beam,
                      description="geometrically exact beam, Lagrange elements of the given order (numpy)"),
    "ancf_continuum": ModelType(options=dict(_ANCF_OPTIONS), build=_build_beam,
                                description="ANCF beam, continuum mechanics (numpy)"),
    "ancf_elastic_line": ModelType(options=dict(_ANCF_OPTIONS), build=_build_beam,
                                   description="ANCF beam, elastic line (numpy)"),
    "ancf_elastic_line_hr": ModelType(options=dict(_ANCF_OPTIONS), build=_build_beam,
                                      description="ANCF beam, elastic line + Hellinger-Reissner (numpy)"),
    "ancf_plate": ModelType(options=dict(_ANCF_OPTIONS), build=_build_beam,
                            description="ANCF plate, continuum mechanics (numpy)"),
}


def build(spec, scene, comm):
    return MODEL_TYPES[spec.type].build(spec, scene, comm)
