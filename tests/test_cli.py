"""The command line: scene validation (exit 2, nothing written), failures kept per speed,
PETSc/SLEPc options from the command line, and the output files' shape."""
import csv
import json
import math

import pytest

from conftest import run_cli
from rotblade.examples import paper_scene, write_toml

CSV_HEADER = ["model", "omega", "mode", "label", "frequency_rad_s", "frequency_hz", "backward_error",
              "stability", "growth_rate_1_s"]

BAD = [  # (id, scene changes, text the one-line message must contain)
    ("typo-key", {"material": {"densty": 2700.0}}, "did you mean 'density'"),
    ("rho-zero", {"material": {"density": 0.0}}, "[material] density = 0.0: must be > 0"),
    ("rho-negative", {"material": {"density": -1.0}}, "[material] density"),
    ("E-zero", {"material": {"youngs_modulus": 0.0}}, "[material] youngs_modulus = 0.0: must be > 0"),
    ("nu-half", {"material": {"poisson_ratio": 0.5}}, "must be in (-1, 0.5)"),
    ("nu-minus-one", {"material": {"poisson_ratio": -1.0}}, "must be in (-1, 0.5)"),
    ("length-zero", {"blade": {"length": 0.0}}, "[blade] length = 0.0: must be > 0"),
    ("width-negative", {"blade": {"width": -0.3}}, "[blade] width"),
    ("thickness-zero", {"blade": {"thickness": 0}}, "[blade] thickness"),
    ("zero-axis", {"rotation": {"axis": [0.0, 0.0, 0.0]}}, "[rotation] axis = [0.0, 0.0, 0.0]: must be a non-zero"),
    ("nan-speed", {"rotation": {"speed_fractions": [0.0, float("nan")]}}, "[rotation] speed_fractions"),
    ("inf-speed", {"rotation": {"speeds": [float("inf")]}}, "[rotation] speeds"),
    ("resolution-zero", {"model": [{"name": "s", "type": "solid3d", "resolution": [0, 4, 1]}]},
     "resolution = [0, 4, 1]"),
    ("degree-zero", {"model": [{"name": "s", "type": "solid3d", "degree": 0}]}, "degree = 0: must be an integer >= 1"),
    ("density-string", {"material": {"density": "heavy"}}, "[material] density = 'heavy': must be a number"),
    ("length-bool", {"blade": {"length": True}}, "[blade] length = True: must be a number"),
    ("missing-length", {"blade": {"width": 0.3, "thickness": 0.03, "length": None}}, "[blade] length: missing"),
    ("empty-speeds", {"rotation": {"speed_fractions": []}}, "[rotation] speed_fractions = []: must be a non-empty list"),
    ("speeds-and-fractions", {"rotation": {"speeds": [1.0], "speed_fractions": [0.5]}}, "give one of them, not both"),
    ("axis-two-components", {"rotation": {"axis": [0.0, 1.0]}}, "[rotation] axis = [0.0, 1.0]: must be a list of 3 numbers"),
    ("unknown-model", {"model": [{"name": "s", "type": "solid2d"}]}, "unknown model type, allowed: solid3d, plate, gebt"),
    ("unknown-effect", {"effects": {"gyroscopic": True}}, "[effects] gyroscopic: unknown key"),
    ("effect-not-bool", {"effects": {"coriolis": "yes"}}, "[effects] coriolis = 'yes': must be true or false"),
    ("old-key-geometric-nonlinearity", {"effects": {"geometric_nonlinearity": False}},
     '[effects] geometric_nonlinearity = false: replaced by equilibrium = "linear_prestress" (docs/effects.md'),
    ("old-key-centrifugal-stiffening", {"effects": {"centrifugal_stiffening": False}},
     '[effects] centrifugal_stiffening = false: replaced by equilibrium = "none" (docs/effects.md'),
    ("old-key-true", {"effects": {"geometric_nonlinearity": True}},
     '[effects] geometric_nonlinearity = true: replaced by equilibrium = "nonlinear"'),
    ("equilibrium-unknown", {"effects": {"equilibrium": "linear"}},
     "[effects] equilibrium = 'linear': must be one of \"nonlinear\", \"linear_prestress\", \"none\""),
    ("duplicate-models", {"model": [{"name": "a", "type": "gebt"}, {"name": "a", "type": "gebt"}]},
     "name = 'a': duplicate model name"),
    ("no-models", {"model": []}, "[[model]]: missing; a scene needs at least one model"),
    ("resolution-not-list", {"model": [{"name": "s", "type": "solid3d", "resolution": 40}]},
     "resolution = 40: must be a list of 3 integers"),
    ("beam-resolution-float", {"model": [{"name": "g", "type": "gebt", "resolution": 4.5}]},
     "resolution = 4.5: must be an integer >= 1"),
    ("unknown-model-key", {"model": [{"name": "s", "type": "solid3d", "degre": 2}]}, "did you mean 'degree'"),
    ("modes-zero", {"output": {"modes": 0}}, "[output] modes = 0: must be an integer >= 1"),
    ("unknown-section", {"rotor": {"speed": 1.0}}, "[scene] rotor: unknown key"),
    ("section-not-table", {"material": 3.0}, "[material] must be a table"),
    ("root-constraint", {"model": [{"name": "a", "type": "ancf_elastic_line", "root_constraints": "welded"}]},
     "root_constraints = 'welded': must be one of \"paper\", \"clamped\""),
]


def _drop_none(raw):
    return {k: _drop_none(v) if isinstance(v, dict) else v for k, v in raw.items() if v is not None}


def test_the_scene_the_bad_cases_break_is_valid(tmp_path):
    """Each BAD case changes one thing in paper_scene(); unchanged, the same scene written the same way
    must load, or the cases would pass for a reason other than their change."""
    from rotblade.scene import load
    sc = load(write_toml(tmp_path / "good.toml", _drop_none(paper_scene())))
    assert sc.material.density == 2699.23 and sc.blade.length == 8.178698
    assert [m.type for m in sc.models] == ["solid3d"] and sc.rotation.speeds == (0.0, 27.02)


@pytest.mark.parametrize("case,changes,message", BAD, ids=[b[0] for b in BAD])
def test_bad_scene_exits_2_with_one_line_and_writes_nothing(tmp_path, case, changes, message):
    raw = paper_scene(**changes)
    if case == "speeds-and-fractions":
        raw["rotation"]["speed_fractions"] = [0.5]
    scene = write_toml(tmp_path / "bad.toml", _drop_none(raw))
    out = tmp_path / "out"
    r = run_cli(["run", str(scene), "--out", str(out)])
    assert r.returncode == 2, r.stderr
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and message in lines[0], r.stderr
    assert not out.exists()


def test_run_writes_csv_and_json(tmp_path):
    scene = write_toml(tmp_path / "s.toml", paper_scene(rotation={"speed_fractions": [0.0, 0.5]},
                                                         output={"modes": 4}))
    r = run_cli(["run", str(scene), "--out", str(tmp_path / "o")])
    assert r.returncode == 0, r.stderr
    rows = list(csv.reader(open(tmp_path / "o" / "frequencies.csv")))
    assert rows[0] == CSV_HEADER and len(rows) == 1 + 2 * 4
    for row in rows[1:]:
        f_rad, f_hz = float(row[4]), float(row[5])
        assert math.isclose(f_hz, f_rad / (2 * math.pi), rel_tol=1e-12)
        assert float(row[6]) < 1e-9
        assert row[7] == "stable" and abs(float(row[8])) < 1e-6 * f_rad
    doc = json.load(open(tmp_path / "o" / "results.json"))
    assert doc["status"] == "complete" and doc["models"][0]["ndofs"] > 0
    assert {"dolfinx", "petsc", "slepc4py"} <= set(doc["versions"])
    assert doc["scene"]["material"]["density"] == 2699.23
    sp = doc["models"][0]["speeds"][1]
    assert sp["solver"]["type"] == "PEP" and sp["equilibrium"]["converged"]
    assert set(sp["seconds"]) >= {"equilibrium", "operators", "eigen"}
    assert "flap" in r.stdout and "rad/s" in r.stdout and "Hz" in r.stdout


def test_failed_speed_is_recorded_and_the_others_written(tmp_path):
    """One Newton iteration cannot reach equilibrium: Ω > 0 fails with its reason, Ω = 0 is kept."""
    scene = write_toml(tmp_path / "s.toml", paper_scene(rotation={"speed_fractions": [0.0, 1.0]}))
    r = run_cli(["run", str(scene), "--out", str(tmp_path / "o"), "--quiet",
                 "-equilibrium_snes_max_it", "1"])
    assert r.returncode == 1
    assert "DIVERGED_MAX_IT" in r.stderr and "27.02" in r.stderr
    rows = list(csv.reader(open(tmp_path / "o" / "frequencies.csv")))
    assert {row[1] for row in rows[1:]} == {"0.0"}
    doc = json.load(open(tmp_path / "o" / "results.json"))
    assert doc["status"] == "failed"
    assert doc["failures"][0]["omega"] == pytest.approx(27.02) and "SNES" in doc["failures"][0]["error"]


def test_command_line_options_override_defaults(tmp_path):
    """-pep_type linear replaces TOAR, -pep_view shows it applied; the frequencies do not change."""
    scene = write_toml(tmp_path / "s.toml", paper_scene(rotation={"speed_fractions": [1.0]},
                                                         output={"modes": 3}))
    ref = run_cli(["run", str(scene), "--out", str(tmp_path / "a"), "--quiet"])
    lin = run_cli(["run", str(scene), "--out", str(tmp_path / "b"), "--quiet",
                   "-pep_type", "linear", "-pep_view"])
    assert ref.returncode == 0 and lin.returncode == 0, lin.stderr
    assert "type: linear" in lin.stdout
    fa = [float(r[4]) for r in list(csv.reader(open(tmp_path / "a" / "frequencies.csv")))[1:]]
    fb = [float(r[4]) for r in list(csv.reader(open(tmp_path / "b" / "frequencies.csv")))[1:]]
    assert fa == pytest.approx(fb, rel=1e-8)
    doc = json.load(open(tmp_path / "b" / "results.json"))
    assert doc["petsc_options"]["pep_type"] == "linear"


def test_solver_type_names_are_checked_against_petsc_and_slepc():
    """Every option that names a solver type by an ending rotblade checks, valid and misspelt: only the
    misspelt are returned, with what the value must be; other options (-pc_gamg_type, -pep_nev, a line
    search type) are not judged here."""
    from rotblade.solvers.options import command_line_options, invalid_types
    good = ["-pep_type", "toar", "-eps_type", "krylovschur", "-st_type", "sinvert", "-st_ksp_type", "preonly",
            "-st_pc_type", "cholesky", "-st_pc_factor_mat_solver_type", "mumps", "-equilibrium_snes_type",
            "newtonls", "-equilibrium_ksp_type", "gmres", "-equilibrium_pc_type", "gamg",
            "-equilibrium_pc_gamg_type", "whatever", "-pep_nev", "3",
            "-equilibrium_snes_linesearch_type", "bt", "-st_ksp_type", "pipegcr",
            "-snes_type", "newtontrdc"]     # a SNES type petsc4py 3.18's SNES.Type lacks: known from the headers
    bad = ["-pep_type", "tor", "-st_pc_factor_mat_solver_type", "mumsp", "-equilibrium_snes_type", "newton",
           "-ksp_type", "GMRES"]
    with command_line_options(good) as given:
        assert invalid_types(given) == []
    with command_line_options(bad) as given:
        found = {name: (value, what) for name, value, what, allowed in invalid_types(given)}
    assert found == {"pep_type": ("tor", "SLEPc PEP type"), "st_pc_factor_mat_solver_type": ("mumsp", "MatSolverType"),
                     "equilibrium_snes_type": ("newton", "SNES type"), "ksp_type": ("GMRES", "KSP type")}


def test_a_singleton_names_open_mpis_ob1_layer_and_a_launched_run_keeps_its_own():
    """rotblade/__init__.py: a run without a launcher starts Open MPI on ob1 (its network probes
    otherwise cost 0.2 s of wall time per command); under mpirun, srun or MPICH's hydra, or with the
    user's own choice of layer, nothing is set."""
    from rotblade import LAUNCHER_VARIABLES, singleton_transport
    assert singleton_transport({"HOME": "/root"}) == {"OMPI_MCA_pml": "ob1"}
    for var in LAUNCHER_VARIABLES:
        assert singleton_transport({var: "0"}) == {}
    assert singleton_transport({"OMPI_MCA_pml": "ucx"}) == {}


def test_a_child_process_chooses_its_own_transport():
    """What rotblade set for itself as a singleton is not inherited by what it starts (mpirun's ranks are no
    singletons; on a cluster they would run on ob1): rotblade.child_environment drops it, and keeps a layer
    the user named."""
    from rotblade import SINGLETON_SETTINGS, child_environment
    from rotblade.examples import mpi_env
    own = {"OMPI_MCA_pml": "ob1"}
    assert child_environment({"OMPI_MCA_pml": "ob1", "HOME": "/root"}, own) == {"HOME": "/root"}
    assert child_environment({"OMPI_MCA_pml": "ucx"}, own) == {"OMPI_MCA_pml": "ucx"}
    if SINGLETON_SETTINGS:                      # this test process is a singleton (not under a launcher)
        assert "OMPI_MCA_pml" not in mpi_env()
