"""Hard cases stay numerically stable: each converges to its reference or stops with a clear error.

The computations are in rotblade/hard_cases.py (bench/hard_cases.py writes them as the table of
docs/hard-cases.md).  Marked `hard`; the ones marked `slow` as well run outside the default test command
(`./do.sh test -m slow`), the others form the representative default subset.
"""
import csv
import json

import numpy as np
import pytest

from rotblade import hard_cases as hc
from conftest import assert_mpi_equals_serial, run_cli
from rotblade.examples import OMEGA0, paper_scene, run_study, write_toml

pytestmark = pytest.mark.hard
ANCF80 = [dict(m, resolution=80) for m in hc.BEAMS[1:]]


def _by_model(rows):
    out = {}
    for r in rows:
        out.setdefault(r["model"], []).append(r)
    return out


# s = Δω²/Ω² at 1e-3 against 2e-3 ω0, largest relative difference over the 6 modes, measured on an Intel
# Xeon: solid3d 8.9e-6, gebt 4.9e-5, ancf_continuum 1.9e-5, ancf_elastic_line 6.7e-5, ancf_elastic_line_hr
# 1.3e-5, ancf_plate 2.8e-3; on an AMD EPYC (OpenBLAS's other kernels): 3.8e-6, 5.2e-5, 2.4e-5, 2.7e-4,
# 1.3e-4, 1.9e-4.  Rounding: Δω² at 1e-3 ω0 is ~1e-8 of ω² for the upper modes, so ε-level differences in
# the eigenvalues show ~1e5 times larger here; noise would be O(1).  Tolerance 2e-4 (gebt's largest ×3.8),
# the elastic lines 6e-4 (×2.2), the plate 8.5e-3 (×3)
SOUTHWELL_RTOL = {"ancf_plate": 8.5e-3, "ancf_elastic_line": 6e-4, "ancf_elastic_line_hr": 6e-4}


@pytest.mark.parametrize("models", [pytest.param([hc.SOLID, hc.BEAMS[0], hc.BEAMS[2]], id="default"),
                                    pytest.param(hc.ALL, id="all", marks=pytest.mark.slow)])
def test_1_omega_to_zero_with_coriolis(models):
    """Ω ∈ {1e-8, 1e-6}·ω0 give the Ω = 0 frequencies to 1e-8; 1e-3 ω0 follows the Ω² law; no stall.

    The physical change at 1e-6 ω0 is ½sΩ²/ω² ≈ 6e-11 for flap 1; a Coriolis term wrongly linear in Ω
    would move a frequency by ~Ω/ω ≈ 1e-5 there.  Measured error (1e-8 and 1e-6 ω0): solid3d 6.2e-11,
    gebt 9.1e-11, ancf_continuum 8.0e-11, ancf_elastic_line 2.5e-10, ancf_elastic_line_hr 1.4e-10,
    ancf_plate 1.6e-9: the physical change and eigen-solver rounding; the bound is 6x the largest."""
    for r in hc.omega_to_zero(models):
        assert r["iterations"] <= 5, r
        assert r["labels_equal"], r
        if r["small"]:
            assert r["error"] < 1e-8, r
        else:
            np.testing.assert_allclose(r["southwell"], r["southwell_2x"], rtol=SOUTHWELL_RTOL.get(r["model"], 2e-4),
                                       err_msg=str(r["model"]))



@pytest.mark.parametrize("models", [pytest.param([hc.SOLID, hc.BEAMS[0]], id="default"),
                                    pytest.param(ANCF80, id="ancf", marks=pytest.mark.slow)])
def test_2_high_speed_reaches_the_spinning_cable(models):
    """Paper blade up to 5 ω0 (root strain 2.3 %): ω_k/Ω within 2 % of √(k(2k−1)) for k = 1, 2 at 5 ω0,
    moving monotonically toward it (Ω = 1 … 5 ω0)."""
    for r in hc.spinning_cable(models):
        assert max(r["errors"][:2]) < 0.02, r
        for k in range(2):
            series = [abs(x[k] / np.sqrt((k + 1) * (2 * k + 1)) - 1) for x in r["ratios"]]
            assert all(b < a for a, b in zip(series, series[1:])), (r["model"], k, series)


@pytest.mark.parametrize("models", [pytest.param([dict(hc.SOLID, resolution=[80, 4, 1]), hc.BEAMS[0]], id="default"),
                                    pytest.param(ANCF80, id="ancf", marks=pytest.mark.slow)])
def test_2_thin_blade_flap_frequencies_are_the_cable_limit(models):
    """A blade 20 times thinner at ω0 (rotation parameter ≈ 700): first three flap within 0.5 %."""
    for r in hc.spinning_cable(models, fractions=(1.0,), thin=20):
        assert len(r["errors"]) == 3 and max(r["errors"]) < 5e-3, r


def test_2_axial_stretch_is_the_nonlinear_rotating_bar():
    """Tip displacement at 5 ω0, ν = 0, against the St Venant–Kirchhoff bar solved as a BVP (0.1 %)."""
    (r,) = hc.axial_stretch(5.0)
    assert r["strain_root"] > 0.02 and r["error"] < 1e-3, r


@pytest.mark.slow
def test_3_thin_blades_scale_as_h_or_refuse():
    """h/L from 4e-3 to 1e-4 at rest (ν = 0): flap 1 ∝ h within 0.5 % for the beams; the 3D solid at
    Q3 does so while double precision can resolve it and refuses thinner blades with a clear error."""
    rows = hc.thin([dict(hc.SOLID, degree=3), hc.BEAMS[0], hc.BEAMS[2],
                    {"name": "plate", "type": "plate", "degree": 2, "resolution": [80, 4]}])
    for model, rs in _by_model(rows).items():
        for r in rs:
            if r["failed"]:
                assert model == "solid3d" and "ill-conditioned" in r["result"], r     # refused, loudly
            else:
                assert r["error"] < 5e-3, r


def test_3_solid_locks_at_low_degree_and_higher_degree_is_the_remedy():
    """h/L = 1e-3 (the paper's blade four times thinner), ν = 0: trilinear Q1 hexahedra lock in shear
    (flap 1 does not scale with h at all: off by a factor ≈ 4); Q2 on the same 40 x 4 x 1 mesh is the
    remedy and keeps the Euler–Bernoulli scaling to 1e-4."""
    rows = hc.thin([dict(hc.SOLID, degree=1, name="solid3d_q1"), hc.SOLID], factors=(1, 4))
    errs = {r["model"]: r["error"] for r in rows if r["case"].startswith("3: h/L = 1.0e-03")}
    assert errs["solid3d"] < 1e-4, rows
    assert errs["solid3d_q1"] > 1.0, rows


@pytest.mark.slow
def test_4_nearly_incompressible_solid_stays_accurate():
    """ν = 0.45 and 0.49, no solver failure; against GEBT with the same E and ν: Q3 40 x 4 x 1 within
    1.5 % (docs/hard-cases.md: Q2 40 x 4 x 1 is 1.5 % / 2.6 % high at 0.45 / 0.49 — volumetric stiffening
    of Q2 on top of the clamp's real Poisson effect, 0.3 % at ν = 0.3 — so use Q3 for ν ≥ 0.45)."""
    for r in hc.incompressible():
        if r["model"] == "solid3d_q3":
            assert r["error"] < 0.015, r


# (ω_flap² − ω_lag²)/Ω² − 1 without Coriolis, measured: solid3d 1.6e-4, gebt 1.7e-4, ancf_elastic_line
# 1.9e-3 (its 10 elements' root, models/beams/TABLES_NOTES.md §2); tolerances 3x
PLAIN_GAP_TOL = {"solid3d": 5e-4, "gebt": 5e-4, "ancf_elastic_line": 5.6e-3}
# Coriolis increment of (ω_flap² − ω_lag²)/Ω² relative to GEBT's (1.18e-3), measured: solid3d +4.8e-3,
# ancf_elastic_line −2.4e-2; tolerances 3x
CORIOLIS_GAP_TOL = {"solid3d": 1.5e-2, "ancf_elastic_line": 7.5e-2}


def test_5_degenerate_pair_labels_tracking_and_coriolis_split():
    """Square section: flap = lag at rest, clean labels, branches kept.  Tilted axis at ω0, split of the
    pair.  Without Coriolis the only term that tells flap from lag is the spin softening ρ|Ω×u|²: the
    tension is the same for both, and at this rotation parameter (Ω√(ρAL⁴/EI) ≈ 11) the centrifugal
    load bends the blade into the plane of rotation (the tip moves 87 % of the way), so the lag (in
    that plane) loses Ω² and the flap nothing: ω_flap² − ω_lag² = Ω² (a blade that kept the 5° tilt
    would give Ω² cos² 5° = 0.9924 Ω²).  Coriolis couples lag with the axial motion and flap with lag;
    a gyroscopic coupling pushes the frequencies apart, so the gap grows, by the same amount in every
    model: each model's increment is compared with the geometrically exact beam's."""
    rows = {r["model"]: r for r in hc.square_section()}
    assert sorted(rows) == sorted(PLAIN_GAP_TOL)
    increment = {m: r["gap2_coriolis"] - r["gap2_plain"] for m, r in rows.items()}
    assert increment["gebt"] > 0, rows["gebt"]
    for model, r in rows.items():
        # measured 4.7e-15 (reference LAPACK: exact by symmetry) and 4.1e-11 (OpenBLAS, scripts/install.sh)
        assert r["error"] < 1.2e-10, r
        assert r["labels"] == {"flap", "lag"} and min(r["shares"]) > 0.99, r
        assert r["kept"], r
        assert abs(r["gap2_plain"] - 1) < PLAIN_GAP_TOL[model], r
        if model != "gebt":
            assert abs(increment[model] / increment["gebt"] - 1) < CORIOLIS_GAP_TOL[model], (model, increment)


@pytest.mark.parametrize("models", [pytest.param([hc.SOLID, hc.BEAMS[0], hc.BEAMS[4]], id="default"),
                                    pytest.param(hc.ALL, id="all", marks=pytest.mark.slow)])
def test_6_units_and_scale(models):
    for r in hc.units_and_scale(models):
        assert r["error"] < 1e-8, r


@pytest.mark.parametrize("models", [pytest.param(hc.BEAMS, id="beams"),
                                    pytest.param(hc.ALL, id="all", marks=pytest.mark.slow)])
def test_7_frame(models):
    for r in hc.frame(models):
        assert r["error"] < 1e-8, r


def test_8_spin_about_the_span_gives_omega1_plus_minus_Omega():
    """Square slender cantilever spinning about its span at Ω = 0.1, 0.2, 0.3 ω1: in the rotating frame
    the first bending pair sits at ω1 − Ω and ω1 + Ω (isotropic section; the spin softening of the
    bending displacement cancels the Ω² of (ω ± Ω)²)."""
    for r in hc.own_axis():
        # measured 6.6e-5 in all three models (solid3d, gebt, ancf_elastic_line) alike: physics that
        # ω1 ± Ω leaves out (of the order of the section's (r/L)² = 3.3e-5), not discretisation
        assert r["error"] < 2e-4, r


def test_10_solver_options_that_cannot_work(tmp_path):
    """Shift-and-invert with an unpreconditioned GMRES: a clear error naming the solver and its reason,
    non-zero exit, results.json marked failed and no rows for the failed speed."""
    scene = write_toml(tmp_path / "s.toml", paper_scene(rotation={"speed_fractions": [1.0]},
                                                         model=[hc.SOLID], output={"modes": 3}))
    r = run_cli(["run", str(scene), "--out", str(tmp_path / "o"), "--quiet", "-st_ksp_type", "gmres",
                 "-st_pc_type", "none"])
    assert r.returncode == 1
    assert "SLEPc PEP" in r.stderr and "KSP gmres" in r.stderr and "DIVERGED_ITS" in r.stderr
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["status"] == "failed"
    assert len(list(csv.reader(open(tmp_path / "o" / "frequencies.csv")))) == 1     # header only


@pytest.mark.mpi
@pytest.mark.parametrize("case", ["omega0-and-5omega0", "square-section"])
def test_9_mpi_two_ranks_equal_serial_for_the_solid_and_the_plate(tmp_path, case):
    """Cases 1, 2 and 5 under mpirun -n 2: the serial frequencies and labels to 1e-8."""
    models = [hc.SOLID, {"name": "plate", "type": "plate", "degree": 2, "resolution": [40, 4]}]
    if case == "square-section":
        side = float(np.sqrt(hc.PAPER["blade"]["width"] * hc.PAPER["blade"]["thickness"]))
        raw = paper_scene(blade={"width": side, "thickness": side}, rotation={"speed_fractions": [0.0, 0.5]},
                          model=[dict(hc.SOLID, resolution=[40, 2, 2]), models[1]], output={"modes": 4})
    else:
        raw = paper_scene(rotation={"speed_fractions": [0.0, 1e-6, 5.0]}, model=models, output={"modes": 4})
    assert_mpi_equals_serial(tmp_path, raw)


def _coned(beta_deg, models, fractions):
    import numpy as np
    b = np.radians(beta_deg)
    return run_study(paper_scene(blade={"span_direction": [float(np.cos(b)), 0.0, float(np.sin(b))]},
                                 model=models, effects={"poisson": False},
                                 rotation={"speed_fractions": list(fractions)}, output={"modes": 4}))


@pytest.mark.parametrize("beta", [2.5, 5.0, 10.0])
def test_12_coned_blade_converges_in_bounded_newton_iterations(beta):
    """Precone β: the blade bends back towards the plane of rotation (a large-rotation equilibrium,
    tip 0.685 m at 5°, ω0).  GEBT and the plate converge at every speed up to 5 ω0 — from rest with
    the continuation in Ω², then from the predicted previous equilibrium — in at most 100 Newton
    iterations at the first speed and 15 at each later one (measured: first speed 37 / 40 / 68 for
    GEBT and 59 / 63 / 75 for the plate at 2.5° / 5° / 10°, later ones ≤ 7).  Up to 5° they agree on
    flap 1 (ω0, 2 ω0, 5 ω0) within 0.2 % (measured ≤ 0.15 %, the largest at 5 ω0 where the strain is
    1.7 %); at 10° the plate's flap 1 at ω0 is 0.46 % below GEBT's — the root's bending boundary
    layer √(EI/T) is then as short as the blade is wide, beyond a beam (docs/hard-cases.md)."""
    from rotblade.study import pick_families
    models = [{"name": "gebt", "type": "gebt", "resolution": 8, "degree": 3},
              {"name": "plate", "type": "plate", "degree": 2, "resolution": [40, 2]}]
    st = _coned(beta, models, (0.0, 0.5, 1.0, 2.0, 5.0))
    assert not st.failures, [(f.model, f.omega, f.error) for f in st.failures]
    flap = {}
    for run in st.runs:
        its = [s.equilibrium["iterations"] for s in run.speeds[1:]]
        assert its[0] <= 100 and max(its[1:]) <= 15, (run.name, its)
        flap[run.name] = np.array([pick_families(s.modes, wanted=(("flap", 1),))["flap1"].frequency_rad_s
                                   for s in run.speeds[2:]])
    if beta <= 5.0:
        assert np.abs(flap["plate"] / flap["gebt"] - 1).max() < 2e-3, flap


def _coned_deck(tmp_path, axial_factor, rpm, resolution=8):
    """GEBT on the paper blade written as a BModes deck (no shear columns: the shear stand-in) with precone
    2.5° at `rpm`, its EA × `axial_factor`: (model, Ω)."""
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.models import sections as S
    from rotblade.readers import bmodes
    from rotblade.scene import blade_file_scene, parse
    blade, material = paper_scene()["blade"], paper_scene()["material"]
    s = S.RectangularSection(blade["width"], blade["thickness"], material["density"], material["youngs_modulus"],
                             material["poisson_ratio"])
    cols = bmodes.rectangle_columns(s, shear=False)
    cols["axial_stff"] *= axial_factor
    path = tmp_path / f"coned_{axial_factor:g}_{rpm:g}.bmi"
    bmodes.write(path, cols, radius=blade["length"], rot_rpm=rpm, precone=2.5)
    raw = blade_file_scene(path)
    raw["model"] = [{"name": "gebt", "type": "gebt", "resolution": resolution, "degree": 3}]
    scene = parse(raw, path=str(path))
    return registry.build(scene.models[0], scene, MPI.COMM_WORLD), scene.rotation.speeds[-1]


@pytest.mark.parametrize("axial_factor", [1e4, 1e6])
def test_12b_a_stiff_axis_converges_from_rest_without_continuation(tmp_path, axial_factor):
    """EA × 1e4 and × 1e6 (EA L²/EI_edge = 7.1e7, 7.1e9; BModes' NREL 5-MW deck has 3.8e9), coned 2.5°, 8 rpm
    (Ω / ω_flap1 = 0.32; the 5-MW's 12.1 rpm is 0.30): Newton's first step from rest bends the blade without
    the axial retraction that goes with it and raises ‖R‖ some 1e10-fold, and the next step brings it back
    (solvers.equilibrium.EquilibriumSolver._converged).  Measured 6 Newton iterations, no continuation; with
    PETSc's own divergence test (one iteration above 1e4 ‖R₀‖) 223 and 193 iterations in 64 continuation
    steps, the most it allows.  Flap 1 is the real EA's within the two modes' own round-off bounds on ω²
    (solvers.eigen._check_cancellation: 5.3e-6 for the real EA, 7.4e-6 and 1.3e-5 for these): measured
    3.9e-7 (the stretch the real EA allows, ε ≈ ρΩ²L²/2E = 9e-7, is of that size) and 2.2e-6; the
    direct solve and a sweep to the same speed part by 1.4e-7 and 5.8e-7 themselves."""
    from rotblade.study import modes_at, SpeedSolver
    model, omega = _coned_deck(tmp_path, axial_factor, 8.0)
    solver = SpeedSolver(model, 4)
    res = solver.solve(omega, None)
    solver.close()
    assert res.equilibrium["iterations"] <= 8 and not res.equilibrium["continuation_steps"], res.equilibrium
    real, _ = _coned_deck(tmp_path, 1.0, 8.0)
    flap, stiff = modes_at(real, omega, 4)[0], res.modes[0]
    assert abs(stiff.frequency_rad_s / flap.frequency_rad_s - 1) <= flap.condition + stiff.condition, (
        stiff.frequency_rad_s, flap.frequency_rad_s, flap.condition, stiff.condition)


def test_12c_the_continuation_restarts_from_the_last_equilibrium(tmp_path):
    """The paper blade as a deck coned 2.5°, straight from rest to ω0 (Ω / ω_flap1 = 10): Newton from rest
    overshoots and the continuation in Ω² takes over.  A step that failed used to leave its last iterate as
    the next step's start, and Newton wandered off until its residual was NaN (an EquilibriumError after 48
    iterations) or PETSc's LU of the tangent met a zero pivot (a PETSc.Error out of the equilibrium).  Now
    each step starts from the last equilibrium: measured 61 Newton iterations in 13 steps, and the
    frequencies those of the sweep 0.5 ω0 → ω0 within 1.7e-9 (two equilibria within the solver's
    tolerance)."""
    from rotblade.study import modes_at, SpeedSolver
    model, omega = _coned_deck(tmp_path, 1.0, 258.0)
    solver = SpeedSolver(model, 4)
    res = solver.solve(omega, None)
    solver.close()
    assert res.equilibrium["continuation_steps"] and res.equilibrium["iterations"] <= 100, res.equilibrium
    swept, _ = _coned_deck(tmp_path, 1.0, 258.0)
    ref = np.array([m.frequency_rad_s for m in modes_at(swept, [0.5 * omega, omega], 4)[-1]])
    got = np.array([m.frequency_rad_s for m in res.modes])
    assert np.abs(got / ref - 1).max() < 1e-8, (got, ref)


def test_12d_a_singular_tangent_is_a_failed_newton_for_the_continuation(monkeypatch):
    """PETSc's own dense LU (the beams') raises a zero pivot where MUMPS reports a failed factorisation: inside
    the equilibrium both are a Newton that failed, and the continuation in Ω² goes on.  The tangent of the
    first Newton made exactly singular: GEBT on the paper blade still reaches ω0, by continuation (measured 6
    iterations in 5 steps), at the frequencies of the undisturbed solve (measured 1.3e-12)."""
    from rotblade.examples import paper_model
    from rotblade.study import modes_at, SpeedSolver
    model = paper_model("gebt", resolution=4, degree=3)
    ref = np.array([m.frequency_rad_s for m in modes_at(paper_model("gebt", resolution=4, degree=3), OMEGA0, 4)])
    calls, J = [], model.J

    def singular_first(x, A):
        J(x, A)
        calls.append(1)
        if len(calls) == 1:
            A.zeroEntries()
            A.assemble()
    monkeypatch.setattr(model, "J", singular_first)
    solver = SpeedSolver(model, 4)
    res = solver.solve(OMEGA0, None)
    solver.close()
    assert res.equilibrium["continuation_steps"], res.equilibrium
    got = np.array([m.frequency_rad_s for m in res.modes])
    assert np.abs(got / ref - 1).max() < 1e-10, (got, ref)


def test_12e_newton_at_the_round_off_floor_of_its_residual_has_converged():
    """The ANCF plate (20 elements) coned 10°, from rest to 0.1 ω0: the centrifugal load (‖R(0)‖ = 5e-3) is
    small against the internal forces of the bent blade, and the residual stalls at ~1e-11 (2.5e-9 of the
    load, above the 1e-9 test) with Newton steps of 3e-10 of the displacement: round-off.  The step test
    (snes_stol 1e-8: after such a step the quadratic error is ~1e-16) takes it as converged — measured 15
    iterations, no continuation — where with 1e-10 every continuation step stalled so until 64 steps and
    738 iterations gave up.  The frequencies those of the sweep 0.025, 0.05, 0.075, 0.1 ω0 within 3.4e-9
    (two equilibria within the solver's tolerance)."""
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import parse
    from rotblade.study import modes_at, SpeedSolver
    b = np.radians(10.0)

    def model():
        scene = parse(paper_scene(blade={"span_direction": [float(np.cos(b)), 0.0, float(np.sin(b))]},
                                  model=[{"name": "ancf_plate", "type": "ancf_plate", "resolution": 20}],
                                  effects={"poisson": False}, output={"modes": 4}))
        return registry.build(scene.models[0], scene, MPI.COMM_WORLD)
    solver = SpeedSolver(model(), 4)
    res = solver.solve(0.1 * OMEGA0, None)
    solver.close()
    assert res.equilibrium["iterations"] <= 30 and not res.equilibrium["continuation_steps"], res.equilibrium
    ref = np.array([m.frequency_rad_s for m in modes_at(model(), [f * OMEGA0 for f in (0.025, 0.05, 0.075, 0.1)], 4)[-1]])
    got = np.array([m.frequency_rad_s for m in res.modes])
    assert np.abs(got / ref - 1).max() < 1e-8, (got, ref)
