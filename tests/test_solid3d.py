"""The 3D continuum reference against the paper, analytic limits and its own invariants.

Reference values: Maqueda, Bauchau & Shabana (2007), Tables 2-4, geometrically exact
beam (GEBT) column, which neglects the Poisson effect (the cross-section is rigid),
so the solid is compared with ν = 0.
"""
import numpy as np
import pytest

from rotblade.models.beams import paper

from rotblade.examples import OMEGA0, flap_lag, paper_scene, run_study

FRACTIONS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
# Tables 2, 3, 4: GEBT column [rad/s]
# the GEBT columns of Tables 2, 3, 4 of Maqueda, Bauchau & Shabana (2007)
GEBT_FLAP1, GEBT_FLAP2, GEBT_LAG1 = (paper.column(t, "gebt") for t in ("table2", "table3", "table4"))


@pytest.fixture(scope="module")
def paper_nu0():
    study = run_study(paper_scene(effects={"poisson": False},
                                  rotation={"speed_fractions": FRACTIONS}))
    assert not study.failures
    return study


def test_paper_tables_2_to_4_gebt_column_nu0(paper_nu0):
    """First flap, second flap, first lag within 0.5 % of the GEBT column at all 11 speeds."""
    speeds = paper_nu0.runs[0].speeds
    for s, f1, f2, l1 in zip(speeds, GEBT_FLAP1, GEBT_FLAP2, GEBT_LAG1):
        computed = flap_lag(s.modes)
        for c, ref, what in zip(computed, (f1, f2, l1), ("flap 1", "flap 2", "lag 1")):
            assert abs(c / ref - 1) < 5e-3, f"{what} at Ω = {s.omega:.4g}: {c:.4f} vs GEBT {ref}"


def test_every_mode_carries_small_backward_error_and_no_real_part(paper_nu0):
    for s in paper_nu0.runs[0].speeds:
        assert len(s.modes) == 6
        for m in s.modes:
            assert m.backward_error < 1e-9
            assert not m.flagged and abs(m.real_part) < 1e-8 * m.frequency_rad_s


def test_solver_type_follows_speed(paper_nu0):
    """Ω = 0: EPS and no equilibrium solve; Ω > 0 with Coriolis: PEP after a Newton solve."""
    speeds = paper_nu0.runs[0].speeds
    assert speeds[0].solver["type"] == "EPS" and speeds[0].equilibrium is None
    for s in speeds[1:]:
        assert s.solver["type"] == "PEP" and s.equilibrium["converged"]


def test_centrifugal_stiffening_trend(paper_nu0):
    """Flap 1 grows ~10× from 0 to ω0 and tends to the spinning-string limit ω/Ω → 1 from above."""
    s = paper_nu0.runs[0].speeds
    f0, fw = flap_lag(s[0].modes)[0], flap_lag(s[-1].modes)[0]
    assert 9 < fw / f0 < 11
    assert 1.0 < fw / OMEGA0 < 1.05


# Ω → 0 with Coriolis on, and the spin about the span (ω1 ± Ω): tests/test_hard.py cases 1 and 8,
# which check the solid alongside the beams.


def _solid(raw, **options):
    from mpi4py import MPI
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import parse
    sc = parse(raw)
    opts = dict(sc.models[0].options, **options)
    return sc, Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, comm=MPI.COMM_WORLD, **opts)


def test_equilibrium_matches_rotating_bar():
    """ν = 0, zero hub: u(x) = ρΩ²/(2E)(xL² − x³/3), σ_xx(L/2) = ρΩ²(L² − x²)/2 (analytic rotating bar)."""
    from rotblade.hard_cases import linear_rotating_bar
    r = linear_rotating_bar()
    res = r["equilibrium"]
    assert res.converged and res.residual_norm <= 1e-9 * res.load_norm
    # measured 6.0e-4: the linear bar leaves out the geometric nonlinearity (root strain 9e-4 at ω0)
    assert r["u_error"] < 1.8e-3
    # measured 1.6e-4 (the same linearisation, and the Q2 stress fit)
    assert abs(r["sigma"] / r["sigma_exact"] - 1) < 5e-4


def test_no_coriolis_builds_no_gyroscopic_term_and_uses_eps():
    """Effects without Coriolis: no gyroscopic form compiled or assembled, EPS used.  The same
    frequencies as the quadratic problem (PEP) of the full scene with its G replaced by a zero
    matrix: Coriolis enters neither the equilibrium nor K and M, and (K + λ·0 + λ²M)φ = 0 is the
    generalized problem Kφ = ω²Mφ."""
    from rotblade.solvers.equilibrium import EquilibriumSolver
    from rotblade.solvers.eigen import solve_modes
    ops, freqs = {}, {}
    for label, raw in (("eps", paper_scene(effects={"coriolis": False})), ("full", paper_scene())):
        sc, m = _solid(raw)
        EquilibriumSolver(m).solve(OMEGA0)
        ops[label] = K, G, M = m.operators(OMEGA0)
        if label == "eps":
            assert G is None
            assert "gyroscopic" not in m.compiled and "gyroscopic" not in m.assembled
            ms = solve_modes(K, M, G, nmodes=6, stiffness_quadratic=m.stiffness_quadratic)
            assert ms.solver == "EPS"
        else:
            assert G.norm() > 0.0                     # the full scene does have Coriolis (323 here)
            G0 = G.duplicate()
            G0.zeroEntries()
            assert G0.norm() == 0.0
            ms = solve_modes(K, M, G0, nmodes=6, stiffness_quadratic=m.stiffness_quadratic)
            assert ms.solver == "PEP"
        freqs[label] = [mo.frequency_rad_s for mo in ms.modes]
    for (A, B) in ((ops["full"][0], ops["eps"][0]), (ops["full"][2], ops["eps"][2])):
        D = A.copy()
        D.axpy(-1.0, B)
        # the same equilibrium, K and M: M equal, K measured 0 on Debian 12 (either LAPACK), and on
        # Debian 13 5.3e-17·‖K‖ apart on the reference BLAS, 5.8e-15·‖K‖ on its OpenBLAS (the two scenes'
        # residual kernels are generated separately, so the two Newton solves, each through MUMPS,
        # reach the equilibrium along round-off-different paths); the bound is 3× the largest
        assert D.norm() <= 2e-14 * A.norm()
    # both solves refined as the models' own (stiffness_quadratic: vᵀKv as an energy integral, free of
    # the cancellation that amplifies K's round-off by ‖K‖/(ω²‖M‖) ~ 1e7 on this thin blade; without it
    # the two differed by 3.6e-10 to 4.0e-9, once above this bound in a Debian 13 suite run): measured
    # 2.5e-12 (Debian 12) and 3.7e-12 (Debian 13).  The bound is the two equilibria's own agreement,
    # each converged only to ‖R‖ ≤ 1e-9‖R(0)‖ (solvers/equilibrium.py), times 3
    np.testing.assert_allclose(freqs["full"], freqs["eps"], rtol=3e-9)


def test_omega_zero_tangent_has_no_rotating_terms():
    """At Ω = 0 the full scene's tangent is the elastic stiffness: that of a scene without spin
    softening and Coriolis, whereas at ω0 (undeformed) it differs from it by exactly the spin
    softening −Ω²M on the two components normal to the axis z; no gyroscopic operator is built.
    (That the study solves no equilibrium at Ω = 0 and uses EPS is test_solver_type_follows_speed.)"""
    _, m = _solid(paper_scene(rotation={"speed_fractions": [0.0]}))
    _, plain = _solid(paper_scene(rotation={"speed_fractions": [0.0]},
                                  effects={"coriolis": False, "spin_softening": False}))
    K_plain = plain.operators(0.0)[0]

    def distance(K):
        D = K.copy()
        D.axpy(-1.0, K_plain)
        return D.norm()                               # Frobenius

    K0, G0, M = m.operators(0.0)
    assert G0 is None and "gyroscopic" not in m.compiled
    at_rest = distance(K0)
    spinning = distance(m.operators(OMEGA0)[0])
    # ρ(Ω×w)·(Ω×δu) = Ω²ρ(w_x δu_x + w_y δu_y): ‖Ω² M_xy‖_F = Ω² √(2/3) ‖M‖_F; measured 2.9e-11
    # (dolfinx 0.5.2) and 6.0e-9 (0.9.0): rounding of the two assemblies
    assert spinning == pytest.approx(OMEGA0 ** 2 * np.sqrt(2 / 3) * M.norm(), rel=2e-8)
    # measured 0 exactly; a rotating term left at Ω = 0 would be of the order of `spinning`, and the
    # bound leaves room only for a different summation order of another form compiler
    assert at_rest <= 1e-12 * spinning
