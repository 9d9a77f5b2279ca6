#!/usr/bin/env python3
"""Benchmark: simulated control steps per wall second of the timed accelerator,
for N = 3, 16, 64, 256 robots in the all-parallel (thesis) and the all-shared
architecture, beside the golden model's whole step on the same states in the
same process (golden_steps_per_s; ratio = golden steps per second / timed
steps per second, i.e. how many golden steps one timed step costs). Each
configuration runs REPEATS times in its own process (seeds 1..REPEATS); the
medians are reported. Writes JSON (with the machine noted) and prints a table.
--before FILE (an earlier output of this script) puts that run's medians
beside each configuration's, with the speed-up.

    python3 regress/bench/run_tlm_bench.py [--build build] [--out FILE] [--repeats 3]
                                          [--robots 3 16 64] [--before FILE] [--with-beat-level]
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ARCHS = {"all-parallel": "thesis_parallel.json", "all-shared": "all_shared.json"}
# Fewer steps for the big scenes so that one run stays within a minute.
STEPS = {3: 400, 16: 100, 64: 20, 256: 4}


def machine():
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpus": os.cpu_count(), "cpu_model": model, "platform": platform.platform()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=None, help="JSON result file (default BUILD/bench/tlm_step_rate.json)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--robots", type=int, nargs="*", default=[3, 16, 64, 256])
    ap.add_argument("--before", default=None, help="an earlier result file to show side by side")
    ap.add_argument("--with-beat-level", action="store_true",
                    help="also run every repetition beat by beat and show it beside the closed form")
    args = ap.parse_args()
    before = {}
    if args.before:
        with open(args.before) as f:
            for r in json.load(f)["results"]:
                before[(r["robots"], r["architecture"])] = r
    exe = os.path.join(args.build, "regress", "bench", "tlm_step_rate")
    if not os.path.exists(exe):
        sys.exit(f"run_tlm_bench: {exe} not found: build first (make test or cmake --build build)")
    results = []
    for n in args.robots:
        for arch, f in ARCHS.items():
            runs, beat_runs = [], []
            for r in range(args.repeats):
                cmd = [exe, "--robots", str(n), "--arch", os.path.join(ROOT, "arch", f),
                       "--steps", str(STEPS.get(n, 20)), "--seed", str(1 + r)]
                for beat, into in ((False, runs), (True, beat_runs)):
                    if beat and not args.with_beat_level:
                        continue
                    out = subprocess.run(cmd + ["--beat-level", "1" if beat else "0"], capture_output=True,
                                         text=True, check=True,
                                         env=dict(os.environ, SYSTEMC_DISABLE_COPYRIGHT_MESSAGE="1"))
                    into.append(json.loads(out.stdout.strip().splitlines()[-1]))
            rates = [x["steps_per_s"] for x in runs]
            lat = [x["mean_latency_cycles"] for x in runs]
            golden = [x["golden_steps_per_s"] for x in runs]
            ratios = [x["ratio"] for x in runs]
            r = {"robots": n, "architecture": arch, "steps_per_run": STEPS.get(n, 20),
                 "repeats": args.repeats, "median_steps_per_s": statistics.median(rates),
                 "steps_per_s": rates, "median_mean_latency_cycles": statistics.median(lat),
                 "median_golden_steps_per_s": statistics.median(golden), "golden_steps_per_s": golden,
                 "median_ratio": statistics.median(ratios), "ratio": ratios,
                 # The same from the process's CPU time (less disturbed by other jobs).
                 "median_cpu_steps_per_s": statistics.median(x["cpu_steps_per_s"] for x in runs),
                 "median_golden_cpu_steps_per_s": statistics.median(x["golden_cpu_steps_per_s"] for x in runs),
                 "median_cpu_ratio": statistics.median(x["cpu_ratio"] for x in runs)}
            line = (f"N={n:4d} {arch:13s} {r['median_steps_per_s']:10.4g} steps/s   "
                    f"golden {r['median_golden_steps_per_s']:10.4g} steps/s   ratio {r['median_ratio']:8.1f}   "
                    f"(cpu: {r['median_cpu_steps_per_s']:10.4g}, ratio {r['median_cpu_ratio']:8.1f})   "
                    f"latency {statistics.median(lat):10.0f} cycles")
            if beat_runs:
                r["direct_channels"] = runs[0]["direct_channels"]
                r["beat_level"] = {
                    "median_steps_per_s": statistics.median(x["steps_per_s"] for x in beat_runs),
                    "steps_per_s": [x["steps_per_s"] for x in beat_runs],
                    "median_ratio": statistics.median(x["ratio"] for x in beat_runs),
                    "median_cpu_steps_per_s": statistics.median(x["cpu_steps_per_s"] for x in beat_runs),
                    "median_cpu_ratio": statistics.median(x["cpu_ratio"] for x in beat_runs),
                    "median_mean_latency_cycles": statistics.median(x["mean_latency_cycles"] for x in beat_runs)}
                r["closed_form_speedup"] = r["median_steps_per_s"] / r["beat_level"]["median_steps_per_s"]
                r["closed_form_cpu_speedup"] = r["median_cpu_steps_per_s"] / r["beat_level"]["median_cpu_steps_per_s"]
                line += (f"   beat level {r['beat_level']['median_steps_per_s']:10.4g} steps/s, ratio "
                         f"{r['beat_level']['median_ratio']:8.1f} (closed form x{r['closed_form_speedup']:.1f})")
                if [x["mean_latency_cycles"] for x in beat_runs] != lat:
                    line += "   BEAT-LEVEL LATENCY DIFFERS"
            b = before.get((n, arch))
            if b is not None:
                r["before"] = {k: b[k] for k in ("median_steps_per_s", "median_golden_steps_per_s", "median_ratio",
                                                 "median_cpu_steps_per_s", "median_golden_cpu_steps_per_s",
                                                 "median_cpu_ratio", "median_mean_latency_cycles") if k in b}
                r["speedup"] = r["median_steps_per_s"] / b["median_steps_per_s"]
                if "median_cpu_steps_per_s" in b:
                    r["cpu_speedup"] = r["median_cpu_steps_per_s"] / b["median_cpu_steps_per_s"]
                line += f"   before {b['median_steps_per_s']:10.4g} steps/s (x{r['speedup']:.1f})"
                if b.get("median_mean_latency_cycles") != r["median_mean_latency_cycles"]:
                    line += "   LATENCY CHANGED"
            results.append(r)
            print(line, flush=True)
    doc = {"benchmark": "tlm_step_rate", "policy": "rvo", "machine": machine(), "results": results}
    out = args.out or os.path.join(args.build, "bench", "tlm_step_rate.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        json.dump(doc, f, indent=2)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
