"""pytest glue: the shared scenes and helpers live in rotblade.examples (the bench uses them too)."""
import gc
import shutil
from pathlib import Path

import pytest

from rotblade import examples
from rotblade.examples import write_toml

ROOT = Path(__file__).resolve().parent.parent


def dense_array(A):
    """A PETSc matrix as a numpy array of its own.  getDenseArray() is a view without a reference to its Mat,
    so the dense copy of `convert` is kept alive until the values are copied out (a view of a freed
    temporary read recycled memory: one entry of 893 025 was once 0 on Debian 13)."""
    D = A.convert("dense")
    out = D.getDenseArray().copy()
    D.destroy()
    return out


def run_cli(args, mpi=None, timeout=900, env=None):
    """examples.run_cli, skipping the test where mpirun is missing."""
    if mpi and shutil.which("mpirun") is None:
        pytest.skip("mpirun not found")
    return examples.run_cli(args, mpi, timeout, env)


@pytest.fixture(autouse=True)
def _collect():
    """Collective PETSc destructors: collect garbage after every test."""
    yield
    gc.collect()


def assert_mpi_equals_serial(tmp_path, raw, rtol=1e-8):
    """`rotblade run` of scene dict `raw` serially and under mpirun -n 2: the same models, speeds,
    mode numbers and labels, and the same frequencies to `rtol`."""
    import csv
    import numpy as np
    scene = write_toml(tmp_path / "mpi_scene.toml", raw)
    rows = {}
    for n in (1, 2):
        r = run_cli(["run", str(scene), "--out", str(tmp_path / f"o{n}"), "--quiet"], mpi=n)
        assert r.returncode == 0, r.stderr
        rows[n] = list(csv.reader(open(tmp_path / f"o{n}" / "frequencies.csv")))[1:]
    assert rows[1] and [x[:4] for x in rows[1]] == [x[:4] for x in rows[2]]   # model, omega, mode, label
    np.testing.assert_allclose([float(x[4]) for x in rows[2]], [float(x[4]) for x in rows[1]], rtol=rtol)


# -- the docs' table "bad input and faults", generated from the tests' parametrisation -----------
#    pytest --collect-only -q --fault-table docs/results/faults.md
def _fault_rows():
    def cell(text):
        return str(text).replace("|", "\\|").replace("\n", " ")
    return {
        "test_bad_scene_exits_2_with_one_line_and_writes_nothing":
            ("Bad scene values (tests/test_cli.py)", lambda p: (p["case"], f'exit 2, nothing written: "{cell(p["message"])}"')),
        "test_fault":
            ("Faults of the environment, hostile names, typos (tests/test_faults.py)",
             lambda p: (p["case"], f'exit {p["status"]}: {cell(p["description"])}')),
        "test_validation_case":
            ("Frames, sizes, modes, stability (tests/test_validation.py)",
             lambda p: (p["case"].id, f'exit {p["case"].exit}: {cell(p["case"].description)}')),
        "test_a_damaged_finished_scene_is_recomputed_with_a_line_saying_so":
            ("Damaged result files in a batch folder (tests/test_results_files.py)",
             lambda p: (f'{p["name"]} {p["how"]}', f'recomputed, one line: "{cell(p["message"])}"')),
        "test_results_json_with_wrong_types_is_named_not_raised":
            ("results.json with wrong types (tests/test_results_files.py)",
             lambda p: (p["case"], f'named, not raised: "{cell(p["message"])}"')),
        "test_bad_value_is_refused_with_one_line_naming_it":
            ("Every numeric scene key with each kind of bad value (tests/test_scene_values.py)",
             lambda p: (p["case"], f'exit 2, nothing written: "{cell(p["message"])}…"')),
        "test_bad_profile_is_one_line_naming_the_key":
            ("[blade] profile keys (tests/test_profile.py)",
             lambda p: (cell(p["keys"]), f'exit 2, nothing written: "…{cell(p["message"])}…"')),
        "test_bad_tip_mass_is_one_line_naming_the_key":
            ("[tip_mass] keys, and bodies the tip face cannot carry (tests/test_tip_mass.py)",
             lambda p: (cell(p["tip"]), f'exit 2, nothing written: "…{cell(p["message"])}…"')),
        "test_bad_sections_key_is_one_line":
            ("[blade] sections = \"file\" (tests/test_blade_files.py)",
             lambda p: (cell(p["blade"]), f'exit 2, nothing written: "…{cell(p["message"])}…"')),
        "test_warning_exactly_in_its_regime":
            ("Known limitations of a model (tests/test_limits.py)",
             lambda p: (p["case"][0], f'warning "…{cell(p["case"][2])}…"' if p["case"][2] else "no warning")),
    }


def pytest_addoption(parser):
    parser.addoption("--fault-table", default=None,
                     help="write the 'bad input and faults' table of the collected parametrised cases")


def pytest_collection_finish(session):
    path = session.config.getoption("--fault-table")
    if not path:
        return
    kinds, groups = _fault_rows(), {}
    for item in session.items:
        name = getattr(item, "originalname", item.name)
        if name in kinds and hasattr(item, "callspec"):
            title, row = kinds[name]
            groups.setdefault(title, []).append(row(item.callspec.params))
    total = sum(len(v) for v in groups.values())
    lines = [f"{total} cases, each a test (generated by `pytest --collect-only -q --fault-table "
             f"docs/results/faults.md` from the tests' parametrisation).", ""]
    for title, rows in groups.items():
        lines += [f"**{title}** — {len(rows)} cases", "", "| case | what rotblade does |", "|---|---|"]
        lines += [f"| {case} | {what} |" for case, what in rows] + [""]
    Path(path).write_text("\n".join(lines))
