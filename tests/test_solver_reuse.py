"""The shared factorisation of K (issue 13): one numeric LU per speed of a sweep serves the eigen solve
of that speed and the Newton of the next (solvers/equilibrium.py, docs/solvers.md); the frequencies are
those of the unshared path (a fresh LU for each Newton iteration and for the spectral transformation)."""
import numpy as np
import pytest
from mpi4py import MPI
from petsc4py import PETSc

from rotblade.examples import OMEGA0, paper_scene
from rotblade.models.solid3d import Solid3D
from rotblade.scene import parse
from rotblade.solvers.eigen import EigenSolveError
from rotblade.solvers.options import command_line_options
from rotblade.study import SpeedSolver

FRACTIONS = [0.0, 0.5, 1.0]
EVENTS = ("MatLUFactorNum", "MatLUFactorSym", "MatCholFctrNum", "MatCholFctrSym")   # LU or LDLᵀ (the default)


def _sweep(options, fractions=FRACTIONS, coriolis=True, resolution=(20, 2, 1)):
    """Frequencies, LU counts and Newton iterations per speed of a sweep of the paper's solid (Q2)."""
    PETSc.Log.begin()
    events = [PETSc.Log.Event(n) for n in EVENTS]
    def count():                 # numeric, symbolic factorisations: LU and LDLᵀ together
        c = np.array([e.getPerfInfo()["count"] for e in events])
        return np.array([c[0] + c[2], c[1] + c[3]])
    sc = parse(paper_scene(effects={"coriolis": coriolis}, rotation={"speed_fractions": fractions}))
    out = []
    with command_line_options(options):
        m = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=2, resolution=resolution,
                    comm=MPI.COMM_WORLD)
        solver = SpeedSolver(m, 6)
        previous = None
        try:
            for f in fractions:
                c0 = count()
                res = solver.solve(f * OMEGA0, previous)
                out.append((np.array([x.frequency_rad_s for x in res.modes]), count() - c0,
                            res.equilibrium["iterations"] if res.equilibrium else 0,
                            max(x.backward_error for x in res.modes)))
                previous = f * OMEGA0 or None
        finally:
            solver.close()
    return out


@pytest.mark.parametrize("coriolis", [True, False], ids=["PEP", "EPS"])
def test_one_numeric_lu_per_sweep_speed_and_the_frequencies_of_the_unshared_path(coriolis):
    shared = _sweep([], coriolis=coriolis)
    unshared = _sweep(["-equilibrium_snes_mf_operator", "false"], coriolis=coriolis)
    # Ω = 0: the one LU of K(0), symbolic and numeric; each speed after it: one numeric LU, no symbolic
    assert list(shared[0][1]) == [1, 1]
    for freqs, lu, its, _ in shared[1:]:
        assert list(lu) == [1, 0], lu
        assert its >= 1
    # the unshared path factors K in every Newton iteration and once more for the eigen solve
    for (_, lu, its, _) in unshared[1:]:
        assert lu[0] == its + 1
    for (a, _, _, ea), (b, _, _, eb) in zip(shared, unshared):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=0)
        assert ea < 1e-9 and eb < 1e-9


def test_from_rest_one_lu_for_the_newton_and_one_for_the_modes():
    """A single speed from rest: the Newton factors the tangent at rest once and iterates on it
    (matrix-free operator, GMRES), the eigen solve factors K at the converged state."""
    (freqs, lu, its, err), = _sweep([], fractions=[1.0])
    (ref, lu_ref, its_ref, _), = _sweep(["-equilibrium_snes_mf_operator", "false"], fractions=[1.0])
    assert lu[0] == 2 and lu_ref[0] == its_ref + 1
    np.testing.assert_allclose(freqs, ref, rtol=1e-10, atol=0)


def _gyroscopic_after_a_sweep(model, speeds):
    """G at the last of `speeds` as the sweep leaves it (assembled at the first speed, rescaled after)
    and a fresh assembly of its form at that speed, in the same state."""
    for omega in speeds:
        _, G, _ = model.operators(omega)
    return G, _fresh(model, "gyroscopic")


def _fresh(model, name):
    """Form `name` assembled into a new matrix of dolfinx's pattern, in the model's current state."""
    from rotblade import compat
    A = compat.create_matrix(model.form(name))
    return compat.assemble_matrix(A, model.form(name), model.bcs, 0.0)


@pytest.mark.parametrize("case", ["solid", "plate_with_tip_body"])
def test_the_rescaled_coriolis_matrix_is_the_assembled_one(case):
    """G = B − Bᵀ is linear in Ω and, for the solid and the plate (a tip body riding on the face too),
    independent of the state (models/fem.py `_gyroscopic`): assembled once, rescaled for every later
    speed; it equals a fresh assembly at the sweep's last speed to round-off, with the state deformed."""
    from rotblade.registry import build
    solid = case == "solid"
    extra = {} if solid else {"tip_mass": {"mass": 0.5, "offset": [0.0, 0.01, 0.0]}}
    sc = parse(paper_scene(rotation={"speed_fractions": [0.0, 1.0]}, **extra,
                           model=[{"name": "m", "type": "solid3d" if solid else "plate",
                                   "resolution": [8, 2, 1] if solid else [8, 2]}]))
    model = build(sc.models[0], sc, MPI.COMM_WORLD)
    model.x.setRandom()                          # a deformed state: G must not depend on it
    model.x.scale(1e-3)
    assert model._state_free("gyroscopic")
    n0 = model.assembled.get("gyroscopic", 0)
    G, fresh = _gyroscopic_after_a_sweep(model, [0.3 * OMEGA0, 0.8 * OMEGA0, 2.5 * OMEGA0])
    assert model.assembled["gyroscopic"] - n0 == 1        # the sweep's three speeds: one assembly
    diff = fresh.copy()
    diff.axpy(-1.0, G)                           # G's pattern is a subset of dolfinx's (models/fem.py _assembled_once)
    assert diff.norm() <= 1e-14 * fresh.norm(), diff.norm() / fresh.norm()
    assert fresh.norm() > 0.0


@pytest.mark.parametrize("case", ["solid", "plate"])
def test_the_mass_and_coriolis_matrices_keep_only_their_nonzeros(case):
    """M and a state-free G are assembled once and kept without the explicit zeros of dolfinx's pattern,
    which couples every component of a node with every other (models/fem.py `_assembled_once`).  They
    are the assembled matrices entry for entry, their diagonal stays in the pattern, their products are
    bitwise those of the full pattern (each row summed in the same order), and they hold fewer entries:
    the solid's mass couples no two components, and G about z only x with y."""
    from rotblade.registry import build
    solid = case == "solid"
    sc = parse(paper_scene(rotation={"speed_fractions": [0.0, 1.0]},
                           model=[{"name": "m", "type": "solid3d" if solid else "plate",
                                   "resolution": [8, 2, 1] if solid else [8, 2]}]))
    model = build(sc.models[0], sc, MPI.COMM_WORLD)
    _, G, M = model.operators(OMEGA0)
    x = G.createVecs()[0]
    x.setRandom()
    for name, A in (("mass", M), ("gyroscopic", G)):
        full = _fresh(model, name)
        diff = full.copy()
        diff.axpy(-1.0, A)
        assert diff.norm() == 0.0
        y, z = A.createVecs()[1], full.createVecs()[1]
        A.mult(x, y), full.mult(x, z)
        assert np.array_equal(y.getArray(), z.getArray())
        ia, ja, _ = A.getValuesCSR()
        start = A.getOwnershipRange()[0]
        rows = np.repeat(np.arange(ia.size - 1), np.diff(ia)) + start
        assert np.count_nonzero(ja == rows) == ia.size - 1          # every row keeps its diagonal
        nnz, nnz_full = A.getInfo()["nz_used"], full.getInfo()["nz_used"]
        if solid:
            assert nnz <= nnz_full / (3 if name == "mass" else 4.5) + (ia.size - 1)   # + the diagonal
        else:
            assert nnz < nnz_full


@pytest.mark.parametrize("coriolis", [True, False], ids=["PEP", "EPS"])
def test_the_symmetric_factorisation_gives_the_frequencies_of_the_lu(coriolis):
    """The UFL models factor their symmetric tangent by MUMPS's LDLᵀ (models/fem.py, "cholesky") for the
    Newton and the shift-and-invert alike; LU instead (-equilibrium_pc_type lu -st_pc_type lu) gives the
    same frequencies to 1e-10 over a sweep from rest, with the same factorisation counts."""
    PETSc.Log.begin()
    chol = PETSc.Log.Event("MatCholFctrNum")
    before = chol.getPerfInfo()["count"]
    ldlt = _sweep([], coriolis=coriolis)
    assert chol.getPerfInfo()["count"] - before == sum(lu[0] for _, lu, _, _ in ldlt) > 0
    lu = _sweep(["-equilibrium_pc_type", "lu", "-st_pc_type", "lu"], coriolis=coriolis)
    for (a, na, _, ea), (b, nb, _, eb) in zip(ldlt, lu):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=0)
        assert list(na) == list(nb) and ea < 1e-9 and eb < 1e-9


@pytest.mark.parametrize("target", ["10", "-30"])
def test_a_nonzero_pep_target_factors_by_lu_and_finds_the_modes_of_the_default_path(target):
    """About a target σ ≠ 0 the PEP's shift-and-invert factors P(σ) = K + σG + σ²M, which the skew Coriolis
    matrix makes non-symmetric: the model's LDLᵀ default (right for P(0) = K) gives way to LU
    (solvers/eigen.py SYMMETRIC_ONLY).  With the LDLᵀ kept, TOAR returned lag 1 6.5e-4 off and real parts
    of 9.4e-4 |λ| (flagged flutter, absent) behind backward errors of 6e-11; with LU the frequencies are the
    default path's to 4.4e-12 and the real parts round-off (≤ 4.2e-13 |λ|), measured at Ω = ω0."""
    default = _speed([])
    shifted = _speed(["-pep_target", target])
    assert shifted.solver["options"]["st_pc_type"] == "lu"
    np.testing.assert_allclose([m.frequency_rad_s for m in shifted.modes],
                               [m.frequency_rad_s for m in default.modes], rtol=1e-10, atol=0)
    assert max(abs(m.real_part) / abs(m.eigenvalue) for m in shifted.modes) < 1e-11
    assert not any(m.flagged for m in shifted.modes)


def test_an_explicit_ldlt_about_a_nonzero_pep_target_is_an_error_not_another_matrix():
    """The same LDLᵀ asked for explicitly (a library caller's options; the CLI refuses it up front, exit 2,
    tests/test_faults.py) is an EigenSolveError naming the option, not modes of a symmetrised P(σ)."""
    with pytest.raises(EigenSolveError, match="-st_pc_type cholesky needs a symmetric matrix"):
        _speed(["-pep_target", "10", "-st_pc_type", "cholesky"])


def _speed(options, resolution=(20, 2, 1)):
    """The modes of the paper's solid (Q2, Coriolis) at ω0 from rest, under the PETSc `options`."""
    sc = parse(paper_scene(rotation={"speed_fractions": [1.0]}))
    with command_line_options(options):
        m = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=2, resolution=resolution,
                    comm=MPI.COMM_WORLD)
        solver = SpeedSolver(m, 6)
        try:
            return solver.solve(OMEGA0, None)
        finally:
            solver.close()
