"""models/sections.py: the 6×6 convention, the scalar description and its transformations (analytic),
the BeamDyn rotation, interpolation and validation."""
import numpy as np
from scipy.integrate import trapezoid
import pytest

from rotblade.models import sections as S
from rotblade.models.beams import section as beam_section

PAPER = dict(width=0.33528, thickness=0.033528, density=2699.23, youngs_modulus=7.27777e10, poisson_ratio=0.3)
#: a section of arbitrary, distinct scalars (SI)
SCALARS = dict(mass=350.0, flap_inertia=40.0, edge_inertia=300.0, EI_flap=2.0e9, EI_edge=5.0e9, GJ=3.0e8,
               EA=6.0e9, shear_flap=4.0e8, shear_edge=7.0e8)


def test_rectangle_is_the_beams_rectangular_section():
    # one implementation: the beams' module re-exports it, and rectangle() is its K and M
    assert beam_section.RectangularSection is S.RectangularSection
    assert beam_section.torsion_constant is S.torsion_constant
    s = S.RectangularSection(**PAPER)
    table = S.rectangle(**PAPER)
    assert list(table.eta) == [0.0, 1.0]
    for eta in (0.0, 0.37, 1.0):
        K, M = table.at(eta)
        np.testing.assert_array_equal(K, s.stiffness_matrix())
        np.testing.assert_array_equal(M[:3, :3], s.mass_per_length() * np.eye(3))
        np.testing.assert_array_equal(M[3:, 3:], s.inertia_tensor())
        np.testing.assert_array_equal(M[:3, 3:], 0.0)
    np.testing.assert_allclose(table.second_moments_of_mass(0.5), s.second_moments_of_mass(), rtol=1e-14, atol=1e-18)


def test_from_scalar_of_the_rectangle_is_rectangle():
    s = S.RectangularSection(**PAPER)
    K = s.stiffness_matrix()
    t = S.from_scalar([0.0, 1.0], s.mass_per_length(), s.density * s.I_flap, s.density * s.I_lag, K[4, 4], K[5, 5],
                      K[3, 3], K[0, 0], shear_flap=K[2, 2], shear_edge=K[1, 1])
    assert t.allclose(S.rectangle(**PAPER), rtol=1e-15)


def test_from_scalar_without_twist_or_offsets_fills_the_diagonal_slots():
    K, M = S.scalar_section(**SCALARS)
    c = SCALARS
    np.testing.assert_array_equal(K, np.diag([c["EA"], c["shear_edge"], c["shear_flap"], c["GJ"], c["EI_flap"], c["EI_edge"]]))
    np.testing.assert_array_equal(M, np.diag([350.0] * 3 + [340.0, 40.0, 300.0]))
    # Euler–Bernoulli data: shear-rigid stand-ins SHEAR_RIGID_FACTOR × EA
    K0, _ = S.scalar_section(**{k: v for k, v in SCALARS.items() if not k.startswith("shear")})
    assert K0[1, 1] == K0[2, 2] == S.SHEAR_RIGID_FACTOR * c["EA"]


def test_twist_of_90_degrees_swaps_flap_and_edge():
    K, M = S.scalar_section(**SCALARS, twist=np.pi / 2)
    np.testing.assert_allclose(np.diag(K), [6e9, 4e8, 7e8, 3e8, 5e9, 2e9], rtol=1e-15)
    np.testing.assert_allclose(np.diag(M), [350.0] * 3 + [340.0, 300.0, 40.0], rtol=1e-15)
    off = K - np.diag(np.diag(K))
    assert np.max(np.abs(off)) < 1e-15 * np.max(K)


def test_twist_couples_flap_and_edge_as_a_tensor_rotation():
    # EI about axes turned by θ: EI_yy = EI_f cos²θ + EI_e sin²θ, EI_yz = (EI_f − EI_e) sin θ cos θ
    th = 0.3
    K, M = S.scalar_section(**SCALARS, twist=th)
    c, s = np.cos(th), np.sin(th)
    assert K[4, 4] == pytest.approx(2e9 * c * c + 5e9 * s * s, rel=1e-14)
    assert K[5, 5] == pytest.approx(2e9 * s * s + 5e9 * c * c, rel=1e-14)
    assert K[4, 5] == pytest.approx((2e9 - 5e9) * s * c, rel=1e-14)
    assert K[0, 0] == 6e9 and K[3, 3] == 3e8                    # extension and torsion unaffected
    np.testing.assert_allclose(np.linalg.eigvalsh(K), np.sort(np.diag(S.scalar_section(**SCALARS)[0])), rtol=1e-14)
    assert M[4, 5] == pytest.approx((40.0 - 300.0) * s * c, rel=1e-14)


def test_tension_centre_offset_is_the_parallel_axis_theorem():
    yt, zt = 0.12, -0.05
    K, _ = S.scalar_section(**SCALARS, tension_centre=(yt, zt))
    EA = SCALARS["EA"]
    assert K[0, 4] == pytest.approx(EA * zt, rel=1e-15)             # extension–flap coupling EA·e
    assert K[0, 5] == pytest.approx(-EA * yt, rel=1e-15)            # extension–lag coupling
    assert K[4, 4] == pytest.approx(SCALARS["EI_flap"] + EA * zt ** 2, rel=1e-15)   # EI + EA e²
    assert K[5, 5] == pytest.approx(SCALARS["EI_edge"] + EA * yt ** 2, rel=1e-15)
    assert K[4, 5] == pytest.approx(-EA * yt * zt, rel=1e-15)
    # bending about the tension centre stretches nothing: κ2 = 1 with Γ1 = −z_t gives N1 = 0
    strain = np.array([-zt, 0, 0, 0, 1.0, 0])
    assert (K @ strain)[0] == pytest.approx(0.0, abs=1e-6 * EA * abs(zt))
    assert (K @ strain)[4] == pytest.approx(SCALARS["EI_flap"], rel=1e-14)


def test_shear_centre_offset_couples_shear_and_torsion():
    ys, zs = 0.2, 0.03
    K, _ = S.scalar_section(**SCALARS, shear_centre=(ys, zs))
    ke, kf = SCALARS["shear_edge"], SCALARS["shear_flap"]
    assert K[1, 3] == pytest.approx(-ke * zs, rel=1e-15)
    assert K[2, 3] == pytest.approx(kf * ys, rel=1e-15)
    assert K[3, 3] == pytest.approx(SCALARS["GJ"] + ke * zs ** 2 + kf * ys ** 2, rel=1e-15)
    # twist about the shear centre shears nothing
    strain = np.array([0, zs, -ys, 1.0, 0, 0])        # Γ at the reference line when Γ_s = 0
    np.testing.assert_allclose((K @ strain)[1:3], 0.0, atol=1e-15 * kf)


def test_cg_offset_gives_the_parallel_axis_mass_moments():
    y, z = -0.3, 0.04
    m = SCALARS["mass"]
    _, M = S.scalar_section(**SCALARS, cg=(y, z))
    assert M[3, 3] == pytest.approx(340.0 + m * (y * y + z * z), rel=1e-15)
    assert M[4, 4] == pytest.approx(40.0 + m * z * z, rel=1e-15)
    assert M[5, 5] == pytest.approx(300.0 + m * y * y, rel=1e-15)
    assert M[4, 5] == pytest.approx(-m * y * z, rel=1e-15)
    assert M[0, 4] == pytest.approx(m * z) and M[0, 5] == pytest.approx(-m * y)    # m η̃ᵀ
    t = S.from_scalar([0, 1], **SCALARS, cg=(y, z))
    np.testing.assert_allclose(t.centre_of_mass(0.5), [y, z], rtol=1e-15)


def test_mass_matrix_is_the_kinetic_energy_of_the_section():
    # point masses in the section plane: T = ½ Σ m_k |v + ω × ΔX_k|² = ½ [v; ω]ᵀ M [v; ω]
    rng = np.random.default_rng(3)
    pts = np.column_stack([np.zeros(7), rng.normal(size=7), 0.2 * rng.normal(size=7)])
    mk = rng.uniform(1, 5, 7)
    m = mk.sum()
    cg = (mk @ pts)[1:] / m
    inertia = sum(w * (p @ p * np.eye(3) - np.outer(p, p)) for w, p in zip(mk, pts))
    M = S.mass_matrix(m, cg, inertia)
    for _ in range(5):
        v, w = rng.normal(size=3), rng.normal(size=3)
        T = 0.5 * sum(mm * np.sum((v + np.cross(w, p)) ** 2) for mm, p in zip(mk, pts))
        x = np.concatenate([v, w])
        assert 0.5 * x @ M @ x == pytest.approx(T, rel=1e-13)
    # and the parallel-axis form of the same inertia
    Icg = sum(w * ((p[1:] - cg) @ (p[1:] - cg) * np.eye(3) - np.outer(p - [0, *cg], p - [0, *cg]))
              for w, p in zip(mk, pts))
    np.testing.assert_allclose(S.parallel_axis(m, cg, Icg), inertia, rtol=1e-13, atol=1e-13)


def _random_spd(rng, scale):
    A = rng.normal(size=(6, 6))
    d = np.sqrt(scale)
    return (A @ A.T + 6 * np.eye(6)) * np.outer(d, d)


def test_beamdyn_convention_round_trip_and_slots():
    rng = np.random.default_rng(0)
    K = np.array([_random_spd(rng, np.array([1e9, 1e8, 1e8, 1e7, 1e8, 1e9])) for _ in range(3)])
    M = np.array([_random_spd(rng, np.array([1e2, 1e2, 1e2, 1.0, 1.0, 1.0])) for _ in range(3)])
    t = S.SectionTable([0.0, 0.4, 1.0], K, M)
    back = S.SectionTable.from_beamdyn(*t.to_beamdyn())
    np.testing.assert_array_equal(back.stiffness, t.stiffness)
    np.testing.assert_array_equal(back.mass, t.mass)
    # BeamDyn's uncoupled K (ShrFlp, ShrEdg, EA, EI_Edg, EI_Flp, GJ) and its mass with (X_cm, Y_cm)
    kbd = np.diag([1.0, 2.0, 30.0, 40.0, 50.0, 6.0])
    m, X, Y = 10.0, 0.1, -0.2
    mbd = np.diag([m, m, m, 3.0, 4.0, 7.0])
    mbd[0, 5] = mbd[5, 0] = -m * Y
    mbd[1, 5] = mbd[5, 1] = m * X
    mbd[2, 3] = mbd[3, 2] = m * Y
    mbd[2, 4] = mbd[4, 2] = -m * X
    bd = S.SectionTable.from_beamdyn([0.0, 1.0], kbd, mbd)
    np.testing.assert_array_equal(np.diag(bd.stiffness_at(0.5)), [30.0, 2.0, 1.0, 6.0, 50.0, 40.0])
    np.testing.assert_allclose(bd.centre_of_mass(0.5), [-Y, X])           # y = −y_BD, z = x_BD
    # the inertia about the reference line: flap (i_Flp) about y, edge (i_Edg) about z
    np.testing.assert_array_equal(np.diag(bd.inertia_tensor(0.5)), [7.0, 4.0, 3.0])


def test_beamdyn_axes_are_a_rotation():
    Q = S.BEAMDYN_TO_BLADE
    np.testing.assert_array_equal(Q @ Q.T, np.eye(3))
    assert np.linalg.det(Q) == 1.0


def test_linear_interpolation_and_totals():
    t = S.from_scalar([0.0, 0.25, 1.0], mass=[100.0, 60.0, 20.0], flap_inertia=1.0, edge_inertia=2.0,
                      EI_flap=[4e9, 2e9, 1e8], EI_edge=5e9, GJ=1e8, EA=1e10)
    K, M = t.at(0.125)
    assert M[0, 0] == pytest.approx(80.0) and K[4, 4] == pytest.approx(3e9)
    Ks, _ = t.at([0.0, 0.25, 1.0])
    np.testing.assert_array_equal(Ks, t.stiffness)
    L = 10.0
    assert t.total_mass(L) == pytest.approx(L * (0.25 * 80 + 0.75 * 40))
    # ∫ m s ds for the piecewise-linear m, by fine quadrature
    s = np.linspace(0, 1, 200001)
    m = t.mass_per_length(s)
    assert t.first_mass_moment(L) == pytest.approx(trapezoid(m * s, s) * L * L, rel=1e-9)
    assert t.first_mass_moment(L, about=1.5) == pytest.approx(t.first_mass_moment(L) + 1.5 * t.total_mass(L))


def test_smooth_interpolation_is_monotone_and_interpolates():
    eta = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    t = S.from_scalar(eta, mass=[600.0, 500.0, 300.0, 100.0, 20.0], flap_inertia=1.0, edge_inertia=2.0,
                      EI_flap=[1e10, 6e9, 2e9, 3e8, 1e7], EI_edge=2e10, GJ=1e9, EA=1e10)
    Ks, Ms = t.at(eta, interpolation="smooth")
    np.testing.assert_allclose(Ks, t.stiffness, rtol=1e-14)
    x = np.linspace(0, 1, 501)
    m = t.at(x, interpolation="smooth")[1][:, 0, 0]
    assert np.all(np.diff(m) <= 1e-12) and m.max() <= 600.0 and m.min() >= 20.0
    with pytest.raises(ValueError, match="interpolation"):
        t.at(0.5, interpolation="cubic")
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        t.at(1.5)


@pytest.mark.parametrize("eta,K,M,match", [
    ([0.0, 0.5, 0.5, 1.0], None, None, "strictly increasing"),
    ([0.1, 1.0], None, None, "first η must be 0"),
    ([0.0, 0.9], None, None, "last 1"),
    ([0.0, 1.0], "asym", None, "station 1 .*symmetric"),
    ([0.0, 1.0], "indefinite", None, "positive definite"),
    ([0.0, 1.0], None, "negative", "mass matrix diagonal must be > 0"),
])
def test_invalid_tables_say_which_station_and_why(eta, K, M, match):
    K0, M0 = S.scalar_section(**SCALARS)
    Ks, Ms = np.array([K0] * len(eta)), np.array([M0] * len(eta))
    if K == "asym":
        Ks[0, 0, 3] = 1e6
    if K == "indefinite":
        Ks[1, 0, 4] = Ks[1, 4, 0] = 2.0 * np.sqrt(K0[0, 0] * K0[4, 4])
    if M == "negative":
        Ms[1, 4, 4] = -1.0
    with pytest.raises(ValueError, match=match):
        S.SectionTable(eta, Ks, Ms)


def test_table_is_read_only():
    t = S.rectangle(**PAPER)
    with pytest.raises(ValueError):
        t.stiffness[0, 0, 0] = 1.0


def _gebt_frequencies(K, n=4):
    """Ω = 0 frequencies [rad/s] of the paper's GEBT (linear sectional law) with its C* replaced by K."""
    import scipy.linalg
    from rotblade.models.beams import GEBT
    b = PAPER
    model = GEBT(8.178698, b["width"], b["thickness"], b["density"], b["youngs_modulus"], b["poisson_ratio"],
                 resolution=8, degree=3, sectional_law="linear")
    model.C = K
    q0 = model.reference_state()
    lam = scipy.linalg.eigh(model.tangent(q0, 0.0), model.mass_matrix(q0), eigvals_only=True)
    return np.sqrt(lam[:n])


def test_default_shear_stiffness_leaves_the_frequencies_unchanged():
    # the shear-rigid stand-in SHEAR_RIGID_FACTOR × EA of Euler–Bernoulli data, on the paper's blade
    # (the most slender in flap): 10× softer moves the first six frequencies by < 3e-5 (measured 2.92e-5
    # on both LAPACKs), 10× stiffer by < 1.2e-4, which is the dense solve's conditioning limit (measured
    # 4.3e-6 on the reference LAPACK, 4.1e-5 on OpenBLAS); the blade's own shear
    # (kGA = 0.33 EA) moves lag 1 by 1e-3 ≈ 8 (w/L)², the Timoshenko correction
    s = S.RectangularSection(**PAPER)
    K = s.stiffness_matrix()
    args = (s.mass_per_length(), s.density * s.I_flap, s.density * s.I_lag, K[4, 4], K[5, 5], K[3, 3], K[0, 0])
    rigid = _gebt_frequencies(S.scalar_section(*args)[0], 6)
    for factor, rtol in ((0.1, 3e-5), (10.0, 1.2e-4)):
        k = factor * S.SHEAR_RIGID_FACTOR * K[0, 0]
        np.testing.assert_allclose(_gebt_frequencies(S.scalar_section(*args, shear_flap=k, shear_edge=k)[0], 6),
                                   rigid, rtol=rtol)
    real = _gebt_frequencies(K, 6)
    assert 1e-4 < np.max(np.abs(rigid / real - 1)) < 8 * (s.width / 8.178698) ** 2
