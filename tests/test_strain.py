"""The equilibrium's strain (Model.max_strain: the largest |principal Green–Lagrange strain| over the
blade, models/strain.py) of every model family against the rotating bar, at rest, on the coned blade,
under MPI; and the run's warning beyond the strain where the models' material laws part."""
import json

import numpy as np
import pytest

from conftest import run_cli
from rotblade.examples import OMEGA0, paper_model, paper_scene, run_study, write_toml
from rotblade.hard_cases import rotating_bar_root_strain
from rotblade.limits import LARGE_STRAIN, strain_warnings

L, RHO, E = 8.178698, 2699.23, 7.27777e10          # the paper's blade (Table 1)
SOLID = {"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [40, 4, 1]}
PLATE = {"name": "plate", "type": "plate", "degree": 2, "resolution": [40, 4]}
GEBT = {"name": "gebt", "type": "gebt", "resolution": 8, "degree": 3}
ANCF = [{"name": t, "type": t, "resolution": 10} for t in
        ("ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr", "ancf_plate")]

#: |max_strain / bar − 1| at 5 ω0, ν = 0: 3 × the measured (docs/results/strain.md): the solid and the
#: plate +1.8e-4 at 40 elements (the root's corners, where the clamp holds the section's own stretch
#: in the width; the plate's 80x8 +1.3e-4, half as wide +1.1e-4 / +4.5e-5), the beams −5e-7
BAR_TOLERANCE = {"solid3d": 5.5e-4, "plate": 5.5e-4, "gebt": 1.5e-6, "ancf_continuum": 1.5e-6,
                 "ancf_elastic_line": 1.5e-6, "ancf_elastic_line_hr": 1.5e-6, "ancf_plate": 1.5e-6}


@pytest.fixture(scope="module")
def straight():
    return run_study(paper_scene(effects={"poisson": False}, rotation={"speed_fractions": [0.0, 5.0]},
                                 output={"modes": 2}, model=[SOLID, PLATE, GEBT] + ANCF))


@pytest.mark.parametrize("name", list(BAR_TOLERANCE))
def test_straight_blade_strain_is_the_rotating_bars_root_strain(straight, name):
    """ν = 0, straight blade along a radius: the St Venant–Kirchhoff rotating bar's root strain
    ε + ε²/2 = 0.022560 at 5 ω0 (rotblade.hard_cases.rotating_bar_root_strain; the linear bar's
    ρΩ²L²/2E is 0.022641)."""
    (run,) = [r for r in straight.runs if r.name == name]
    rest, fast = run.speeds
    assert rest.max_strain == 0.0                     # Ω = 0: the undeformed blade, exactly
    bar = rotating_bar_root_strain(L, RHO, E, 5.0 * OMEGA0)
    assert fast.max_strain == pytest.approx(bar, rel=BAR_TOLERANCE[name])


def _coned(models, fraction=1.0, beta=5.0):
    b = np.radians(beta)
    st = run_study(paper_scene(effects={"poisson": False}, rotation={"speed_fractions": [fraction]}, output={"modes": 2},
                               blade={"span_direction": [float(np.cos(b)), 0.0, float(np.sin(b))]}, model=models))
    assert not st.failures
    return {r.name: r.speeds[0].max_strain for r in st.runs}


def test_coned_blade_strain_has_the_bending():
    """Coned 5°, ω0: the blade bends back towards the plane of rotation in a layer √(EI/T) ≈ 0.3 m
    at the root, and the bending strain adds to the axial one: GEBT's max_strain (8 elements) is 7.8
    times the bar's 0.000905, converged (64 elements) 6.0 times; the solid's and the plate's 5.2 times
    at 40 elements (docs/results/strain.md, and the slow test below)."""
    eps = _coned([GEBT])
    assert eps["gebt"] > 5.0 * rotating_bar_root_strain(L, RHO, E, OMEGA0)


@pytest.mark.slow
def test_coned_blade_strain_of_the_solid_plate_and_gebt_agree():
    """Coned 5°, ω0: the solid and the plate agree (40 elements: measured −2.6e-5); refined, the plate
    (160x8: 0.005392, still rising as the root's bending layer is resolved: 0.004689, 0.005181 at
    40x4, 80x4) and GEBT (64 elements: 0.005453) agree to the measured −1.1e-2; tolerances 3 × those
    (docs/results/strain.md).  Both are 6 times the bar's axial strain."""
    eps = _coned([SOLID, PLATE, dict(PLATE, name="fine", resolution=[160, 8]), dict(GEBT, resolution=64)])
    assert eps["solid3d"] == pytest.approx(eps["plate"], rel=8e-5)
    assert eps["fine"] == pytest.approx(eps["gebt"], rel=3.4e-2)
    assert eps["fine"] > 5.0 * rotating_bar_root_strain(L, RHO, E, OMEGA0)


@pytest.mark.parametrize("fraction, warned", [(15.0, False), (17.5, True)])
def test_warning_beyond_the_large_strain_only(fraction, warned):
    """GEBT at 15 ω0 (max_strain 0.199) is inside the range where GEBT and the solid agree to 0.5 %,
    at 17.5 ω0 (0.270) outside (LARGE_STRAIN, measured in bench/high_speed.py)."""
    st = run_study(paper_scene(effects={"poisson": False}, rotation={"speed_fractions": [fraction]},
                               output={"modes": 2}, model=[GEBT]))
    (s,) = st.runs[0].speeds
    assert (s.max_strain > LARGE_STRAIN) == warned
    lines = strain_warnings(st.runs)
    assert len(lines) == int(warned)
    if warned:
        assert lines[0].startswith("[gebt] at Ω = 472.85 rad/s") and f"{s.max_strain:.3f}" in lines[0]
        assert "0.5 %" in lines[0] and "−0.56 % at 0.270" in lines[0]


def test_the_run_warns_once_per_model_and_results_json_records_the_strains(tmp_path):
    raw = paper_scene(model=[GEBT], effects={"poisson": False}, rotation={"speed_fractions": [0.0, 1.0, 18.0, 20.0]},
                      output={"modes": 3})
    r = run_cli(["run", str(write_toml(tmp_path / "s.toml", raw)), "--out", str(tmp_path / "o"), "--quiet"])
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stderr.splitlines() if l.startswith("rotblade: warning:")]
    assert len(lines) == 1 and "[gebt] at Ω = 486.36, 540.4 rad/s" in lines[0], r.stderr
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["warnings"] == [lines[0][len("rotblade: warning: "):]]
    eps = [s["max_strain"] for s in doc["models"][0]["speeds"]]
    assert eps[0] == 0.0
    assert eps[1] == pytest.approx(rotating_bar_root_strain(L, RHO, E, OMEGA0), rel=1.5e-6)
    assert LARGE_STRAIN < eps[2] < eps[3]


@pytest.mark.mpi
def test_solid_strain_under_two_ranks_equals_serial(tmp_path):
    """mpirun -n 2: the max over ranks is the serial max (to the equilibrium's tolerance)."""
    raw = write_toml(tmp_path / "s.toml", paper_scene(
        effects={"poisson": False}, rotation={"speed_fractions": [0.0, 5.0]}, output={"modes": 2},
        model=[dict(SOLID, resolution=[20, 2, 1]), dict(PLATE, resolution=[20, 2])]))
    eps = {}
    for n in (1, 2):
        r = run_cli(["run", str(raw), "--out", str(tmp_path / f"o{n}"), "--quiet"], mpi=n)
        assert r.returncode == 0, r.stderr
        doc = json.loads((tmp_path / f"o{n}" / "results.json").read_text())
        assert doc["mpi_size"] == n
        eps[n] = [s["max_strain"] for m in doc["models"] for s in m["speeds"]]
    assert eps[1][0] == eps[2][0] == 0.0
    np.testing.assert_allclose(eps[2], eps[1], rtol=1e-10)


def test_compat_evaluate_gives_points_by_row_major_components():
    """compat.evaluate's layout (cells, points, components), components row-major: what
    FiniteElementModel.max_strain reshapes into 3 × 3 tensors, on dolfinx 0.5 and 0.9 alike."""
    import ufl
    from mpi4py import MPI
    from rotblade import compat
    from rotblade.models.strain import reference_cell_points
    mesh = compat.box_mesh(MPI.COMM_SELF, [(0.0, 0.0, 0.0), (1.0, 2.0, 3.0)], (1, 1, 1))
    X = ufl.SpatialCoordinate(mesh)
    points = reference_cell_points(3)
    e = ufl.as_tensor([[X[i] + 10 * j for j in range(3)] for i in range(3)])     # e_ij = X_i + 10 j
    v = compat.evaluate(compat.expression(e, points), mesh, compat.owned_cells(mesh))
    assert v.shape == (1, 9, 9)
    x = points * np.array([1.0, 2.0, 3.0])                                        # the cell's own points
    np.testing.assert_allclose(v[0].reshape(9, 3, 3), x[:, :, None] + 10 * np.arange(3)[None, None, :],
                               atol=1e-12)


def test_largest_principal_of_fibre_strains_in_closed_form():
    """Tensors with only a first row and column (the beams' fibre strains) take the closed form
    (|a| + √(a² + 4(b² + c²)))/2: equal to the symmetric eigen solve's to 1e-15 relative, either sign of a."""
    from rotblade.models.strain import largest_principal
    rng = np.random.default_rng(5)
    for scale in (1e-8, 1e-3, 0.3):
        E = np.zeros((50, 3, 3))
        E[:, 0, :] = scale * rng.standard_normal((50, 3))
        E[:, :, 0] = E[:, 0, :]
        full = float(np.max(np.abs(np.linalg.eigvalsh(E))))
        assert abs(largest_principal(E) - full) <= 1e-15 * full
        E[7, 1, 2] = E[7, 2, 1] = 1e-30 * scale           # a full tensor: the eigen solve
        assert abs(largest_principal(E) - float(np.max(np.abs(np.linalg.eigvalsh(E))))) <= 1e-15 * full


def test_gebt_strain_compiled_or_not():
    """GEBT's max_strain at a random state: from the compiled sectional strains and from the numpy ones,
    the same to 1e-13."""
    from rotblade.models.beams import compiled
    assert compiled.library() is not None, compiled.reason()
    m = paper_model("gebt", resolution=4, degree=3)
    rng = np.random.default_rng(2)
    m.x.setArray(1e-3 * rng.standard_normal(m.ndofs))
    fast = m.max_strain()
    m.compiled = False
    slow = m.max_strain()
    assert fast > 0 and abs(fast - slow) <= 1e-13 * slow
