"""What accuracy costs in time: every model of rotblade on the paper blade, against the finest 3D solid.

For each model and resolution: the error of first flap, second flap and first lag at 0 and ω0
(ν = 0.3, the paper's material) against the 3D solid Q3 160x8x2 of bench/solid3d_convergence.py,
the wall time of the two speeds (best of two runs, JIT compilation excluded) and the peak
memory of the process.  Writes accuracy.csv, accuracy.md (the table of docs/accuracy.md) and
accuracy.png (error against time, log-log, one series per model, the Pareto front).

    python bench/accuracy.py [--out docs/results]          (or: rotblade bench accuracy)
    python bench/accuracy.py --one '<json model spec>'      one case, JSON on stdout
"""
import argparse
import csv
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
FINEST = ((160, 8, 2), 3)
NAMES = ["flap1_0", "flap2_0", "lag1_0", "flap1_w0", "flap2_w0", "lag1_w0"]

CASES = (
    [{"type": "solid3d", "degree": 2, "resolution": [n, 4, 1]} for n in (20, 40, 80, 160)]
    + [{"type": "solid3d", "degree": 3, "resolution": r} for r in ([40, 4, 1], [80, 8, 2])]
    + [{"type": "plate", "degree": 2, "resolution": [n, 4]} for n in (20, 40, 80, 160)]
    + [{"type": "plate", "degree": 3, "resolution": [40, 4]}]
    + [{"type": "gebt", "degree": 3, "resolution": n} for n in (2, 4, 8, 16)]
    + [{"type": "gebt", "degree": 2, "resolution": n} for n in (4, 8)]
    + [{"type": t, "resolution": n} for t in ("ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr",
                                              "ancf_plate") for n in (5, 10, 20, 40)]
)


def label(spec):
    res = spec["resolution"]
    res = "x".join(map(str, res)) if isinstance(res, list) else f"{res} el."
    extra = (f" p{spec['degree']}" if spec["type"] == "gebt" else f" Q{spec['degree']}") if "degree" in spec else ""
    return f"{spec['type']}{extra} {res}"


def measure(spec):
    from rotblade.examples import flap_lag, paper_scene, run_study
    raw = paper_scene(rotation={"speed_fractions": [0.0, 1.0]}, output={"modes": 6},
                      model=[dict(spec, name=spec["type"])])
    best, freqs, ndofs = None, None, None
    for _ in range(2):                       # the first run may compile forms (JIT): not measured
        t0 = time.perf_counter()
        st = run_study(raw)
        t = time.perf_counter() - t0
        assert not st.failures, st.failures
        best = t if best is None else min(best, t)
        freqs = [x for s in st.runs[0].speeds for x in flap_lag(s.modes)]
        ndofs = st.runs[0].ndofs
    return {"spec": spec, "label": label(spec), "ndofs": ndofs, "seconds": best, "f": freqs,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def pareto(rows, key):
    """Rows not dominated in (time, error[key])."""
    front, best = [], float("inf")
    for r in sorted(rows, key=lambda r: r["seconds"]):
        if r["err"][key] < best:
            front.append(r)
            best = r["err"][key]
    return front


def cheapest(rows, error, target):
    """The fastest of `rows` whose error(row) ≤ target, or None."""
    ok = [r for r in rows if error(r) <= target]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--one")
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    a = ap.parse_args(argv)
    if a.one:
        print(json.dumps(measure(json.loads(a.one))))
        return 0
    out = Path(a.out)
    conv = json.loads((out / "solid3d_convergence.json").read_text())["0.3"]["rows"]
    fine = next(r for r in conv if (tuple(r["resolution"]), r["degree"]) == FINEST)["f"]
    rows = []
    for spec in CASES:
        r = subprocess.run([sys.executable, __file__, "--one", json.dumps(spec)], capture_output=True, text=True)
        if r.returncode:
            print(f"{label(spec)}: failed\n{r.stderr[-2000:]}", file=sys.stderr)
            continue
        row = json.loads(r.stdout.strip().splitlines()[-1])
        row["err"] = {n: abs(f / g - 1) for n, f, g in zip(NAMES, row["f"], fine)}
        rows.append(row)
        print(f"{row['label']:32s} {row['ndofs']:7d} DOFs {row['seconds']:7.3f} s  "
              + " ".join(f"{row['err'][n]:.1e}" for n in NAMES), flush=True)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "accuracy.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "case", "ndofs", "seconds", "peak_rss_mb"] + [f"err_{n}" for n in NAMES])
        for r in rows:
            w.writerow([r["spec"]["type"], r["label"], r["ndofs"], r["seconds"], r["peak_rss_mb"]]
                       + [r["err"][n] for n in NAMES])
    machine = f"{platform.machine()}, {os.cpu_count()} cores"
    lines = [f"Paper blade, ν = 0.3, Ω = 0 and ω0; errors against the 3D solid Q3 160x8x2 (252 525 DOFs); "
             f"time: both speeds, best of two runs, JIT excluded; machine: {machine}.", "",
             "| case | DOFs | time [s] | peak RSS [MiB] | " + " | ".join(NAMES) + " |",
             "|---" * (4 + len(NAMES)) + "|"]
    for r in rows:
        lines.append(f"| {r['label']} | {r['ndofs']} | {r['seconds']:.3f} | {r['peak_rss_mb']:.0f} | "
                     + " | ".join(f"{r['err'][n]:.1e}" for n in NAMES) + " |")
    lines.append("")
    for target in (1e-2, 1e-3):
        for key in ("flap1_w0", "flap2_w0", "lag1_w0", "flap1_0"):
            c = cheapest(rows, lambda r: r["err"][key], target)
            if c:
                lines.append(f"- {target:.1%} on {key.replace('_w0', ' at ω0').replace('_0', ' at rest')}: "
                             f"cheapest is **{c['label']}**, {c['seconds']:.3f} s ({c['err'][key]:.1e})")
            else:
                lines.append(f"- {target:.1%} on {key}: no case reaches it")
    (out / "accuracy.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    from matplotlib.figure import Figure          # no pyplot, no backend switch: `rotblade bench` calls this in-process
    fig = Figure(figsize=(13, 5))
    axes = fig.subplots(1, 2, sharey=True)
    for ax, key in zip(axes, ("flap1_w0", "lag1_w0")):
        for t in dict.fromkeys(r["spec"]["type"] for r in rows):
            rs = sorted((r for r in rows if r["spec"]["type"] == t), key=lambda r: r["seconds"])
            ax.loglog([r["seconds"] for r in rs], [max(r["err"][key], 1e-9) for r in rs], "o-", ms=4, label=t)
        fr = pareto(rows, key)
        ax.loglog([r["seconds"] for r in fr], [max(r["err"][key], 1e-9) for r in fr], "k--", lw=0.8,
                  label="Pareto front")
        ax.set_xlabel("wall time, 2 speeds [s]")
        ax.set_title(key.replace("_w0", " at ω0"))
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("relative error vs 3D solid Q3 160x8x2")
    axes[1].legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "accuracy.png", dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
