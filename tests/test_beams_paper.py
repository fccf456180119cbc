"""rotblade.models.beams against the published Tables 2–5 of Maqueda, Bauchau & Shabana (2007).

Targets (cell by cell, 0.5 %): GEBT all of Tables 2–4; ANCF continuum and elastic-line
beams Tables 2–4; ANCF plate Tables 2–3 (flap).  A cell the paper's own column shows to be a
misprint (the keys of paper.MISPRINTS) is not compared with its printed value but with the
smooth progression of its printed neighbours; the remaining deviations (HR column, plate lag,
Table 5 ν = 0) are explained in docs/notes/beams-tables.md and checked here for the
property the explanation rests on.  Analytic references: the Euler–Bernoulli cantilever
(frequencies and Southwell coefficients), computed below.
"""
import functools

import numpy as np
import pytest

from rotblade.models.beams import paper
from rotblade.models.spec import Effects
from rotblade.examples import paper_model
from rotblade.study import equilibrate, modes_at, pick_families
from rotblade.tables import compute_cells

TARGETS = {  # model: tables whose column must agree within 0.5 %
    "gebt": ("table2", "table3", "table4"),
    "ancf_continuum": ("table2", "table3", "table4"),
    "ancf_elastic_line": ("table2", "table3", "table4"),
    "ancf_plate": ("table2", "table3"),
}
BETA = (1.87510407, 4.69409113)    # cantilever roots of cos β cosh β = −1, modes 1 and 2


def euler_bernoulli(k, depth):
    """ω_k = β_k² √(EI/(ρAL⁴)) of the paper's blade (Table 1) bending across `depth`, I/A = depth²/12."""
    b = paper.BLADE
    return BETA[k] ** 2 * np.sqrt(b["youngs_modulus"] * depth ** 2 / 12 / (b["density"] * b["length"] ** 4))


def southwell(k):
    """Southwell coefficient s = d(ω²)/d(Ω²) at Ω → 0 of the uniform Euler–Bernoulli cantilever, zero
    hub, bending out of the plane of rotation: the Rayleigh quotient ∫(1 − ξ²)/2 φ'² dξ / ∫φ² dξ of its
    mode φ_k (first-order perturbation by the centrifugal tension T = ρAΩ²(L² − x²)/2; exact as
    Ω → 0): 1.19334 and 6.47822.  In the plane of rotation the spin softening takes Ω²: s − 1."""
    x, w = np.polynomial.legendre.leggauss(64)
    x, w, b = (x + 1) / 2, w / 2, BETA[k]
    sigma = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    phi = np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))
    dphi = b * (np.sinh(b * x) + np.sin(b * x) - sigma * (np.cosh(b * x) - np.cos(b * x)))
    return float(np.sum(w * (1 - x ** 2) / 2 * dphi ** 2) / np.sum(w * phi ** 2))


COLUMN_NAME = {"gebt": "GEBT", "ancf_continuum": "ANCF continuum",
               "ancf_elastic_line": "ANCF elastic line", "ancf_elastic_line_hr": "ANCF elastic line + HR",
               "ancf_plate": "ANCF plate"}


@functools.lru_cache(maxsize=None)
def cells():
    """{(table, speed_fraction, model): computed} for Tables 2–4, and Table 5 rows."""
    out = {}
    for t, mode, f, model, c, p, d in compute_cells():
        out[(t, mode if t == "table5" else f, model)] = c
    return out


def target_cells():
    for model, tables in TARGETS.items():
        for t in tables:
            for f in paper.SPEED_FRACTIONS:
                if (t, f, model) in paper.MISPRINTS:
                    yield pytest.param(t, f, model, marks=pytest.mark.skip(
                        reason="printed value is a misprint: test_table3_continuum_0p9_is_a_misprint "
                               "compares the cell with its column's printed neighbours"))
                else:
                    yield t, f, model


@pytest.mark.parametrize("table,fraction,model", list(target_cells()))
def test_paper_cell_within_half_percent(table, fraction, model):
    computed = cells()[(table, fraction, model)]
    printed = paper.paper_value(table, fraction, model)
    # e.g. "Table 2, GEBT column, 0.3 ω0": the published value
    assert computed == pytest.approx(printed, rel=5e-3), \
        f"{table.replace('table', 'Table ')}, {COLUMN_NAME[model]} column, {fraction} ω0"


def test_table3_continuum_0p9_is_a_misprint():
    # Table 3, ANCF continuum column prints 65.51 at 0.9 ω0.  It breaks its column's smooth
    # progression (ω² vs Ω²) by −1.5 %; every other interior cell of the column fits to 0.3 %.
    printed = paper.column("table3", "ancf_continuum")
    dev = paper.leave_one_out_deviation(printed)
    k = paper.SPEED_FRACTIONS.index(0.9)
    assert dev[k] < -0.01
    assert max(abs(d) for i, d in enumerate(dev[:8]) if i != k) < 3e-3
    # the computed column is smooth everywhere: measured 6.1e-5
    computed = [cells()[("table3", f, "ancf_continuum")] for f in paper.SPEED_FRACTIONS]
    assert max(abs(d) for d in paper.leave_one_out_deviation(computed)) < 2e-4
    # the paper's own progression at 0.9 ω0, the cubic in Ω² through its printed 0.6, 0.7, 0.8 and
    # 1.0 ω0 cells: 64.516 (the printed 65.51 with one digit changed would be 64.51).  Measured
    # 5.4e-5; the 2-decimal rounding of those four cells alone moves this reference by 9e-5 (1 σ).
    from_neighbours = printed[k] * (1 + dev[k])
    assert computed[k] == pytest.approx(from_neighbours, rel=1.6e-4)


def test_hr_column_row_zero_is_the_stated_model():
    # Table 2/4, HR column at 0.0 ω0 (2.64, 25.22): the HR model with the root constraints (63)
    # gives them; its rows 0.1–1.0 do not continue from row 0.0 (leave-one-out deviation of row
    # 0.0 > 4 % in Table 4, the rest of the column smooth to 0.1 %) — docs/notes/beams-tables.md §3.
    assert cells()[("table2", 0.0, "ancf_elastic_line_hr")] == pytest.approx(2.64, rel=5e-3)
    assert cells()[("table4", 0.0, "ancf_elastic_line_hr")] == pytest.approx(25.22, rel=5e-3)
    lag = paper.column("table4", "ancf_elastic_line_hr")
    assert paper.leave_one_out_deviation(lag)[0] > 0.04
    assert max(abs(d) for d in paper.leave_one_out_deviation(lag[1:], paper.SPEED_FRACTIONS[1:])) < 1e-3


def test_hr_rows_above_zero_match_a_lag_clamped_root():
    # Table 4, HR column, 0.1–1.0 ω0: reproduced within 0.6 % when r_x|y, r_x|z are clamped at the
    # root as well (with (63) alone the lag stays ~1 rad/s lower, like the elastic-line column)
    model = paper_model("ancf_elastic_line_hr", root_constraints="clamped")
    for f in (0.1, 0.5, 1.0):
        lag = pick_families(modes_at(model, f * paper.OMEGA0))["lag1"].frequency_rad_s
        assert lag == pytest.approx(paper.paper_value("table4", f, "ancf_elastic_line_hr"), rel=6e-3)


def test_hr_and_elastic_line_share_the_centrifugal_stiffening():
    # HR changes only the transverse-shear energy, and the centrifugal equilibrium has no
    # transverse shear; so ω²_HR − ω²_EL hardly changes with speed (computed lag: −4.96 at 0.0,
    # −4.97 at 0.1, −5.70 rad²/s² at 1.0 ω0), whereas in the paper's Table 4 it jumps from −6.1
    # (0.0) to +47.0 rad²/s² (0.1 ω0).
    el, hr = paper_model("ancf_elastic_line"), paper_model("ancf_elastic_line_hr")
    diff = []
    for f in (0.0, 0.1, 1.0):
        lag = [pick_families(modes_at(m, f * paper.OMEGA0))["lag1"].frequency_rad_s
               for m in (hr, el)]
        diff.append(lag[0] ** 2 - lag[1] ** 2)
    p_hr, p_el = paper.column("table4", "ancf_elastic_line_hr"), paper.column("table4", "ancf_elastic_line")
    paper_jump = (p_hr[1] ** 2 - p_el[1] ** 2) - (p_hr[0] ** 2 - p_el[0] ** 2)
    assert paper_jump > 50.0
    assert max(abs(d - diff[0]) for d in diff) < 1.0
    equilibrate(el, paper.OMEGA0)
    Ue = el._element_changes(el.q)
    eps = el.terms[0].strains(Ue)[1]
    assert np.abs(eps[..., 4:6]).max() <= 1e-12 * np.abs(eps[..., 0]).max()   # γ_xy = γ_xz = 0


def test_plate_lag_stiffening_matches_the_beams():
    # Table 4: the lag's centrifugal gain ω²(ω0) − ω²(0) is 131 rad²/s² for GEBT (paper), and
    # the plate shares the beams' mass and tension; computed plate 130 (GEBT 127), whereas the
    # paper's plate column gains 228 — the paper's plate lag at speed is inconsistent with its
    # own beam columns (docs/notes/beams-tables.md §4)
    gain = {}
    for name in ("gebt", "ancf_plate"):
        lag = [cells()[("table4", f, name)] for f in (0.0, 1.0)]
        gain[name] = lag[1] ** 2 - lag[0] ** 2
    assert gain["ancf_plate"] == pytest.approx(gain["gebt"], rel=0.05)
    p = paper.column("table4", "gebt")
    assert p[-1] ** 2 - p[0] ** 2 == pytest.approx(gain["gebt"], rel=0.05)
    pp = paper.column("table4", "ancf_plate")
    assert pp[-1] ** 2 - pp[0] ** 2 > 1.6 * gain["ancf_plate"]


def test_table5_poisson_columns():
    # Table 5, GEBT and "ANCF continuum, ν = 0.3" columns: within 0.5 %
    for mode, (g, c3, _) in paper.TABLE5.items():
        assert cells()[("table5", mode, "gebt")] == pytest.approx(g, rel=5e-3)
        assert cells()[("table5", mode, "ancf_continuum")] == pytest.approx(c3, rel=5e-3)
    # "ν = 0.0" column, lag (26.45): within 0.5 %
    assert cells()[("table5", "lag1", "ancf_continuum_nu0")] == pytest.approx(26.45, rel=5e-3)


def test_table5_nu0_flap_is_not_the_model_at_rest():
    # Table 5, ν = 0 column: flap1 2.76 is 4.5 % above the Euler–Bernoulli limit 2.6417, yet the
    # ν = 0 continuum element with 10 elements is only 0.19 % above it (measured; it converges to
    # it).  The column's pattern — flap1 much raised, flap2 a little, lag not at all — is the
    # signature of a small rotation (docs/notes/beams-tables.md §5); the model's response to one is the
    # analytic one: its Southwell coefficients are those of the Euler–Bernoulli cantilever.
    m = paper_model("ancf_continuum", effects=Effects(poisson=False))
    rest = pick_families(modes_at(m, 0.0))
    eb = euler_bernoulli(0, paper.BLADE["thickness"])
    assert rest["flap1"].frequency_rad_s == pytest.approx(eb, rel=3e-3)     # measured 1.9e-3
    assert 2.76 / eb - 1 > 0.04
    # Ω = 0.01 ω0, rotation parameter 0.36, where the next term of ω²(Ω²) changes s by 1.3e-4 (Ritz).
    # Measured (s/s_EB − 1): flap1 +1.6e-3, flap2 +5.1e-3, lag1 −6.0e-4; tolerances 3x
    omega = 0.01 * paper.OMEGA0
    spun = pick_families(modes_at(m, omega))
    for mode, s_eb, tol in (("flap1", southwell(0), 4.8e-3), ("flap2", southwell(1), 1.5e-2),
                            ("lag1", southwell(0) - 1, 1.8e-3)):
        s = (spun[mode].frequency_rad_s ** 2 - rest[mode].frequency_rad_s ** 2) / omega ** 2
        assert s == pytest.approx(s_eb, rel=tol), mode


def test_gebt_at_rest_is_the_euler_bernoulli_cantilever():
    # GEBT at Ω = 0 against β_k²√(EI/(ρAL⁴)) (flap: I = wh³/12, lag: I = hw³/12): 2.64167, 16.5551,
    # 26.4167 rad/s.  Measured (GEBT − EB)/EB: flap1 −1.3e-5, flap2 −5.9e-5, lag1 −1.32e-3 (shear
    # and rotary inertia, which GEBT has and Euler–Bernoulli has not); tolerances 3x
    b = paper.BLADE
    for table, k, depth, tol in (("table2", 0, b["thickness"], 4e-5), ("table3", 1, b["thickness"], 1.8e-4),
                                 ("table4", 0, b["width"], 4e-3)):
        assert cells()[(table, 0.0, "gebt")] == pytest.approx(euler_bernoulli(k, depth), rel=tol), table


def test_gebt_lag_column_with_the_svk_fibre_law():
    # Table 4, GEBT column, 0.1 … 1.0 ω0: within 0.05 % (measured ≤ 0.025 %).  Bauchau's linear
    # sectional law drifts with Ω² to −0.12 % at ω0: its centrifugal stiffening lacks the fibre law's
    # (3/2) E Γ₁ I κ² (docs/physics.md, "GEBT and the solid under prestress").
    for f in paper.SPEED_FRACTIONS[1:]:
        assert cells()[("table4", f, "gebt")] == pytest.approx(paper.paper_value("table4", f, "gebt"), rel=5e-4), f
    linear = pick_families(modes_at(paper_model("gebt", sectional_law="linear"), paper.OMEGA0))["lag1"]
    assert linear.frequency_rad_s / 28.72 - 1 < -1e-3                  # measured −1.16e-3
    # at rest there is no prestress and the laws agree: the printed 26.34 is 0.18 % below the
    # converged solid (26.3876, docs/results/solid3d_paper.csv), GEBT 26.3875 with either law
    rest = pick_families(modes_at(paper_model("gebt", sectional_law="linear"), 0.0))["lag1"]
    assert rest.frequency_rad_s == pytest.approx(cells()[("table4", 0.0, "gebt")], rel=1e-12)


#: the round-off floor of a cell: the previous implementation itself, with only the order of its
#: quadrature points permuted (the same sums in another order), moved the lowest frequencies at rest
#: by up to 4.6e-9 (ancf_plate), 2.2e-10 (ancf_elastic_line), 2e-11 (…_hr), 9e-11 (ancf_continuum):
#: the thin blade's K is ~1e11 × its first flap eigenvalue times M (solvers/eigen.rayleigh_refine), so
#: 1e-10 cannot be asked of these columns from any reformulation; 5 × the floor is.  GEBT's cells hold
#: 1e-10 on the reference LAPACK (measured 3.1e-11), but on OpenBLAS (scripts/install.sh) its cells at
#: Ω ≤ 0.1 ω0 move by 4.5e-10 (and ancf_continuum_nu0's by 2.8e-10): the dense eigensolve's own
#: round-off, another library's order of the same sums; 3 × that is GEBT's floor
ROUND_OFF_FLOOR = {"ancf_plate": 2.5e-8, "ancf_elastic_line": 1.1e-9, "ancf_elastic_line_hr": 1.1e-9,
                   "ancf_continuum": 1.1e-9, "ancf_continuum_nu0": 1.1e-9, "gebt": 1.4e-9}


def test_tables_unchanged():
    # Regression oracle, not a physics reference: docs/results/tables.csv holds every cell of
    # `rotblade tables` as written by the implementation before the closed-form ANCF operators
    # (issue 13, "results unchanged: all frequencies as before to 1e-10 relative"), to each cell's
    # round-off floor (ROUND_OFF_FLOOR, on either LAPACK); the physics references are
    # the paper's values, compared above.
    import csv
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "docs" / "results" / "tables.csv"
    stored = {(r["table"], r["mode"] if r["table"] == "table5" else float(r["speed_fraction"]), r["model"]):
              float(r["computed_rad_s"]) for r in csv.DictReader(path.open())}
    now = cells()
    assert set(now) == set(stored)
    bad = {k: abs(now[k] - v) / abs(v) for k, v in stored.items()
           if not abs(now[k] - v) <= ROUND_OFF_FLOOR[k[2]] * abs(v)}
    assert not bad, f"cells changed beyond their round-off floor: {bad}"
