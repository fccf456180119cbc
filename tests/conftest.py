"""Shared fixtures: the paper's blade (Maqueda, Bauchau & Shabana 2007, Table 1) as a scene dict."""
import copy
import gc
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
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
            return '"' + v.replace('"', '\\"') + '"'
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


def rotblade_command():
    exe = Path(sys.executable).with_name("rotblade")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "rotblade"]


def mpi_env():
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    return env


def run_cli(args, mpi=None, timeout=900):
    """Run `rotblade ARGS` in a subprocess (under mpirun -n MPI if given)."""
    cmd = rotblade_command() + list(args)
    if mpi:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            pytest.skip("mpirun not found")
        cmd = [mpirun, "-n", str(mpi)] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, env=mpi_env(), timeout=timeout)


@pytest.fixture(autouse=True)
def _collect():
    """Collective PETSc destructors: collect garbage after every test."""
    yield
    gc.collect()


def run_study(raw):
    """Validate a scene dict and run it in-process; returns the rotblade.study.Study."""
    from mpi4py import MPI
    from rotblade.scene import parse
    from rotblade.study import Study
    return Study(parse(raw), MPI.COMM_WORLD).run()


def family_frequencies(modes, family):
    """Frequencies [rad/s] of the modes labelled `family`, ascending."""
    return sorted(m["frequency_rad_s"] for m in modes if m["label"] == family)


def flap_lag(modes):
    """(first flap, second flap, first lag) of one speed's modes [rad/s]."""
    flap, lag = family_frequencies(modes, "flap"), family_frequencies(modes, "lag")
    return flap[0], flap[1], lag[0]


def assert_mpi_equals_serial(tmp_path, raw, rtol=1e-8):
    """`rotblade run` of scene dict `raw` serially and under mpirun -n 2: the same models, speeds,
    mode numbers and labels, and the same frequencies to `rtol`."""
    import csv
    import numpy as np
    scene = write_toml(tmp_path / "mpi_scene.toml", raw)
    rows = {}
    for n in (1, 2):
        r = run_cli(["run", str(scene), "--out", str(tmp_path / f"o{n}"), "--quiet"], mpi=n)
        assert r.returncode == 0, r.stderr
        rows[n] = list(csv.reader(open(tmp_path / f"o{n}" / "frequencies.csv")))[1:]
    assert rows[1] and [x[:4] for x in rows[1]] == [x[:4] for x in rows[2]]   # model, omega, mode, label
    np.testing.assert_allclose([float(x[4]) for x in rows[2]], [float(x[4]) for x in rows[1]], rtol=rtol)
