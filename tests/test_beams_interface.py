"""rotblade.models.beams: the model interface, its invariants and the meaning of Effects.

Every number asserted here says where it comes from: the paper (Maqueda, Bauchau &
Shabana 2007, "the paper"), an identity of the formulation, or an invariance.
"""
import numpy as np
import scipy.linalg
import pytest

from rotblade.models.beams import MODELS
from rotblade.models.spec import Effects
from rotblade.solvers.dense import solve_quadratic
from rotblade.models.beams.paper import BLADE, OMEGA0
from rotblade.examples import paper_model
from rotblade.study import equilibrate, modes_at, pick_families

NAMES = tuple(MODELS)
SMALL = dict(length=2.0, width=0.2, thickness=0.05, density=2699.23,
             youngs_modulus=7.27777e10, poisson_ratio=0.3)


def small_model(name, **kw):
    kw.setdefault("resolution", 2 if name == "ancf_plate" else 3)
    if name == "gebt":
        kw.setdefault("degree", 2)
    return MODELS[name](**SMALL, **kw)


def lowest(model, omega, n=6):
    return np.array([m.frequency_rad_s for m in modes_at(model, omega, n)])


def test_dof_counts():
    # paper Sec. 6: "the total number of degrees of freedom of the system is 126 and 252
    # for the beam and plate models" (10 elements); GEBT "has 72 degrees of freedom"
    for name in ("ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr"):
        assert paper_model(name).ndofs == 126
    assert paper_model("ancf_plate").ndofs == 252
    assert paper_model("gebt").ndofs == 72                     # 12 free nodes x 6
    assert paper_model("gebt", resolution=6, degree=2).ndofs == 72


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("spin_softening", [True, False])
def test_tangent_is_derivative_of_residual(name, spin_softening):
    # central differences at a random state, general axis and axis point: error O(h²)
    model = small_model(name, omega_axis=(1.0, 2.0, 3.0), axis_point=(-0.5, 0.1, 0.2),
                        effects=Effects(spin_softening=spin_softening))
    rng = np.random.default_rng(7)
    q = 0.05 * rng.standard_normal(model.ndofs)         # finite rotations ~0.05–0.15 rad in GEBT
    d = rng.standard_normal(model.ndofs)
    omega, h = 30.0, 1e-6
    Kd = model.tangent(q, omega) @ d
    fd = (model.residual(q + h * d, omega) - model.residual(q - h * d, omega)) / (2 * h)
    assert np.linalg.norm(fd - Kd) <= 1e-7 * np.linalg.norm(Kd)
    K = model.tangent(q, omega)
    assert np.allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())   # Hessian of a potential


@pytest.mark.parametrize("name", ["ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr",
                                  "ancf_plate"])
def test_elastic_residual_is_gradient_of_strain_energy(name):
    # (34)/(40): Q_e = −∂W/∂e; at ω = 0 the residual is ∂W/∂q_i
    model = small_model(name)
    rng = np.random.default_rng(3)
    q, d, h = 0.01 * rng.standard_normal(model.ndofs), rng.standard_normal(model.ndofs), 1e-6
    dW = (model.strain_energy(q + h * d) - model.strain_energy(q - h * d)) / (2 * h)
    assert dW == pytest.approx(model.residual(q, 0.0) @ d, rel=1e-6)


@pytest.mark.parametrize("name", NAMES)
def test_gyroscopic_skew_and_mass_spd(name):
    model = paper_model(name, resolution=4 if name != "gebt" else 2)
    equilibrate(model, OMEGA0)
    K, G, M = model.operators(OMEGA0)
    assert np.abs(G + G.T).max() == 0.0 or np.abs(G + G.T).max() <= 1e-14 * np.abs(G).max()
    assert np.allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0.0                      # M positive definite
    assert np.allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())


@pytest.mark.parametrize("name", NAMES)
def test_no_coriolis_means_no_G(name):
    model = paper_model(name, resolution=2, effects=Effects(coriolis=False))
    equilibrate(model, OMEGA0)
    assert model.operators(OMEGA0)[1] is None
    model = paper_model(name, resolution=2)
    assert model.operators(0.0)[1] is None                        # ω = 0: no G either
    assert model.operators(OMEGA0)[1] is not None


@pytest.mark.parametrize("name", NAMES)
def test_no_newton_at_rest_and_without_stiffening(name):
    model = paper_model(name, resolution=2)
    calls = []
    original = model.residual
    model.residual = lambda q, omega: calls.append(omega) or original(q, omega)
    assert equilibrate(model, 0.0) is None and calls == []        # ω = 0: no Newton at all
    assert np.array_equal(model.q, model.reference_state())
    model = paper_model(name, resolution=2, effects=Effects(equilibrium="none"))
    model.residual = lambda q, omega: calls.append(omega) or original(q, omega)
    assert equilibrate(model, OMEGA0) is None and calls == []
    assert np.array_equal(model.q, model.reference_state())
    model = paper_model(name, resolution=2, effects=Effects(equilibrium="linear_prestress"))
    eq = equilibrate(model, OMEGA0)
    assert eq.method == "linear" and eq.iterations == 1           # one linear solve


def test_without_prestress_the_flap_stays_at_its_rest_value():
    # spin softening acts in the plane of rotation only (P = Ω̃ᵀΩ̃ = ω² diag(1,1,0) for Ω ∥ z),
    # so without the prestress the flap frequency stays at its ω = 0 value (Table 2, row 0.0)
    model = paper_model("gebt", effects=Effects(equilibrium="none"))
    f0 = pick_families(modes_at(model, 0.0))["flap1"].frequency_rad_s
    fr = [m for m in modes_at(model, OMEGA0) if m.label == "flap"][0].frequency_rad_s
    assert fr == pytest.approx(f0, rel=2e-3)
    assert f0 == pytest.approx(2.64, rel=5e-3)                      # Table 2, GEBT column, 0.0 ω0


@pytest.mark.parametrize("name", ["gebt", "ancf_continuum", "ancf_plate"])
def test_spin_softening_lowers_lag_by_omega_squared(name):
    # first-order perturbation: dropping ½∫ρ|Ω×u|² adds Ω² M_P to K, so the in-plane lag mode
    # gains Δω² = Ω² φᴴM_Pφ/φᴴMφ ≈ Ω² (its kinetic energy lies in the plane of rotation)
    on = paper_model(name, effects=Effects(coriolis=False))
    off = paper_model(name, effects=Effects(coriolis=False, spin_softening=False))
    lag = [pick_families(modes_at(m, OMEGA0))["lag1"].frequency_rad_s for m in (on, off)]
    assert (lag[1] ** 2 - lag[0] ** 2) / OMEGA0 ** 2 == pytest.approx(1.0, abs=5e-3)


@pytest.mark.parametrize("name", NAMES)
def test_poisson_false_is_nu_zero(name):
    a = lowest(paper_model(name, resolution=3, poisson_ratio=0.0), 0.5 * OMEGA0)
    b = lowest(paper_model(name, resolution=3, effects=Effects(poisson=False)), 0.5 * OMEGA0)
    assert np.allclose(a, b, rtol=1e-12, atol=0)


@pytest.mark.parametrize("name", NAMES)
def test_reversing_the_spin_gives_the_same_frequencies(name):
    # Ω → −Ω: centrifugal terms are even in Ω, G is odd; the spectrum of K + λG + λ²M is unchanged
    a = lowest(paper_model(name, resolution=3, omega_axis=(0.0, 0.0, 1.0)), 0.7 * OMEGA0)
    b = lowest(paper_model(name, resolution=3, omega_axis=(0.0, 0.0, -1.0)), 0.7 * OMEGA0)
    assert np.allclose(a, b, rtol=1e-9, atol=0)


@pytest.mark.parametrize("name", NAMES)
def test_units_invariance_mm_tonne_s(name):
    # the same blade in mm, tonne, s: ρ [t/mm³] = 1e-12 ρ [kg/m³], E [MPa] = 1e-6 E [Pa];
    # frequencies in rad/s must agree (nothing in the models assumes a unit scale)
    n = 3
    si = paper_model(name, resolution=n)
    mm = paper_model(name, resolution=n, length=1e3 * BLADE["length"], width=1e3 * BLADE["width"],
                     thickness=1e3 * BLADE["thickness"], density=1e-12 * BLADE["density"],
                     youngs_modulus=1e-6 * BLADE["youngs_modulus"],
                     **({"axis_point": (0.0, -1e3 * BLADE["width"] / 2, 0.0)}
                        if name == "ancf_plate" else {}))
    for omega in (0.0, 0.7 * OMEGA0):
        assert np.allclose(lowest(si, omega), lowest(mm, omega), rtol=1e-8, atol=0)


@pytest.mark.parametrize("name", NAMES)
def test_energy_shares_sum_to_at_most_one(name):
    model = paper_model(name, resolution=4 if name != "gebt" else 2)
    for mode in modes_at(model, 0.6 * OMEGA0, 6):
        s = sum(mode.energy_shares.values())
        assert 0.0 < s <= 1.0 + 1e-12
        assert mode.label in ("flap", "lag", "torsion", "axial")
    fams = [m.label for m in modes_at(model, 0.0, 3)]
    # at rest, ordered: flap1 (2.64), flap2 (16.55), lag1 (26.34) — Table 5, GEBT column
    assert fams == ["flap", "flap", "lag"]


def test_shift_invert_equals_dense():
    # the fast path of the tables is the same linearisation, solved for the lowest pairs only
    model = paper_model("ancf_continuum", resolution=5)
    equilibrate(model, OMEGA0)
    K, G, M = model.operators(OMEGA0)
    dense = solve_quadratic(K, G, M, 6)
    fast = solve_quadratic(K, G, M, 6, method="shift_invert")
    assert np.allclose(dense.frequencies, fast.frequencies, rtol=1e-10, atol=0)
    assert dense.backward_errors.max() < 1e-14          # QZ: backward stable
    # ARPACK stops at tol = 1e-14 relative to the Ritz values of (A − σB)⁻¹B; mapped back
    # to the quadratic problem that is a backward error of order 1e-13
    assert fast.backward_errors.max() < 1e-12
    undamped = solve_quadratic(K, None, M, 6)
    sym = np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    assert np.allclose(undamped.frequencies, np.sort(sym)[:6], rtol=1e-9)


def test_lowest_symmetric_pairs_are_scipys():
    """Without Coriolis the dense path calls LAPACK's ?sygvx straight (solvers.dense._largest_reversed): the
    driver scipy.linalg.eigh uses for a subset, with the same arguments, so the same numbers to the last
    bit; an indefinite K (a divergent state) is handed back (None) to the general solve."""
    from rotblade.solvers.dense import _largest_reversed
    model = paper_model("gebt", resolution=2)
    equilibrate(model, OMEGA0)
    K, _, M = model.operators(OMEGA0)
    n = K.shape[0]
    w2, X = _largest_reversed(K, M, 6)
    mu, Y = scipy.linalg.eigh(M, K, subset_by_index=[n - 6, n - 1])
    assert np.array_equal(w2, 1.0 / mu) and np.array_equal(X, Y)
    assert _largest_reversed(K - 2.0 * w2[-1] * M, M, 6) is None   # ω² shifted past the lowest: K indefinite


# measured |ω_gyroscopic/ω_QZ − 1| at ω0 (the round-off of the two solves times each pencil's
# eigenvalue condition, largest for the plate's ‖K‖/‖M‖; ARPACK's shift-invert against the QZ: 1.6e-12,
# 2.7e-12, 5.8e-12, 4.0e-12, 3.4e-12): the larger of the reference LAPACK's and OpenBLAS's (scripts/
# install.sh; gebt 5.7e-14 and 7.2e-13, …_hr 4.2e-13 and 3.8e-12, the others within 10 % of each
# other), bounds ≈ 3× these
GYRO_VS_QZ = {"gebt": (7.2e-13, 2.2e-12), "ancf_continuum": (3.1e-13, 1e-12), "ancf_plate": (2.1e-11, 6.5e-11),
              "ancf_elastic_line": (3.2e-12, 1e-11), "ancf_elastic_line_hr": (3.8e-12, 1.2e-11)}


@pytest.mark.parametrize("name", sorted(GYRO_VS_QZ))
def test_gyroscopic_hermitian_form_equals_qz(name):
    """The structured solve (K, M > 0, G skew → Hermitian iT, solvers/dense.py) against the full QZ of
    the companion linearisation, at ω0 on the paper blade: the same six pairs, each backward stable
    (measured ≤ 5.2e-17, QZ ≤ 1.5e-16), the same shapes."""
    model = paper_model(name, resolution=4 if name != "gebt" else 2)
    equilibrate(model, OMEGA0)
    K, G, M = model.operators(OMEGA0)
    qz = solve_quadratic(K, G, M, 6)
    gy = solve_quadratic(K, G, M, 6, method="gyroscopic")
    np.testing.assert_allclose(gy.frequencies, qz.frequencies, rtol=GYRO_VS_QZ[name][1], atol=0)
    np.testing.assert_allclose(gy.eigenvalues.real, 0.0, atol=0)   # stable: purely imaginary λ
    assert gy.backward_errors.max() < 2e-16
    # the same mode shapes: |cos| of the angle between φ's of the two solves (simple modes)
    cos = np.abs(np.sum(np.conj(gy.vectors) * qz.vectors, axis=0))
    np.testing.assert_allclose(cos, 1.0, atol=1e-9)


def test_skew_route_equals_the_hermitian_solve():
    """Ward & Gray's route of the structured solve (?gehrd to skew-tridiagonal, the bidiagonal's singular
    values, solvers/dense.skew_pairs) against LAPACK's Hermitian ?heevr of iT itself, on the skew T of GEBT
    at ω0 (paper blade, 2 × p3): the six largest θ = 1/ω to 1e-14 of θ₁ = ‖T‖ (measured 1.2e-15), each
    vector an eigenvector of iT to 5e-15 ‖T‖ (measured 6.9e-16) and the six orthonormal to 1e-14
    (measured 1.3e-15)."""
    from rotblade.solvers import dense
    model = paper_model("gebt", resolution=2)
    equilibrate(model, OMEGA0)
    K, G, M = (np.asarray(A) for A in model.operators(OMEGA0))
    D = dense.equilibration(K, M)
    _, T = dense.skew_form(*(D[:, None] * A * D[None, :] for A in (K, G, M)))
    theta, Z = dense.skew_pairs(T, 6)
    exact = scipy.linalg.eigh(1j * T, eigvals_only=True, driver="evr")[::-1][:6]
    np.testing.assert_allclose(theta, exact, rtol=0, atol=1e-14 * exact[0])
    assert np.linalg.norm(1j * T @ Z - Z * theta, axis=0).max() <= 5e-15 * exact[0]
    np.testing.assert_allclose(Z.conj().T @ Z, np.eye(6), atol=1e-14)


@pytest.mark.parametrize("nmodes", [1, 2, 3])
def test_gyroscopic_cluster_of_equal_frequencies(nmodes):
    """Double frequencies (K = diag(1, 1, 4, 4, 9, 9, 16, 16), M = 1, a weak Coriolis coupling inside each
    pair: ω = 1 ± ε, 2 ± ε, …), asked for a number of modes that cuts a pair in two (2) or not (1, 3):
    the structured solve's transformations are orthogonal throughout, so every answer is exact to 2e-15
    (measured 2.2e-16) with a backward error below 1e-16 (measured 7.1e-18)."""
    eps = 1e-9
    K = np.diag([1.0, 1.0, 4.0, 4.0, 9.0, 9.0, 16.0, 16.0])
    G = np.zeros((8, 8))
    for i in range(0, 8, 2):
        G[i, i + 1], G[i + 1, i] = -2 * eps, 2 * eps          # (K + λG + λ²)φ = 0: λ = i(√k ± ε) to O(ε²)
    sol = solve_quadratic(K, G, np.eye(8), nmodes, method="gyroscopic")
    exact = np.sort(np.concatenate([np.sqrt(np.diag(K))[::2] + d for d in (-eps, eps)]))[:nmodes]
    np.testing.assert_allclose(sol.frequencies, exact, rtol=2e-15, atol=0)
    assert sol.backward_errors.max() < 1e-16


def test_more_modes_than_the_gyroscopic_pencil_has_is_an_error_not_a_crash():
    """The rotating-frame oscillator (2 DOFs, 2 pairs) asked for 3 modes: the structured solve delivers its 2
    and solve_modes says it delivered 2 of 3 (an EigenSolveError, which a study records for the speed)."""
    from rotblade.solvers.eigen import EigenSolveError, solve_modes
    k, Om = 9.0, 0.5
    K = (k - Om ** 2) * np.eye(2)
    G = 2 * Om * np.array([[0.0, -1.0], [1.0, 0.0]])
    sol = solve_quadratic(K, G, np.eye(2), 3, method="gyroscopic")
    np.testing.assert_allclose(sol.frequencies, [3.0 - Om, 3.0 + Om], rtol=1e-15)
    with pytest.raises(EigenSolveError, match="delivered 2 of 3"):
        solve_modes(K, np.eye(2), G, nmodes=3)


def test_gyroscopic_form_refuses_an_unstable_state():
    """K indefinite (the rotating-frame oscillator past Ω² = k: a divergence) or G not skew: the
    structured solve says so and the study's dense path falls back to the general QZ."""
    from rotblade.solvers.dense import NotGyroscopic
    from rotblade.solvers.eigen import solve_modes
    k, Om = 1.0, 1.5                                    # k − Ω² < 0
    K = (k - Om ** 2) * np.eye(2)
    G = 2 * Om * np.array([[0.0, -1.0], [1.0, 0.0]])
    with pytest.raises(NotGyroscopic):
        solve_quadratic(K, G, np.eye(2), 1, method="gyroscopic")
    with pytest.raises(NotGyroscopic):
        solve_quadratic(np.eye(2), np.ones((2, 2)), np.eye(2), 1, method="gyroscopic")
    # exact: λ = i(√k ± Ω) still, Ω > √k gives frequencies Ω − 1 = 0.5 and Ω + 1 = 2.5
    ms = solve_modes(K, np.eye(2), G, nmodes=2)
    assert ms.options["method"] == "dense"
    np.testing.assert_allclose([m.frequency_rad_s for m in ms.modes], [Om - 1, Om + 1], rtol=1e-14)


def test_quadratic_solver_on_a_gyroscopic_pair():
    # 2-DOF rotating-frame oscillator: ẍ − 2Ωẏ + (k − Ω²)x = 0, ÿ + 2Ωẋ + (k − Ω²)y = 0
    # has frequencies √k ± Ω exactly (shaft in rotating coordinates)
    k, Om = 9.0, 0.5
    K = (k - Om ** 2) * np.eye(2)
    G = 2 * Om * np.array([[0.0, -1.0], [1.0, 0.0]])
    sol = solve_quadratic(K, G, np.eye(2))
    assert np.allclose(sol.frequencies, [3.0 - Om, 3.0 + Om], rtol=1e-14)
    assert sol.backward_errors.max() < 1e-15


def test_gebt_svk_fibre_excess_is_the_section_integral():
    # the closed form against a 4 x 4 Gauss rule over the rectangle (exact: the integrand has degree
    # ≤ 4 in y and z) of ½E(E₁₁² − e²), E₁₁ = e + ½e² + ½s², at random sectional strains
    model = small_model("gebt")
    rng = np.random.default_rng(11)
    x, wq = np.polynomial.legendre.leggauss(4)
    ys, wy = x * model.width / 2, wq * model.width / 2
    zs, wz = x * model.thickness / 2, wq * model.thickness / 2
    y, z = np.meshgrid(ys, zs, indexing="ij")
    w = np.outer(wy, wz)
    for _ in range(5):
        g1, g2, g3, k1, k2, k3 = s = rng.standard_normal(6) * [1e-2, 1e-2, 1e-2, 1.0, 1.0, 1.0]
        e = g1 + k2 * z - k3 * y
        E11 = e + 0.5 * e * e + 0.5 * ((g2 - k1 * z) ** 2 + (g3 + k1 * y) ** 2)
        quad = np.sum(w * 0.5 * model.youngs_modulus * (E11 ** 2 - e ** 2))
        assert model.svk_fibre_excess(list(s)) == pytest.approx(quad, rel=1e-12)
    # and it is of third order: no change of the energy's Hessian at the undeformed state
    a, b = small_model("gebt"), small_model("gebt", sectional_law="linear")
    assert np.allclose(a.tangent(a.reference_state(), 0.0), b.tangent(b.reference_state(), 0.0), rtol=1e-13, atol=0)
