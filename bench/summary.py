"""The README's results summary: every model of the default scene against the paper and the converged solid.

Computes nothing new: it collects what the other bench scripts wrote into docs/results/ and
writes docs/results/summary.md (one table, one row per model of scenes/maqueda2007.toml at
the resolution given there).  Each cell is the worst of flap 1, flap 2 and lag 1:

* against the paper at Ω = 0 and ω0: the beam models against their own column of Tables 2–4
  (tables.csv, written by `rotblade tables`); the 3D solid and the director plate, which the
  paper does not have, at ν = 0 against its GEBT column (solid3d_paper.csv, plate_notes.csv);
* against the converged 3D solid (Q3 160x8x2, ν = 0.3) at Ω = 0 and ω0, with DOFs, time and
  peak memory (accuracy.csv).

    python bench/summary.py [--out docs/results]        (then python bench/update_readme.py)
"""
import argparse
import csv
import sys
import textwrap
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from accuracy import label  # noqa: E402  (the case names of accuracy.csv)

MODES = ("flap1", "flap2", "lag1")


def pretty(mode):
    return mode[:-1] + " " + mode[-1]


def worst(cells):
    """(value, mode) of the cell with the largest magnitude; cells: {mode: value}."""
    mode = max(cells, key=lambda m: abs(cells[m]))
    return cells[mode], mode


def paper_beams(results):
    """{model: {fraction: {mode: diff %}}} from tables.csv (Tables 2–4, the model's own column)."""
    out = {}
    with open(results / "tables.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["table"] in ("table2", "table3", "table4"):
                out.setdefault(r["model"], {}).setdefault(float(r["speed_fraction"]), {})[r["mode"]] = \
                    float(r["diff_percent"])
    return out


def paper_continuum(results):
    """{"solid3d"/"plate": {fraction: {mode: diff %}}} at ν = 0 against the paper's GEBT column."""
    gebt, out = {}, {"solid3d": {}, "plate": {}}
    with open(results / "solid3d_paper.csv", newline="") as f:
        for r in csv.DictReader(f):
            frac, mode = float(r["speed_fraction"]), r["mode"].replace(" ", "")
            gebt[frac, mode] = float(r["gebt_paper_rad_s"])
            out["solid3d"].setdefault(frac, {})[mode] = float(r["diff_nu0_percent"])
    with open(results / "plate_notes.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["model"] == "plate nu=0":
                frac = float(r["speed_fraction"])
                out["plate"].setdefault(frac, {})[r["mode"]] = \
                    100.0 * (float(r["frequency_rad_s"]) / gebt[frac, r["mode"]] - 1.0)
    return out


def accuracy(results):
    with open(results / "accuracy.csv", newline="") as f:
        return {r["case"]: r for r in csv.DictReader(f)}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    ap.add_argument("--scene", default=str(HERE.parent / "scenes" / "maqueda2007.toml"))
    a = ap.parse_args(argv)
    results = Path(a.out)
    scene = tomllib.loads(Path(a.scene).read_text())
    paper = {**paper_beams(results), **paper_continuum(results)}
    acc = accuracy(results)

    lines = textwrap.wrap(
        f"The models of `{Path(a.scene).name}` at its resolutions; each cell is the worst of flap 1, flap 2 "
        "and lag 1 in % (computed / reference − 1).  *Paper*: a beam model against its own column of "
        "Tables 2–4 (ν = 0.3); the 3D solid and the director plate, which the paper does not have, at ν = 0 "
        "against its GEBT column; the ANCF models with the paper's root constraints (63).  *Converged solid*: "
        "size of the error against the 3D solid Q3 160x8x2 (ν = 0.3), the ANCF models with their default, "
        "clamped root (DOFs, time and memory are those of this set-up).  "
        "Time: Ω = 0 and ω0, best of two runs, JIT excluded.  From `bench/summary.py`.", 100) + [
        "",
        "| model | resolution | DOFs | paper, Ω = 0 | paper, ω0 | converged solid, Ω = 0 | converged solid, ω0 "
        "| time [s] | peak RSS [MiB] |",
        "|---" * 9 + "|",
    ]
    for m in scene["model"]:
        spec = {k: v for k, v in m.items() if k != "name"}
        case = label(spec)
        if case not in acc:
            raise SystemExit(f"{case}: not in {results / 'accuracy.csv'} (run bench/accuracy.py with this case)")
        row = acc[case]
        cells = []
        for frac in (0.0, 1.0):
            v, mode = worst(paper[m["type"]][frac])
            cells.append(f"{v:+.2f} ({pretty(mode)})")
        for at in ("0", "w0"):
            v, mode = worst({md: float(row[f"err_{md}_{at}"]) for md in MODES})
            cells.append(f"{100 * v:.2f} ({pretty(mode)})")
        resolution = case[len(m["type"]):].strip()
        lines.append(f"| {m['type']} | {resolution} | {row['ndofs']} | " + " | ".join(cells)
                     + f" | {float(row['seconds']):.3f} | {float(row['peak_rss_mb']):.0f} |")
    (results / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
