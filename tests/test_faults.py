"""Bad input and faults: what rotblade does with each (exit status, the one line it prints), and
that nothing is ever written outside the output folders.

FAULT_CASES is the table "case -> what rotblade does": one (id, change, exit status,
description, text stderr must contain) tuple per case.  `change` says how the case differs from
a small valid run of one GEBT beam at two speeds:

    args        extra command-line arguments ({tmp}: the test's folder, {out}: the output folder)
    scene       sections of the scene changed (rotblade.examples.paper_scene)
    scene_file  the scene's file name;   bom: the scene file starts with a UTF-8 byte-order mark
    command     "batch" instead of "run" (then --out is the batch folder)
    setup       "file": {tmp}/afile is a regular file;  "results_dir": {out}/results.json is a folder
    interrupt   SIGINT once the first speed is written;  mpi: run under mpirun -n 2
"""
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import run_cli
from rotblade.examples import mpi_env, paper_scene, rotblade_command, write_toml

GEBT = [{"name": "gebt", "type": "gebt", "resolution": 4, "degree": 3}]
SOLID = [{"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [10, 2, 1]}]


def _named(name):
    return {"model": [{"name": name, "type": "gebt", "resolution": 4, "degree": 3}]}


FAULT_CASES = [
    # -- model names become file names: only [A-Za-z0-9._-]{1,64}, not starting with '.'
    ("model-name-absolute", {"scene": _named("{tmp}/escape"), "args": ["--modes-out", "{tmp}/m"]}, 2,
     "an absolute model name is refused at validation: nothing written anywhere",
     "[model.0] name = '{tmp}/escape': must be 1-64 characters from A-Z a-z 0-9 . _ - and not start with '.'"),
    ("model-name-dotdot", {"scene": _named("../../escape"), "args": ["--modes-out", "{tmp}/m/d"]}, 2,
     "a model name climbing out of the --modes-out folder is refused", "[model.0] name = '../../escape'"),
    ("model-name-slash", {"scene": _named("a/b")}, 2, "a model name with a path separator is refused",
     "not start with '.'"),
    ("model-name-dot", {"scene": _named(".hidden")}, 2, "a model name starting with '.' is refused",
     "[model.0] name = '.hidden'"),
    ("model-name-nul", {"scene": _named("a\0b")}, 2, "a model name with a NUL character is refused",
     "name = 'a\\x00b'"),
    ("model-name-300-chars", {"scene": _named("m" * 300)}, 2, "a 300-character model name is refused",
     "must be 1-64 characters"),
    ("model-name-mathtext", {"scene": _named("$\\frac$")}, 2, "a model name with mathtext is refused",
     "name = '$\\\\frac$'"),
    ("model-name-empty", {"scene": _named("")}, 2, "an empty model name is refused", "name = ''"),
    # -- output folders: checked before anything is computed, exit 3, one line
    ("out-is-file", {"setup": "file", "args": ["--out", "{tmp}/afile"]}, 3,
     "--out names a regular file: one line, nothing computed",
     "output folder '{tmp}/afile' is not writable: it is a file, not a folder"),
    ("out-parent-is-file", {"setup": "file", "args": ["--out", "{tmp}/afile/sub"]}, 3,
     "--out below a regular file", "output folder '{tmp}/afile/sub' is not writable: Not a directory"),
    ("out-in-proc", {"args": ["--out", "/proc/x"]}, 3, "--out where no folder can be made (/proc/x)",
     "output folder '/proc/x' is not writable"),
    ("out-unwritable-folder", {"args": ["--out", "/proc"]}, 3,
     "--out an existing folder no file can be created in, even by root (/proc)",
     "output folder '/proc' is not writable"),
    ("out-read-only", {"setup": "readonly", "args": ["--out", "{tmp}/ro"]}, 3,
     "--out a read-only folder (mode 555; not a test as root, who may write there)",
     "output folder '{tmp}/ro' is not writable: Permission denied"),
    ("modes-out-is-file", {"setup": "file", "args": ["--modes-out", "{tmp}/afile"]}, 3,
     "--modes-out names a regular file: nothing computed, --out not even created",
     "output folder '{tmp}/afile' is not writable: it is a file, not a folder"),
    ("batch-out-is-file", {"command": "batch", "setup": "file", "args": ["--out", "{tmp}/afile"]}, 3,
     "rotblade batch --out names a regular file", "output folder '{tmp}/afile' is not writable"),
    ("out-is-file-mpi", {"mpi": 2, "setup": "file", "args": ["--out", "{tmp}/afile"]}, 3,
     "mpirun -n 2 with --out a regular file: every rank stops (rank 0 tests, broadcasts), no hang",
     "output folder '{tmp}/afile' is not writable"),
    ("write-fails-mid-run-mpi", {"mpi": 2, "setup": "results_dir", "scene": {"model": GEBT + SOLID}}, 1,
     "mpirun -n 2, rank 0 cannot write results.json (a folder by that name) after the first speed: "
     "one line, the job is aborted instead of rank 1 waiting for ever", "aborting the MPI job"),
    # -- the command line
    ("single-dash-out", {"args": ["-out", "{tmp}/x"]}, 2,
     "-out is not taken as a PETSc option", "-out: not a rotblade option (single-dash tokens go to "
     "PETSc/SLEPc); did you mean --out?"),
    ("single-dash-quiet", {"args": ["-quiet"]}, 2, "-quiet is refused", "did you mean --quiet?"),
    ("single-dash-modes-out", {"args": ["-modes-out", "{tmp}/m"]}, 2, "-modes-out is refused",
     "did you mean --modes-out?"),
    ("single-dash-modes_out", {"args": ["-modes_out", "{tmp}/m"]}, 2, "-modes_out is refused",
     "did you mean --modes-out?"),
    ("single-dash-table", {"args": ["-table"]}, 2, "-table is refused", "did you mean --table?"),
    ("single-dash-version", {"args": ["-version"]}, 2, "-version is refused", "did you mean --version?"),
    ("abbreviated-modes", {"args": ["--modes=3"]}, 2, "--modes=3 is not read as --modes-out 3",
     "unrecognized arguments: --modes=3"),
    ("abbreviated-quiet", {"args": ["--qui"]}, 2, "--qui is not read as --quiet", "unrecognized arguments: --qui"),
    ("petsc-option-unknown", {"args": ["-frobnicate", "3"]}, 0,
     "an option no PETSc object reads: computed, then one warning line",
     "warning: PETSc option -frobnicate 3 was not used"),
    ("petsc-option-unused-solver", {"args": ["-pep_type", "linear"]}, 0,
     "-pep_type on beams only (the dense path, SLEPc never configured): one warning line",
     "warning: PETSc option -pep_type linear was not used"),
    ("petsc-option-bad-type", {"scene": {"model": GEBT + SOLID}, "args": ["-st_pc_type", "nonsense"]}, 2,
     "a solver type PETSc does not know (-st_pc_type nonsense): refused before anything is computed, "
     "not a failure at every speed", "PETSc option -st_pc_type nonsense: not a PC type; one of asm, "),
    ("petsc-option-bad-type-unused", {"args": ["-pep_type", "nonsense"]}, 2,
     "an unknown type is refused even for a solver the scene does not configure (beams only)",
     "PETSc option -pep_type nonsense: not a SLEPc PEP type; one of ciss, jd, linear, qarnoldi, stoar, toar"),
    ("petsc-option-bad-type-batch", {"command": "batch", "args": ["-equilibrium_ksp_type", "gmress"]}, 2,
     "rotblade batch with an unknown KSP type", "PETSc option -equilibrium_ksp_type gmress: not a KSP type"),
    ("petsc-option-bad-type-environment", {"scene": {"model": GEBT + SOLID}, "env": {"PETSC_OPTIONS": "-st_pc_type lux"}},
     2, "an unknown type in the PETSC_OPTIONS variable, which PETSc reads at start-up: refused up front too",
     "PETSc option -st_pc_type lux (from PETSC_OPTIONS or a PETSc options file): not a PC type"),
    ("compiled-setting-not-a-boolean", {"env": {"ROTBLADE_COMPILED": "maybe"}}, 2,
     "ROTBLADE_COMPILED (GEBT's compiled point derivatives) neither on nor off: refused up front, where it "
     "once counted as on", "environment variable ROTBLADE_COMPILED='maybe': neither on (1, true, yes, on) nor off"),
    ("petsc-option-symmetric-solver-nonzero-shift", {"scene": {"model": GEBT + SOLID},
                                                     "args": ["-pep_target", "10", "-st_pc_type", "cholesky"]}, 2,
     "an LDLᵀ asked for the PEP's shift-and-invert about σ ≠ 0, where P(σ) = K + σG + σ²M is not symmetric: "
     "refused up front (it would invert another matrix and report flutter that is not there)",
     "PETSc option -st_pc_type cholesky: needs a symmetric matrix, and with -pep_target 10 the shift-and-invert"),
    ("petsc-option-target-not-a-number", {"scene": {"model": GEBT + SOLID}, "args": ["-pep_target", "abc"]}, 2,
     "a target that is not a number: refused up front, not a PETSc error at every speed of the solid",
     "PETSc option -pep_target abc: not a real number"),
    ("petsc-option-tolerance-not-a-number", {"args": ["-equilibrium_snes_divergence_tolerance", "abc"]}, 2,
     "a tolerance that is not a number: refused up front, where PETSc failed at every speed (exit 1)",
     "PETSc option -equilibrium_snes_divergence_tolerance abc: not a real number (a tolerance)"),
    ("petsc-option-count-infinite", {"args": ["-equilibrium_snes_max_it", "inf"]}, 2,
     "an infinite iteration count: refused up front like any other non-integer, not a traceback",
     "PETSc option -equilibrium_snes_max_it inf: not an integer (a count)"),
    ("petsc-option-count-not-an-integer", {"env": {"PETSC_OPTIONS": "-equilibrium_snes_max_it default"}}, 2,
     "PETSc's word for a default as an iteration count, in PETSC_OPTIONS: refused up front, where the SNES took "
     "it and stopped without a converged reason at every speed (PETSc error 77)",
     "PETSc option -equilibrium_snes_max_it default (from PETSC_OPTIONS or a PETSc options file): not an integer"),
    ("petsc-option-cg-nonzero-shift-environment", {"scene": {"model": GEBT + SOLID},
                                                   "env": {"PETSC_OPTIONS": "-pep_target 5 -st_ksp_type cg"}}, 2,
     "CG asked for the same non-symmetric solve, in the PETSC_OPTIONS variable", "PETSc option -st_ksp_type cg "
     "(from PETSC_OPTIONS or a PETSc options file): needs a symmetric matrix, and with -pep_target 5"),
    ("amg-nonzero-shift", {"scene": {"model": [{**SOLID[0], "linear_solver": "amg"}]},
                           "args": ["-pep_target", "10"]}, 2,
     "the AMG path (CG in the shift-and-invert) with a PEP target σ ≠ 0, where P(σ) is not symmetric: refused "
     "up front, naming the model's key, instead of failing at every speed",
     "[model] solid3d: linear_solver = \"amg\" solves the shift-and-invert by CG"),
    ("amg-nonzero-shift-batch", {"command": "batch", "scene": {"model": [{**SOLID[0], "linear_solver": "amg"}]},
                                 "args": ["-pep_target", "10"]}, 2,
     "the same in rotblade batch: that scene is refused as invalid before it is computed (the manifest says "
     "why), instead of failing at every speed (exit 1)",
     "[model] solid3d: linear_solver = \"amg\" solves the shift-and-invert by CG"),
    # -- the Campbell diagram: user text is text, a plot never changes the status of results
    ("title-mathtext", {"scene": {"title": "$\\frac$"}, "files": ["out/campbell.png"]}, 0,
     "a title that is bad mathtext is drawn as it is written", ""),
    ("title-100000-characters", {"scene": {"title": "t" * 100000}, "files": ["out/campbell.png"]}, 0,
     "a 100 000-character title is shortened on the diagram", ""),
    # -- scene files and interruptions
    ("scene-utf8-bom", {"bom": True, "files": ["out/results.json"]}, 0,
     "a scene file starting with a UTF-8 byte-order mark is read", ""),
    ("batch-scene-named-manifest", {"command": "batch", "scene_file": "manifest.json.toml",
                                    "files": ["out/manifest.json", "out/manifest.json-*/results.json"]}, 0,
     "rotblade batch of manifest.json.toml: its folder is not the manifest's name", ""),
    ("ctrl-c", {"interrupt": True, "scene": {"model": SOLID, "rotation": {"speed_fractions": [
        0.05 * k for k in range(21)]}}, "files": ["out/results.json"]}, 130,
     "SIGINT during a sweep: one line saying what is kept and how to resume, results.json whole",
     "rotblade: interrupted; {out}/results.json keeps the speeds finished so far"),
]

_TMP_ROOT_NAMES = {"s.toml", "afile", "ro", "out", "m", "manifest.json.toml"}


def _params(cases):
    return [pytest.param(*c, id=c[0], marks=[pytest.mark.mpi] if c[1].get("mpi") else [])
            for c in cases]


def _subst(x, tmp, out):
    if isinstance(x, str):
        return x.replace("{tmp}", str(tmp)).replace("{out}", str(out))
    if isinstance(x, list):
        return [_subst(v, tmp, out) for v in x]
    if isinstance(x, dict):
        return {k: _subst(v, tmp, out) for k, v in x.items()}
    return x


def _files(root):
    return sorted(str(p.relative_to(root)) for p in Path(root).rglob("*"))


def _run_case(tmp_path, change):
    out = tmp_path / "out"
    raw = paper_scene(**{"output": {"modes": 4}, "model": GEBT, **_subst(change.get("scene", {}), tmp_path, out)})
    scene = write_toml(tmp_path / change.get("scene_file", "s.toml"), raw)
    if change.get("bom"):
        scene.write_bytes(b"\xef\xbb\xbf" + scene.read_bytes())
    if change.get("setup") == "file":
        (tmp_path / "afile").write_text("a regular file\n")
    if change.get("setup") == "results_dir":
        (out / "results.json").mkdir(parents=True)
    if change.get("setup") == "readonly":
        if os.geteuid() == 0:
            pytest.skip("root writes into a read-only folder")
        (tmp_path / "ro").mkdir(mode=0o555)
    command = change.get("command", "run")
    args = [command, str(scene), "--out", str(out), *_subst(change.get("args", []), tmp_path, out)]
    if not change.get("interrupt"):
        return run_cli(args, mpi=change.get("mpi"), timeout=120, env=change.get("env"))
    proc = subprocess.Popen(rotblade_command() + args, env=mpi_env(), text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    t0 = time.time()
    while not (out / "results.json").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.time() - t0 < 120
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(args, proc.returncode, stdout, stderr)


@pytest.mark.parametrize("case,change,status,description,expect", _params(FAULT_CASES))
def test_fault(tmp_path, case, change, status, description, expect):
    r = _run_case(tmp_path, change)
    assert r.returncode == status, (r.stdout, r.stderr)
    assert _subst(expect, tmp_path, tmp_path / "out") in r.stderr, r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    for pattern in change.get("files", []):
        found = list(tmp_path.glob(pattern))
        assert found and all(f.stat().st_size > 0 for f in found), (pattern, _files(tmp_path))
        for f in found:
            if f.suffix == ".json":
                json.loads(f.read_text())          # whole, not half a file
            if f.suffix == ".png":
                assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    if status in (2, 3):
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        if change.get("mpi"):        # the launcher has its say too (Open MPI 5: interfaces, the exit)
            assert any(l.startswith("rotblade") for l in lines), r.stderr
        else:
            assert lines and lines[0].startswith(("rotblade", "usage:")), r.stderr
            assert len([l for l in lines if l.startswith("rotblade")]) == 1, r.stderr
        # no results; a batch's manifest records the scenes it refused, and why
        assert not [f for f in _files(tmp_path) if f.endswith((".csv", ".json", ".png"))
                    and not f.startswith("out/results.json")
                    and not (change.get("command") == "batch" and f == "out/manifest.json")], _files(tmp_path)
    # nothing outside the output folders
    assert {f.split("/")[0] for f in _files(tmp_path)} <= _TMP_ROOT_NAMES, _files(tmp_path)


def test_model_file_refuses_what_validation_refuses(tmp_path):
    from rotblade.paths import model_file, valid_model_name
    assert model_file(tmp_path, "gebt", "_modes.pvd") == tmp_path / "gebt_modes.pvd"
    assert model_file(tmp_path, "a.b-c_1", ".png", prefix="campbell_").name == "campbell_a.b-c_1.png"
    for bad in ("/tmp/x", "../../escape", "a/b", ".", "..", ".x", "a\0b", "m" * 65, "", "$x$", "a b", None, 3):
        assert not valid_model_name(bad)
        with pytest.raises(ValueError):
            model_file(tmp_path, bad)
    assert valid_model_name("m" * 64)


def test_a_diagram_that_cannot_be_drawn_leaves_results_and_status(tmp_path, monkeypatch, capsys):
    """Any failure while drawing (here: campbell_figure raises) is one line; the CSV/JSON are
    whole, the other files written and the run's status that of the computation."""
    from mpi4py import MPI  # noqa: F401  (the runner's communicator)
    from rotblade import report, runner
    from rotblade.scene import parse

    def broken(runs, title, excitation_orders=4):
        raise RuntimeError("no room on the canvas\nsecond line")
    monkeypatch.setattr(report, "campbell_figure", broken)
    scene = parse(paper_scene(output={"modes": 4}, model=GEBT))
    study = runner.execute(scene, tmp_path / "out", quiet=True)
    assert not study.failures
    err = capsys.readouterr().err.splitlines()
    assert err == [f"rotblade: Campbell diagram not drawn: {n}: RuntimeError: no room on the canvas"
                   for n in ("campbell_gebt.png", "campbell.png")]
    assert json.loads((tmp_path / "out" / "results.json").read_text())["status"] == "complete"
    assert sorted(_files(tmp_path / "out")) == ["campbell.csv", "frequencies.csv", "mode_signatures.npz",
                                                "results.json"]


def test_campbell_texts_are_never_mathtext():
    from types import SimpleNamespace as NS
    from rotblade.report import campbell_figure, display_text
    from rotblade.solvers.eigen import Mode
    from rotblade.solvers.sweep import Branch
    speeds = [NS(omega=w, modes=[Mode(1j * (5.0 + w), None, 0.0)]) for w in (0.0, 1.0)]
    run = NS(name="m", speeds=speeds, branches=[Branch(0, [(0, 0, None), (1, 0, 0.99)], "flap", 1.0, [])])
    fig = campbell_figure([run], "$\\frac$ " + "x" * 1000)
    ax = fig.axes[0]
    texts = [ax.title, *ax.get_legend().get_texts()]
    assert len(texts) == 2 and not any(t.get_parse_math() for t in texts)
    title = ax.get_title()
    assert title.startswith("$\\frac$ x") and len(title.splitlines()[0]) <= 60
    assert display_text("a\nb   c") == "a b c"
