"""The AMG path of the solid (`linear_solver = "amg"`, docs/solvers.md): Newton by CG + GAMG with the
rigid-body near-nullspace, the eigen solve by shift-and-invert whose solves are CG + GAMG to a tight
tolerance — the direct path's frequencies to ~1e-7 relative, serially and on two ranks."""
import numpy as np
import pytest

from conftest import assert_mpi_equals_serial, run_cli
from rotblade.examples import paper_scene, run_study, write_toml

SMALL = {"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [8, 1, 1]}
FRACTIONS = [0.0, 1.0]


def _scene(linear_solver, coriolis=True):
    return paper_scene(effects={"coriolis": coriolis}, rotation={"speed_fractions": FRACTIONS},
                       model=[dict(SMALL, linear_solver=linear_solver)])


def _freqs(study):
    assert not study.failures, study.failures
    return np.array([[m.frequency_rad_s for m in s.modes] for s in study.runs[0].speeds])


@pytest.mark.parametrize("coriolis", [True, False], ids=["PEP", "EPS"])
def test_amg_path_gives_the_direct_frequencies(coriolis):
    direct = run_study(_scene("direct", coriolis))
    amg = run_study(_scene("amg", coriolis))
    np.testing.assert_allclose(_freqs(amg), _freqs(direct), rtol=1e-7, atol=0)
    speeds = amg.runs[0].speeds
    assert speeds[-1].solver["options"]["st_pc_type"] == "gamg"
    assert max(m.backward_error for s in speeds for m in s.modes) < 1e-8


def test_amg_path_is_overridable_from_the_command_line(tmp_path):
    """-st_pc_type hypre (BoomerAMG, in Debian's PETSc) replaces GAMG for the eigen solve's solves."""
    from petsc4py import PETSc
    if not PETSc.Sys.hasExternalPackage("hypre"):
        pytest.skip("PETSc without hypre")
    scene = write_toml(tmp_path / "s.toml", _scene("amg", coriolis=False))
    r = run_cli(["run", str(scene), "--out", str(tmp_path / "o"), "--quiet", "-st_pc_type", "hypre",
                 "-equilibrium_pc_type", "hypre"])
    assert r.returncode == 0, r.stderr
    import json
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["models"][0]["speeds"][-1]["solver"]["options"]["st_pc_type"] == "hypre"


def test_bad_linear_solver_is_one_line_exit_2(tmp_path):
    scene = write_toml(tmp_path / "bad.toml", _scene("multigrid"))
    r = run_cli(["run", str(scene), "--out", str(tmp_path / "o"), "--quiet"])
    assert r.returncode == 2
    line = r.stderr.strip().splitlines()
    assert len(line) == 1 and "linear_solver" in line[0] and "multigrid" in line[0] and '"amg"' in line[0], line


@pytest.mark.mpi
def test_amg_path_mpi_two_ranks_equal_serial(tmp_path):
    assert_mpi_equals_serial(tmp_path, _scene("amg"), rtol=1e-7)


def test_a_nonzero_pep_target_on_the_amg_path_fails_at_once_naming_the_remedy():
    """About σ ≠ 0 the PEP's P(σ) = K + σG + σ²M is not symmetric and the AMG path's CG does not apply
    (GMRES + GAMG reached no 1e-10 in 20 000 iterations on the paper's solid): the moving speed fails with
    an EigenSolveError naming the remedy, before any inner solve, not after minutes of iterations."""
    from rotblade.solvers.options import command_line_options
    with command_line_options(["-pep_target", "10"]):
        study = run_study(_scene("amg"))
    speeds = study.runs[0].speeds
    assert speeds[0].modes and not speeds[0].error          # Ω = 0: no Coriolis, the EPS
    assert 'use linear_solver = "direct"' in speeds[1].error and "not symmetric" in speeds[1].error
