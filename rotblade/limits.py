"""Known limitations of a model in the scene's regime, as warnings of the run.

Each check of `regime_warnings` looks at the scene only (ν, the blade's proportions, the model's
resolution and options) and, where the scene is in a regime where a model is known to be wrong by
more than a fraction of a percent, returns one line with the measured size of the error and what to
do instead; the CLI prints them before computing.  `strain_warnings` looks at the computed
equilibria: a model strained beyond where the models' material laws agree; the CLI prints them
after the sweep.  results.json records both (`warnings`).
The figures quoted are measured by the tests and bench named in each message.
"""
import math

import numpy as np


def _locked_modulus_excess(nu):
    """√(E_locked/E) − 1 of a section whose transverse strains are held: frequencies scale with it."""
    return math.sqrt((1 - nu) / ((1 + nu) * (1 - 2 * nu))) - 1


def _ancf_root(spec):
    if spec.options.get("root_constraints", "clamped") == "paper":
        return (f"[{spec.name}] root_constraints = \"paper\": the root constraints (63) of Maqueda et al. "
                "leave r_x free, so the root tends to a pin as the mesh is refined (the paper blade's "
                "lag 1: 4 %, 6 %, 11 % below the clamp at 10, 20, 40 elements, tests/test_beams_physics.py); "
                "use it to reproduce the paper's tables, \"clamped\" for a blade")


def _ancf_continuum(spec, scene):
    nu = scene.material.poisson_ratio if scene.effects.poisson else 0.0
    excess = _locked_modulus_excess(nu)
    if excess > 2e-3:
        return (f"[{spec.name}] ancf_continuum with ν = {nu:g}: Poisson locking (the element's section is "
                f"linear in y and z, its transverse strains are held), frequencies about {100 * excess:.1f} % "
                "high (√((1−ν)/((1+ν)(1−2ν))), measured ×1.1602–1.1612 at ν = 0.3, docs/notes/beams-tables.md); "
                "use gebt, the plate or the solid, or set [effects] poisson = false")


def _ancf_plate(spec, scene):
    n = spec.options.get("resolution", 10)
    aspect = scene.blade.length / n / scene.blade.width          # element length / width
    if aspect > 3.0:
        return (f"[{spec.name}] ancf_plate with elements {aspect:.1f} times longer than the blade is wide: "
                "its in-plane (lag) bending locks (measured on a blade with b/L = 0.005: lag 1 +69 % at 10 "
                "elements, +22 % at 20, +5.8 % at 40, i.e. element length / width 20, 10, 5); use at least "
                f"{math.ceil(scene.blade.length / (3.0 * scene.blade.width))} elements, or the UFL plate")


def _solid(spec, scene):
    nu = scene.material.poisson_ratio if scene.effects.poisson else 0.0
    degree = spec.options.get("degree", 2)
    if nu >= 0.45 and degree <= 2:
        return (f"[{spec.name}] solid3d of degree {degree} with ν = {nu:g}: volumetric locking (Q2 40x4x1 is "
                "1.5 % / 2.6 % above GEBT at ν = 0.45 / 0.49, Q3 0.9 % / 1.3 %, docs/hard-cases.md case 4; "
                "coarser meshes lock more); use degree = 3 or higher")


def _plate(spec, scene):
    nu = scene.material.poisson_ratio if scene.effects.poisson else 0.0
    if spec.options.get("thickness_law") == "3d" and nu > 0:
        return (f"[{spec.name}] plate with thickness_law = \"3d\" and ν = {nu:g}: thickness locking (flap "
                "+5.05 % at rest on the paper blade, docs/notes/plate.md); the default \"plane_stress\" law "
                "is free of it")


def _gebt(spec, scene):
    if scene.blade.sections is not None:
        if spec.options.get("sectional_law") == "svk":
            return (f"[{spec.name}] gebt with sectional_law = \"svk\" and [blade] sections from a file: the fibre "
                    "law needs the section's shape, which 6×6 matrices do not give; the run uses the linear law")
        return None
    if spec.options.get("sectional_law", "svk") == "linear" and scene.effects.equilibrium != "none" \
            and any(scene.rotation.speeds):
        return (f"[{spec.name}] gebt with sectional_law = \"linear\" (Bauchau's law): its centrifugal "
                "stiffening falls short of the 3D solid's St Venant–Kirchhoff material (lag 1 of the paper "
                "blade −0.12 % at ω0, of a stocky blade −1.3 % at μ = 10, docs/physics.md); the default "
                "\"svk\" law has the solid's")


#: EA L²/EI of a section table above which the axial stiffness is a placeholder for "inextensible" (real
#: blades: 10³–10⁴; ElastoDyn's stand-in 10⁴, models.sections.AXIAL_RIGID_FACTOR)
INEXTENSIBLE = 1.0e7


def _gebt_inextensible(spec, scene):
    """A section table whose EA is a rigid placeholder makes the nonlinear equilibrium slow, not wrong."""
    table = scene.blade.sections
    if table is None or scene.effects.equilibrium != "nonlinear" or not any(scene.rotation.speeds):
        return None
    K = np.asarray(table.stiffness)
    bending = np.linalg.eigvalsh(K[:, 4:, 4:])[:, -1]                 # the larger EI of each station
    ratio = K[:, 0, 0] * scene.blade.length ** 2 / bending
    i = int(np.argmax(ratio))
    if ratio[i] <= INEXTENSIBLE:
        return None
    return (f"[{spec.name}] gebt on sections whose EA L²/EI reaches {ratio[i]:.1e} (η = {table.eta[i]:.3g}; real "
            "blades have 1e3–1e4): an axial stiffness that stands for \"inextensible\" couples stretch and bending "
            "so stiffly that the nonlinear equilibrium from rest needs a continuation in Ω² — BModes' NREL 5-MW "
            "deck (3.8e9), 10 × p3 at 12.1 rpm: 123 Newton iterations in 34 steps, against 6 with EA / 1e4, the "
            "frequencies within 1e-4 of each other (bench/peers.py); give the blade's own EA, or [effects] "
            "equilibrium = \"linear_prestress\" (BModes' physics) for one linear solve a speed")


#: the computed equilibrium strain (Model.max_strain, models/strain.py) beyond which GEBT and the 3D
#: solid part by more than 0.5 % (lag 1 of the paper blade, ν = 0, bench/high_speed.py: −0.43 % at
#: 0.199, −0.56 % at 0.270; interpolated, 0.5 % at 0.237)
LARGE_STRAIN = 0.24
_MEASURED = "−0.43 % at 0.199, −0.56 % at 0.270, −0.68 % at 0.351"


def strain_warnings(runs):
    """One line per model whose equilibrium strain exceeds LARGE_STRAIN at some speed of `runs`
    (rotblade.study.ModelRun): the speeds, the strains and the measured divergence of the models."""
    out = []
    for run in runs:
        over = [s for s in run.speeds if s.max_strain is not None and s.max_strain > LARGE_STRAIN]
        if over:
            at = ", ".join(f"{s.omega:.6g}" for s in over)
            eps = ", ".join(f"{s.max_strain:.3f}" for s in over)
            out.append(f"[{run.name}] at Ω = {at} rad/s the equilibrium strain (largest principal "
                       f"Green–Lagrange strain) is {eps}, far outside small strain: beyond {LARGE_STRAIN:g} "
                       f"the models' material laws part by more than 0.5 % (GEBT against the 3D solid, lag 1 "
                       f"of the paper blade: {_MEASURED}, docs/hard-cases.md); the numbers are those of "
                       "St Venant–Kirchhoff, not of a real material")
    return out


_CHECKS = {
    "ancf_continuum": (_ancf_root, _ancf_continuum),
    "ancf_elastic_line": (_ancf_root,),
    "ancf_elastic_line_hr": (_ancf_root,),
    "ancf_plate": (_ancf_root, _ancf_plate),
    "solid3d": (_solid,),
    "plate": (_plate,),
    "gebt": (_gebt, _gebt_inextensible),
}


def regime_warnings(scene):
    """One line per known limitation that applies to a model of the scene."""
    out = []
    for spec in scene.models:
        for check in _CHECKS.get(spec.type, ()):
            text = check(spec) if check is _ancf_root else check(spec, scene)
            if text:
                out.append(text)
    return out
