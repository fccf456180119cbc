"""Accuracy on request, verified: for requested accuracies 1e-2, 1e-3, 1e-4, the rung rotblade.accuracy
chooses, each mode's estimated discretisation error, its true error against a converged reference,
and the time it took, on the paper's blade (GEBT, ANCF elastic line, 3D solid), a Wright-type slender
blade (a uniform rotating Euler-Bernoulli beam; GEBT and ANCF elastic line) and the tapered blade
where a model type takes one.  Writes docs/results/accuracy_on_request.md and .json.

A *case* is one mode (family and rank) at one speed of the scene for one requested accuracy.  The
estimate is the one rotblade reports (frequencies.csv discretisation_error_rad_s); the modes at the
speeds between the two pilot speeds are checked too.  References:

* GEBT: the same model at the ladder's rung of 32 elements (degree 3: O(h^6), far below every
  estimate here);
* ANCF elastic line: Richardson extrapolation of 160 and 320 elements with the rate observed on 80,
  160, 320 (rotblade.accuracy.estimate on three rungs beyond any the ladder chooses); its own
  estimated error is in the table;
* 3D solid (paper's blade, ν = 0.3): Q3 160x8x2 (252 525 DOFs) from docs/results/solid3d_convergence.json
  (bench/solid3d_convergence.py), flap 1, flap 2, lag 1 at 0 and ω0 — the reported modes there;
* 3D solid (tapered blade): the converged solid of bench/accuracy_tapered.py (its REFERENCE, Q3 200x2x1,
  docs/results/accuracy_tapered.json), its first 6 modes at α = 0 and 4.4.

The tapered blade is the one of bench/accuracy_tapered.py (issue 12: taper ratio 0.5 in chord and
thickness, L/chord = 20 at the root, pretwist 0–45°, ν = 0, α = 0 … 4.4): GEBT at 1e-2, 1e-3, 1e-4,
the solid at 1e-2 and 1e-3.  `--only tapered` runs the cases whose name starts with "tapered" and
merges them into docs/results/accuracy_on_request.{md,json}, keeping the other cases as computed
before (each case says the commit and date it was computed at).

    python bench/accuracy_on_request.py [--out DIR] [--only NAME|tapered]
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

from rotblade import accuracy, registry, scene as scenes
from rotblade.examples import OMEGA0, paper_scene
from rotblade.scene import ModelSpec
from rotblade.study import modes_at

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
import accuracy_tapered as tapered          # noqa: E402  (the tapered blade and its converged solid)
ACCURACIES = (1e-2, 1e-3, 1e-4)
COMM = MPI.COMM_WORLD

#: Wright-type slender blade: a uniform beam L/h = 500, lag stiffer than flap (w/h = 5); speeds as
#: the nondimensional λ = Ω / sqrt(EI_flap / (ρ A L⁴)) = 0, 2, …, 12 (Wright et al. 1982's range)
SLENDER = {"length": 10.0, "width": 0.1, "thickness": 0.02}
LAMBDAS = (0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0)


def slender_scale(material=paper_scene()["material"], blade=SLENDER):
    """sqrt(EI/(ρA L⁴)) of the slender blade's flap bending [rad/s]."""
    E, rho = material["youngs_modulus"], material["density"]
    return blade["thickness"] / blade["length"] ** 2 * math.sqrt(E / (12.0 * rho))


def paper_raw(mtype, fractions, modes):
    return paper_scene(rotation={"speed_fractions": list(fractions)}, model=[{"type": mtype}],
                       output={"modes": modes})


def slender_raw(mtype, modes=6):
    scale = slender_scale()
    return paper_scene(blade=dict(SLENDER), rotation={"speeds": [lam * scale for lam in LAMBDAS]},
                       model=[{"type": mtype}], output={"modes": modes})


def sweep(scene, opts, nmodes=None):
    """{omega: {(family, rank): frequency}} of one model at every speed of the scene (the study's path)."""
    spec = scene.models[0]
    model = registry.build(ModelSpec(spec.name, spec.type, opts), scene, COMM)
    t0 = time.perf_counter()
    out = modes_at(model, scene.rotation.speeds, nmodes or scene.modes + accuracy.EXTRA_MODES)
    seconds = time.perf_counter() - t0
    return ({w: dict(zip(accuracy.family_keys(m), (x.frequency_rad_s for x in m)))
             for w, m in zip(scene.rotation.speeds, out)},
            {w: accuracy.family_keys(m)[:scene.modes] for w, m in zip(scene.rotation.speeds, out)}, seconds)


def reference_fine(lr, k):
    """The model at rung k at every speed (GEBT)."""
    freqs, _, _ = sweep(lr.scene, lr.options(k))
    return freqs, {}, f"the same model at {accuracy.describe(lr.spec.type, lr.options(k))}"


def reference_richardson(lr, k):
    """Richardson of rungs k−1, k with the rate observed on k−2 … k, at every speed (ANCF)."""
    f = [sweep(lr.scene, lr.options(j))[0] for j in (k - 2, k - 1, k)]
    ref, err = {}, {}
    for w in lr.scene.rotation.speeds:
        ref[w], err[w] = {}, {}
        for key in f[2][w]:
            if key in f[0][w] and key in f[1][w]:
                e = accuracy.estimate(f[0][w][key], f[1][w][key], f[2][w][key], lr.theory)
                ref[w][key], err[w][key] = e.extrapolated_rad_s, e.relative
    name = (f"Richardson of {accuracy.describe(lr.spec.type, lr.options(k - 1))} and "
            f"{accuracy.describe(lr.spec.type, lr.options(k))}")
    return ref, err, name


def reference_solid_stored(lr, k=None):
    doc = json.loads((ROOT / "docs" / "results" / "solid3d_convergence.json").read_text())
    row = doc["0.3"]["rows"][-1]
    assert row["degree"] == 3 and row["resolution"] == [160, 8, 2]
    f = row["f"]       # flap1_0, flap2_0, lag1_0, flap1_w0, flap2_w0, lag1_w0
    keys = [("flap", 1), ("flap", 2), ("lag", 1)]
    return ({0.0: dict(zip(keys, f[:3])), OMEGA0: dict(zip(keys, f[3:]))}, {},
            "3D solid Q3 160x8x2 (docs/results/solid3d_convergence.json)")


def tapered_raw(mtype, speeds, modes):
    """The tapered, pretwisted blade of bench/accuracy_tapered.py for one model type (its defaults)."""
    raw = tapered.raw_scene(mtype, 4, None, tapered.TWIST, speeds=speeds, modes=modes)
    raw["model"] = [{"name": mtype, "type": mtype}]
    return raw


def reference_solid_tapered(lr, k=None):
    """The converged solid of bench/accuracy_tapered.py (docs/results/accuracy_tapered.json)."""
    doc = json.loads((ROOT / "docs" / "results" / "accuracy_tapered.json").read_text())
    ref = doc["reference"][f"{tapered.TWIST:g}"]["reference"]
    assert ref["spec"]["resolution"] == tapered.REFERENCE[0] and ref["spec"]["degree"] == tapered.REFERENCE[1]
    speeds = [0.0, tapered.ALPHA0]
    return ({w: {tuple(key): f for key, f in zip(keys, fs)} for w, keys, fs in zip(speeds, ref["keys"], ref["f"])},
            {}, f"3D solid {tapered.label(ref['spec'])} (docs/results/accuracy_tapered.json, "
                f"bench/accuracy_tapered.py)")


TAPERED_BLADE = f"tapered blade, twist {tapered.TWIST:g}°"


#: (case name, blade, scene dict, reference, its argument[, requested accuracies])
def cases():
    fr = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    out = [
        ("paper-gebt", "paper blade", paper_raw("gebt", fr, 6), reference_fine, 5),
        # three speeds: the reference's 160 and 320 elements cost minutes per speed (dense N² beams)
        ("paper-ancf_elastic_line", "paper blade", paper_raw("ancf_elastic_line", [0.0, 0.5, 1.0], 6),
         reference_richardson, 6),
        ("paper-solid3d", "paper blade", paper_raw("solid3d", [0.0, 1.0], 3), reference_solid_stored, None),
        ("slender-gebt", "Wright-type slender blade", slender_raw("gebt"), reference_fine, 5),
        ("tapered-gebt", TAPERED_BLADE, tapered_raw("gebt", [0.0, 1.1, 2.2, 3.3, tapered.ALPHA0], 6),
         reference_fine, 5),
        ("tapered-solid3d", TAPERED_BLADE, tapered_raw("solid3d", [0.0, tapered.ALPHA0], 6),
         reference_solid_tapered, None, (1e-2, 1e-3)),
    ]
    return out


def tapered_note():
    able = {t: sorted(mt.profile) for t, mt in registry.MODEL_TYPES.items() if getattr(mt, "profile", False)}
    twist = [t for t, p in able.items() if "twist" in p]
    return (f"Tapered blade: the types that take one are {', '.join(f'{t} ({chr(43).join(p)})' for t, p in able.items())}; "
            f"the blade here is twisted, so it runs {' and '.join(twist)} (tapered-gebt, tapered-solid3d); the "
            f"plate takes taper only and the ANCF types refuse a profiled blade in one line "
            f"(docs/results/accuracy_tapered.md lists the refusals).")


def verify(name, blade, raw, reference, ref_arg, accuracies=ACCURACIES):
    """Rows of the table (one per requested accuracy) and the cases behind them."""
    scene = scenes.parse(raw)
    lr = accuracy.LadderRun(scene.models[0], scene, COMM)
    t0 = time.perf_counter()
    ref, ref_err, ref_name = reference(lr, ref_arg)
    ref_seconds = time.perf_counter() - t0
    rows, studies = [], {}
    for a in accuracies:
        try:
            c = lr.choose(a)
        except accuracy.Unreachable as e:
            rows.append({"case": name, "blade": blade, "model": lr.spec.type, "requested": a, "refused": str(e),
                         "ladder_seconds": sum(g.seconds for g in lr.rungs)})
            continue
        key_opts = json.dumps(c.options, sort_keys=True, default=list)
        if key_opts not in studies and set(scene.rotation.speeds) == set(lr.pilots):
            g = c.rungs[-1]       # the study's speeds are the pilot speeds: the chosen rung solved them
            studies[key_opts] = g.frequencies, g.reported, g.seconds
        if key_opts not in studies:
            studies[key_opts] = sweep(scene, c.options, scene.modes)
        freqs, reported, study_seconds = studies[key_opts]
        items = []
        for w in scene.rotation.speeds:
            for key in reported[w]:
                if w not in ref or key not in ref[w]:
                    continue
                f, fr = freqs[w][key], ref[w][key]
                rel = c.relative(key)
                true = abs(f - fr) / fr
                rerr = ref_err.get(w, {}).get(key)
                items.append({"omega": w, "mode": accuracy.key_name(key), "frequency_rad_s": f,
                              "reference_rad_s": fr, "true_rel": true, "estimate_rel": rel,
                              "reference_error_rel": rerr, "chosen": accuracy.describe(lr.spec.type, c.options),
                              "covered": rel is not None and true <= rel,
                              # the reference's own estimated error is larger than the estimate checked
                              "reference_blunt": rerr is not None and rel is not None and rerr > rel})
        est = [i["estimate_rel"] for i in items if i["estimate_rel"] is not None]
        ratios = [i["true_rel"] / i["estimate_rel"] for i in items if i["estimate_rel"]]
        rows.append({"case": name, "blade": blade, "model": lr.spec.type, "requested": a,
                     "chosen": accuracy.describe(lr.spec.type, c.options), "ndofs": c.ndofs,
                     "worst_estimate": max(est) if est else None,
                     "worst_true": max(i["true_rel"] for i in items) if items else None,
                     "met": all(i["true_rel"] <= a for i in items),
                     "cases": len(items), "covered": sum(i["covered"] for i in items),
                     "ratio_median": float(np.median(ratios)) if ratios else None,
                     "ratio_max": max(ratios) if ratios else None,
                     "reference_error_max": max((i["reference_error_rel"] for i in items
                                                 if i["reference_error_rel"] is not None), default=None),
                     "choosing_seconds": c.seconds, "study_seconds": study_seconds,
                     "rungs": [{"case": accuracy.describe(lr.spec.type, g.options), "ndofs": g.ndofs,
                                "seconds": g.seconds} for g in c.rungs],
                     "items": items})
    return {"name": name, "reference": ref_name, "reference_seconds": ref_seconds,
            "speeds": list(scene.rotation.speeds), "modes": scene.modes, "rows": rows}


def _g(x, fmt=".1e"):
    return "—" if x is None else format(x, fmt)


def markdown(results, machine):
    rows = [r for res in results for r in res["rows"]]
    done = [r for r in rows if "refused" not in r]
    n = sum(r["cases"] for r in done)
    k = sum(r["covered"] for r in done)
    distinct = {(res["name"], i["chosen"], i["omega"], i["mode"]): i for res in results for r in res["rows"]
                if "items" in r for i in r["items"]}
    nd, kd = len(distinct), sum(i["covered"] for i in distinct.values())
    sharp = [i for r in done for i in r["items"] if not i["reference_blunt"]]
    misses = [(res["name"], r["requested"], i) for res in results for r in res["rows"] if "items" in r
              for i in r["items"] if not i["covered"]]
    lines = [
        "Accuracy on request (`rotblade run --accuracy A`): the rung chosen, the worst estimated and true "
        "relative error over the reported modes at every speed of the scene, and how often the true error "
        f"lies below the estimate.  Safety factor {accuracy.SAFETY_FACTOR} where two successive observed rates "
        f"agree within {accuracy.RATE_AGREEMENT:.0%}, else {accuracy.SAFETY_FACTOR_UNPROVEN:g}; refinement ratio "
        f"{accuracy.REFINEMENT_RATIO}; pilot speeds the lowest and highest.  "
        f"Time: choosing (the ladder's rungs at the pilot speeds) and the study at the chosen rung; {machine}.  "
        "Each case below says when it was computed.",
        "",
        (f"**True error ≤ estimate in {k} of {n} cases ({100.0 * k / n:.1f} %)**; counting each model, "
         f"rung, speed and mode once (several requests choosing the same rung): {kd} of {nd} "
         f"({100.0 * kd / nd:.1f} %); leaving out the cases whose reference is less accurate than the "
         f"estimate checked: {sum(i['covered'] for i in sharp)} of {len(sharp)} "
         f"({100.0 * sum(i['covered'] for i in sharp) / max(len(sharp), 1):.1f} %)." if n else "no cases"),
        "",
        "| blade | model | requested | chosen | DOFs | worst estimate | worst true | true ≤ estimate | "
        "true/estimate median, max | met | choosing [s] | study [s] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "refused" in r:
            lines.append(f"| {r['blade']} | {r['model']} | {r['requested']:g} | refused | | | | | | | "
                         f"{r['ladder_seconds']:.1f} | |")
            continue
        lines.append(f"| {r['blade']} | {r['model']} | {r['requested']:g} | {r['chosen']} | {r['ndofs']} | "
                     f"{_g(r['worst_estimate'])} | {_g(r['worst_true'])} | {r['covered']}/{r['cases']} | "
                     f"{_g(r['ratio_median'], '.2f')}, {_g(r['ratio_max'], '.2f')} | "
                     f"{'yes' if r['met'] else 'no'} | {r['choosing_seconds']:.1f} | {r['study_seconds']:.1f} |")
    lines += ["", "References and refusals:", ""]
    for res in results:
        ref_err = max((r["reference_error_max"] for r in res["rows"] if r.get("reference_error_max") is not None),
                      default=None)
        extra = f" (its own estimated error ≤ {ref_err:.1e})" if ref_err is not None else ""
        done_res = [r for r in res["rows"] if "items" in r]
        nk = sum(r["covered"] for r in done_res), sum(r["cases"] for r in done_res)
        when = res.get("computed")
        when = f"; computed at {when['commit']}, {when['date']}" if when else ""
        lines.append(f"- {res['name']}: {len(res['speeds'])} speeds, {res['modes']} modes reported; "
                     f"reference {res['reference']}{extra}, {res['reference_seconds']:.1f} s; "
                     f"true ≤ estimate in {nk[0]} of {nk[1]}{when}")
        for r in res["rows"]:
            if "refused" in r:
                lines.append(f"  - {r['requested']:g}: `{r['refused']}`")
    lines += ["", "Cases where the true error exceeds the estimate:", ""]
    for name, a, i in misses:
        ref = "" if i["reference_error_rel"] is None else f", reference's own estimated error {i['reference_error_rel']:.1e}"
        lines.append(f"- {name} at {a:g} ({i['chosen']}): {i['mode']} at Ω = {i['omega']:.4g} rad/s, true "
                     f"{i['true_rel']:.2e}, estimate {_g(i['estimate_rel'], '.2e')}{ref}")
    lines += ["", f"- {tapered_note()}"]
    return "\n".join(lines)


def provenance():
    """The commit (bench/machine.py) and date of this run."""
    from machine import commit
    return {"commit": commit(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}


def previous_provenance(path):
    """For cases stored before they carried one: the commit that last wrote the file."""
    import subprocess
    out = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%h %ad", "--date=format:%Y-%m-%d %H:%M",
                          "--", str(path)], capture_output=True, text=True).stdout.split()
    return {"commit": out[0], "date": " ".join(out[1:]) + " UTC"} if out else {"commit": "?", "date": "?"}


def selected(name, only):
    return not only or any(name == o or name.startswith(o + "-") for o in only)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "results"))
    ap.add_argument("--only", action="append",
                    help="case name(s) or prefixes (tapered: tapered-gebt, tapered-solid3d) to run and merge "
                         "into the stored results (default: all)")
    args = ap.parse_args(argv)
    import os
    from machine import busy_since_boot, conditions, others_share
    load0, mark = os.getloadavg()[0], busy_since_boot()
    here = provenance()
    results = []
    for name, blade, raw, reference, ref_arg, *acc in cases():
        if not selected(name, args.only):
            continue
        t0 = time.perf_counter()
        res = verify(name, blade, raw, reference, ref_arg, *acc)
        res["computed"] = dict(here, seconds=time.perf_counter() - t0)
        print(f"{name}: {res['computed']['seconds']:.1f} s", file=sys.stderr, flush=True)
        results.append(res)
    machine = (f"the cases of the latest run ({here['commit']}, {here['date']}): "     # before a file is written
               + conditions(load0, os.getloadavg()[0], others_share(mark)).rstrip("."))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "accuracy_on_request.json"
    if args.only and path.exists():         # keep the other cases as computed before
        before = previous_provenance(path)
        new = {r["name"]: r for r in results}
        kept = [dict(r, computed=r.get("computed", before)) for r in json.loads(path.read_text())
                if r["name"] not in new]
        order = [c[0] for c in cases()]
        results = sorted(kept + results, key=lambda r: order.index(r["name"]) if r["name"] in order else len(order))
    path.write_text(json.dumps(results, indent=1, default=float))
    md = markdown(results, machine)
    (out / "accuracy_on_request.md").write_text(md + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
