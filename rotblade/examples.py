"""The paper's blade (Maqueda, Bauchau & Shabana 2007, Table 1) as scene dicts and models: the
scenes the tests and the bench share.

`paper_scene(**sections)` is the paper's scene dict with sections updated; `run_study(raw)` runs
one in-process; `paper_model(type, **overrides)` is a beam model as the paper set it up.
"""
import copy
import json
import shutil
import subprocess
import sys
from pathlib import Path

from rotblade.models.beams import MODELS, paper
from rotblade.models.labels import Family
from rotblade.models.spec import Effects

OMEGA0 = 27.02          # Table 1 [rad/s]

PAPER = {
    "title": "maqueda2007",
    "blade": {"length": 8.178698, "width": 0.33528, "thickness": 0.033528},
    "material": {"density": 2699.23, "youngs_modulus": 7.27777e10, "poisson_ratio": 0.3},
    "rotation": {"axis": [0.0, 0.0, 1.0], "point": [0.0, 0.0, 0.0], "reference_speed": OMEGA0,
                 "speed_fractions": [0.0, 1.0]},
    "effects": {},
    "output": {"modes": 6},
    "model": [{"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [40, 4, 1]}],
}


def paper_scene(**sections):
    """The paper's scene dict with sections updated, e.g. paper_scene(effects={"poisson": False})."""
    raw = copy.deepcopy(PAPER)
    sections = copy.deepcopy(sections)
    if "speeds" in sections.get("rotation", {}):
        raw["rotation"].pop("speed_fractions")
    for name, value in sections.items():
        if isinstance(value, dict) and isinstance(raw.get(name), dict):
            raw[name].update(value)
        else:
            raw[name] = value
    return raw


def write_toml(path, raw):
    """Write a scene dict as TOML (flat tables, arrays of tables for models)."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v, ensure_ascii=False)     # a TOML basic string: \\, \", \uXXXX escapes
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, float):
            return repr(v) if v == v and abs(v) != float("inf") else ("nan" if v != v else ("inf" if v > 0 else "-inf"))
        return str(v)
    lines = []
    for k, v in raw.items():
        if not isinstance(v, (dict, list)) or (isinstance(v, list) and not all(isinstance(x, dict) for x in v)):
            lines.append(f"{k} = {val(v)}")
    for k, v in raw.items():
        if isinstance(v, dict):
            lines.append(f"[{k}]")
            lines += [f"{kk} = {val(vv)}" for kk, vv in v.items()]
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for item in v:
                lines.append(f"[[{k}]]")
                lines += [f"{kk} = {val(vv)}" for kk, vv in item.items()]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def run_study(raw):
    """Validate a scene dict and run it in-process; returns the rotblade.study.Study."""
    from mpi4py import MPI
    from rotblade.scene import parse
    from rotblade.study import Study
    return Study(parse(raw), MPI.COMM_WORLD).run()


def family_frequencies(modes, family):
    """Frequencies [rad/s] of the modes labelled `family`, ascending."""
    return sorted(m.frequency_rad_s for m in modes if m.label == family)


def flap_lag(modes):
    """(first flap, second flap, first lag) of one speed's modes [rad/s]."""
    flap, lag = family_frequencies(modes, Family.FLAP), family_frequencies(modes, Family.LAG)
    return flap[0], flap[1], lag[0]




# How each beam model is set up for the paper (scenes/maqueda2007_tables*.toml say the same): the
# rotation axis is z through the root centroid; the plate's through the root corner (0, −w/2, 0),
# where the paper's plate element has its frame (50), (67); the ANCF models with the paper's root
# constraints (63).  GEBT: the 72-DOF mesh.
PAPER_SETUP = {
    "gebt": dict(resolution=4, degree=3),
    "ancf_continuum": dict(resolution=10, root_constraints="paper"),
    "ancf_elastic_line": dict(resolution=10, root_constraints="paper"),
    "ancf_elastic_line_hr": dict(resolution=10, root_constraints="paper"),
    "ancf_plate": dict(resolution=10, root_constraints="paper", axis_point=(0.0, -paper.BLADE["width"] / 2.0, 0.0)),
}


def paper_model(type, effects=Effects(), **overrides):
    """One of the five beam models on the blade of Table 1 as set up for the paper (PAPER_SETUP);
    keyword overrides (resolution, axis_point, model options) replace the paper's choice."""
    kw = dict(paper.BLADE, omega_axis=(0.0, 0.0, 1.0), axis_point=(0.0, 0.0, 0.0))
    kw.update(PAPER_SETUP[type])
    kw.update(overrides)
    return MODELS[type](effects=effects, **kw)


def rotblade_command():
    """The `rotblade` command of this Python environment."""
    exe = Path(sys.executable).with_name("rotblade")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "rotblade"]


def mpi_env():
    """The environment (less rotblade's own singleton settings, rotblade.child_environment) with Open MPI
    allowed to run as root and to oversubscribe the cores."""
    from rotblade import child_environment
    env = child_environment()
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    return env


def run_cli(args, mpi=None, timeout=900, env=None):
    """Run `rotblade ARGS` in a subprocess (under mpirun -n MPI if given; `env`: variables added)."""
    cmd = rotblade_command() + list(args)
    if mpi:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            raise FileNotFoundError("mpirun not found")
        cmd = [mpirun, "-n", str(mpi)] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, env={**mpi_env(), **(env or {})}, timeout=timeout)


def paper_sweep(model, fractions=paper.SPEED_FRACTIONS, nmodes=8):
    """{speed fraction: {"flap1", "flap2", "lag1": Mode}} of a model over fractions of ω0, through
    the study's path (rotblade.study.modes_at)."""
    from rotblade.study import modes_at, pick_families
    modes = modes_at(model, [f * paper.OMEGA0 for f in fractions], nmodes)
    return {f: pick_families(m) for f, m in zip(fractions, modes)}


def offset_rectangle_table(width, thickness, density, youngs_modulus, poisson_ratio, offset):
    """The SectionTable (models.sections.from_scalar) of a homogeneous rectangle whose reference line is
    moved by `offset` = (a, b) from its centroid: centre of mass, shear and tension centres at (a, b).
    The same body as the centred rectangle about a line moved alike (tests/test_gebt_sections.py)."""
    from rotblade.models.sections import RectangularSection, from_scalar
    s = RectangularSection(width, thickness, density, youngs_modulus, poisson_ratio)
    kga = s.shear_factor * s.shear_modulus * s.area
    rho, e = density, youngs_modulus
    return from_scalar([0.0, 1.0], mass=rho * s.area, flap_inertia=rho * s.I_flap, edge_inertia=rho * s.I_lag,
                       EI_flap=e * s.I_flap, EI_edge=e * s.I_lag, GJ=s.shear_modulus * s.J, EA=e * s.area,
                       shear_flap=kga, shear_edge=kga, cg=offset, shear_centre=offset, tension_centre=offset)
