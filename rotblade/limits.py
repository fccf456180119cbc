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
    "gebt": (_gebt,),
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
