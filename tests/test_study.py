"""One pipeline: every model type goes through the same study code — the one predictor, the one SNES
with its continuation, the one eigen interface — and implements the one model interface."""
import pytest

from rotblade import registry, study
from rotblade.examples import OMEGA0, paper_scene, run_study
from rotblade.models.interface import Model
from rotblade.scene import parse
from rotblade.solvers import equilibrium

#: every model type, at its cheapest sensible resolution (the paper's blade)
EVERY_TYPE = [{"name": "solid3d", "type": "solid3d", "degree": 1, "resolution": [8, 1, 1]},
              {"name": "plate", "type": "plate", "degree": 1, "resolution": [8, 1]},
              {"name": "gebt", "type": "gebt", "resolution": 2, "degree": 2},
              {"name": "ancf_continuum", "type": "ancf_continuum", "resolution": 2},
              {"name": "ancf_elastic_line", "type": "ancf_elastic_line", "resolution": 2},
              {"name": "ancf_elastic_line_hr", "type": "ancf_elastic_line_hr", "resolution": 2},
              {"name": "ancf_plate", "type": "ancf_plate", "resolution": 2}]


def test_every_model_type_is_covered_and_implements_the_interface():
    assert sorted(m["type"] for m in EVERY_TYPE) == sorted(registry.MODEL_TYPES)
    from mpi4py import MPI
    scene = parse(paper_scene(model=EVERY_TYPE))
    for spec in scene.models:
        model = registry.build(spec, scene, MPI.COMM_WORLD)
        assert isinstance(model, Model), spec.type
        assert model.type == spec.type and model.name == spec.name


def test_every_model_type_uses_the_one_predictor_and_the_one_snes(monkeypatch):
    """A spy on rotblade.study.predict and on the SNES wrapper sees every model type at the second
    speed with the first as the previous one: no model has a Newton or predictor of its own."""
    predicted, solved = [], []
    predict, solve = study.predict, equilibrium.EquilibriumSolver.solve
    monkeypatch.setattr(study, "predict", lambda model, omega, previous, earlier=None:
                        predicted.append((model.type, omega, previous)) or predict(model, omega, previous, earlier))
    monkeypatch.setattr(equilibrium.EquilibriumSolver, "solve", lambda self, omega, previous=None, **kw:
                        solved.append((self.problem.type, omega)) or solve(self, omega, previous, **kw))
    st = run_study(paper_scene(model=EVERY_TYPE, rotation={"speed_fractions": [0.0, 0.5, 1.0]},
                               output={"modes": 4}))
    assert not st.failures
    types = sorted(registry.MODEL_TYPES)
    assert sorted(t for t, omega, prev in predicted if omega == OMEGA0 and prev == 0.5 * OMEGA0) == types
    assert sorted(t for t, omega in solved if omega == OMEGA0) == types
    # and the predictor made the second Newton cheap for every model: one or two iterations
    for run in st.runs:
        assert run.speeds[2].equilibrium["iterations"] <= 2, (run.name, run.speeds[2].equilibrium)


def test_linear_equilibrium_is_one_solve_for_every_model_type():
    st = run_study(paper_scene(model=EVERY_TYPE, rotation={"speed_fractions": [1.0]},
                               effects={"equilibrium": "linear_prestress"}, output={"modes": 4}))
    assert not st.failures
    for run in st.runs:
        eq = run.speeds[0].equilibrium
        assert eq["method"] == "linear" and eq["iterations"] == 1, run.name


@pytest.mark.parametrize("cone_deg, scaled", [(0.0, True), (5.0, False)])
def test_predictor_scales_by_the_load_ratio_unless_that_raises_the_residual(cone_deg, scaled):
    """Flat blade: the displacement grows as Ω² and the scaled state is the better start; a coned
    blade bends back towards the plane of rotation and its displacement saturates, so scaling the
    0.5 ω0 equilibrium by 4 would overshoot: the predictor keeps the previous equilibrium."""
    import numpy as np
    from mpi4py import MPI
    a = np.radians(cone_deg)
    scene = parse(paper_scene(blade={"span_direction": [np.cos(a), 0.0, np.sin(a)]},
                              model=[{"name": "g", "type": "gebt", "resolution": 2, "degree": 3}]))
    model = registry.build(scene.models[0], scene, MPI.COMM_WORLD)
    study.equilibrate(model, 0.5 * OMEGA0)
    before = model.q.copy()
    study.predict(model, OMEGA0, 0.5 * OMEGA0)
    expected = model.q_ref + (4.0 if scaled else 1.0) * (before - model.q_ref)
    assert np.allclose(model.q, expected, rtol=1e-14, atol=0)


@pytest.mark.parametrize("spec", [EVERY_TYPE[2], EVERY_TYPE[0]], ids=["gebt", "solid3d"])
@pytest.mark.parametrize("fractions", [(0.5, 0.75, 1.0), (0.8, 0.9, 1.0), (2.0, 2.5, 3.0)])
def test_the_second_order_predictor_from_two_equilibria_is_far_closer_than_the_scaling(spec, fractions):
    """With an earlier equilibrium the predictor takes the parabola in s = Ω² through the undeformed blade
    (s = 0), the earlier and the previous equilibrium: its error is of third order in the step, the
    scaling's of second.  Against the converged equilibrium at the third speed (a flat blade) the parabola
    was measured 183-2470 × closer (GEBT 2 × p3; the solid Q1 8×1×1 alike): at least 100 × here."""
    import numpy as np
    from mpi4py import MPI
    scene = parse(paper_scene(model=[spec]))
    model = registry.build(scene.models[0], scene, MPI.COMM_WORLD)
    (earlier, previous, omega), states = (f * OMEGA0 for f in fractions), []
    for w in (earlier, previous, omega):
        study.equilibrate(model, w)
        states.append(model.save_state())
    converged = states[2].getArray().copy()

    def error(*earlier_state):
        model.restore_state(states[1])
        study.predict(model, omega, previous, *earlier_state)
        return np.linalg.norm(model.x.getArray() - converged) / np.linalg.norm(converged)
    first, second = error(), error((earlier, states[0]))
    assert 0 < 100 * second < first, (first, second)


@pytest.mark.parametrize("spec", EVERY_TYPE, ids=[m["type"] for m in EVERY_TYPE])
def test_the_modes_described_together_are_each_described_alone(spec):
    """modes_data(V) of a speed's modes as columns (one pass: models/labels.describe_many, GEBT's batched
    section fit) gives every mode the shares and signature it has as a column of its own."""
    import numpy as np
    from mpi4py import MPI
    scene = parse(paper_scene(model=[spec]))
    model = registry.build(scene.models[0], scene, MPI.COMM_WORLD)
    modes = study.modes_at(model, OMEGA0, 5)
    V = np.column_stack([m.vector for m in modes])
    together = model.modes_data(V)
    for j, (shares, signature, parts) in enumerate(together):
        alone = model.modes_data(V[:, j:j + 1])[0]
        assert shares == pytest.approx(alone[0], rel=1e-13, abs=1e-15)
        np.testing.assert_allclose(signature, alone[1], rtol=1e-13, atol=1e-15 * np.abs(signature).max())
        assert sum(shares.values()) <= 1.0 + 1e-12 and max(shares.values()) > 0.5


def test_a_finished_model_is_destroyed_and_nothing_piles_up_speed_by_speed(monkeypatch, capfd):
    """petsc4py does not destroy an object Python drops: it sets it aside on the object's communicator until a
    collective PETSc.garbage_cleanup, and dolfinx frees a mesh's communicator with the mesh, so what was set
    aside there stays for good.  The study destroys every model it has finished with (its matrices freed:
    before, a batch of the demo's solid kept 60 MB a scene), and its run, of 2 speeds or of 5, sets nothing
    aside (before: a state vector and two more a speed, and a beam's tangent matrix)."""
    import re
    from petsc4py import PETSc
    from rotblade.models import fem
    from rotblade.models.beams import base

    def aside(model):                       # the objects set aside on the model's communicator
        capfd.readouterr()
        PETSc.garbage_view(model.mesh.comm if hasattr(model, "mesh") else model.comm)
        return int(re.search(r"Total entries: (\d+)", capfd.readouterr().out)[1])
    at_build, during = {}, {}
    build = registry.build

    def spy_build(spec, scene, comm):
        model = build(spec, scene, comm)
        at_build[id(model)] = aside(model)
        return model
    monkeypatch.setattr(registry, "build", spy_build)
    for cls in (fem.FiniteElementModel, base.BeamModel):
        def spy(self, destroy=cls.destroy):
            during.setdefault(self.type, []).append(aside(self) - at_build[id(self)])
            matrices = list(getattr(self, "_mats", {}).values())
            destroy(self)
            assert all(A.handle == 0 for A in matrices)                    # the UFL models' K, M, G
            assert hasattr(self, "mesh") or self.x.handle == 0              # a beam's state
        monkeypatch.setattr(cls, "destroy", spy)
    for n in (2, 5):
        run_study(paper_scene(model=EVERY_TYPE, rotation={"speed_fractions": [k / (n - 1) for k in range(n)]}))
    assert sorted(during) == sorted(registry.MODEL_TYPES)
    assert all(counts == [0, 0] for counts in during.values()), during
