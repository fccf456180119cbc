"""`rotblade tables`: Tables 2–5 of Maqueda, Bauchau & Shabana (2007) as runs of scenes, then a
comparison of every cell with the published value (models/beams/paper.py).

The scenes (scenes/maqueda2007_tables*.toml, …_table5_nu0.toml) set the models up as the paper
did: its resolutions (72 DOFs for GEBT, 10 elements for ANCF), its root constraints (63) and, for
the plate, the axis through the root corner.  Modes are identified by their label (flap/lag),
not by index.  Each row is (table, mode, speed_fraction, model, computed_rad_s, paper_rad_s,
diff_percent).
"""
from pathlib import Path

from rotblade.models.beams import paper
from rotblade.scene import default_scene_path, load
from rotblade.study import Study, pick_families

SCENES = ("maqueda2007_tables.toml", "maqueda2007_tables_plate.toml", "maqueda2007_table5_nu0.toml")
COLUMNS = ("table", "mode", "speed_fraction", "model", "computed_rad_s", "paper_rad_s", "diff_percent")


class TablesError(RuntimeError):
    """A speed of the tables' scenes failed: there is no cell to compare."""


def scene_paths():
    return [Path(default_scene_path()).parent / name for name in SCENES]


def run_scenes(comm, timings=None):
    """The runs of every model of the tables' scenes (rotblade.study.ModelRun)."""
    runs = []
    for path in scene_paths():
        study = Study(load(path), comm, branches=False).run()     # the cells need labels, not branches
        if study.failures:
            f = study.failures[0]
            raise TablesError(f"{path.name}: {f.model} at Ω = {f.omega:.6g} rad/s failed: {f.error}")
        for run in study.runs:
            if timings is not None:
                timings[run.name] = run.setup_seconds + sum(s.seconds["total"] for s in run.speeds)
            runs.append((study.scene, run))
    return runs


def cells(runs):
    """Every cell of Tables 2–4 and 5 beside the published value."""
    rows, fam, rest = [], {}, {}
    for scene, run in runs:
        for s in run.speeds:
            fraction = round(s.omega / scene.rotation.reference_speed, 1)
            fam[run.name, fraction] = pick_families(s.modes)
            if fraction == 0.0:
                rest[run.name] = fam[run.name, fraction]
    for name in (n for n in paper.MODELS if any((n, f) in fam for f in paper.SPEED_FRACTIONS)):
        for table, mode in paper.MODES.items():
            for f in paper.SPEED_FRACTIONS:
                c, p = fam[name, f][mode].frequency_rad_s, paper.paper_value(table, f, name)
                rows.append((table, mode, f, name, c, p, 100.0 * (c - p) / p))
    for col, name in enumerate(paper.TABLE5_COLUMNS):
        for mode, values in paper.TABLE5.items():
            c, p = rest[name][mode].frequency_rad_s, values[col]
            rows.append(("table5", mode, 0.0, name, c, p, 100.0 * (c - p) / p))
    return rows


def compute_cells(comm=None, timings=None):
    from mpi4py import MPI
    return cells(run_scenes(comm or MPI.COMM_WORLD, timings))


def markdown(rows):
    lines = ["| table | mode | Ω/ω₀ | model | computed [rad/s] | paper [rad/s] | diff % |",
             "|---|---|---|---|---|---|---|"]
    for t, m, f, name, c, p, d in rows:
        lines.append(f"| {t} | {m} | {f:.1f} | {name} | {c:.4f} | {p:.2f} | {d:+.2f} |")
    return "\n".join(lines)
