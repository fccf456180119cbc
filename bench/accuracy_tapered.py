"""What accuracy costs in time on the tapered, pretwisted blade of issue 12 (acceptance 7).

The blade of bench/gebt_profile.py (rotblade.published.scene): L = 1, root h₀ = L/60, b₀ = 3h₀
(L/chord = 20 at the root), taper ratio 0.5 in chord and thickness, pretwist linear from 0 at the
root to TWIST at the tip, ν = 0, at rest and at α = ALPHA0 (≈ the first flap frequency at rest).
Every model type that takes the blade, at several resolutions: the first N frequencies (sorted) at
both speeds against the converged solid (REFERENCE, whose own convergence is shown from the mesh
CHECK), and the wall time of the two speeds (same run; best of two where one run is short, JIT
excluded by a first run; the time includes setting the model up — mesh, or GEBT's section
properties, which on this blade are most of GEBT's time).  The ANCF types take taper but not twist:
they run the same blade without twist, against the solid of that blade, beside GEBT's rows on it.  Types that refuse the blade are listed with their
refusal.  Writes accuracy_tapered.md, .json and .png (error against time, log-log).

    python bench/accuracy_tapered.py [--out docs/results]
    python bench/accuracy_tapered.py --one '<json spec>'     one case, JSON on stdout
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from accuracy import cheapest, label, pareto          # noqa: E402  (bench/accuracy.py: the same labels, front, pick)

TWIST = 45.0
ALPHA0 = 4.4                                 # as bench/gebt_profile.py
SLENDERNESS = 60.0                           # L/h₀; b₀ = 3h₀: L/chord = 20
TAPER = 0.5
N = 6
REFERENCE = ([200, 2, 1], 3)               # Q3 200x4x2 (164 k DOFs) did not fit the time on a loaded machine
CHECK = ([100, 2, 1], 3)

ANCF = ("ancf_continuum", "ancf_elastic_line", "ancf_elastic_line_hr", "ancf_plate")
CASES = (
    [{"type": "solid3d", "degree": 2, "resolution": [n, 2, 1], "twist": TWIST} for n in (25, 50, 100, 200)]
    + [{"type": "solid3d", "degree": 2, "resolution": [200, 4, 2], "twist": TWIST}]
    + [{"type": "solid3d", "degree": 3, "resolution": [50, 2, 1], "twist": TWIST}]
    + [{"type": "gebt", "degree": 3, "resolution": n, "twist": TWIST} for n in (2, 4, 8, 16)]
    + [{"type": "plate", "degree": 2, "resolution": [n, 2], "twist": TWIST} for n in (25, 50, 100, 200)]
    + [{"type": "gebt", "degree": 3, "resolution": n, "twist": 0.0} for n in (2, 4, 8, 16)]
    + [{"type": t, "resolution": n, "twist": 0.0} for t in ANCF for n in (8, 16, 32)]
)
REFUSING = ANCF                              # the twist (they take the taper: their rows are untwisted)


def raw_scene(mtype, resolution, degree=None, twist=TWIST, speeds=(0.0, ALPHA0), modes=N + 2):
    """The scene dict of the blade for one model (rotblade.published.scene), at the given speeds."""
    from rotblade import published
    raw = published.scene(c_b=TAPER, c_h=TAPER, twist_deg=twist, slenderness=SLENDERNESS, alpha=0.0,
                          resolution=resolution, degree=degree or 2, modes=modes, model=mtype)
    raw["rotation"]["speeds"] = [float(s) for s in speeds]
    if degree is None:
        raw["model"][0].pop("degree")
    return raw


def refusal(mtype, twist=TWIST):
    """The one-line refusal of a type that does not take the blade (None if it takes it)."""
    from rotblade.scene import parse
    try:
        parse(raw_scene(mtype, 10 if mtype.startswith("ancf") else [10, 2], None, twist))
    except Exception as e:      # noqa: BLE001  (SceneError: the message is the point)
        return str(e).strip()
    return None


def measure(spec):
    from mpi4py import MPI
    from rotblade import accuracy
    from rotblade.registry import build
    from rotblade.scene import parse
    from rotblade.study import modes_at
    sc = parse(raw_scene(spec["type"], spec["resolution"], spec.get("degree"), spec["twist"]))
    if isinstance(spec["resolution"], list):
        # the FEM types' forms compiled (FFCx JIT, or read from its cache) on a mesh of 8 cells along the span
        # first: the compiled kernels depend on the forms and the degree, not on the mesh, so the timed runs
        # below never include a compilation, whether the JIT cache is warm or not
        small = parse(raw_scene(spec["type"], [8] + [1] * (len(spec["resolution"]) - 1), spec.get("degree"),
                                spec["twist"]))
        modes_at(build(small.models[0], small, MPI.COMM_WORLD), list(small.rotation.speeds), N + 2)
    best, runs = None, 0
    while runs < 2 and (best is None or best < 10.0):   # a long run is timed once
        t0 = time.perf_counter()               # the model's set-up counts (GEBT: its sections' properties)
        model = build(sc.models[0], sc, MPI.COMM_WORLD)
        out = [sorted(modes_at(model, w, N + 2), key=lambda m: m.frequency_rad_s) for w in sc.rotation.speeds]
        t = time.perf_counter() - t0
        best = t if best is None else min(best, t)
        runs += 1
    return {"spec": spec, "label": label(spec) + ("" if spec["twist"] else ", no twist"),
            "ndofs": int(getattr(model, "ndofs", 0) or 0), "seconds": best, "runs": runs,
            "f": [[m.frequency_rad_s for m in ms] for ms in out],
            "keys": [[list(k) for k in accuracy.family_keys(ms)] for ms in out],
            "labels": [[f"{m.label} {100 * m.label_share:.0f} %" for m in ms] for ms in out]}


def run_one(spec, cache=None):
    """One case in a fresh process (JSON back); with `cache`, a case already measured there is read back."""
    key = None
    if cache:
        key = Path(cache) / (json.dumps(spec, sort_keys=True).replace(" ", "").replace('"', "").replace("/", "_")
                             + ".json")
        if key.exists():
            return dict(json.loads(key.read_text()), cached=True)
    r = subprocess.run([sys.executable, __file__, "--one", json.dumps(spec)], capture_output=True, text=True)
    if r.returncode:
        print(f"{label(spec)}: failed\n{r.stderr[-2000:]}", file=sys.stderr)
        return None
    row = json.loads(r.stdout.strip().splitlines()[-1])
    if key:
        key.parent.mkdir(parents=True, exist_ok=True)
        key.write_text(json.dumps(row))
    return row


def errors(row, ref):
    return [[abs(f / g - 1) for f, g in zip(fs[:N], gs[:N])] for fs, gs in zip(row["f"], ref["f"])]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--one")
    ap.add_argument("--out", default=str(HERE.parent / "docs" / "results"))
    ap.add_argument("--cache", help="directory keeping each case's measurement (a rerun reads them back)")
    a = ap.parse_args(argv)
    if a.one:
        print(json.dumps(measure(json.loads(a.one))))
        return 0
    out = Path(a.out)
    from machine import busy_since_boot, conditions, others_share
    t_all, load0, mark = time.perf_counter(), os.getloadavg()[0], busy_since_boot()
    refs = {}
    for twist in (TWIST, 0.0):
        for res, deg in (REFERENCE, CHECK):
            refs[(twist, tuple(res), deg)] = run_one({"type": "solid3d", "degree": deg, "resolution": res,
                                                      "twist": twist}, a.cache)
            r = refs[(twist, tuple(res), deg)]
            print(f"reference twist {twist:g}: {r['label']} {r['ndofs']} DOFs {r['seconds']:.1f} s", flush=True)
    rows, failed = [], []
    for spec in CASES:
        row = run_one(spec, a.cache)
        if row is None:
            failed.append(label(spec))
            continue
        row["err"] = errors(row, refs[(spec["twist"], tuple(REFERENCE[0]), REFERENCE[1])])
        rows.append(row)
        print(f"{row['label']:34s} {row['ndofs']:7d} DOFs {row['seconds']:7.3f} s  "
              + " ".join(f"{e:.1e}" for es in row["err"] for e in es), flush=True)
    refusals = {t: refusal(t) for t in REFUSING}
    total = time.perf_counter() - t_all
    machine = conditions(load0, os.getloadavg()[0], others_share(mark)).rstrip(".")   # before a file is written
    doc = {"twist_deg": TWIST, "alpha": [0.0, ALPHA0], "modes": N, "taper": TAPER, "slenderness": SLENDERNESS,
           "reference": {f"{tw:g}": {"reference": refs[(tw, tuple(REFERENCE[0]), REFERENCE[1])],
                                      "check": refs[(tw, tuple(CHECK[0]), CHECK[1])]} for tw in (TWIST, 0.0)},
           "rows": rows, "refusals": refusals, "failed": failed, "total_seconds": total,
           "cached": sum(1 for r in rows + [r for r in refs.values() if r] if r.get("cached"))}
    out.mkdir(parents=True, exist_ok=True)
    (out / "accuracy_tapered.json").write_text(json.dumps(doc, indent=1))
    ref_lbl = f"Q{REFERENCE[1]} {'x'.join(map(str, REFERENCE[0]))}"
    chk_lbl = f"Q{CHECK[1]} {'x'.join(map(str, CHECK[0]))}"
    cols = [f"m{i + 1} α=0" for i in range(N)] + [f"m{i + 1} α={ALPHA0:g}" for i in range(N)]
    lines = [f"Tapered blade (taper ratio {TAPER:g} in chord and thickness, L/chord = 20 at the root), pretwist "
             f"0–{TWIST:g}°, ν = 0, α = 0 and {ALPHA0:g}; errors of the first {N} frequencies (sorted) against "
             f"the 3D solid {ref_lbl} of the same blade; the GEBT and ANCF rows marked \"no twist\" are on "
             f"the same blade without twist (the ANCF types take taper only), against the solid {ref_lbl} of "
             f"that blade.  Time: setting the model up (mesh; GEBT: its sections' properties) and both speeds, "
             f"each case in a fresh process, best of two where the first took < 10 s, the FEM types' forms compiled "
             f"beforehand on an 8-cell mesh of the same case (no JIT in the times); {machine}.  Whole bench {total:.0f} s"
             + (f" ({doc['cached']} cases read back from an earlier run's --cache)" if doc["cached"] else "")
             + (f"; failed (not in the table): {', '.join(failed)}" if failed else "") + ".  "
             "From `bench/accuracy_tapered.py`.", ""]
    for twist in (TWIST, 0.0):
        ref, chk = refs[(twist, tuple(REFERENCE[0]), REFERENCE[1])], refs[(twist, tuple(CHECK[0]), CHECK[1])]
        cells = "; ".join(f"{f:.5f} ({l})" for f, l in zip(ref["f"][1][:N], ref["labels"][1][:N]))
        lines.append(f"- Reference, twist {twist:g}°: {ref_lbl} ({ref['ndofs']} DOFs, {ref['seconds']:.0f} s); "
                     f"at α = {ALPHA0:g}: {cells}.  Its own convergence: {chk_lbl} / {ref_lbl} − 1, largest "
                     f"over the {N} modes: {max(max(e) for e in errors(chk, ref)):.1e} at α = 0, "
                     f"{max(errors(chk, ref)[1]):.1e} at α = {ALPHA0:g}.")
    lines += ["", "| case | DOFs | time [s] | worst | " + " | ".join(cols) + " |", "|---" * (4 + len(cols)) + "|"]
    for r in rows:
        flat = [e for es in r["err"] for e in es]
        lines.append(f"| {r['label']} | {r['ndofs']} | {r['seconds']:.3f} | {max(flat):.1e} | "
                     + " | ".join(f"{e:.1e}" for e in flat) + " |")
    lines += ["", "Models that refuse the twisted blade:", ""]
    for t, msg in refusals.items():
        lines.append(f"- {t}: " + (f"`{msg}`" if msg else "accepted"))
    lines.append("")
    for target in (1e-2, 1e-3, 1e-4):
        for twist in (TWIST, 0.0):
            c = cheapest([r for r in rows if r["spec"]["twist"] == twist], lambda r: max(max(e) for e in r["err"]),
                         target)
            tw = f"twist {twist:g}°"
            if c:
                lines.append(f"- {target:g} on all {N} modes at both speeds, {tw}: cheapest is **{c['label']}**, "
                             f"{c['seconds']:.3f} s (worst {max(max(e) for e in c['err']):.1e})")
            else:
                lines.append(f"- {target:g} on all {N} modes, {tw}: no case reaches it")
    (out / "accuracy_tapered.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    from matplotlib.figure import Figure
    fig = Figure(figsize=(13, 5))
    axes = fig.subplots(1, 2, sharey=True)
    for ax, twist in zip(axes, (TWIST, 0.0)):
        sub = [dict(r, worst={"w": max(max(e) for e in r["err"])}) for r in rows if r["spec"]["twist"] == twist]
        family = lambda r: r["spec"]["type"] + (f" Q{r['spec']['degree']}" if r["spec"]["type"] != "gebt"
                                                and "degree" in r["spec"] else "")   # noqa: E731
        for t in dict.fromkeys(family(r) for r in sub):
            rs = sorted((r for r in sub if family(r) == t), key=lambda r: r["seconds"])
            ax.loglog([r["seconds"] for r in rs], [max(r["worst"]["w"], 1e-9) for r in rs], "o-", ms=4, label=t)
        fr = pareto([dict(r, err=r["worst"]) for r in sub], "w")
        ax.loglog([r["seconds"] for r in fr], [max(r["worst"]["w"], 1e-9) for r in fr], "k--", lw=0.8,
                  label="Pareto front")
        ax.set_xlabel("wall time, 2 speeds [s]")
        ax.set_title(f"pretwist {twist:g}°, worst of {N} modes at α = 0 and {ALPHA0:g}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[0].set_ylabel(f"relative error vs 3D solid {ref_lbl}")
    fig.tight_layout()
    fig.savefig(out / "accuracy_tapered.png", dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
