"""Many scenes in one job: each into its own folder, recorded in a manifest, resumable, and
safe to run as several workers on one output folder (docs/batch.md).

    rotblade batch SCENE... --out DIR

DIR/manifest.json lists every scene, keyed by its resolved path, with its content hash,
status (ok, failed, invalid, running), what the last run did with it (computed, resumed,
skipped, rejected), timings and the error.  A rerun skips scenes whose folder holds a
complete sweep of the same hash whose files check out (rotblade.report.read_previous), and
continues an unfinished sweep at the first speed not yet written; damaged files are named
and recomputed.  Every file is written atomically (rotblade.report.atomic_write), so a
job killed at any moment leaves whole files only.

Workers sharing DIR: a scene is computed under an exclusive, non-blocking flock on
DIR/<folder>/.lock; a scene another worker holds is "taken by another worker" and left to
it.  A folder belongs to one scene (DIR/<folder>/.scene holds its resolved path, created
exclusively); a scene whose stem names another scene's folder goes to <stem>-<hash>.  The
manifest is updated under a flock on DIR/.manifest.lock: re-read, this worker's entry
merged, written atomically.

The entry of a scene with unstable modes lists them (`unstable`, one line per speed as
`rotblade run` prints them).

Exit status: 0 all ok, 1 some scene or speed failed or some scene has unstable modes, 2 some
scene file is invalid (the others still run).  Scenes taken by another worker do not count.
"""
import contextlib
import errno
import fcntl
import hashlib
import json
import os
import sys
import tempfile
import time
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

MANIFEST = "manifest.json"
MANIFEST_LOCK = ".manifest.lock"
SCENE_LOCK = ".lock"
OWNER = ".scene"
_NO_FLOCK = (errno.ENOLCK, errno.ENOSYS, errno.EOPNOTSUPP, errno.EINVAL)


def _now():
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def scene_key(path):
    """A scene's key in the manifest: its resolved path (the same file by a relative and an
    absolute path, or through a symlink, is one scene)."""
    return str(Path(path).resolve())


def _hashed(key):
    return (Path(key).stem.lstrip(".") or "scene") + "-" + hashlib.sha256(key.encode()).hexdigest()[:8]


def _folders(keys):
    """Preferred output folder name per scene: its stem, made unique with a short hash of the
    resolved path where stems collide, and where the stem is not a folder name of its own: the
    manifest's (manifest.json.toml would make the folder DIR/manifest.json, the manifest file
    itself) or one starting with '.' (hidden; ..toml would be DIR/. , the batch folder)."""
    stems = [Path(k).stem for k in keys]
    return [_hashed(k) if stems.count(s) > 1 or s.lower() == MANIFEST or s.startswith(".") else s
            for k, s in zip(keys, stems)]


def load_manifest(out):
    """{resolved scene path: entry} of DIR/manifest.json ({} if absent or unreadable).  Entries
    of an older manifest keyed by the path as given are re-keyed by its resolved path."""
    try:
        doc = json.loads((out / MANIFEST).read_text())
        return {scene_key(e["scene"]): e for e in doc["scenes"]}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


_warned = []


def _lock(path, blocking):
    """An exclusive flock on `path` (created if need be): its file descriptor, or None when another
    process holds it and `blocking` is False.  Closing the descriptor (or the process ending,
    however it ends) releases it.  On a file system without flock the descriptor comes back
    unlocked, with one warning: a single worker still runs, concurrent ones are not safe."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
    except BlockingIOError:
        os.close(fd)
        return None
    except OSError as e:
        if e.errno not in _NO_FLOCK:
            os.close(fd)
            raise
        if not _warned:
            _warned.append(True)
            print(f"rotblade batch: {path.parent}: the file system does not lock files ({e.strerror}); "
                  f"do not run several workers on this folder", file=sys.stderr)
    return fd


@contextmanager
def _locked(path):
    fd = _lock(path, blocking=True)
    try:
        yield
    finally:
        os.close(fd)


def _owner(folder):
    try:
        return (folder / OWNER).read_text().strip() or None
    except FileNotFoundError:
        return None


def _claim(folder, key, manifest):
    """True if `folder` is (now) the folder of scene `key`: its .scene file names it, or there was
    none and this call created it (exclusively: of two workers claiming one folder for two
    scenes, one wins).  A folder without .scene that the manifest gives to another scene (an
    older rotblade's) is that scene's."""
    folder.mkdir(parents=True, exist_ok=True)
    owner = _owner(folder)
    if owner is None:
        if any(e.get("out") == folder.name and k != key for k, e in manifest.items()):
            return False
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f"{OWNER}.{os.getpid()}.", suffix=".tmp")
        with os.fdopen(fd, "w") as f:
            f.write(key + "\n")
        try:
            os.link(tmp, folder / OWNER)        # atomic and exclusive, with its content
        except FileExistsError:
            pass
        except OSError:                         # no hard links here: exclusive create, then write
            try:
                with open(folder / OWNER, "x") as f:
                    f.write(key + "\n")
            except FileExistsError:
                pass
        finally:
            with contextlib.suppress(FileNotFoundError):   # another worker's cleanup may have taken it
                os.unlink(tmp)
        for _ in range(50):                     # a claim created but not yet written (no hard links)
            owner = _owner(folder)
            if owner:
                break
            time.sleep(0.02)
    if owner == key:
        _remove_dead_claims(folder)
    return owner == key


def _remove_dead_claims(folder):
    """Remove the claim temporaries (.scene.<pid>.*.tmp) of workers that no longer run: a worker killed
    between writing its claim and removing the temporary leaves it behind."""
    for tmp in folder.glob(f"{OWNER}.*.tmp"):
        pid = tmp.name[len(OWNER) + 1:].split(".", 1)[0]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
        except PermissionError:             # alive, another user's
            pass


def _folder_for(out, key, preferred, manifest):
    """The folder of scene `key` under `out`: where the manifest recorded it, else `preferred`,
    else <stem>-<hash>, whichever is or becomes its own."""
    recorded = (manifest.get(key) or {}).get("out")
    for name in dict.fromkeys(n for n in (recorded, preferred, _hashed(key)) if n):
        if _claim(out / name, key, manifest):
            return name
    raise RuntimeError(f"no folder for {key} under {out}: {preferred} and {_hashed(key)} belong to other scenes")


class _Manifest:
    """This worker's entries, merged into DIR/manifest.json under its lock (rank 0 only)."""

    def __init__(self, out, rank0):
        self.out, self.rank0 = out, rank0
        self.pending = {}

    def current(self):
        return load_manifest(self.out) if self.rank0 else {}

    def put(self, key, entry, now=True):
        """Record `entry`; written now, or with the next write (`now=False`: skipped scenes)."""
        self.pending[key] = dict(entry)
        if now:
            self.flush()

    def flush(self):
        if not (self.rank0 and self.pending):
            return
        from rotblade.report import atomic_write
        self.out.mkdir(parents=True, exist_ok=True)
        with _locked(self.out / MANIFEST_LOCK):
            entries = load_manifest(self.out)
            entries.update(self.pending)
            doc = {"updated": _now(), "scenes": list(entries.values())}
            atomic_write(self.out / MANIFEST, json.dumps(doc, indent=1) + "\n")
        self.pending = {}


def batch(paths, out, petsc_args, quiet=False, force=False):
    from rotblade import scene as scenes
    from rotblade.runner import amg_shift_conflicts, execute
    from rotblade.report import read_previous
    from rotblade.study import describe_instability
    from rotblade.solvers.options import command_line_options
    from mpi4py import MPI
    comm = MPI.COMM_WORLD
    rank0 = comm.rank == 0
    manifest = _Manifest(out, rank0)
    counts = {"ok": 0, "failed": 0, "invalid": 0, "skipped": 0, "taken": 0, "unstable": 0}
    keys = list(dict.fromkeys(scene_key(p) for p in paths))        # each scene once
    given = {}
    for p in paths:
        given.setdefault(scene_key(p), str(p))

    with command_line_options(petsc_args):
        for key, preferred in zip(keys, _folders(keys)):
            name = given[key]
            entry = {"scene": key, "path": name, "out": None, "hash": None, "status": None, "action": None,
                     "started": None, "finished": None, "seconds": None, "error": None, "failed_speeds": 0}
            try:
                sc = scenes.load(name, force=force)
            except scenes.SceneError as e:
                entry.update(status="invalid", action="rejected", error=str(e), finished=_now())
                counts["invalid"] += 1
                manifest.put(key, entry)
                if rank0:
                    print(f"rotblade batch: {name}: {e}", file=sys.stderr)
                continue
            entry["hash"] = sc.hash
            conflicts = amg_shift_conflicts(sc)        # refused before it is computed, as `rotblade run` does
            if conflicts:
                entry.update(status="invalid", action="rejected", error="; ".join(conflicts), finished=_now())
                counts["invalid"] += 1
                manifest.put(key, entry)
                if rank0:
                    for line in conflicts:
                        print(f"rotblade batch: {name}: {line}", file=sys.stderr)
                continue
            lock, decision = None, None
            if rank0:
                try:
                    current = manifest.current()
                    folder = _folder_for(out, key, preferred, current)
                    lock = _lock(out / folder / SCENE_LOCK, blocking=False)
                    if lock is None:
                        decision = ("taken", folder, None, None)
                    else:
                        prev = read_previous(out / folder, sc.hash)
                        done = prev.complete and prev.status == "complete"
                        decision = ("skip" if done else "run", folder, prev.damage, bool(prev.speeds))
                        old = current.get(key, {})
                except Exception as e:          # told to every rank: none may wait in bcast
                    decision = ("error", preferred, f"{type(e).__name__}: {e}", None)
            kind, folder, damage, resumable = comm.bcast(decision)
            entry["out"] = folder
            try:
                if kind == "taken":
                    counts["taken"] += 1
                    if rank0 and not quiet:
                        print(f"{name}: taken by another worker (skipped)")
                    continue
                if kind == "error":
                    entry.update(status="failed", action="rejected", error=damage, finished=_now())
                    counts["failed"] += 1
                    manifest.put(key, entry)
                    if rank0:
                        print(f"rotblade batch: {name}: {damage}", file=sys.stderr)
                    continue
                if kind == "skip":
                    if rank0:
                        manifest.put(key, dict(old, **{k: entry[k] for k in ("scene", "path", "out", "hash")},
                                               status="ok", action="skipped"), now=False)
                    counts["skipped"] += 1
                    counts["unstable"] += bool(rank0 and old.get("unstable"))
                    continue
                if damage and rank0:
                    print(f"rotblade batch: {name}: {'; '.join(damage)}; recomputing", file=sys.stderr)
                entry.update(status="running", action="resumed" if resumable else "computed", started=_now(),
                             damage=damage or None)
                manifest.put(key, entry)
                t0 = time.perf_counter()
                try:
                    study = execute(sc, out / folder, quiet=True, resume=True)
                    failures = study.failures
                    entry.update(status="failed" if failures else "ok", failed_speeds=len(failures),
                                 speeds_computed=study.computed,
                                 error="; ".join(f"{f.model} at Ω = {f.omega:.6g}: {f.error}"
                                                 for f in failures) or None,
                                 unstable=[describe_instability(*u) for u in study.instabilities])
                    counts["unstable"] += bool(entry["unstable"])
                except Exception as e:          # one scene's crash must not stop the batch
                    entry.update(status="failed", error=f"{type(e).__name__}: {e}")
                entry.update(finished=_now(), seconds=time.perf_counter() - t0)
                counts["ok" if entry["status"] == "ok" else "failed"] += 1
                manifest.put(key, entry)        # before the lock goes: the next worker sees it done
                if rank0 and not quiet:
                    print(f"{name}: {entry['status']} ({entry['action']}, {entry['seconds']:.1f} s)"
                          + (f" — {entry['error']}" if entry["error"] else ""))
            finally:
                if lock is not None:
                    os.close(lock)
    manifest.flush()
    if rank0:
        print(f"batch: {counts['ok']} ok, {counts['failed']} failed, {counts['invalid']} invalid, "
              f"{counts['skipped']} skipped, {counts['taken']} taken by another worker, "
              f"{counts['unstable']} with unstable modes; "
              f"manifest {out / MANIFEST}")
    if counts["invalid"]:
        return 2
    return 1 if counts["failed"] or counts["unstable"] else 0
