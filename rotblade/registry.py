"""Model types a scene can name, the keys each accepts, and how each is built."""
from dataclasses import dataclass
from typing import Callable

from rotblade.scene import integer, _fail


def cells3(section, key, value):
    """[n_span, n_width, n_thickness] element counts of a box mesh."""
    if (not isinstance(value, list) or len(value) != 3
            or any(isinstance(n, bool) or not isinstance(n, int) for n in value)):
        _fail(section, key, value, "must be a list of 3 integers >= 1 (span, width, thickness)")
    if min(value) < 1:
        _fail(section, key, value, "must be a list of 3 integers >= 1 (span, width, thickness)")
    return tuple(value)


@dataclass(frozen=True)
class ModelType:
    options: dict
    build: Callable
    description: str


def _build_solid3d(spec, scene, comm):
    from rotblade.models.solid3d import Solid3D
    return Solid3D(scene.blade, scene.material, scene.rotation, scene.effects, comm=comm,
                   name=spec.name, **spec.options)


MODEL_TYPES = {
    "solid3d": ModelType(
        options={"degree": integer(1), "resolution": cells3, "quadrature_degree": integer(1)},
        build=_build_solid3d,
        description="3D St Venant-Kirchhoff solid, Lagrange hexahedra (UFL/dolfinx)"),
}


def build(spec, scene, comm):
    return MODEL_TYPES[spec.type].build(spec, scene, comm)
