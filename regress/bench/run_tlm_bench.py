#!/usr/bin/env python3
"""Benchmark: simulated control steps per wall second of the timed accelerator,
for N = 3, 16, 64, 256 robots in the all-parallel (thesis) and the all-shared
architecture. Each configuration runs REPEATS times in its own process; the
median is reported. Writes JSON (with the machine noted) and prints a table.

    python3 regress/bench/run_tlm_bench.py [--build build] [--out FILE] [--repeats 3]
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
    args = ap.parse_args()
    exe = os.path.join(args.build, "regress", "bench", "tlm_step_rate")
    if not os.path.exists(exe):
        sys.exit(f"run_tlm_bench: {exe} not found: build first (make test or cmake --build build)")
    results = []
    for n in args.robots:
        for arch, f in ARCHS.items():
            runs = []
            for r in range(args.repeats):
                cmd = [exe, "--robots", str(n), "--arch", os.path.join(ROOT, "arch", f),
                       "--steps", str(STEPS.get(n, 20)), "--seed", str(1 + r)]
                out = subprocess.run(cmd, capture_output=True, text=True, check=True,
                                     env=dict(os.environ, SYSTEMC_DISABLE_COPYRIGHT_MESSAGE="1"))
                runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
            rates = [x["steps_per_s"] for x in runs]
            lat = [x["mean_latency_cycles"] for x in runs]
            results.append({"robots": n, "architecture": arch, "steps_per_run": STEPS.get(n, 20),
                            "repeats": args.repeats, "median_steps_per_s": statistics.median(rates),
                            "steps_per_s": rates, "median_mean_latency_cycles": statistics.median(lat)})
            print(f"N={n:4d} {arch:13s} {statistics.median(rates):10.4g} steps/s   "
                  f"latency {statistics.median(lat):10.0f} cycles", flush=True)
    doc = {"benchmark": "tlm_step_rate", "policy": "rvo", "machine": machine(), "results": results}
    out = args.out or os.path.join(args.build, "bench", "tlm_step_rate.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        json.dump(doc, f, indent=2)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
