"""`[effects] equilibrium`: one meaning per choice, the same in every model (docs/effects.md).

1. Cross-model: on the paper's blade with ν = 0, each choice ("nonlinear", "linear_prestress",
   "none") gives every model the solid's first two flap and first lag frequencies to that model's
   discretisation accuracy, and the shift from "nonlinear" to "linear_prestress" — what the
   initial-displacement terms are worth — is the same in every model.
2. Analytic: a uniform rotating Euler–Bernoulli cantilever under the linear prestress
   T(x) = ρAΩ²(L² − x²)/2 (zero hub radius) has the first flap frequency of Wright, Smith, Thresher &
   Wang (1982), J. Appl. Mech. 49, 197–202, Table 1 (the same numbers in Banerjee (2000), J. Sound
   Vib. 233, 857–875, Table 1); the Southwell coefficient of the first mode, 1.1932 as λ → 0.
   GEBT and the solid under "linear_prestress" reproduce it to their discretisation error.
3. Small speeds: "linear_prestress" and "nonlinear" agree to first order in the load up to the
   initial-displacement term the linear prestress leaves out (for St Venant–Kirchhoff bending the
   fibre stiffening, of relative size (r/L)²): (ω²_LP − ω²_NL) = a (ω²_NL − ω²_none) + O(Ω⁴).
4. The old keys are one line and exit 2 (tests/test_cli.py, BAD).
5. A linear-prestress scene builds no SNES and no nonlinear form; the solid's K_σ, derived from
   the energy Π_σ, is the textbook ∫ S_L : ∇δuᵀ∇w; the same frequencies under mpirun -n 2.
"""
import numpy as np
import pytest

from rotblade.examples import OMEGA0, paper_scene, run_study
from rotblade.models.labels import Family

CHOICES = ("nonlinear", "linear_prestress", "none")
MODELS = [{"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [40, 2, 1]},
          {"name": "plate", "type": "plate", "degree": 2, "resolution": [40, 2]},
          {"name": "gebt", "type": "gebt", "resolution": 8, "degree": 3},
          {"name": "ancf_continuum", "type": "ancf_continuum", "resolution": 20},
          {"name": "ancf_elastic_line", "type": "ancf_elastic_line", "resolution": 20},
          {"name": "ancf_elastic_line_hr", "type": "ancf_elastic_line_hr", "resolution": 20},
          {"name": "ancf_plate", "type": "ancf_plate", "resolution": 20}]
FRACTIONS = (0.5, 2.0)           # of ω0


def _stable(modes, family):
    return sorted(m.frequency_rad_s for m in modes if m.label == family and m.stability == "stable")


def _flap_flap_lag(modes):
    flap, lag = _stable(modes, Family.FLAP), _stable(modes, Family.LAG)
    return np.array([flap[0], flap[1], lag[0] if lag else np.nan])


@pytest.fixture(scope="module")
def every_model():
    """{(choice, model name, fraction): (flap 1, flap 2, lag 1) [rad/s]} (lag NaN where divergent)."""
    out = {}
    for choice in CHOICES:
        st = run_study(paper_scene(effects={"equilibrium": choice, "poisson": False}, model=MODELS,
                                   rotation={"speed_fractions": list(FRACTIONS)}, output={"modes": 6}))
        assert not st.failures, st.failures
        for run in st.runs:
            for f, s in zip(FRACTIONS, run.speeds):
                out[choice, run.name, f] = _flap_flap_lag(s.modes)
    return out


# frequency / solid − 1, worst over the choices, speeds and the three modes (measured: plate 6.4e-12 at
# ν = 0 on Debian 12, 3.6e-11 on Debian 13 — the plate and the solid are the same body at ν = 0, so this is
# the solvers' round-off —, gebt 7.5e-4, ancf_continuum 2.8e-3, elastic line 2.8e-3, HR 2.6e-3, ancf_plate 6.4e-3 — its
# lag at rest is 0.45 % above the solid's); tolerances 3× measured
MODEL_TOLERANCE = {"plate": 1.1e-10, "gebt": 2.5e-3, "ancf_continuum": 9e-3, "ancf_elastic_line": 9e-3,
                   "ancf_elastic_line_hr": 8e-3, "ancf_plate": 2e-2}


@pytest.mark.parametrize("choice", CHOICES)
def test_every_model_gives_the_solids_frequencies_for_each_equilibrium_choice(every_model, choice):
    for f in FRACTIONS:
        ref = every_model[choice, "solid3d", f]
        for name, tol in MODEL_TOLERANCE.items():
            got = every_model[choice, name, f]
            assert np.array_equal(np.isnan(got), np.isnan(ref)), (name, f, got, ref)   # lag divergent in all or none
            ok = ~np.isnan(ref)
            np.testing.assert_allclose(got[ok], ref[ok], rtol=tol, err_msg=f"{name} at {f} ω0, {choice}")


def test_the_linear_prestress_shift_from_nonlinear_is_the_same_in_every_model(every_model):
    """At 2 ω0 ω_LP − ω_NL of the solid is +0.078 / +0.127 / +0.112 rad/s (flap 1, flap 2, lag 1);
    every model's shift is the solid's to 0.41 % (measured; the plate's to 2.2e-9 on Debian 12, 1.2e-8 on
    Debian 13): the linear prestress leaves out the same terms everywhere.  Tolerance 3× measured."""
    shift = lambda name: every_model["linear_prestress", name, 2.0] - every_model["nonlinear", name, 2.0]
    ref = shift("solid3d")
    assert np.all(ref > 0.05)
    for name in MODEL_TOLERANCE:
        np.testing.assert_allclose(shift(name), ref, rtol=3.7e-8 if name == "plate" else 1.3e-2, err_msg=name)


def test_without_prestress_the_lag_diverges_in_every_model_at_twice_the_lag_frequency(every_model):
    """"none" with spin softening: lag ω² = ω_lag² − Ω²·(share in the plane) < 0 at 2 ω0 in every model."""
    for name in MODEL_TOLERANCE:
        assert np.isnan(every_model["none", name, 2.0][2])
        assert not np.isnan(every_model["linear_prestress", name, 2.0][2])


# -- 2. the rotating Euler–Bernoulli cantilever ---------------------------------------------------

#: first flap frequency ω L² √(ρA/EI) against λ = Ω L² √(ρA/EI), zero hub radius: Wright et al. (1982)
#: Table 1 (also Banerjee 2000, Table 1); 3.5160 = 1.8751² at rest
WRIGHT_1982 = {0.0: 3.5160, 1.0: 3.6816, 2.0: 4.1373, 5.0: 6.4495, 10.0: 11.2023}


def euler_bernoulli_rotating(lam, elements=200):
    """First flap frequency of the uniform rotating cantilever, EI = ρA = L = 1, T = λ²(1 − x²)/2, by
    Hermite cubic elements (an independent reference: (EI w″)″ − (T w′)′ = ρA ω² w)."""
    import scipy.linalg
    h = 1.0 / elements
    g, wg = np.polynomial.legendre.leggauss(6)
    n = 2 * (elements + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(elements):
        for gi, wi in zip(g, wg):
            t = (gi + 1) / 2
            x, wq = (e + t) * h, wi * h / 2
            H = np.array([1 - 3 * t ** 2 + 2 * t ** 3, h * (t - 2 * t ** 2 + t ** 3), 3 * t ** 2 - 2 * t ** 3,
                          h * (t ** 3 - t ** 2)])
            dH = np.array([6 * t ** 2 - 6 * t, h * (1 - 4 * t + 3 * t ** 2), 6 * t - 6 * t ** 2,
                           h * (3 * t ** 2 - 2 * t)]) / h
            ddH = np.array([12 * t - 6, h * (6 * t - 4), 6 - 12 * t, h * (6 * t - 2)]) / h ** 2
            s = slice(2 * e, 2 * e + 4)
            K[s, s] += wq * (np.outer(ddH, ddH) + lam ** 2 * (1 - x ** 2) / 2 * np.outer(dH, dH))
            M[s, s] += wq * np.outer(H, H)
    # the reversed pencil M x = μ K x, μ = 1/ω²: the lowest ω² as the largest μ, to relative accuracy (the
    # direct K x = ω² M x gives it only to ε·ω²_max, ~1e-6 here at 200 elements, and that moved the
    # Southwell coefficient below by 1e-4 between the reference LAPACK and OpenBLAS)
    n = K.shape[0] - 2
    mu = scipy.linalg.eigh(M[2:, 2:], K[2:, 2:], eigvals_only=True, subset_by_index=[n - 1, n - 1])[0]
    return float(1.0 / np.sqrt(mu))


def test_the_reference_reproduces_wright_1982():
    for lam, published in WRIGHT_1982.items():
        assert euler_bernoulli_rotating(lam) == pytest.approx(published, abs=6e-5)     # 5 digits printed
    # Southwell coefficient (ω̄² − ω̄₀²)/λ² of the first mode as λ → 0: 1.1932 (λ = 0.25: 1.19323)
    assert (euler_bernoulli_rotating(0.25) ** 2 - euler_bernoulli_rotating(0.0) ** 2) / 0.25 ** 2 == \
        pytest.approx(1.1932, abs=1e-4)


LAMBDAS = (0.0, 0.25, 1.0, 2.0, 5.0, 10.0)
#: ω(λ)/ω(0) against the reference's, worst over LAMBDAS, measured: solid Q2 40x2x1 2.6e-5, GEBT p3 8 el.
#: 3.8e-6 (the paper blade, L/h = 244: Euler–Bernoulli to that); tolerances 3× measured
ANALYTIC_TOLERANCE = {"solid3d": 8e-5, "gebt": 1.2e-5}


def test_linear_prestress_of_gebt_and_the_solid_is_the_rotating_euler_bernoulli_beam():
    """Flap (out of the plane of rotation) without spin softening and Coriolis: the linear state is
    the bar's, N = ρAΩ²(L² − x²)/2, and K_σ its tension on w′² — the classical rotating beam."""
    b = paper_scene()["blade"]
    mat = paper_scene()["material"]
    unit = np.sqrt(mat["youngs_modulus"] * b["thickness"] ** 2 / 12 / mat["density"]) / b["length"] ** 2
    st = run_study(paper_scene(effects={"equilibrium": "linear_prestress", "poisson": False,
                                        "spin_softening": False, "coriolis": False},
                               model=[MODELS[0], MODELS[2]], rotation={"speeds": [lam * unit for lam in LAMBDAS]},
                               output={"modes": 4}))
    assert not st.failures
    ref = np.array([euler_bernoulli_rotating(lam) for lam in LAMBDAS])
    for run in st.runs:
        f = np.array([_stable(s.modes, Family.FLAP)[0] for s in run.speeds])
        np.testing.assert_allclose(f / f[0], ref / ref[0], rtol=ANALYTIC_TOLERANCE[run.name], err_msg=run.name)
        southwell = ((f[1] / f[0]) ** 2 - 1) * (ref[0] / LAMBDAS[1]) ** 2
        assert southwell == pytest.approx(1.1932, abs=2.5e-4), run.name     # measured 1.19315, 1.19328


# -- 3. small speeds --------------------------------------------------------------------------------

SMALL = (0.025, 0.05, 0.1, 0.2, 0.4)       # of ω0


def test_linear_prestress_and_nonlinear_agree_to_first_order_but_for_the_initial_displacement_term():
    """d(Ω) = (ω²_LP − ω²_NL)/(ω²_NL − ω²_none) → a at Ω → 0, and d − a = O(Ω²): the increments of d
    between the speeds of SMALL (each twice the last) fall at the rate 2 (measured 2.00–2.04, solid and
    GEBT, flap 1 and lag 1), i.e. ω²_LP − ω²_NL = a·(prestress) + O(Ω⁴).  a is the first-order
    initial-displacement term: for the St Venant–Kirchhoff fibre the full tangent has EI(1 + 3Γ₁), the
    linear prestress EI + N I/A (K_σ), so a < 0, of order (r/L)² and ∝ I/A: lag 1 −3.44e-4, flap 1
    −3.4e-6, their ratio 99.9 (solid) and 102.7 (GEBT) against (w/h)² = 100; a the same in the solid and
    GEBT (measured 0.10 % lag, 2.9 % flap).  Tolerances 3× measured."""
    models = [MODELS[0], MODELS[2]]
    w = {}
    for choice in CHOICES:
        st = run_study(paper_scene(effects={"equilibrium": choice, "poisson": False, "coriolis": False},
                                   model=models, rotation={"speed_fractions": list(SMALL)}, output={"modes": 4}))
        assert not st.failures
        for run in st.runs:
            w[choice, run.name] = np.array([[min(m.frequency_rad_s for m in s.modes if m.label == fam)
                                             for fam in (Family.FLAP, Family.LAG)] for s in run.speeds]) ** 2
    a = {}
    for name in ("solid3d", "gebt"):
        d = (w["linear_prestress", name] - w["nonlinear", name]) / (w["nonlinear", name] - w["none", name])
        increments = np.diff(d, axis=0)
        for j in range(2):
            rate = np.polyfit(np.log(SMALL[1:]), np.log(np.abs(increments[:, j])), 1)[0]
            assert rate == pytest.approx(2.0, abs=0.12), (name, j, rate)
        a[name] = d[0] - increments[0] / 3        # d(Ω₀) − (d(2Ω₀) − d(Ω₀))/3: the Ω² term removed
        assert np.all(a[name] < 0)
        assert a[name][1] / a[name][0] == pytest.approx((paper_scene()["blade"]["width"]
                                                          / paper_scene()["blade"]["thickness"]) ** 2, rel=0.09)
        assert 2e-4 < -a[name][1] < 5e-4          # lag: 2 I_lag/A ∫N w″²/∫N w′² of the blade's lag mode
    assert a["gebt"][0] == pytest.approx(a["solid3d"][0], rel=0.09)       # flap
    assert a["gebt"][1] == pytest.approx(a["solid3d"][1], rel=3e-3)       # lag


# -- 5. what a linear-prestress scene builds -----------------------------------------------------------

def test_a_linear_prestress_scene_builds_no_snes_and_no_nonlinear_form():
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import parse
    from rotblade.study import SpeedSolver
    for eq in ("linear_prestress", "none"):
        scene = parse(paper_scene(effects={"equilibrium": eq}, model=[MODELS[0]]))
        model = registry.build(scene.models[0], scene, MPI.COMM_WORLD)
        solver = SpeedSolver(model, 4)
        for omega in (0.0, OMEGA0):
            result = solver.solve(omega)
            assert (result.equilibrium or {}).get("method") == ("linear" if eq != "none" and omega else None)
        assert solver._snes is None
        assert "residual" not in model.compiled and "tangent" not in model.compiled, model.compiled
        assert "residual" not in model.assembled and "tangent" not in model.assembled
        if eq == "linear_prestress":
            assert model.assembled["load"] == 1 and model.assembled["linear_tangent"] == 2   # K at rest, K(0) at ω0
            assert model.assembled["prestressed_tangent"] == 1
        else:
            assert "prestressed_tangent" not in model._ufl and "load" not in model.compiled
        solver.close()


@pytest.mark.parametrize("kind", ["gebt", "solid3d"])
def test_the_kept_linear_solver_refactors_each_speed_as_a_new_one_would(kind):
    """SpeedSolver keeps one LinearEquilibrium (one KSP, its options read once) across a model's speeds;
    K(0) depends on Ω through the spin softening, so a KSP that kept the first speed's factors would give
    a different x_L at the second.  Kept and new must give the same x_L, to the last bit (the same LU)."""
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import parse
    from rotblade.solvers.equilibrium import LinearEquilibrium
    scene = parse(paper_scene(effects={"equilibrium": "linear_prestress"},
                              model=[{"type": kind, "resolution": [4, 2, 1] if kind == "solid3d" else 4}]))
    model = registry.build(scene.models[0], scene, MPI.COMM_WORLD)

    def linear_state(solver, omega):
        solver.solve(omega)
        return solver.xL.getArray().copy()
    kept = LinearEquilibrium(model)
    first = linear_state(kept, OMEGA0)
    second = linear_state(kept, 3 * OMEGA0)
    fresh = LinearEquilibrium(model)
    reference = linear_state(fresh, 3 * OMEGA0)
    kept.destroy(), fresh.destroy()
    # the load grows as Ω², the state faster (spin softening lowers K(0)): a stale LU would give 9 × first
    assert np.abs(second - 9 * first).max() > 1e-6 * np.abs(second).max()
    np.testing.assert_array_equal(second, reference)


@pytest.mark.mpi
def test_linear_prestress_under_two_mpi_ranks_equals_serial(tmp_path):
    """The linear state lives in a ghosted dolfinx vector beside the (undeformed) state: the solid and
    the plate under mpirun -n 2 give the serial frequencies."""
    from conftest import assert_mpi_equals_serial
    assert_mpi_equals_serial(tmp_path, paper_scene(effects={"equilibrium": "linear_prestress"},
                                                   model=[dict(MODELS[0], resolution=[20, 2, 1]),
                                                          dict(MODELS[1], resolution=[20, 2])],
                                                   rotation={"speed_fractions": [0.0, 1.0]}, output={"modes": 4}))


def test_the_solids_initial_stress_stiffness_is_the_linear_stress_on_grad_du_t_grad_w():
    """K_σ derived from Π_σ = ∫ S_L : E(u) equals the textbook ∫ S_L : (∇δuᵀ∇w) dV with
    S_L = λ tr ε I + 2μ ε, ε = sym ∇u_L (ν = 0.3: every stress component enters), to rounding."""
    import ufl
    from mpi4py import MPI
    from rotblade import compat
    from rotblade.forms import lame_parameters
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import parse
    from rotblade.solvers.equilibrium import LinearEquilibrium
    sc = parse(paper_scene(effects={"equilibrium": "linear_prestress"}))
    model = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=2, resolution=(10, 2, 1),
                    comm=MPI.COMM_WORLD)
    LinearEquilibrium(model).solve(OMEGA0)
    du, w = ufl.TestFunction(model.V), ufl.TrialFunction(model.V)
    lmbda, mu = lame_parameters(model.E, model.nu)
    eps = ufl.sym(ufl.grad(model.u_L))
    S = lmbda * ufl.tr(eps) * ufl.Identity(3) + 2 * mu * eps
    dx = ufl.dx(domain=model.mesh, metadata={"quadrature_degree": model.quadrature_degree})
    textbook = ufl.inner(S, ufl.grad(du).T * ufl.grad(w)) * dx
    from conftest import dense_array
    dense = lambda a: dense_array(compat.assemble_matrix(compat.create_matrix(compat.form(a)), compat.form(a),  # noqa: E731
                                                         [], 0.0))
    K_sigma = dense(model._ufl["prestressed_tangent"]) - dense(model._ufl["linear_tangent"])
    ref = dense(textbook)
    assert np.abs(ref).max() > 0
    # measured 1.4e-11 of max |K_σ|: the difference of two K(0)-sized matrices, ~1e3 × larger
    np.testing.assert_allclose(K_sigma, ref, rtol=0, atol=5e-11 * np.abs(ref).max())
