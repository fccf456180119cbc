"""Bad input and faults, each a case of VALIDATION_CASES: what the scene changes, the exit status of
`rotblade run` and what it must say.  The constant is the source of the docs table "bad input and
faults" (id, expected exit, description), so every case carries a one-line description.

Exit 2 cases are refused before anything is computed and write nothing; the others run.
"""
import copy
import csv
import json
from typing import NamedTuple

import pytest

from conftest import run_cli
from rotblade.examples import OMEGA0, paper_scene, write_toml

GEBT = {"name": "gebt", "type": "gebt", "resolution": 4, "degree": 3}      # the paper's 72 DOFs
SMALL_SOLID = {"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [10, 2, 1]}


class Case(NamedTuple):
    id: str
    changes: dict          # sections of the scene replaced or updated (rotblade.examples.paper_scene)
    exit: int              # exit status of `rotblade run`
    description: str       # what rotblade does, one line (the docs table)
    stderr: str = ""       # text the error output must contain
    args: tuple = ()       # extra command-line arguments
    check: object = None   # check(out folder) of what was written
    env: dict = {}         # environment variables of the run


def _rows(out):
    return list(csv.DictReader(open(out / "frequencies.csv")))


def _divergent(n, omega):
    """n rows at `omega` say "divergent" with frequency 0 and growth rate Re λ > 0, as results.json."""
    def check(out):
        rows = [r for r in _rows(out) if float(r["omega"]) == pytest.approx(omega)]
        bad = [r for r in rows if r["stability"] != "stable"]
        assert len(bad) == n and all(r["stability"] == "divergent" for r in bad)
        assert all(float(r["frequency_rad_s"]) == 0.0 and float(r["growth_rate_1_s"]) > 0 for r in bad)
        rates = sorted(float(r["growth_rate_1_s"]) for r in bad)
        assert len(set(rates)) == n                       # each ± pair once
        doc = json.load(open(out / "results.json"))
        modes = [m for run in doc["models"] for s in run["speeds"] if s["omega"] == pytest.approx(omega)
                 for m in s["modes"]]
        assert sorted(m["growth_rate_1_s"] for m in modes if m["stability"] == "divergent") == rates
        assert all(abs(float(r["growth_rate_1_s"])) < 1e-6 * float(r["frequency_rad_s"])
                   for r in rows if r["stability"] == "stable")
    return check


VALIDATION_CASES = [
    # -- the blade's frame (item 9) -----------------------------------------------------------
    Case("width-parallel-span", {"blade": {"width_direction": [1.0, 0.0, 0.0]}}, 2,
         "width_direction along span_direction: no frame, refused",
         "[blade] width_direction = [1.0, 0.0, 0.0]: must not be parallel to span_direction"),
    Case("width-opposite-span", {"blade": {"span_direction": [0.0, 0.0, 2.0], "width_direction": [0.0, 0.0, -1.0]}},
         2, "width_direction opposite to span_direction: refused", "must not be parallel to span_direction"),
    Case("width-nearly-parallel", {"blade": {"width_direction": [1.0, 1e-8, 0.0]}}, 2,
         "width_direction within 1e-6 rad of span_direction: refused", "(angle 1e-08 rad, needs > 1e-06 rad)"),
    Case("span-zero", {"blade": {"span_direction": [0.0, 0.0, 0.0]}}, 2,
         "zero span_direction: refused", "[blade] span_direction = [0.0, 0.0, 0.0]: must be a non-zero vector"),
    Case("width-zero", {"blade": {"width_direction": [0, 0, 0]}}, 2,
         "zero width_direction: refused", "[blade] width_direction = [0, 0, 0]: must be a non-zero vector"),
    Case("rotation-axis-zero", {"rotation": {"axis": [0.0, 0.0, 0.0]}}, 2,
         "zero rotation axis: refused", "[rotation] axis = [0.0, 0.0, 0.0]: must be a non-zero vector"),
    Case("directions-any-length", {"blade": {"span_direction": [5.0, 0.0, 0.0], "width_direction": [3.0, 1e300, 0.0]},
                                   "rotation": {"axis": [0.0, 0.0, 1e-300]}, "model": [GEBT]}, 0,
         "directions of any length and a width direction not normal to the span: normalised, solved"),
    # -- sizes: memory and modes, checked before anything is built (items 6 and 12) --------------
    Case("solid-million-cells", {"model": [{"name": "s", "type": "solid3d", "resolution": [1000000, 1, 1]}]}, 2,
         "a solid of 54 million DOFs: the memory estimate exceeds what the machine has, refused at once",
         "[model.0] resolution = [1000000, 1, 1]: 54 000 027 DOFs, ~"),
    Case("gebt-million-elements", {"model": [{"name": "g", "type": "gebt", "resolution": 1000000}]}, 2,
         "GEBT of 12 million DOFs (dense numpy matrices): refused at once with its estimate",
         "[model.0] resolution = 1000000: 12 000 000 DOFs, ~"),
    Case("plate-degree-nine", {"model": [{"name": "p", "type": "plate", "degree": 9, "resolution": [800, 40]}]}, 2,
         "a plate of degree 9 on 800 × 40 cells: refused with the estimate", "[model.0] resolution = [800, 40], "
         "degree = 9: 15 597 366 DOFs"),
    Case("memory-limit", {}, 2, "ROTBLADE_MEMORY_LIMIT below the estimate: refused, naming the limit",
         "more than the 1.05 MB allowed by ROTBLADE_MEMORY_LIMIT; use a coarser resolution or --force",
         env={"ROTBLADE_MEMORY_LIMIT": "1M"}),
    Case("memory-limit-forced", {}, 0, "the same with --force: run", args=("--force",),
         env={"ROTBLADE_MEMORY_LIMIT": "1M"}),
    Case("modes-more-than-dofs", {"output": {"modes": 1000000}}, 2,
         "more modes than GEBT's 72 DOFs: refused before solving",
         "[output] modes = 1000000: [model.0] 'gebt' (gebt, 72 DOFs) delivers at most 72 modes"),
    Case("modes-every-dof", {"output": {"modes": 72}}, 0, "as many modes as the beam's DOFs: all delivered"),
    Case("modes-solid-pep", {"model": [{"name": "s", "type": "solid3d", "resolution": [2, 1, 1]}],
                             "rotation": {"speed_fractions": [0.0, 0.5]}, "output": {"modes": 51}}, 2,
         "a Coriolis solve asking for more than (free DOFs − 8)/2 modes: refused",
         "[output] modes = 51: [model.0] 's' (solid3d, 135 DOFs, 27 held at the root) delivers at most 50 modes"),
    Case("modes-solid-eps", {"model": [{"name": "s", "type": "solid3d", "resolution": [2, 1, 1]}],
                             "output": {"modes": 109}}, 2,
         "at Ω = 0 more modes than free DOFs: refused", "delivers at most 108 modes (SLEPc EPS: one per free DOF)"),
    Case("modes-forced", {"output": {"modes": 73}}, 2, "--force does not lift the modes limit",
         "delivers at most 72 modes", args=("--force",)),
    # -- unstable modes (item 13) -------------------------------------------------------------
    Case("gebt-divergent", {"rotation": {"speed_fractions": [3.0]},
                            "effects": {"coriolis": False, "equilibrium": "none"}}, 1,
         "GEBT at 3 ω0 with spin softening but no prestress: the lag pair diverges, one row 'divergent' "
         "with its growth rate √(Ω² − ω_lag²); exit 1 with one line",
         "gebt at Ω = 81.06 rad/s: 1 unstable mode (1 divergent), growth rates 76.6 1/s",
         check=_divergent(1, 3 * OMEGA0)),
    Case("solid-divergent-pep", {"model": [SMALL_SOLID], "rotation": {"speed_fractions": [3.0]},
                                 "effects": {"equilibrium": "none"}}, 1,
         "solid (SLEPc PEP) spinning at 3 ω0 with no prestress: the divergent ± pair is one row, the "
         "growing one; exit 1", "solid3d at Ω = 81.06 rad/s: 1 unstable mode (1 divergent)",
         check=_divergent(1, 3 * OMEGA0)),
]

ACCEPTED_FREQUENCIES = {"directions-any-length"}    # cases whose frequencies equal the plain scene's


def case_scene(case):
    """The paper's blade with the case's changes, at Ω = 0 (GEBT unless the case names a model)."""
    base = paper_scene(model=[GEBT], rotation={"speed_fractions": [0.0]}, output={"modes": 6})
    changes = copy.deepcopy(case.changes)
    for name, value in changes.items():
        if isinstance(value, dict) and isinstance(base.get(name), dict):
            if "speeds" in value:
                base[name].pop("speed_fractions", None)
            base[name].update(value)
        else:
            base[name] = value
    return base


def _frequencies(folder):
    return [float(r["frequency_rad_s"]) for r in csv.DictReader(open(folder / "frequencies.csv"))]


@pytest.mark.parametrize("case", VALIDATION_CASES, ids=[c.id for c in VALIDATION_CASES])
def test_validation_case(tmp_path, monkeypatch, case):
    for k, v in case.env.items():
        monkeypatch.setenv(k, v)
    scene = write_toml(tmp_path / "scene.toml", case_scene(case))
    out = tmp_path / "out"
    r = run_cli(["run", str(scene), "--out", str(out), "--quiet", *case.args])
    assert r.returncode == case.exit, r.stderr
    assert case.stderr in r.stderr, r.stderr
    if case.exit == 2:
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        assert len(lines) == 1, r.stderr
        assert not out.exists()
    else:
        assert (out / "frequencies.csv").exists() and (out / "results.json").exists()
    if case.check:
        case.check(out)
    if case.id in ACCEPTED_FREQUENCIES:
        plain = write_toml(tmp_path / "plain.toml", case_scene(Case("plain", {"model": [GEBT]}, 0, "")))
        assert run_cli(["run", str(plain), "--out", str(tmp_path / "plain"), "--quiet"]).returncode == 0
        assert _frequencies(out) == pytest.approx(_frequencies(tmp_path / "plain"), rel=1e-10)


def test_every_case_has_an_id_and_a_description():
    ids = [c.id for c in VALIDATION_CASES]
    assert len(set(ids)) == len(ids)
    assert all(c.description and "\n" not in c.description for c in VALIDATION_CASES)


# -- the eigen solvers' side of unstable modes -----------------------------------------------------
def test_pep_lists_a_divergent_pair_once_as_the_dense_path_does():
    """SLEPc's PEP kept Im λ ≥ 0, so a real pair ±a came out twice (the −a member labelled 'axial');
    now the same modes as the dense solve of the same operators: +a once, then the stable ones."""
    import numpy as np
    from rotblade.models.solid3d import Solid3D
    from rotblade.scene import parse
    from rotblade.solvers.eigen import solve_modes
    from rotblade.study import equilibrate
    sc = parse(case_scene(Case("", {"model": [SMALL_SOLID], "effects": {"equilibrium": "none"}}, 0, "")))
    model = Solid3D(sc.blade, sc.material, sc.rotation, sc.effects, degree=2, resolution=(10, 2, 1))
    omega = 3 * OMEGA0
    equilibrate(model, omega)
    K, G, M = model.operators(omega)
    pep = solve_modes(K, M, G, nmodes=6).modes
    from conftest import dense_array
    ref = solve_modes(dense_array(K), dense_array(M), dense_array(G), nmodes=6, method="dense").modes
    assert [m.stability for m in pep] == [m.stability for m in ref] == ["divergent"] + ["stable"] * 5
    np.testing.assert_allclose([m.eigenvalue.real for m in pep[:1]], [ref[0].eigenvalue.real], rtol=1e-8)
    np.testing.assert_allclose([m.frequency_rad_s for m in pep[1:]], [m.frequency_rad_s for m in ref[1:]],
                               rtol=1e-5)        # the dense path is not Rayleigh-refined (a thin solid)


@pytest.mark.parametrize("method", ["dense", "slepc"])
def test_flutter_pair_is_two_rows_growing_first(method):
    """A gyroscopic system of two negative stiffnesses, K = diag(−1, −4), M = 1, G = 2J: λ⁴ − λ² + 4 = 0
    has the quadruple ±(a ± ib), λ² = (1 ± i√15)/2: the two members with Im λ > 0, λ = a + ib growing
    and −λ̄ decaying, are both 'flutter', the growing one first.  Stable blocks pad the system so
    the SLEPc path has room for its subspace."""
    import numpy as np
    from rotblade.solvers.eigen import solve_modes
    n = 12
    K, G, M = np.diag([-1.0, -4.0] + [float(k) for k in range(10, 10 + n - 2)]), np.zeros((n, n)), np.eye(n)
    G[0, 1], G[1, 0] = 2.0, -2.0
    modes = solve_modes(K, M, G, nmodes=3, method=method).modes
    lam = np.sqrt((1 + 1j * np.sqrt(15)) / 2)                  # λ² = (1 ± i√15)/2
    assert [m.stability for m in modes[:2]] == ["flutter", "flutter"] and modes[2].stability == "stable"
    assert modes[0].growth_rate == pytest.approx(abs(lam.real), rel=1e-8)
    assert modes[1].growth_rate == pytest.approx(-abs(lam.real), rel=1e-8)
    assert modes[0].frequency_rad_s == pytest.approx(modes[1].frequency_rad_s, rel=1e-8)
    assert modes[0].frequency_rad_s == pytest.approx(abs(lam.imag), rel=1e-8)


def test_batch_records_unstable_modes_and_exits_1(tmp_path):
    """`rotblade batch`: the scene with divergent modes is computed and written (status ok), its
    manifest entry lists the speed's line, the batch exits 1; a rerun skips it and still exits 1."""
    case = next(c for c in VALIDATION_CASES if c.id == "gebt-divergent")
    scene = write_toml(tmp_path / "div.toml", case_scene(case))
    for action in ("computed", "skipped"):
        r = run_cli(["batch", str(scene), "--out", str(tmp_path / "b"), "--quiet"])
        assert r.returncode == 1, r.stderr
        entry = json.load(open(tmp_path / "b" / "manifest.json"))["scenes"][0]
        assert entry["status"] == "ok" and entry["action"] == action
        assert len(entry["unstable"]) == 1 and case.stderr in entry["unstable"][0]


# -- rotblade.sizing: the formulas behind the size checks, against the built models -----------------
SIZED_MODELS = [  # (type, options): small meshes of every type, degrees and root conditions
    ("solid3d", {"degree": 1, "resolution": [3, 2, 1]}),
    ("solid3d", {"degree": 2, "resolution": [4, 2, 1]}),
    ("solid3d", {"degree": 3, "resolution": [2, 1, 2]}),
    ("plate", {"degree": 1, "resolution": [5, 2]}),
    ("plate", {"degree": 2, "resolution": [4, 3]}),
    ("gebt", {"resolution": 4, "degree": 3}),
    ("gebt", {"resolution": 5}),
    ("ancf_continuum", {"resolution": 3}),
    ("ancf_elastic_line", {"resolution": 4, "root_constraints": "clamped"}),
    ("ancf_elastic_line_hr", {"resolution": 2}),
    ("ancf_plate", {"resolution": 3}),
    ("ancf_plate", {"resolution": 2, "root_constraints": "clamped"}),
]


def _built(mtype, opts):
    from mpi4py import MPI
    from rotblade import registry
    from rotblade.scene import parse
    sc = parse(paper_scene(model=[{"name": "m", "type": mtype, **opts}], rotation={"speed_fractions": [0.0]},
                           output={"modes": 1}))
    return registry.build(sc.models[0], sc, MPI.COMM_WORLD)


@pytest.mark.parametrize("mtype,opts", SIZED_MODELS, ids=[f"{t}-{i}" for i, (t, _) in enumerate(SIZED_MODELS)])
def test_dof_formula_is_the_models_ndofs(mtype, opts):
    """sizing.dofs is model.ndofs; for the FE models `held` is the number of Dirichlet rows (zero
    diagonal in M) and the sparsity formula is the number of nonzeros of K in dolfinx's pattern (the
    pattern of every stiffness above compat.COO_MAX_ENTRIES element values, the sizes sizing is for;
    below it, in a sweep of fem.COO_MIN_SPEEDS speeds, compat.CellAssembler's K holds fewer: its bc rows and columns only their diagonal)."""
    import numpy as np
    from rotblade import sizing
    model = _built(mtype, opts)
    n, held = sizing.dofs(mtype, opts)
    assert n == model.ndofs
    if mtype in sizing.FE_MODELS:
        from rotblade import compat
        K, _, M = model.operators(0.0)
        assert held == int(np.sum(M.getDiagonal().getArray() == 0.0))
        a = model.form("tangent")
        dolfinx_pattern = compat.assemble_matrix(compat.create_matrix(a), a, model.bcs, 1.0)
        assert sizing.sparsity(mtype, opts) == dolfinx_pattern.getInfo()["nz_used"]
        assert K.getInfo()["nz_used"] <= dolfinx_pattern.getInfo()["nz_used"]
    else:
        assert held == 0


def test_defaults_are_the_constructors():
    """The defaults sizing assumes where a scene leaves resolution or degree out are the models'."""
    import inspect
    from rotblade import sizing
    from rotblade.models.beams import MODELS
    from rotblade.models.beams.base import BeamModel
    from rotblade.models.beams.ancf import ANCFModel
    from rotblade.models.plate import PlateDirector
    from rotblade.models.solid3d import Solid3D

    def defaults(f):
        return {k: p.default for k, p in inspect.signature(f).parameters.items() if p.default is not p.empty}
    for mtype, cls in (("solid3d", Solid3D), ("plate", PlateDirector)):
        d = defaults(cls.__init__)
        assert sizing.DEFAULTS[mtype] == {"degree": d["degree"], "resolution": tuple(d["resolution"])}
    assert sizing.DEFAULTS["gebt"] == {"resolution": defaults(BeamModel.__init__)["resolution"],
                                       "degree": defaults(MODELS["gebt"]._setup)["degree"]}
    for mtype in ("ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr", "ancf_plate"):
        assert sizing.DEFAULTS[mtype] == {"resolution": defaults(BeamModel.__init__)["resolution"],
                                          "root_constraints": defaults(ANCFModel._setup)["root_constraints"]}


FILL_CASES = [("solid3d", 2, [40, 4, 1]), ("solid3d", 1, [8, 8, 8]), ("solid3d", 2, [20, 8, 2]),
              ("plate", 2, [80, 4]), ("plate", 1, [60, 60])]


@pytest.mark.parametrize("mtype,degree,res", FILL_CASES, ids=[f"{t}-{d}-{'x'.join(map(str, r))}" for t, d, r in FILL_CASES])
def test_nested_dissection_estimates_mumps_fill(mtype, degree, res):
    """The factor entries of sizing's nested dissection are within a factor of 2.5 of MUMPS' own
    count (INFOG(20)) of the LU it computes for the eigen solve, for bars, slabs and cubes."""
    from slepc4py import SLEPc
    from rotblade import sizing
    from rotblade.solvers.eigen import EPS_DEFAULTS
    from rotblade.solvers.options import petsc_options
    opts = {"degree": degree, "resolution": res}
    K, _, M = _built(mtype, opts).operators(0.0)
    eps = SLEPc.EPS().create()
    eps.setOperators(K, M)
    eps.setDimensions(2)
    with petsc_options("", EPS_DEFAULTS):
        eps.setFromOptions()
    eps.solve()
    mumps = eps.getST().getKSP().getPC().getFactorMatrix().getMumpsInfog(20)
    eps.destroy()
    assert 1 / 2.5 < mumps / sizing.factor_entries(mtype, opts) < 2.5


def test_pep_mode_limit_keeps_clear_of_the_held_dofs():
    """At the PEP's limit, (free − 8)/2 modes, no spurious eigenvalue of the held (Dirichlet) rows
    comes out (measured: from free/2 − 2 modes on they do, as huge real λ, see rotblade.sizing)."""
    import numpy as np
    from rotblade import sizing
    from rotblade.solvers.eigen import solve_modes
    free, held = 40, 10
    n = free + held
    rng = np.random.default_rng(0)
    K = np.diag(np.r_[np.linspace(1.0, 4.0, free), np.ones(held)])
    M = np.diag(np.r_[np.ones(free), np.zeros(held)])
    A = np.zeros((n, n))
    A[:free, :free] = 0.05 * rng.standard_normal((free, free))
    G = A - A.T
    limit = sizing.mode_limit("PEP", n, held)
    assert limit == 16
    ok = solve_modes(K, M, G, nmodes=limit, method="slepc").modes
    assert len(ok) == limit and max(abs(m.eigenvalue) for m in ok) < 3
    assert all(m.stability == "stable" for m in ok)


def test_ulimit_is_the_limit_of_one_process(tmp_path):
    """Under `ulimit -v` (RLIMIT_AS, a batch system's memory cap) a model that fits the machine but
    not the process is refused with exit 2 naming the limit, instead of a MemoryError traceback."""
    import resource
    import subprocess
    from rotblade.examples import mpi_env, rotblade_command
    from rotblade import sizing
    from rotblade.models.spec import Effects
    solid = {"name": "s", "type": "solid3d", "degree": 2, "resolution": [320, 8, 2]}
    need = sizing.estimate("solid3d", solid, Effects(), (0.0, OMEGA0), 6).address_space
    cap = 2 ** 30
    if not need > cap or need > sizing.available().node:
        pytest.skip(f"the test needs a model between 1 GiB and what this machine has (it takes {need:.3g} B)")
    scene = write_toml(tmp_path / "s.toml", case_scene(Case("", {"model": [solid]}, 2, "")))
    r = subprocess.run(rotblade_command() + ["run", str(scene), "--out", str(tmp_path / "o")], capture_output=True,
                       text=True, env=mpi_env(), timeout=300,
                       preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_AS, (cap, cap)))
    assert r.returncode == 2, r.stderr
    assert "one process may address (ulimit)" in r.stderr and "1.07 GB" in r.stderr
    assert not (tmp_path / "o").exists()


def test_batch_refuses_a_scene_too_large_unless_forced(tmp_path, monkeypatch):
    """`rotblade batch`: a scene over the memory limit is 'invalid' with the estimate in the manifest
    (exit 2) and nothing computed; with --force it runs."""
    monkeypatch.setenv("ROTBLADE_MEMORY_LIMIT", "1M")
    scene = write_toml(tmp_path / "s.toml", case_scene(Case("", {}, 0, "")))
    r = run_cli(["batch", str(scene), "--out", str(tmp_path / "b"), "--quiet"])
    assert r.returncode == 2, r.stderr
    entry = json.load(open(tmp_path / "b" / "manifest.json"))["scenes"][0]
    assert entry["status"] == "invalid" and "allowed by ROTBLADE_MEMORY_LIMIT" in entry["error"]
    assert not (tmp_path / "b" / "s").exists()
    r = run_cli(["batch", str(scene), "--out", str(tmp_path / "b"), "--quiet", "--force"])
    assert r.returncode == 0, r.stderr
    assert json.load(open(tmp_path / "b" / "manifest.json"))["scenes"][0]["status"] == "ok"


def test_memory_under_mpirun_is_shared_by_fe_ranks_and_repeated_by_beam_ranks(monkeypatch):
    """4 ranks, 2 on this node: a FE model's memory is split over the ranks (half of it here, plus
    two processes' base), a numpy beam's is computed on every rank (twice here)."""
    from rotblade import sizing
    from rotblade.models.spec import Effects
    args = (Effects(), (0.0, OMEGA0), 6)
    solid, beam = ("solid3d", {"resolution": [80, 4, 1]}), ("gebt", {"resolution": 100})
    serial = {m[0]: sizing.memory(*m, *args) for m in (solid, beam)}
    monkeypatch.setenv("OMPI_COMM_WORLD_SIZE", "4")
    monkeypatch.setenv("OMPI_COMM_WORLD_LOCAL_SIZE", "2")
    assert sizing.ranks() == (4, 2)
    base = sizing.MEMORY_FIT["base"]
    node, proc = sizing.memory(*solid, *args)
    assert node == pytest.approx(2 * base + (serial["solid3d"][0] - base) / 2)
    assert proc == pytest.approx(base + (serial["solid3d"][0] - base) / 4)
    node, proc = sizing.memory(*beam, *args)
    assert node == pytest.approx(2 * serial["gebt"][0]) and proc == pytest.approx(serial["gebt"][0])


@pytest.mark.parametrize("text,value", [("8G", 8 * 2 ** 30), ("512M", 512 * 2 ** 20), ("1.5GiB", 1.5 * 2 ** 30),
                                        ("123456", 123456), ("2 TB", 2 * 2 ** 40), ("lots", None)])
def test_memory_limit_syntax(text, value):
    from rotblade import sizing
    assert sizing.parse_bytes(text) == value
