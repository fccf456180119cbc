"""The director plate (forms/plate.py, models/plate.py) against the 3D solid, its theory and the ANCF plate.

References:
* the 3D solid: rotblade's Solid3D, Q2 40×4×1 (within 0.06 % of the default 80×4×1 for these
  modes, bench/solid3d_convergence.py), on the paper's blade (Maqueda, Bauchau & Shabana 2007,
  Table 1, ω0 = 27.02 rad/s), all effects on, at 0, 0.5 and 1.0 ω0;
* the ANCF plate element of the paper ((47)–(48), (66)–(67)), models/beams/ancf_plate.py;
* Poisson thickness locking, derived in docs/notes/plate.md: with the "3d" law the bending
  modulus of the blade is E/(1 − ν²) instead of E, frequency factor 1/√(1 − ν²).
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from conftest import assert_mpi_equals_serial, dense_array
from rotblade.examples import flap_lag, paper_scene, run_study

SPEEDS = [0.0, 0.5, 1.0]
SOLID = {"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [40, 4, 1]}
PLATE = {"name": "plate", "type": "plate", "degree": 2, "resolution": [40, 4]}
LOCKED = dict(PLATE, name="plate_3d", thickness_law="3d")
NU = 0.3                      # Table 1
SMALL = dict(PLATE, resolution=[20, 2])


def _run(poisson, models):
    st = run_study(paper_scene(effects={"poisson": poisson}, rotation={"speed_fractions": SPEEDS},
                               model=models))
    assert not st.failures, [s.error for s in st.failures]
    return {r.name: r for r in st.runs}


@pytest.fixture(scope="module")
def nu0():
    return _run(False, [SOLID, PLATE])


@pytest.fixture(scope="module")
def nu03():
    return _run(True, [SOLID, PLATE, LOCKED])


def _flap_lag(run):
    return np.array([flap_lag(s.modes) for s in run.speeds])      # rows: speeds; flap 1, flap 2, lag 1


def test_nu0_plate_matches_solid_within_1_percent(nu0):
    """ν = 0: first flap, second flap, first lag of the plate within 1 % of the 3D solid at 0, 0.5, 1.0 ω0.
    In fact the same to 1e-8 (measured ~1e-13): with ν = 0 nothing drives the z² part of the Q2 solid's
    one element through the thickness, so on the same in-plane mesh the solid *is* this plate
    (docs/notes/plate.md)."""
    p, s = _flap_lag(nu0["plate"]), _flap_lag(nu0["solid3d"])
    np.testing.assert_array_less(np.abs(p / s - 1), 0.01)
    np.testing.assert_allclose(p, s, rtol=1e-8)


def test_nu03_plane_stress_plate_matches_solid_within_1_percent(nu03):
    """ν = 0.3, thickness_law "plane_stress" (the default): within 1 % of the 3D solid with ν = 0.3."""
    p, s = _flap_lag(nu03["plate"]), _flap_lag(nu03["solid3d"])
    np.testing.assert_array_less(np.abs(p / s - 1), 0.01)


def test_locked_plate_stiffening_is_the_thickness_locking_factor(nu03):
    """ν = 0.3, thickness_law "3d": flap (out-of-plane bending) stiffened by the locking factor
    1/√(1 − ν²) = 1.0483 against the remedy at rest (docs/notes/plate.md: E_zz cannot vary through the
    thickness, so the blade's bending modulus E becomes E/(1 − ν²); a little more near the clamped root,
    where the anticlastic curvature is suppressed); lag (in-plane bending: E_zz constant in z) not at
    all; the centrifugal stiffness does not lock, so the factor fades with speed (Tables 2–3, last column)."""
    locked, remedy = _flap_lag(nu03["plate_3d"]), _flap_lag(nu03["plate"])
    ratio = locked / remedy
    theory = 1 / math.sqrt(1 - NU ** 2)
    for flap in ratio[0, :2]:
        assert theory <= flap < theory * 1.005, (flap, theory)
    assert abs(ratio[0, 2] - 1) < 1e-6                  # lag: membrane states keep the 3D law exactly
    assert np.all(np.diff(ratio[:, 0]) < 0) and ratio[-1, 0] < 1.005
    # against the solid the locked plate is off by about the same factor (the paper's plate: 2.83 vs 2.64)
    assert theory * 0.997 < locked[0, 0] / _flap_lag(nu03["solid3d"])[0, 0] < theory * 1.01


def test_plate_labels_are_the_solids(nu03):
    """Mode labels from kinetic-energy shares (mid-surface and director) as the solid's, at every speed."""
    for p, s in zip(nu03["plate"].speeds, nu03["solid3d"].speeds):
        assert [m.label for m in p.modes] == [m.label for m in s.modes]
        assert min(m.label_share for m in p.modes) > 0.95
        assert all(m.backward_error < 1e-9 for m in p.modes)


def _plate_model(raw, **options):
    from mpi4py import MPI
    from rotblade.models.plate import PlateDirector
    from rotblade.scene import parse
    sc = parse(raw)
    return PlateDirector(sc.blade, sc.material, sc.rotation, sc.effects, comm=MPI.COMM_WORLD, **options)


def _energies(poisson, field, laws=("plane_stress", "3d")):
    """Π of the state `field` (a callable for dolfinx interpolation) under each thickness law."""
    from rotblade import compat
    out = []
    for law in laws:
        m = _plate_model(paper_scene(effects={"poisson": poisson}), degree=2, resolution=(4, 1), thickness_law=law)
        m.u.interpolate(field)
        compat.scatter_forward(m.u)
        out.append(m.strain_energy())
    return out


def test_thickness_laws_agree_where_nothing_locks():
    """The remedy changes only the z-varying thickness strain: with ν = 0 the two laws are one energy
    for any state; with ν = 0.3 they agree on membrane states (u₀ linear, δd uniform: E constant in z)."""
    c = 1e-3 * np.random.default_rng(3).standard_normal((6, 3))
    general = lambda x: c[:, :1] * np.sin(x[0]) + c[:, 1:2] * x[1] ** 2 + c[:, 2:] * x[0] * x[1] / 10
    membrane = lambda x: np.vstack([c[:3, :1] * x[0] + c[:3, 1:2] * x[1], np.tile(c[3:, 2:], (1, x.shape[1]))])
    a, b = _energies(False, general)
    assert abs(a / b - 1) < 1e-13
    a, b = _energies(True, membrane)
    assert abs(a / b - 1) < 1e-13


def test_closed_form_thickness_integral_is_the_gauss_sum():
    """ψ_A in closed form (moments h, h³/12, h⁵/80 of Ẽ₀ + zẼ₁ + z²Ẽ₂) equals the 3-point Gauss sum of
    ψ(Ẽ(z_k)) — exact for the degree-4 polynomial in z — for large random states, both laws, ν = 0.3."""
    import ufl
    from rotblade import compat
    from rotblade.forms import lame_parameters
    from rotblade.forms.plate import plate_energy_density, plate_energy_density_gauss
    from mpi4py import MPI
    c = 0.05 * np.random.default_rng(5).standard_normal((6, 4))
    state = lambda x: (c[:, :1] * np.sin(x[0]) + c[:, 1:2] * x[1] * 10 + c[:, 2:3] * x[0] * x[1]
                       + c[:, 3:] * np.cos(20 * x[1]))
    for law in ("plane_stress", "3d"):
        m = _plate_model(paper_scene(), degree=2, resolution=(4, 1), thickness_law=law)
        m.u.interpolate(state)
        compat.scatter_forward(m.u)
        lm, mu = lame_parameters(m.E, m.nu)
        dx = ufl.dx(domain=m.mesh, metadata={"quadrature_degree": 4})
        energy = [MPI.COMM_WORLD.allreduce(compat.assemble_scalar(compat.form(f(m.u, m.Q, m.h, lm, mu, law) * dx)),
                                           op=MPI.SUM) for f in (plate_energy_density, plate_energy_density_gauss)]
        assert abs(energy[0] / energy[1] - 1) < 1e-12, (law, energy)


def test_bending_moduli_of_the_two_thickness_laws():
    """Pure bending u₀ = −½κ(x² − ν'y²) e_z, δd = κ(x e_x − ν'y e_y): no shear, E_xx = zκ, E_yy = −zν'κ.
    Π = ½ D κ² (h³/12) L w with the closed-form moduli (docs/notes/plate.md):
      cylindrical (ν' = 0):           3d  λ + 2μ = E(1−ν)/((1+ν)(1−2ν)),   plane_stress  E/(1 − ν²);
      anticlastic, free (ψ minimal):  3d  E/(1 − ν²) at ν' = ν/(1−ν),      plane_stress  E at ν' = ν —
    the 3D solid's beam modulus E, so the locking factor of a free-width blade is 1/(1 − ν²) in stiffness."""
    from rotblade.examples import PAPER
    E, L, w, h = (PAPER["material"]["youngs_modulus"], PAPER["blade"]["length"], PAPER["blade"]["width"],
                  PAPER["blade"]["thickness"])
    kappa, nu = 1e-9, NU                       # small: the quadratic terms of E are 1e-8 of the linear
    lam, mu = E * nu / ((1 + nu) * (1 - nu * 2)), E / (2 * (1 + nu))

    def bending(nu_y):
        return lambda x: np.vstack([np.zeros((2, x.shape[1])), -0.5 * kappa * (x[0] ** 2 - nu_y * x[1] ** 2),
                                    kappa * x[0], -nu_y * kappa * x[1], np.zeros(x.shape[1])])

    def modulus(energy):
        return energy / (0.5 * kappa ** 2 * h ** 3 / 12 * L * w)

    ps, locked = _energies(True, bending(0.0))
    assert abs(modulus(locked) / (lam + 2 * mu) - 1) < 1e-6
    assert abs(modulus(ps) / (E / (1 - nu ** 2)) - 1) < 1e-6
    ps, = _energies(True, bending(nu), ("plane_stress",))
    locked, = _energies(True, bending(nu / (1 - nu)), ("3d",))
    assert abs(modulus(ps) / E - 1) < 1e-6
    assert abs(modulus(locked) / (E / (1 - nu ** 2)) - 1) < 1e-6


def test_locking_excess_is_a_root_layer_that_vanishes_with_the_width():
    """The flap factor 3d / plane_stress exceeds 1/√(1 − ν²) by a root boundary layer (the clamp stops the
    anticlastic curvature over a length ~ w): halving the width halves the excess, and the linear
    extrapolation of w/2 and w/4 to w → 0 is the theory to 0.05 % (bench/plate_notes.py: 1.05116,
    1.04952, 1.04884 at w, w/2, w/4 with 80×4)."""
    theory = 1 / math.sqrt(1 - NU ** 2)
    ratios = []
    for scale in (0.5, 0.25):
        blade = dict(paper_scene()["blade"], width=0.33528 * scale)
        f = {}
        for model in (PLATE, LOCKED):
            st = run_study(paper_scene(blade=blade, rotation={"speed_fractions": [0.0]}, model=[model]))
            f[model["name"]] = flap_lag(st.runs[0].speeds[0].modes)[0]
        ratios.append(f["plate_3d"] / f["plate"])
    excess = [r - theory for r in ratios]
    assert 0 < excess[1] < excess[0]
    assert abs((2 * ratios[1] - ratios[0]) / theory - 1) < 5e-4


def test_ancf_plate_element_is_the_ufl_plate_on_its_fields():
    """The ANCF plate element (66)–(67) and the UFL plate (thickness_law "3d") agree to 1e-10 relative:
    strain energy, internal force (34), rotating-frame residual, tangent, mass and gyroscopic matrices.

    What is representable: the ANCF position is r = r₀(x, y) + z r_z(x, y) with r₀ in the span of
    the 12 incomplete-bicubic Hermite functions S₁,S₂,S₃,S₅,… (no twist coordinates) and r_z bilinear
    (S₄, S₈, S₁₂, S₁₆ = z × bilinear).  Both lie in Q3 on the element's rectangle, so a UFL plate of
    Lagrange degree 3 on one quadrilateral contains *every* ANCF field: u₀ = r₀ − X₀ and δd = r_z − e₃
    are its Q3 interpolants, exactly — hence any nodal coordinates e, small or large, are a field in
    both spaces (the converse fails: Q3 is larger).  With U = T e (T: interpolation of each ANCF shape
    function) the energies are one function, Π_ancf(e) = Π_plate(T e), so Q = Tᵀ R, K = Tᵀ K_plate T,
    M = Tᵀ M_plate T, G = Tᵀ G_plate T.  Quadrature: the UFL plate at degree 12 (7 × 7 Gauss points,
    the ANCF element's 7 × 7), 3 points in z in both: exact for these integrands (degree ≤ 12 in x and
    y, 4 in z), so the two agree to rounding.  A generic axis and axis point; ν = 0.3 (all SVK terms).
    """
    from mpi4py import MPI
    from rotblade import compat
    from rotblade.models.beams import ANCFPlate
    from rotblade.models.beams.ancf import plate_shape_functions
    from rotblade.models.plate import PlateDirector
    from rotblade.models.spec import Blade, Effects, Material, Rotation

    l, w, h, rho, E = 0.8, 0.3, 0.04, 2700.0, 7.0e10
    axis, point, omega = (0.3, -0.5, 0.8), (-0.4, 0.1, 0.2), 40.0
    a = np.asarray(axis) / np.linalg.norm(axis)
    ancf = ANCFPlate(l, w, h, rho, E, NU, omega_axis=a, axis_point=point, resolution=1)
    plate = PlateDirector(Blade(l, w, h), Material(rho, E, NU), Rotation(axis=axis, point=point), Effects(),
                          degree=3, resolution=(1, 1), quadrature_degree=12, thickness_law="3d",
                          comm=MPI.COMM_SELF)
    slots = ancf.elem_slots[0]

    def ancf_field(change):
        """(u₀, δd) of the ANCF coordinate change (48,) at mesh points x (3, n): y ∈ [−w/2, w/2], η = y/w + ½."""
        Ue = change.reshape(ancf.nslot, 3)[slots]
        def f(x):
            xi, eta, z0 = x[0] / l, x[1] / w + 0.5, np.zeros(x.shape[1])
            return np.vstack([(plate_shape_functions(l, w, xi, eta, z0) @ Ue).T,
                              (plate_shape_functions(l, w, xi, eta, z0, 0, 0, 1) @ Ue).T])
        return f

    n = ancf.nfull
    T = np.zeros((plate.x.getSize(), n))
    for k in range(n):
        plate.u.interpolate(ancf_field(np.eye(n)[k]))
        T[:, k] = plate.u.x.array
    free = ancf.free

    def dense(name):
        A = compat.create_matrix(plate.form(name))
        compat.assemble_matrix(A, plate.form(name), [], 0.0)
        return T.T @ dense_array(A) @ T

    def rel(x, y):
        return np.linalg.norm(x - y) / np.linalg.norm(y)

    rng = np.random.default_rng(11)
    for amplitude in (1e-3, 0.2):          # near the reference, and far into the nonlinear range
        q = amplitude * rng.standard_normal(ancf.ndofs)
        plate.u.x.array[:] = T @ ancf._expand(q)
        assert abs(plate.strain_energy() / ancf.strain_energy(q) - 1) < 1e-10
        for om in (0.0, omega):
            plate.set_speed(om)
            b = compat.assemble_residual(plate.create_vector(), plate.form("residual"), [])
            R = T.T @ b.getArray()
            if om == 0.0:                  # the internal force on all 48 coordinates, root ones included
                assert rel(R, ancf._elastic(q, False)[0]) < 1e-10
            assert rel(R[free], ancf.residual(q, om)) < 1e-10
            assert rel(dense("tangent")[np.ix_(free, free)], ancf.tangent(q, om)) < 1e-10
    assert rel(dense("mass")[np.ix_(free, free)], ancf.mass_matrix()) < 1e-10
    assert rel(dense("gyroscopic")[np.ix_(free, free)], ancf.gyroscopic_matrix(omega)) < 1e-10


def test_plate_forms_build_on_an_abstract_mesh():
    """forms/plate.py is UFL only: the Lagrangian on an abstract quadrilateral mesh; the mass depends on
    ρ and h alone (no state, no Ω), the gyroscopic term on ρ, h, Ω."""
    import ufl
    from rotblade.compat import ufl_vector_element
    from rotblade.forms import Lagrangian, eigen_forms, lame_parameters
    from rotblade.forms.plate import mid_surface_position, plate_energy_density, plate_kinetic_energy_density
    mesh = ufl.Mesh(ufl_vector_element("quadrilateral", 1, dim=2))
    V = ufl.FunctionSpace(mesh, ufl_vector_element("quadrilateral", 2, dim=6))
    U, Ud = ufl.Coefficient(V), ufl.Coefficient(V)
    rho, h, E, nu = (ufl.Constant(mesh) for _ in range(4))
    Q, Om = ufl.Constant(mesh, shape=(3, 3)), ufl.Constant(mesh, shape=(3,))
    root, p = ufl.Constant(mesh, shape=(3,)), ufl.Constant(mesh, shape=(3,))
    lm, mu = lame_parameters(E, nu)
    for law in ("plane_stress", "3d"):
        X0 = mid_surface_position(ufl.SpatialCoordinate(mesh), root, Q)
        L = Lagrangian(plate_energy_density(U, Q, h, lm, mu, law),
                       plate_kinetic_energy_density(rho, h, Ud, U, X0 - p, Q, Om), U, Ud, ufl.dx)
        K, G, M = eigen_forms(L, ufl.TestFunction(V), ufl.TrialFunction(V))
        assert M.coefficients() == () and set(M.constants()) == {rho, h}
        assert G.coefficients() == () and set(G.constants()) == {rho, h, Om}
        assert U in K.coefficients()
    with pytest.raises(ValueError):
        plate_energy_density(U, Q, h, lm, mu, "plane_strain")


def test_plate_scene_options_are_validated():
    from rotblade.scene import SceneError, parse
    ok = parse(paper_scene(model=[dict(PLATE, thickness_law="3d")]))
    assert ok.models[0].options == {"degree": 2, "resolution": (40, 4), "thickness_law": "3d"}
    for bad, key in (({"thickness_law": "plane"}, "thickness_law"), ({"resolution": [40, 4, 1]}, "resolution"),
                     ({"degree": 0}, "degree")):
        with pytest.raises(SceneError, match=key):
            parse(paper_scene(model=[dict(PLATE, **bad)]))


def _freqs(study):
    return np.array([[m.frequency_rad_s for m in s.modes] for s in study.runs[0].speeds])


def test_rotated_scene_gives_the_same_plate_frequencies():
    """Blade, root, axis and axis point rotated by one rotation and translated: the same frequencies (1e-8)."""
    Q = Rotation.random(random_state=7).as_matrix()
    shift = np.array([1.5, -2.0, 0.25])
    tr = lambda v: list(Q @ np.asarray(v, dtype=float))
    base = dict(rotation={"speed_fractions": [0.0, 1.0]}, model=[SMALL])
    ref = run_study(paper_scene(**base))
    rot = run_study(paper_scene(
        blade={"root": list(shift), "span_direction": tr([1, 0, 0]), "width_direction": tr([0, 1, 0])},
        rotation={"axis": tr([0, 0, 1]), "point": list(shift), "speed_fractions": [0.0, 1.0]}, model=[SMALL]))
    assert not ref.failures and not rot.failures
    np.testing.assert_allclose(_freqs(rot), _freqs(ref), rtol=1e-8)
    labels = lambda s: [[m.label for m in sp.modes] for sp in s.runs[0].speeds]
    assert labels(rot) == labels(ref)


@pytest.mark.mpi
def test_plate_mpi_two_ranks_equal_serial(tmp_path):
    """mpirun -n 2 rotblade run gives the serial plate frequencies to 1e-8 relative, with the same labels."""
    assert_mpi_equals_serial(tmp_path, paper_scene(rotation={"speed_fractions": [0.0, 1.0]}, model=[SMALL]))
