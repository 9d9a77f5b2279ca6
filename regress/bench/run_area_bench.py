#!/usr/bin/env python3
"""Benchmark (not a test): area against step latency, per architecture.

For each architecture of arch/ (thesis_parallel, pipelined_shared,
all_shared by default): `mrca synth all --robots N --arch A` (Yosys
synth_xilinx: LUT, FF, DSP per block and the accelerator's total, the
scheduler holding N controllers) and `mrca accel --states S --arch A` over
the same seeded random N-robot steps (step latency min/p50/p99/max, cycles).
Latency is deterministic (simulated cycles), so one run each; the synth
times are wall seconds. Writes one JSON document (default
build/bench/area_bench.json) and prints a table; docs/synth.md quotes it.
Python standard library only.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "regress", "common"))
import bench_host  # noqa: E402
from random_steps import random_steps  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"), help="the mrca binary")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench", "area_bench.json"))
    ap.add_argument("--robots", type=int, default=8)
    ap.add_argument("--steps", type=int, default=200, help="random steps for the latency")
    ap.add_argument("--seed", type=int, default=8)
    ap.add_argument("--archs", default="thesis_parallel,pipelined_shared,all_shared",
                    help="comma-separated names of arch/*.json")
    a = ap.parse_args()
    if not os.access(a.mrca, os.X_OK):
        sys.exit("run_area_bench: --mrca %s: not an executable (build it first)" % a.mrca)
    states = tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False)
    states.write(random_steps(a.seed, a.robots, a.steps))
    states.close()
    rows = []
    try:
        for name in a.archs.split(","):
            arch = os.path.join(ROOT, "arch", name + ".json")
            print("run_area_bench: %s: mrca synth all --robots %d ..." % (name, a.robots), file=sys.stderr)
            t0 = time.time()
            s = subprocess.run([a.mrca, "synth", "all", "--robots", str(a.robots), "--arch", arch],
                               capture_output=True, text=True)
            if s.returncode != 0:
                sys.exit("run_area_bench: %s: mrca synth failed: %s" % (name, s.stderr.strip()))
            synth = json.loads(s.stdout)
            synth_s = time.time() - t0
            p = subprocess.run([a.mrca, "accel", "--states", states.name, "--arch", arch],
                               capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit("run_area_bench: %s: mrca accel failed: %s" % (name, p.stderr.strip()))
            report = json.loads(p.stdout.splitlines()[-1])["report"]
            rows.append({"architecture": name, "accelerator": synth["accelerator"],
                         "blocks": {b["block"]: {k: b[k] for k in ("lut", "ff", "dsp", "bram")}
                                    for b in synth["blocks"]},
                         "latency_cycles": report["latency_cycles"], "synth_wall_s": round(synth_s, 1)})
    finally:
        os.unlink(states.name)
    doc = {"benchmark": "area_bench", "robots": a.robots, "steps": a.steps, "seed": a.seed,
           "machine": bench_host.machine_info(), "architectures": rows}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    print("| architecture | LUT | FF | DSP | latency p50 | p99 |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        t, l = r["accelerator"], r["latency_cycles"]
        print("| %s | %s | %s | %s | %s | %s |" % (r["architecture"], "{:,}".format(t["lut"]), "{:,}".format(t["ff"]),
                                                  t["dsp"], "{:,}".format(l["p50"]), "{:,}".format(l["p99"])))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
