#!/usr/bin/env python3
"""Benchmark (not a test): the shipped exploration spaces, recorded.

For each space of arch/spaces/ (default: shared_vs_parallel, scaling):
`mrca explore SPACE --out OUT/SPACE` twice, the first with an empty synthesis
cache and study (cold: every block variant synthesised, every point
simulated), the second over the same folder (warm: nothing measured). Records
points per minute of each run and copies the results that people compare
(report.md, points.csv, pareto.csv, the plots) into --record, with the
machine they ran on. Python standard library only; `mrca explore` brings its
own environment.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import bench_host  # noqa: E402

KEEP = ("report.md", "points.csv", "pareto.csv", "pareto.png", "pareto.svg", "latency_vs_robots.png",
        "latency_vs_robots.svg", "utilisation.png", "utilisation.svg")


def explore(mrca, space, out, jobs):
    t0 = time.time()
    p = subprocess.run([mrca, "explore", space, "--out", out, "-j", str(jobs)], stderr=subprocess.PIPE, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        sys.exit("run_explore_bench: %s: mrca explore failed: %s" % (space, p.stderr.strip()[-600:]))
    m = re.search(r"(\d+) points measured, (\d+) reused, (\d+) refused", p.stderr)
    measured, reused, refused = (int(x) for x in m.groups())
    with open(os.path.join(out, "points.csv")) as f:
        points = sum(1 for _ in f) - 1  # every combination, the refused ones included
    return {"wall_s": round(wall, 1), "points": points, "measured": measured, "refused": refused,
            "points_per_min": round(points / wall * 60.0, 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"), help="the mrca binary")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench", "explore"))
    ap.add_argument("--record", default=os.path.join(ROOT, "build", "bench", "explore-record"),
                    help="where the compared results and explore_bench.json go")
    ap.add_argument("--spaces", default="shared_vs_parallel,scaling", help="names of arch/spaces/*.json")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    if not os.access(a.mrca, os.X_OK):
        sys.exit("run_explore_bench: --mrca %s: not an executable (build it first)" % a.mrca)
    doc = {"benchmark": "explore_bench", "jobs": a.jobs, "machine": bench_host.machine_info(), "spaces": []}
    for name in a.spaces.split(","):
        space = os.path.join(ROOT, "arch", "spaces", name + ".json")
        out = os.path.join(a.out, name)
        shutil.rmtree(out, ignore_errors=True)  # cold: no study, no synthesis cache
        print("run_explore_bench: %s: cold ..." % name, file=sys.stderr)
        cold = explore(a.mrca, space, out, a.jobs)
        print("run_explore_bench: %s: warm ..." % name, file=sys.stderr)
        warm = explore(a.mrca, space, out, a.jobs)
        rec = os.path.join(a.record, name)
        os.makedirs(rec, exist_ok=True)
        for f in KEEP:
            if os.path.exists(os.path.join(out, f)):
                shutil.copy(os.path.join(out, f), os.path.join(rec, f))
        shutil.copy(space, os.path.join(rec, "space.json"))
        doc["spaces"].append({"space": name, "cold": cold, "warm": warm})
        print("| %s | cold: %d points (%d measured) in %.0f s (%.1f/min) | warm: %.1f s (%.0f/min) |"
              % (name, cold["points"], cold["measured"], cold["wall_s"], cold["points_per_min"], warm["wall_s"],
                 warm["points_per_min"]))
    os.makedirs(a.record, exist_ok=True)
    with open(os.path.join(a.record, "explore_bench.json"), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
