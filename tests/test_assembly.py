"""compat.CellAssembler: a stiffness assembled again and again into one matrix, inserted through PETSc's
COO map instead of dolfinx's MatSetValuesLocal (issue 13).  The kernels, cells, coefficients and
coordinates are dolfinx's, so the matrix is dolfinx's but for the order of each entry's sum: both are
held to products equal to 1e-15 of their norm (measured 4.4e-17 on the demo's solid tangent)."""
import numpy as np
import pytest

from rotblade import compat
from rotblade.examples import OMEGA0, paper_scene

PRODUCT_TOLERANCE = 1e-15


def _model(kind, **sections):
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import parse
    spec = {"solid3d": {"type": "solid3d", "degree": 2, "resolution": [8, 2, 1]},
            "plate": {"type": "plate", "degree": 2, "resolution": [8, 2]}}[kind]
    scene = parse(paper_scene(model=[spec], **sections))
    return registry.build(scene.models[0], scene, MPI.COMM_WORLD)


def _products_differ(A, B):
    """max over random vectors of ‖Ax − Bx‖ / ‖Ax‖."""
    x, y = A.createVecs()
    z = y.duplicate()
    worst = 0.0
    for seed in range(3):
        x.setArray(np.random.default_rng(seed).standard_normal(x.getLocalSize()))
        A.mult(x, y)
        B.mult(x, z)
        z.axpy(-1.0, y)
        worst = max(worst, z.norm() / y.norm())
    return worst


def _deformed(model, omega):
    """The model at its equilibrium at omega (a state u ≠ 0, the tangent's coefficient)."""
    from rotblade import study
    study.equilibrate(model, omega)


@pytest.mark.parametrize("kind", ["solid3d", "plate"])
def test_the_cell_assembler_gives_dolfinxs_tangent_at_every_state(kind):
    """The tangent at rest and again at the deformed state of 3 ω0 (its coefficient u and the speed
    changed): the kept assembler follows both, and equals dolfinx's assembly of the same form."""
    model = _model(kind)
    a = model.form("tangent")
    A, B = compat.create_matrix(a), compat.create_matrix(a)
    assembler = compat.matrix_assembler(A, a, model.bcs, 1.0)
    assert isinstance(assembler, compat.CellAssembler)
    model.set_speed(0.0)
    assembler()
    at_rest = A.copy()
    compat.assemble_matrix(B, a, model.bcs, 1.0)
    assert _products_differ(A, B) < PRODUCT_TOLERANCE
    _deformed(model, 3 * OMEGA0)
    assembler()
    compat.assemble_matrix(B, a, model.bcs, 1.0)
    assert _products_differ(A, B) < PRODUCT_TOLERANCE
    assert _products_differ(A, at_rest) > 1e-6          # the state did change the tangent


def test_bc_rows_and_columns_hold_only_the_diagonal():
    """dolfinx keeps explicit zeros in the bc rows and columns; the COO pattern leaves them out, and the
    diagonal there is the one asked for (1 for a stiffness, so K's bc block is the identity)."""
    model = _model("solid3d")
    a = model.form("tangent")
    A = compat.create_matrix(a)
    compat.matrix_assembler(A, a, model.bcs, 1.0)()
    dofs = np.concatenate([bc.dof_indices()[0] for bc in model.bcs])
    start = A.getOwnershipRange()[0]
    for row in dofs[:12]:
        cols, vals = A.getRow(start + row)
        assert list(cols) == [start + row] and list(vals) == [1.0]
    B = compat.create_matrix(a)
    compat.assemble_matrix(B, a, model.bcs, 1.0)
    assert A.getInfo()["nz_used"] < B.getInfo()["nz_used"]


def test_forms_it_does_not_take_go_to_dolfinxs_assembler(monkeypatch):
    """A tip body adds a boundary integral to the solid's tangent: dolfinx assembles it.  Above
    COO_MAX_ENTRIES element values (the memory the map would hold) dolfinx does too; either way the
    model's frequencies are those of the COO path."""
    tip = _model("solid3d", tip_mass={"mass": 50.0})
    assert not compat.CellAssembler.takes(compat.create_matrix(tip.form("tangent")), tip.form("tangent"))
    model = _model("solid3d")
    a = model.form("tangent")
    assert compat.CellAssembler.takes(compat.create_matrix(a), a)
    monkeypatch.setattr(compat, "COO_MAX_ENTRIES", 8 * 2 * 1 * 81 ** 2 - 1)     # one value too many
    assert not compat.CellAssembler.takes(compat.create_matrix(a), a)


@pytest.mark.parametrize("speeds, coo", [(2, False), (6, True)])
def test_only_a_sweep_of_several_speeds_pays_the_coo_set_up(speeds, coo):
    """The COO map's set-up (0.12 s once per matrix on the demo's solid) pays back after about five
    assemblies: a run of 2 speeds keeps dolfinx's insertion (its pattern, bc entries and all), a sweep of
    fem.COO_MIN_SPEEDS = 6 inserts the tangent through the map (no bc entries but the diagonal)."""
    from rotblade import study
    model = _model("solid3d", rotation={"speed_fractions": list(np.linspace(0.0, 1.0, speeds))})
    study.modes_at(model, OMEGA0, 4)
    a = model.form("tangent")
    B = compat.assemble_matrix(compat.create_matrix(a), a, model.bcs, 1.0)
    K = model.create_matrix()
    assert (K.getInfo()["nz_used"] < B.getInfo()["nz_used"]) == coo
    assert _products_differ(K, B) < PRODUCT_TOLERANCE


def test_the_frequencies_do_not_depend_on_the_insertion(monkeypatch):
    """The solid at ω0 with Coriolis, the study's whole path (Newton on the lagged LU, the shared
    factorisation, PEP): COO insertion and dolfinx's give the same frequencies to round-off and the
    equilibrium's tolerance (‖R‖ ≤ 1e-9 of the load: the two Newton paths end at states that differ
    within it), measured 1.0e-12 relative at most on an Intel Xeon, 5.7e-12 on an AMD EPYC (OpenBLAS picks
    other kernels, so the Newton paths round differently)."""
    from rotblade import study
    from rotblade.models import fem

    def frequencies():
        model = _model("solid3d")
        return np.array([m.frequency_rad_s for m in study.modes_at(model, [0.5 * OMEGA0, OMEGA0], 6)[-1]])
    monkeypatch.setattr(fem, "COO_MIN_SPEEDS", 1)         # the COO path for this two-speed scene too
    coo = frequencies()
    monkeypatch.setattr(compat, "COO_MAX_ENTRIES", 0)
    dolfinx_insertion = frequencies()
    np.testing.assert_allclose(coo, dolfinx_insertion, rtol=2e-11)
