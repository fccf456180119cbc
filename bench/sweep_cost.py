"""The cost of a speed sweep against its number of speeds: 10, 100 and 1000 speeds of GEBT
(resolution 4, degree 3: the paper's 72 DOFs, 6 modes) through `rotblade run`.

A sweep is linear when the time per speed does not grow with the number of speeds: the
results are appended to frequencies.csv and results.json is rewritten only at checkpoints
(rotblade.report.ResultsWriter).  Rewriting everything after every speed made it quadratic
(before: 250 speeds 29 s, 1000 speeds 394 s).

    python bench/sweep_cost.py [--out docs/results] [--speeds 10 100 1000] [--repeats 3] [--compare]

Writes sweep_cost.md: per number of speeds the process's wall time, the sweep's time
(results.json wall_seconds less the model's set-up), its time per speed split into solving
(the speeds' own timings) and the rest (writing the results, tracking, bookkeeping), and the
ratio of the time per speed to the smallest sweep's; the machine, and whether it was quiet
(1-minute load average before and after).  Each size is the best of --repeats runs, the
sizes taken in turn (10, 100, 1000, 10, ...) so that a busy spell of the machine does not
fall on one size only; BLAS and OpenMP run one thread (the 72-DOF solves gain nothing from
more, and threads spinning on a shared machine only add noise).  --compare adds the same
sweeps with results.json and the signatures rewritten after every speed (the old way, less
its whole-CSV rewrite): what the checkpoints save.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from machine import busy_since_boot, conditions, others_share      # bench/machine.py

from rotblade.examples import paper_scene, rotblade_command, mpi_env, write_toml

MODEL = [{"name": "gebt", "type": "gebt", "resolution": 4, "degree": 3}]
ONE_THREAD = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}

EVERY_SPEED = """
import sys
from rotblade import report
from rotblade.cli import main
report.CHECKPOINT_SHARE = 1e12          # no spacing by cost: a checkpoint after every speed
sys.exit(main(sys.argv[1:]))
"""


def run_sweep(n, tmp, every_speed=False):
    """One `rotblade run` of an n-speed GEBT scene: a row of the table."""
    scene = write_toml(tmp / f"sweep{n}.toml", paper_scene(
        rotation={"speed_fractions": [float(x) for x in np.linspace(0.0, 1.0, n)]}, model=MODEL))
    out = tmp / f"out{n}"
    cmd, env = rotblade_command(), dict(mpi_env(), **ONE_THREAD)
    if every_speed:
        cmd, env = [sys.executable, "-c", EVERY_SPEED], dict(env, ROTBLADE_CHECKPOINT_SECONDS="0")
    t0 = time.perf_counter()
    subprocess.run(cmd + ["run", str(scene), "--out", str(out), "--quiet"], check=True, env=env,
                   capture_output=True)
    wall = time.perf_counter() - t0
    doc = json.loads((out / "results.json").read_text())
    assert doc["status"] == "complete" and doc["speeds_done"] == n
    run = doc["models"][0]
    sweep = doc["wall_seconds"] - run["setup_seconds"]
    solve = sum(s["seconds"]["total"] for s in run["speeds"])
    return {"speeds": n, "wall": wall, "sweep": sweep, "per_speed": sweep / n, "solve_per_speed": solve / n,
            "rest_per_speed": (sweep - solve) / n}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "docs" / "results"))
    ap.add_argument("--speeds", type=int, nargs="+", default=[10, 100, 1000])
    ap.add_argument("--repeats", type=int, default=3, help="best of N runs per size")
    ap.add_argument("--compare", action="store_true", help="also with a checkpoint after every speed")
    args = ap.parse_args(argv)
    load0, mark = os.getloadavg(), busy_since_boot()
    best = {}
    with tempfile.TemporaryDirectory() as d:
        for k in range(args.repeats):
            for n in args.speeds:
                row = run_sweep(n, Path(d))
                print(f"run {k + 1}: {n:6d} speeds: wall {row['wall']:8.2f} s, sweep {row['sweep']:8.2f} s, "
                      f"{1e3 * row['per_speed']:7.2f} ms/speed", flush=True)
                if n not in best or row["per_speed"] < best[n]["per_speed"]:
                    best[n] = row
        if args.compare:
            for n in args.speeds:
                best[n]["every"] = run_sweep(n, Path(d), every_speed=True)["per_speed"]
                print(f"every speed checkpointed: {n:6d} speeds: {1e3 * best[n]['every']:7.2f} ms/speed", flush=True)
    load1 = os.getloadavg()
    rows = [best[n] for n in args.speeds]
    base = rows[0]["per_speed"]
    cmp_head, cmp_sep = (" every speed checkpointed [ms] |", "---|") if args.compare else ("", "")
    lines = [f"Conditions: {conditions(load0[0], load1[0], others_share(mark))}", "",
             f"| speeds | process [s] | sweep [s] | per speed [ms] | solving [ms] | the rest [ms] | "
             f"per speed / {rows[0]['speeds']} speeds |" + cmp_head,
             "|---|---|---|---|---|---|---|" + cmp_sep]
    for r in rows:
        lines.append(f"| {r['speeds']} | {r['wall']:.2f} | {r['sweep']:.2f} | {1e3 * r['per_speed']:.2f} | "
                     f"{1e3 * r['solve_per_speed']:.2f} | {1e3 * r['rest_per_speed']:.2f} | "
                     f"{r['per_speed'] / base:.2f} |" + (f" {1e3 * r['every']:.2f} |" if args.compare else ""))
    worst = max(r["per_speed"] / base - 1.0 for r in rows)          # growth: a shorter time per speed is not
    rest = max(r["rest_per_speed"] for r in rows)
    lines += ["", f"GEBT resolution 4, degree 3 (72 DOFs), 6 modes, `rotblade run --quiet`, one BLAS thread, "
              f"best of {args.repeats}; sweep = results.json `wall_seconds` less the model's set-up; solving = "
              f"the speeds' own `seconds.total`; the rest = writing the results, tracking, bookkeeping.  "
              + (f"The time per speed grows by at most {100 * worst:.0f} % over the {rows[0]['speeds']}-speed "
                 "sweep's" if worst > 0 else f"The time per speed falls from the {rows[0]['speeds']}-speed sweep's "
                 f"{1e3 * base:.2f} ms to {1e3 * min(r['per_speed'] for r in rows):.2f} ms (a sweep's fixed costs, "
                 "the first speed from rest and the first writes, spread over more speeds)")
              + (": linear within 20 %." if worst <= 0.2 else ": NOT linear within 20 %.")
              + f"  The rest is at most {1e3 * rest:.2f} ms per speed."
              + (" *Every speed checkpointed*: the same sweep with results.json and the signatures "
                 "rewritten after each speed (the old way, less its whole-CSV rewrite)." if args.compare else "")
              + "  Written by `bench/sweep_cost.py`."]
    text = "\n".join(lines)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep_cost.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
