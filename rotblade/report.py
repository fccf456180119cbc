"""Results on disk and on the terminal.

frequencies.csv has exactly the columns CSV_COLUMNS (one row per mode per speed,
ω in rad/s); results.json holds the same plus the scene echo, solver settings,
DOF counts, timings, failures and library versions.  Files are written
atomically (temporary file, then rename): a run killed at any moment leaves
either the previous file or the new one, never half of one.
"""
import csv
import io
import json
import os
import tempfile
from dataclasses import asdict
from pathlib import Path

CSV_COLUMNS = ("model", "omega", "mode", "label", "frequency_rad_s", "frequency_hz", "backward_error")


def atomic_write(path, text):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def frequency_rows(runs):
    for run in runs:
        for s in run.speeds:
            for m in s.modes:
                yield {"model": run.name, "omega": s.omega, "mode": m["mode"], "label": m["label"],
                       "frequency_rad_s": m["frequency_rad_s"], "frequency_hz": m["frequency_hz"],
                       "backward_error": m["backward_error"]}


def frequencies_csv(runs):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for row in frequency_rows(runs):
        w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    return buf.getvalue()


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if hasattr(x, "item") and callable(x.item):        # numpy scalars
        return x.item()
    return x


def results_json(study, extra):
    runs = [dict(asdict(r)) for r in study.runs]
    doc = {
        "title": study.scene.title,
        "scene_path": study.scene.path,
        "scene": study.scene.source,
        "status": "failed" if study.failures else "complete",
        "failures": [{"model": s.model, "omega": s.omega, "error": s.error} for s in study.failures],
        "models": runs,
        **extra,
    }
    return json.dumps(_jsonable(doc), indent=1, allow_nan=True)


def write_results(study, out_dir, extra):
    out = Path(out_dir)
    atomic_write(out / "frequencies.csv", frequencies_csv(study.runs))
    atomic_write(out / "results.json", results_json(study, extra))


def print_table(study, file):
    for run in study.runs:
        print(f"\n{run.name} ({run.type}, {run.ndofs} DOFs)", file=file)
        print(f"{'omega [rad/s]':>13} {'mode':>4}  {'label':<8} {'share':>5}  {'freq [rad/s]':>12} "
              f"{'freq [Hz]':>10}  {'backward err':>12}  {'Re(lambda)':>10}", file=file)
        for s in run.speeds:
            if s.error:
                print(f"{s.omega:13.5g}  FAILED: {s.error}", file=file)
                continue
            for m in s.modes:
                flag = "  <- real part: unstable or solver error" if m["flagged"] else ""
                print(f"{s.omega:13.5g} {m['mode']:4d}  {m['label']:<8} {m['label_share']:5.2f}  "
                      f"{m['frequency_rad_s']:12.5f} {m['frequency_hz']:10.5f}  "
                      f"{m['backward_error']:12.2e}  {m['real_part']:10.2e}{flag}", file=file)
