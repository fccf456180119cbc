"""Batch runs: one folder per scene, a manifest, resumable, atomic writes."""
import csv
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import run_cli
from rotblade.examples import mpi_env, paper_scene, rotblade_command, write_toml

SOLID = [{"name": "solid3d", "type": "solid3d", "degree": 2, "resolution": [20, 2, 1]}]


def _scene(tmp_path, name, fractions, model=SOLID):
    return write_toml(tmp_path / f"{name}.toml", paper_scene(rotation={"speed_fractions": fractions},
                                                             output={"modes": 3}, model=model))


def _env():
    """The subprocess environment, results.json checkpointed after every speed (as far as its cost
    allows): the tests kill a batch after a given number of speeds."""
    return dict(mpi_env(), ROTBLADE_CHECKPOINT_SECONDS="0")


def _wait_for(predicate, proc, timeout=300):
    t0 = time.time()
    while not predicate():
        assert proc.poll() is None, "batch ended before it could be killed"
        assert time.time() - t0 < timeout
        time.sleep(0.02)


def _manifest(out):
    try:
        return json.loads((out / "manifest.json").read_text())["scenes"]
    except (OSError, ValueError):
        return []


def test_killed_batch_reruns_only_what_is_missing(tmp_path):
    """Kill a batch after 2 of 4 scenes: the rerun computes the 2 missing ones and leaves the others."""
    scenes = [str(_scene(tmp_path, f"s{i}", [0.0, 0.2 * (i + 1), 0.5, 0.8, 1.0])) for i in range(4)]
    out = tmp_path / "out"
    proc = subprocess.Popen(rotblade_command() + ["batch", *scenes, "--out", str(out), "--quiet"],
                            env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _wait_for(lambda: sum(e["status"] == "ok" for e in _manifest(out)) >= 2, proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = {e["scene"]: e for e in _manifest(out)}
    done = {s for s, e in before.items() if e["status"] == "ok"}
    assert done == set(scenes[:2])                 # the batch goes through its scenes in order
    stamps = {s: (out / Path(s).stem / "results.json").stat().st_mtime_ns for s in done}
    # a scene killed while running is resumed if a checkpoint of it had reached the disk
    started = {s for s in before if (out / Path(s).stem / "results.json").exists()}
    r = run_cli(["batch", *scenes, "--out", str(out), "--quiet"])
    assert r.returncode == 0, r.stderr
    assert "2 ok, 0 failed, 0 invalid, 2 skipped" in r.stdout
    entries = {e["scene"]: e for e in _manifest(out)}
    for s in scenes:
        assert entries[s]["status"] == "ok"
        # done: skipped; killed while running with a checkpoint on disk: resumed; never started,
        # or killed before its first checkpoint: computed from scratch
        expected = "skipped" if s in done else "resumed" if s in started else "computed"
        assert entries[s]["action"] == expected, (s, before.get(s))
    for s, t in stamps.items():
        assert (out / Path(s).stem / "results.json").stat().st_mtime_ns == t
    for s in scenes:                      # no half-written or temporary file anywhere
        assert not list((out / Path(s).stem).glob(".*.tmp"))


def test_interrupted_sweep_continues_at_the_first_speed_not_written(tmp_path):
    fr = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    scene = str(_scene(tmp_path, "sweep", fr))
    ref = run_cli(["run", scene, "--out", str(tmp_path / "ref"), "--quiet"])
    assert ref.returncode == 0
    out = tmp_path / "out"
    proc = subprocess.Popen(rotblade_command() + ["batch", scene, "--out", str(out), "--quiet"],
                            env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE)

    def two_speeds_written():
        try:
            doc = json.loads((out / "sweep" / "results.json").read_text())
            return len(doc["models"][0]["speeds"]) >= 2
        except (OSError, ValueError, KeyError, IndexError):
            return False
    _wait_for(two_speeds_written, proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    written = len(json.loads((out / "sweep" / "results.json").read_text())["models"][0]["speeds"])
    assert written < len(fr)
    r = run_cli(["batch", scene, "--out", str(out), "--quiet"])
    assert r.returncode == 0, r.stderr
    entry = _manifest(out)[0]
    assert entry["action"] == "resumed" and entry["speeds_computed"] == len(fr) - written
    rows = lambda p: list(csv.reader(open(p)))[1:]
    a, b = rows(tmp_path / "ref" / "frequencies.csv"), rows(out / "sweep" / "frequencies.csv")
    assert [x[:4] for x in a] == [x[:4] for x in b]
    np.testing.assert_allclose([float(x[4]) for x in b], [float(x[4]) for x in a], rtol=1e-8)
    ca, cb = rows(tmp_path / "ref" / "campbell.csv"), rows(out / "sweep" / "campbell.csv")
    assert [x[:4] for x in ca] == [x[:4] for x in cb]       # the same branches after resuming


def test_failed_and_invalid_scenes_are_recorded_and_the_rest_run(tmp_path):
    good = str(_scene(tmp_path, "good", [0.0, 0.5], model=[{"name": "gebt", "type": "gebt"}]))
    bad = write_toml(tmp_path / "bad.toml", paper_scene(material={"poisson_ratio": 0.5}))
    r = run_cli(["batch", str(bad), good, "--out", str(tmp_path / "out"), "--quiet"])
    assert r.returncode == 2
    entries = {Path(e["scene"]).name: e for e in _manifest(tmp_path / "out")}
    assert entries["bad.toml"]["status"] == "invalid" and "poisson_ratio" in entries["bad.toml"]["error"]
    assert entries["good.toml"]["status"] == "ok"
    assert "1 ok, 0 failed, 1 invalid, 0 skipped" in r.stdout


def test_crash_during_a_write_leaves_the_previous_file_intact(tmp_path, monkeypatch):
    from rotblade import report
    target = tmp_path / "frequencies.csv"
    report.atomic_write(target, "old,content\n")

    def crash(fd):
        raise OSError("disk gone while writing")
    monkeypatch.setattr(os, "fsync", crash)
    with pytest.raises(OSError):
        report.atomic_write(target, "new,content,that,never,lands\n")
    assert target.read_text() == "old,content\n"
    assert [p.name for p in tmp_path.iterdir()] == ["frequencies.csv"]


# -- several workers on one folder ----------------------------------------------------------

TINY = [{"name": "gebt", "type": "gebt", "resolution": 2}]


def _tiny(tmp_path, name, fraction=0.5):
    return str(_scene(tmp_path, name, [0.0, fraction], model=TINY))


def _computed_lines(stdout):
    """{scene as given: how many times this worker computed it} from a batch's per-scene lines."""
    out = {}
    for line in stdout.splitlines():
        if ": ok (computed" in line or ": ok (resumed" in line:
            name = line.split(": ok (")[0]
            out[name] = out.get(name, 0) + 1
    return out


@pytest.mark.parametrize("lists", ["identical", "overlapping"])
def test_three_workers_on_one_folder_compute_each_scene_once(tmp_path, lists):
    """Three `rotblade batch` processes at once on one --out (an `xargs -P 3`, a job array): every
    scene computed by exactly one of them, none failed, the manifest lists all six."""
    scenes = [_tiny(tmp_path, f"s{i}", 0.1 * (i + 1)) for i in range(6)]
    out = tmp_path / "out"
    if lists == "identical":
        work = [scenes, scenes[::-1], scenes[2:] + scenes[:2]]
    else:
        work = [scenes[0:3], scenes[2:5], scenes[4:6] + scenes[0:1]]
    procs = [subprocess.Popen(rotblade_command() + ["batch", *w, "--out", str(out)], env=_env(),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for w in work]
    results = [p.communicate(timeout=600) for p in procs]
    for p, (o, e) in zip(procs, results):
        assert p.returncode == 0, e
        assert "FileNotFoundError" not in o + e and "failed" not in o.split("batch:")[0], o + e
    counts = {}
    for o, _ in results:
        for name, n in _computed_lines(o).items():
            counts[name] = counts.get(name, 0) + n
    assert counts == {s: 1 for s in scenes}, counts
    entries = {e["scene"]: e for e in _manifest(out)}
    assert sorted(entries) == sorted(str(Path(s).resolve()) for s in scenes)
    assert all(e["status"] == "ok" for e in entries.values())
    for s in scenes:
        doc = json.loads((out / Path(s).stem / "results.json").read_text())
        assert doc["status"] == "complete" and doc["speeds_done"] == 2
    assert not list(out.rglob("*.tmp"))
    r = run_cli(["batch", *scenes, "--out", str(out), "--quiet"])         # all there: nothing to do
    assert r.returncode == 0 and "0 ok, 0 failed, 0 invalid, 6 skipped" in r.stdout


def test_a_scene_locked_by_another_worker_is_left_to_it(tmp_path):
    import fcntl
    a, b = _tiny(tmp_path, "a"), _tiny(tmp_path, "b")
    out = tmp_path / "out"
    (out / "a").mkdir(parents=True)
    with open(out / "a" / ".lock", "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        r = run_cli(["batch", a, b, "--out", str(out)])
        assert r.returncode == 0, r.stderr
        assert f"{a}: taken by another worker (skipped)" in r.stdout
        assert "1 ok, 0 failed, 0 invalid, 0 skipped, 1 taken by another worker" in r.stdout
        assert not (out / "a" / "results.json").exists()
        assert [Path(e["scene"]).name for e in _manifest(out)] == ["b.toml"]
    r = run_cli(["batch", a, b, "--out", str(out)])
    assert "1 ok, 0 failed, 0 invalid, 1 skipped, 0 taken" in r.stdout, r.stdout
    assert sorted(Path(e["scene"]).name for e in _manifest(out)) == ["a.toml", "b.toml"]


def test_the_same_scene_by_relative_and_absolute_path_is_one_scene(tmp_path):
    s = _tiny(tmp_path, "s")
    out = tmp_path / "out"
    run = lambda *args: subprocess.run(rotblade_command() + ["batch", *args, "--out", str(out)], cwd=tmp_path,
                                       env=_env(), capture_output=True, text=True, timeout=600)
    r = run("s.toml", s)                      # both in one call: computed once
    assert r.returncode == 0, r.stderr
    assert "1 ok, 0 failed, 0 invalid, 0 skipped" in r.stdout
    r = run("./s.toml")                       # another spelling later: skipped
    assert "0 ok, 0 failed, 0 invalid, 1 skipped" in r.stdout, r.stdout
    entries = _manifest(out)
    assert len(entries) == 1 and entries[0]["scene"] == str(Path(s).resolve()) and entries[0]["hash"]
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["s"]


def test_scenes_with_one_stem_from_different_calls_get_their_own_folders(tmp_path):
    """a/s.toml and then b/s.toml (another scene) into one --out: b does not overwrite a's folder."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a, b = _tiny(tmp_path / "a", "s", 0.3), _tiny(tmp_path / "b", "s", 0.6)
    out = tmp_path / "out"
    assert run_cli(["batch", a, "--out", str(out), "--quiet"]).returncode == 0
    before = (out / "s" / "results.json").read_bytes()
    r = run_cli(["batch", b, "--out", str(out), "--quiet"])
    assert r.returncode == 0 and "1 ok" in r.stdout, r.stderr
    assert (out / "s" / "results.json").read_bytes() == before
    entries = {Path(e["scene"]).parent.name: e for e in _manifest(out)}
    assert entries["a"]["out"] == "s" and entries["b"]["out"].startswith("s-")
    assert json.loads((out / entries["b"]["out"] / "results.json").read_text())["scene_path"] == b
    r = run_cli(["batch", a, b, "--out", str(out), "--quiet"])
    assert "0 ok, 0 failed, 0 invalid, 2 skipped" in r.stdout, r.stdout


def test_an_older_manifest_keyed_by_the_given_path_is_read_by_resolved_path(tmp_path, monkeypatch):
    from rotblade.batch import load_manifest
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "manifest.json").write_text(json.dumps(
        {"scenes": [{"scene": "s.toml", "out": "s", "hash": "h", "status": "ok"}]}))
    assert list(load_manifest(tmp_path / "out")) == [str(tmp_path.resolve() / "s.toml")]


def test_a_claim_left_by_a_killed_worker_is_removed_and_a_live_ones_kept(tmp_path):
    """rotblade.batch._claim: a worker killed between writing its folder claim and removing the temporary
    leaves .scene.<pid>.*.tmp; the next claim of the folder removes it when that pid no longer runs,
    and keeps one whose worker is alive."""
    import os
    from rotblade.batch import _claim
    folder = tmp_path / "s"
    folder.mkdir()
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = folder / f".scene.{dead.pid}.abc123.tmp"
    live = folder / f".scene.{os.getppid()}.def456.tmp"
    stale.write_text("x\n"), live.write_text("y\n")
    assert _claim(folder, "scene-key", {})
    assert not stale.exists() and live.exists()
    assert (folder / ".scene").read_text().strip() == "scene-key"
