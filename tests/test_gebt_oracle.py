"""GEBT's closed-form operators (the default, `differentiation = "closed"`), their compiled point derivatives
(gebt_points.c, the default where it builds) and their numpy forms, against the jets (jet.py), which
differentiate the same energies written once: residual, tangent, mass, gyroscopic and the linear prestress
K_σ agree to round-off (≤ 1e-12 relative, Frobenius) at random states, on the uniform blade, a tapered and
twisted profile, a SectionTable with the centre of mass and the elastic axes off the reference line and an
oblique axis, a tip body with an offset, each law, Coriolis and spin softening on and off."""
import numpy as np
import pytest

from rotblade.examples import OMEGA0, offset_rectangle_table, paper_model
from rotblade.models.beams import compiled, gebt, jet
from rotblade.models.beams.gebt import GEBT
from rotblade.models.spec import Blade, Effects, Profile, TipMass

TOL = 1e-12


def offset_table_model(**kw):
    """tests/test_gebt_sections.py's section whose reference line is moved by (a, b) from its centroid."""
    l, w, h, rho, e, nu = 2.0, 0.2, 0.05, 2700.0, 7e10, 0.3
    tab = offset_rectangle_table(w, h, rho, e, nu, (0.03, 0.01))
    return GEBT(l, w, h, rho, e, nu, blade=Blade(l, w, h, sections=tab), omega_axis=(0.2, 0.3, 1.0),
                axis_point=(-0.5, 0.1, 0.2), resolution=3, degree=3, **kw)


def profile_model(**kw):
    """A tapered, twisted profile (twist 0 → 30°) with a tip body off its centre."""
    blade = Blade(1.0, 0.4, 0.04, profile=Profile((0.0, 1.0), (0.4, 0.2), (0.04, 0.02), (0.0, 30.0)),
                  tip_mass=TipMass(0.3, (0.05, 0.02, -0.01), None))
    return GEBT(1.0, 0.4, 0.04, 2700.0, 7e10, 0.3, blade=blade, omega_axis=(0.0, 0.3, 1.0),
                axis_point=(0.1, 0.0, 0.0), resolution=3, degree=2, **kw)


EFFECTS = {"all": Effects(), "no_coriolis": Effects(coriolis=False),
           "no_spin_softening": Effects(spin_softening=False)}
CASES = {
    "paper_svk": lambda e: paper_model("gebt", effects=e, resolution=2, degree=3),
    "paper_linear": lambda e: paper_model("gebt", effects=e, resolution=2, degree=3, sectional_law="linear"),
    "profile_tip_svk": lambda e: profile_model(effects=e),
    "profile_tip_linear": lambda e: profile_model(effects=e, sectional_law="linear"),
    "table_offset": lambda e: offset_table_model(effects=e),
}


def operators(m, q, dq, omega, how):
    """The operators by "compiled" (closed forms, compiled point derivatives), "numpy" (closed forms in
    numpy) or "jets"."""
    m.differentiation = "jets" if how == "jets" else "closed"
    m.compiled = how == "compiled"
    return {"residual": m.residual(q, omega), "tangent": m.tangent(q, omega), "mass": m.mass_matrix(q),
            "gyroscopic": m.gyroscopic_matrix(omega, q), "initial_stress": m.initial_stress_stiffness(dq),
            "residual_at_rest": m.residual(q, 0.0), "tangent_at_rest": m.tangent(q, 0.0)}


def relative(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def test_the_compiled_point_derivatives_are_built_here():
    """Where a C compiler is at hand (dolfinx's JIT needs one) the compiled path is the one taken: else
    the test below would compare the numpy forms with themselves."""
    assert compiled.library() is not None, compiled.reason()
    assert GEBT.compiled


@pytest.mark.parametrize("how", ["compiled", "numpy"])
@pytest.mark.parametrize("effects", EFFECTS)
@pytest.mark.parametrize("case", CASES)
def test_closed_form_operators_are_the_jets(case, effects, how):
    """Every operator of the closed-form path, its point derivatives compiled or in numpy, is the jets' to
    1e-12 relative, at three random states (rotations up to ≈ 0.3 rad, strains of a few per cent)."""
    m = CASES[case](EFFECTS[effects])
    assert m.differentiation == "closed"                         # the default
    rng = np.random.default_rng(13)
    omega = 0.7 * OMEGA0
    for _ in range(3):
        q = m.reference_state() + 0.1 * rng.standard_normal(m.ndofs)
        dq = 1e-3 * rng.standard_normal(m.ndofs)
        fast = operators(m, q, dq, omega, how)
        oracle = operators(m, q, dq, omega, "jets")
        m.differentiation, m.compiled = "closed", True
        for name in fast:
            assert relative(fast[name], oracle[name]) <= TOL, (name, relative(fast[name], oracle[name]))


def test_wiener_milenkovic_derivatives_are_the_jets():
    """R, H and their first and second derivatives in c (wm_derivatives) against jets in c, and the
    sectional strains' Jacobian and curvature term (strain_derivatives) against jets in [u′, c, c′]."""
    rng = np.random.default_rng(3)
    c = 0.8 * rng.standard_normal((5, 3))
    closed = gebt.wm_derivatives(c)
    v = jet.variables(c)
    for name, M in (("R", gebt.wm_rotation(v)), ("H", gebt.material_tangent(v))):
        for i in range(3):
            for j in range(3):
                e = M[i][j]
                value, grad, hess = (e.v, e.g, e.h) if isinstance(e, jet.Jet) else (e, 0.0, 0.0)
                assert np.allclose(closed[name][:, i, j], value, rtol=0, atol=1e-15)
                assert np.allclose(closed["d" + name][:, :, i, j], grad, rtol=0, atol=1e-15)
                assert np.allclose(closed["d2" + name][:, :, :, i, j], hess, rtol=0, atol=1e-15)
    z = 0.5 * rng.standard_normal((5, 9))
    eps, J, curvature = gebt.strain_derivatives(z)
    vz = jet.variables(z)
    strain = GEBT.sectional_strains(vz[0:3], vz[3:6], vz[6:9])
    sigma = rng.standard_normal((5, 6))
    assert np.allclose(eps, np.stack([e.v for e in strain], -1), rtol=0, atol=1e-15)
    assert np.allclose(J, np.stack([e.g for e in strain], -2), rtol=0, atol=1e-15)
    assert np.allclose(curvature(sigma), sum(sigma[:, i, None, None] * strain[i].h for i in range(6)),
                       rtol=0, atol=1e-14)


@pytest.mark.parametrize("twist", [0.0, 30.0])
def test_svk_fibre_excess_derivatives_are_the_jets(twist):
    """The fibre excess's gradient and Hessian in the 6 strains from its monomials (_SVK_MONOMIALS)
    against jets of svk_fibre_excess, on a tapered profile, untwisted and twisted."""
    blade = Blade(1.0, 0.4, 0.04, profile=Profile((0.0, 1.0), (0.4, 0.2), (0.04, 0.02), (0.0, twist)))
    m = GEBT(1.0, 0.4, 0.04, 2700.0, 7e10, 0.3, blade=blade, resolution=3, degree=2)
    eps = 0.05 * np.random.default_rng(5).standard_normal(m.ss.shape + (6,))
    g, h = m._svk_fibre_excess_derivatives(eps)
    X = m.svk_fibre_excess(jet.variables(eps))
    assert relative(g, X.g) <= TOL and relative(h, X.h) <= TOL


@pytest.mark.parametrize("case", ["paper_svk", "profile_tip_svk", "table_offset"])
def test_section_fit_is_the_jets(case):
    """The labels' input (_section_fit: the sections' rigid motion, with H(c) at the state kept for the
    modes of a speed) is the per-mode jets version's, at a random state, for two complex vectors."""
    m = CASES[case](Effects())
    rng = np.random.default_rng(7)
    m.x.setArray(0.05 * rng.standard_normal(m.ndofs) / m.D)          # the state q = q_ref + D x
    for _ in range(2):
        phi = rng.standard_normal(m.ndofs) + 1j * rng.standard_normal(m.ndofs)
        m.differentiation = "jets"
        e0, f0 = m._section_fit(phi)
        m.differentiation = "closed"
        e1, f1 = m._section_fit(phi)
        assert abs(e1 / e0 - 1.0) <= TOL and set(f0) == set(f1)
        for k in f0:
            assert relative(f1[k], f0[k]) <= TOL, k


def test_tangent_kept_from_the_residual_is_the_fresh_one():
    """The closed path's tangent kept from the last residual (same state, speed and model data) is the
    tangent computed afresh; another state, speed or C* is computed anew."""
    m = CASES["profile_tip_svk"](Effects())
    rng = np.random.default_rng(11)
    q = m.reference_state() + 0.1 * rng.standard_normal(m.ndofs)
    m.residual(q, OMEGA0)
    kept = m.tangent(q, OMEGA0)
    m._kept_tangent = None
    assert np.array_equal(kept, m.tangent(q, OMEGA0))
    m.residual(q, OMEGA0)
    assert relative(m.tangent(q, 0.5 * OMEGA0), operators(m, q, q, 0.5 * OMEGA0, "jets")["tangent"]) <= TOL
    m.differentiation = "closed"
    m.residual(q, OMEGA0)
    m.C = 2.0 * m.C
    K2 = m.tangent(q, OMEGA0)
    m._kept_tangent = None
    assert np.array_equal(K2, m.tangent(q, OMEGA0))


@pytest.mark.parametrize("effects", EFFECTS)
@pytest.mark.parametrize("case", CASES)
def test_potential_at_rest_is_pi_minus_omega_squared_t0(case, effects):
    """From rest the element gradient and Hessian are Π's at the reference and T₀'s at Ω = 1 kept and
    combined as Π − Ω²T₀(·; 1) (gebt._potential_at_rest): the closed form at the reference to round-off,
    at several speeds after one set-up (offsets, an oblique axis, a tip body, spin softening on and off)."""
    m = CASES[case](EFFECTS[effects])
    for omega in (0.3 * OMEGA0, OMEGA0, 7.0 * OMEGA0):
        re, ke = m._potential_at_rest(omega)
        rd, kd = m._potential_closed(m.q_ref, omega)
        assert relative(re, rd) <= TOL and relative(ke, kd) <= TOL, (relative(re, rd), relative(ke, kd))
        assert np.linalg.norm(rd) > 0.0
