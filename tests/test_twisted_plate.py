"""The director plate on a pretwisted blade (issue 12): its reference mid-surface the helicoid of the
twist, the director its normal (forms/plate.py, "Curved reference"; docs/physics.md, "Profiled blades").

The blade is rotblade.published's, tapered 0.5 in width and thickness and twisted 0 → 90° (L/h₀ = 100,
b₀/h₀ = 3, L/b₀ = 33, ν = 0), at rest and at α = 6, δ = 0.5.  The plate is refined along the span
(40, 80, 160 × 2 Q2: its error is the span's), its rate fitted from the three meshes and its
Richardson limit held against GEBT (16 cubic elements) and the solid (Q2 160x4x1).
"""
import math

import numpy as np
import pytest
import ufl
from mpi4py import MPI
from scipy.integrate import dblquad

from rotblade import compat, published
from rotblade.models.plate import PlateDirector
from rotblade.registry import build
from rotblade.scene import parse
from rotblade.study import modes_at

BLADE = dict(c_b=0.5, c_h=0.5)
PLATE_MESHES = ((40, 2), (80, 2), (160, 2))


def _scene(model, resolution, twist_deg, alpha, modes=6):
    delta = 0.5 if alpha else 0.0
    return parse(published.scene(model=model, resolution=resolution, degree=3 if model == "gebt" else 2,
                                 twist_deg=twist_deg, alpha=alpha, delta=delta, modes=modes, **BLADE))


def _modes(model, resolution, twist_deg, alpha, n=6):
    sc = _scene(model, resolution, twist_deg, alpha, n)
    return modes_at(build(sc.models[0], sc, MPI.COMM_WORLD), sc.rotation.speeds[0], n)


def _freqs(modes):
    return np.array([m.frequency_rad_s for m in modes])


def _plate_limit(twist_deg, alpha):
    """(rates, Richardson limit, finest, labels) of the plate's first 6 frequencies over PLATE_MESHES."""
    runs = [_modes("plate", r, twist_deg, alpha) for r in PLATE_MESHES]
    f = [_freqs(m) for m in runs]
    d1, d2 = f[1] - f[0], f[2] - f[1]
    rates = np.log2(d1 / d2)
    limit = f[2] + d2 / (2.0 ** rates - 1.0)
    return rates, limit, f[2], [m.label for m in runs[2]]


def test_the_curved_reference_reduces_to_the_flat_plate():
    """The general (curved-reference) path forced on an untwisted, tapered blade at speed: G₀ = Q,
    G₁ = 0, C = I, j₀ = 1 up to round-off, so the same first 6 frequencies to round-off (measured
    ≤ 7.3e-13 relative, 20x2 Q2; the in-plane quadrature differs by 2 degrees).  The scene's own plate on
    that blade builds no curved terms (its forms are the flat ones of before)."""
    sc = _scene("plate", (20, 2), 0.0, 6.0)
    args = (sc.blade, sc.material, sc.rotation, sc.effects)
    flat = PlateDirector(*args, resolution=(20, 2))
    curved = PlateDirector(*args, resolution=(20, 2), curved_reference=True)
    assert flat.reference is None and curved.reference is not None
    omega = sc.rotation.speeds[0]
    np.testing.assert_allclose(_freqs(modes_at(curved, omega, 6)), _freqs(modes_at(flat, omega, 6)),
                               rtol=1e-11, atol=0)


def test_only_a_twisted_blade_gets_the_curved_reference():
    """Simulate only what the scene calls for: a tapered blade keeps the flat reference, a twisted one
    gets the helicoid (forms are built, not compiled, here)."""
    for twist, curved in ((0.0, False), (30.0, True)):
        sc = _scene("plate", (4, 1), twist, 0.0)
        assert build(sc.models[0], sc, MPI.COMM_WORLD).curved is curved


def test_the_same_scene_built_again_has_the_same_forms():
    """The JIT cache is keyed on the forms' signatures, so a scene's model built a second time in the same
    process must give the same ones, however many Constants were made in between and whether or not a form
    of it was compiled first.  Two causes made them differ, both on Debian 12's UFL/FFCx: UFL orders a
    sum's operands by the repr of their Constants, which holds their global count as a string
    (compat._constant_counts_of_one_length); FFCx's analysis of a form replaced its mesh's coordinate
    element in place (compat._coordinates_as_compiled).  The twisted plate's tangent then came out with
    another signature in the second build of a process, or after a cache miss of its residual, and
    compiled again, about 60 s."""
    names = ("residual", "tangent", "mass", "gyroscopic")
    signatures = []
    for extra, analysed_first in ((0, False), (7, True), (93, False)):   # Constants made in between, as
        sc = _scene("plate", (4, 1), 30.0, 6.0)                          # other models would
        model = build(sc.models[0], sc, MPI.COMM_WORLD)
        if analysed_first:               # what a JIT cache miss of the residual does before the others compile
            compat.jit_analysis(model._ufl["residual"])
        signatures.append({k: model._ufl[k].signature() for k in names})
        for _ in range(extra):
            compat.constant(model.mesh, 0.0)
    assert signatures[1] == signatures[0] and signatures[2] == signatures[0]


def test_the_twisted_reference_has_the_helicoids_area():
    """∫ j₀ dA over the parameter mesh = the area of the tapered helicoid, ∫∫ √(1 + y²θ′²) dy dx over
    |y| ≤ w(x)/2 (scipy's dblquad), θ′ = (π/2)/L, and its excess over the flat mid-surface's area
    (5.8e-5 of it here) to 1e-9 (measured 2e-16 and 5.3e-12 at 16x2 Q2, quadrature degree 6)."""
    sc = _scene("plate", (16, 2), 90.0, 0.0)
    m = build(sc.models[0], sc, MPI.COMM_WORLD)
    dx = ufl.dx(domain=m.mesh, metadata={"quadrature_degree": 6})
    total = lambda f: MPI.COMM_WORLD.allreduce(compat.assemble_scalar(compat.form(f * dx)), op=MPI.SUM)
    area, flat = total(m.reference.jacobian), total(1.0)
    L, b0, k = sc.blade.length, sc.blade.width, (math.pi / 2) / sc.blade.length
    w = lambda x: b0 * (1 - 0.5 * x / L)
    exact = dblquad(lambda y, x: math.sqrt(1 + (y * k) ** 2), 0, L, lambda x: -w(x) / 2, lambda x: w(x) / 2,
                    epsabs=0, epsrel=1e-13)[0]
    assert area == pytest.approx(exact, rel=1e-9)
    assert (area - flat) / (exact - flat) == pytest.approx(1.0, rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("alpha", [0.0, 6.0], ids=["rest", "alpha6-delta0.5"])
def test_twisted_plate_converges_and_agrees_with_gebt_and_the_solid(alpha):
    """Tapered 0.5, twisted 0 → 90°: the plate along the span 40 → 80 → 160 (×2 Q2) converges at a
    fitted rate of 3.21 … 3.58 (rest) and 3.22 … 3.58 (α = 6) over the first 6 modes — the untwisted
    plate's pre-asymptotic rate on the same blade is 3.08 … 3.79 — its finest mesh within 1.4e-5 of its
    Richardson limit.  The limit against the solid (Q2 160x4x1) and GEBT (16 cubic): measured at rest
    +8.5e-5, −2.7e-5, +5.9e-5, +0.8e-5, −1.9e-5, +6.8e-5 (solid) and −5.5e-5, −9.3e-5, +5.6e-5, −4.1e-5,
    +1.5e-5, +9.5e-5 (GEBT); at α = 6, δ = 0.5 within 5.9e-5 (solid) and 6.8e-5 (GEBT).  GEBT and the
    solid differ by as much (1.41e-4 on flap 1 at rest), and the solid's own mesh moves mode 6 by 1.0e-4
    from 80x2x1 to 160x4x1: the plate sits inside the spread of the three discretised models; the
    labels are the solid's."""
    rates, limit, finest, labels = _plate_limit(90.0, alpha)
    solid = _modes("solid3d", (160, 4, 1), 90.0, alpha)
    gebt = _freqs(_modes("gebt", 16, 90.0, alpha))
    assert np.all((rates > 2.7) & (rates < 4.2)), rates
    assert np.max(np.abs(finest / limit - 1)) < 3e-5, finest / limit - 1
    assert labels == [m.label for m in solid]
    np.testing.assert_allclose(limit, _freqs(solid), rtol=3e-4, atol=0)
    np.testing.assert_allclose(limit, gebt, rtol=3e-4, atol=0)


def _strip_torsion_constant(b, h, shear_factor):
    """J of a Reissner–Mindlin strip b × h with free long edges: (bh³/3)(1 − tanh(λb/2)/(λb/2)),
    λ² = 12k/h² (the edge layer of the twisting moment; Kirchhoff's bh³/3 as λ → ∞).  k = 5/6 gives the
    rectangle's Saint-Venant J within 0.1 % at b/h = 3; the director plate's shear strain is constant through
    the thickness with no correction factor: k = 1."""
    a = math.sqrt(12.0 * shear_factor) / h * b / 2
    return b * h ** 3 / 3 * (1 - math.tanh(a) / a)


@pytest.mark.slow
def test_the_plates_torsion_is_that_of_a_shear_strip_without_correction():
    """Where the plate differs from the solid: torsion.  Uniform b/h = 3 blade (L/h = 100, ν = 0), first
    torsion mode: the plate (Q2 40x8) is 1.13 % above the solid (Q2 40x16x4; both clamp the warping,
    which puts them 0.5 % above GEBT, whose warping is free), as predicted by the plate's strip
    torsion constant J(k = 1) against the rectangle's (models.sections.torsion_constant):
    √(J(1)/J_rect) − 1 = 1.11 %, while J(5/6) would give −0.05 %.  Measured: 1.131 % against 1.109 %; the
    solid's section (8x2 → 16x4) moved it by 0.1 %: tolerance 0.25 %.  The same term on the tapered,
    twisted blade: the plate Q2 80x16 is 1.03 % above the solid Q2 160x8x2 (docs/physics.md)."""
    from rotblade.models.sections import torsion_constant
    tors = lambda model, res: next(m.frequency_rad_s for m in _uniform(model, res) if m.label == "torsion")
    got = tors("plate", (40, 8)) / tors("solid3d", (40, 16, 4)) - 1
    b, h = 0.03, 0.01
    predicted = math.sqrt(_strip_torsion_constant(b, h, 1.0) / torsion_constant(b, h)) - 1
    assert predicted == pytest.approx(0.01109, abs=1e-5)
    assert abs(math.sqrt(_strip_torsion_constant(b, h, 5 / 6) / torsion_constant(b, h)) - 1) < 1e-3
    assert got == pytest.approx(predicted, abs=2.5e-3), (got, predicted)


def _uniform(model, resolution, n=10):
    sc = parse(published.scene(model=model, resolution=resolution, modes=n))
    return modes_at(build(sc.models[0], sc, MPI.COMM_WORLD), sc.rotation.speeds[0], n)


@pytest.mark.slow
def test_twisted_plate_with_a_tip_mass_agrees_with_the_solid():
    """The [tip_mass] (3e-3, its default inertia: spread over the tip section) on the tapered blade twisted
    0 → 90°, α = 6, δ = 0.5: the plate's tip-edge density sits on the twisted section (X₀ + zD); its first 4
    modes within 3e-4 of the solid's (measured +0.6e-5, +0.2e-5, +9.1e-5, +3.4e-5 at Q2 80x2 and 80x2x1;
    untwisted the same pair differs by ≤ 4.6e-6; the size of the solid's degree-1 geometry error, whose cells
    of Δθ = 1.125° hold Δθ²/6 = 6.4e-5 too little volume, docs/physics.md)."""
    def freqs(model, res):
        sc = parse(published.scene(model=model, resolution=res, twist_deg=90.0, tip_mass={"mass": 3e-3},
                                   alpha=6.0, delta=0.5, modes=4, **BLADE))
        return _freqs(modes_at(build(sc.models[0], sc, MPI.COMM_WORLD), sc.rotation.speeds[0], 4))
    np.testing.assert_allclose(freqs("plate", (80, 2)), freqs("solid3d", (80, 2, 1)), rtol=3e-4, atol=0)


@pytest.mark.slow
def test_the_shifter_couples_tension_and_twist_as_in_the_solid():
    """Where the plate first differed: a tensioned pretwisted blade.  Tapered, twisted 0 → 90°, α = 20 in
    nonlinear equilibrium (the tension untwists the blade): with the first-order shifter of the pull-back
    (forms/plate.py, C₁ = −G₀⁻¹G₁C) the plate Q2 80x4 is within 4.4e-5 of the solid Q2 160x4x1 over the
    first 4 modes (measured −8.8e-6, −4.2e-6, +4.4e-5, −2.3e-5; GEBT 16 cubic: −2.3e-5 … +2.1e-5); with the
    mid-surface pull-back alone (shifter=False) by up to 2.1e-4 (+8.4e-5, −0.7e-5, −1.07e-4, +2.1e-4),
    which refining the plate to 160x4 does not remove (it moves them by ≤ 1.9e-5)."""
    raw = published.scene(model="plate", resolution=(80, 4), twist_deg=90.0, alpha=20.0, modes=4, **BLADE)
    raw.setdefault("effects", {})["equilibrium"] = "nonlinear"
    sc = parse(raw)
    omega = sc.rotation.speeds[0]
    plate = lambda shifter: _freqs(modes_at(PlateDirector(sc.blade, sc.material, sc.rotation, sc.effects,
                                                          resolution=(80, 4), shifter=shifter), omega, 4))
    raw_solid = published.scene(resolution=(160, 4, 1), twist_deg=90.0, alpha=20.0, modes=4, **BLADE)
    raw_solid.setdefault("effects", {})["equilibrium"] = "nonlinear"
    ss = parse(raw_solid)
    solid = _freqs(modes_at(build(ss.models[0], ss, MPI.COMM_WORLD), omega, 4))
    with_shifter, without = plate(True) / solid - 1, plate(False) / solid - 1
    assert np.max(np.abs(with_shifter)) < 1.5e-4, with_shifter
    assert np.linalg.norm(with_shifter) < 0.4 * np.linalg.norm(without), (with_shifter, without)
