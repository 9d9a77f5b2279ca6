#!/usr/bin/env python3
"""Benchmark (not a test): real-time factor of the closed loop, all TLM.

Runs `mrca run` on the circle scene (robots on a ring swapping to the
antipodal point, `mrca scenario circle --robots N`) for each N, several
repetitions each, with the rvo policy and the default thesis-parallel
architecture (or --arch, and --config for parameters such as the neighbour
selection), and writes one JSON document with the medians, the options and
the machine it ran on; prints a table. The real-time factor is robot seconds per wall second
(summary.json's real_time_factor); cpu_rtf is robot seconds per CPU second of
the mrca process, which a machine shared with other jobs disturbs less;
process_wall_s the whole process (writing the outputs included) and
max_rss_mb its peak memory. --trace-steps N records the transaction trace of
the first N control steps, as `mrca run` does by default (100); the default
here is 0, the loop alone. --with-beat-level runs each repetition a second
time with `mrca run --beat-level` (every beat of the private pools through
the 4-phase protocol) and reports it beside the default, which times those
pools in closed form, with the speed-up; both must give the same steps.

Usage: run_closed_loop_bench.py --mrca PATH [--robots 3,16,64] [--reps 3]
                                [--duration S] [--arch A.json] [--config C.json]
                                [--trace-steps N] [--with-beat-level] [--out FILE.json]
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_host import children_cpu_s, machine_info  # noqa: E402
from peer_orca import recorded_command  # noqa: E402


def run_once(mrca, scene, out_dir, duration, arch, config, trace_steps=0, beat_level=False):
    args = [mrca, "run", scene, "--out", out_dir, "--no-plot", "--trace-steps", str(trace_steps),
            "--log-level", "error"] + (["--beat-level"] if beat_level else [])
    if duration:
        args += ["--duration", str(duration)]
    if arch:
        args += ["--arch", arch]
    if config:
        args += ["--config", config]
    cpu0 = children_cpu_s()
    t0 = time.monotonic()
    with tempfile.TemporaryFile("w+") as err:
        # wait4: this process's own peak memory (ru_maxrss, KiB on Linux).
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=err, text=True)
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        wall = time.monotonic() - t0
        cpu = children_cpu_s() - cpu0
        if p.returncode != 0:
            err.seek(0)
            sys.exit("mrca run failed (%d): %s" % (p.returncode, err.read().strip()))
    with open(os.path.join(out_dir, "summary.json")) as f:
        s = json.load(f)
    return {
        "real_time_factor": s["real_time_factor"],
        "cpu_rtf": s["end_s"] / cpu if cpu > 0 else None,
        "robot_s": s["end_s"],
        "wall_s": s["wall_s"],
        "process_wall_s": wall,
        "max_rss_mb": usage.ru_maxrss / 1024.0,
        "cpu_s": cpu,
        "all_reached": s["all_reached"],
        "reached": s["reached_count"],
        "contacts": s["safety"]["physical_contacts"],
        "min_separation_m": s["safety"]["min_separation_m"],
        "latency_p50_cycles": s["accelerator"]["latency_cycles"]["p50"],
        "latency_p99_cycles": s["accelerator"]["latency_cycles"]["p99"],
        "steps": s["accelerator"]["steps"],
        "deadline_misses": s["accelerator"]["deadline_misses"],
        "fallbacks": s["accelerator"]["fallbacks"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default=os.environ.get("MRCA_BIN", ""), help="the mrca binary")
    ap.add_argument("--robots", default="3,16,64", help="comma-separated robot counts")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--duration", type=float, default=0, help="robot-time limit (default: the scene's)")
    ap.add_argument("--arch", default="", help="architecture file (default: mrca's, thesis-parallel)")
    ap.add_argument("--config", default="", help="parameters file, e.g. a neighbour selection (docs/config.md)")
    ap.add_argument("--trace-steps", type=int, default=0,
                    help="transaction trace of the first N steps (mrca run's default is 100; here 0)")
    ap.add_argument("--with-beat-level", action="store_true",
                    help="also run each repetition with --beat-level and show it beside the default")
    ap.add_argument("--out", default="", help="write the JSON here (default: stdout only)")
    o = ap.parse_args()
    if o.trace_steps < 0:
        sys.exit("run_closed_loop_bench.py: --trace-steps: expected 0 or more, got %d" % o.trace_steps)
    if not o.mrca or not os.path.isfile(o.mrca):
        sys.exit("run_closed_loop_bench.py: --mrca PATH to the mrca binary is required")
    for field in ("arch", "config"):
        if getattr(o, field) and not os.path.isfile(getattr(o, field)):
            sys.exit("run_closed_loop_bench.py: --%s: no such file: %s" % (field, getattr(o, field)))
    try:
        counts = [int(x) for x in o.robots.split(",") if x]
    except ValueError:
        sys.exit("run_closed_loop_bench.py: --robots: not a comma-separated list of integers: " + o.robots)
    if not counts or min(counts) < 1 or o.reps < 1:
        sys.exit("run_closed_loop_bench.py: --robots and --reps: at least one robot count and one repetition")
    arch = json.load(open(o.arch)) if o.arch else None
    config = json.load(open(o.config)) if o.config else {}
    tmp = tempfile.mkdtemp(prefix="mrca-closed-loop-bench-")
    try:
        machine = machine_info()
        results = []
        for n in counts:
            scene = os.path.join(tmp, "circle%d.json" % n)
            p = subprocess.run([o.mrca, "scenario", "circle", "--robots", str(n), "-o", scene],
                               capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit("mrca scenario failed: " + p.stderr.strip())
            runs, beat_runs = [], []
            for k in range(o.reps):
                for beat, into in ((False, runs), (True, beat_runs)):
                    if beat and not o.with_beat_level:
                        continue
                    into.append(run_once(o.mrca, scene, os.path.join(tmp, "run%d_%d_%d" % (n, k, beat)),
                                         o.duration, o.arch, o.config, o.trace_steps, beat))
                    print("  circle %d, run %d%s: RTF %.3f (cpu %.3f), %.1f s robot time in %.1f s"
                          % (n, k + 1, " beat level" if beat else "", into[-1]["real_time_factor"],
                             into[-1]["cpu_rtf"], into[-1]["robot_s"], into[-1]["wall_s"]), file=sys.stderr)
                    if beat and (into[-1]["steps"], into[-1]["latency_p99_cycles"], into[-1]["contacts"]) != (
                            runs[-1]["steps"], runs[-1]["latency_p99_cycles"], runs[-1]["contacts"]):
                        sys.exit("run_closed_loop_bench.py: --beat-level changed the run (circle %d)" % n)
            results.append({
                "scene": "circle",
                "robots": n,
                "repetitions": o.reps,
                "median_real_time_factor": statistics.median(r["real_time_factor"] for r in runs),
                "median_cpu_rtf": statistics.median(r["cpu_rtf"] for r in runs),
                "median_wall_s": statistics.median(r["wall_s"] for r in runs),
                "median_process_wall_s": statistics.median(r["process_wall_s"] for r in runs),
                "median_max_rss_mb": statistics.median(r["max_rss_mb"] for r in runs),
                "robot_s": runs[0]["robot_s"],
                "deadline_misses": runs[0]["deadline_misses"],
                "all_reached": runs[0]["all_reached"],
                "contacts": runs[0]["contacts"],
                "min_separation_m": runs[0]["min_separation_m"],
                "latency_p50_cycles": runs[0]["latency_p50_cycles"],
                "latency_p99_cycles": runs[0]["latency_p99_cycles"],
                "runs": runs,
            })
            if beat_runs:
                b = {"median_real_time_factor": statistics.median(r["real_time_factor"] for r in beat_runs),
                     "median_cpu_rtf": statistics.median(r["cpu_rtf"] for r in beat_runs),
                     "median_wall_s": statistics.median(r["wall_s"] for r in beat_runs),
                     "runs": beat_runs}
                results[-1]["beat_level"] = b
                results[-1]["closed_form_speedup"] = (results[-1]["median_real_time_factor"] /
                                                      b["median_real_time_factor"])
        doc = {
            "benchmark": "closed-loop real-time factor (mrca run, circle scene, rvo, %s, all TLM)"
                         % (arch["name"] if arch else "thesis-parallel"),
            "command": recorded_command("run_closed_loop_bench.py", sys.argv[1:]),
            "architecture": arch,
            "config": config,
            "trace_steps": o.trace_steps,
            "machine": machine,
            "results": results,
        }
        text = json.dumps(doc, indent=2) + "\n"
        if o.out:
            with open(o.out, "w") as f:
                f.write(text)
        else:
            sys.stdout.write(text)
        print("\n%7s %10s %10s %10s %9s %10s %8s %8s %9s %10s"
              % ("robots", "RTF", "cpu RTF", "robot s", "wall s", "process s", "RSS MB", "reached", "contacts",
                 "p99 cyc"), file=sys.stderr)
        for r in results:
            print("%7d %10.3f %10.3f %10.1f %9.1f %10.1f %8.0f %8s %9d %10d"
                  % (r["robots"], r["median_real_time_factor"], r["median_cpu_rtf"], r["robot_s"],
                     r["median_wall_s"], r["median_process_wall_s"], r["median_max_rss_mb"],
                     "%d/%d" % (r["runs"][0]["reached"], r["robots"]), r["contacts"],
                     r["latency_p99_cycles"])
                  + ("   beat level RTF %.3f (closed form x%.2f)" % (r["beat_level"]["median_real_time_factor"],
                                                                  r["closed_form_speedup"])
                     if "beat_level" in r else ""), file=sys.stderr)
        print("(medians of %d runs; %d CPUs, %s)" % (o.reps, machine["nproc"], machine["cpu_model"]),
              file=sys.stderr)
        if o.out:
            print("wrote " + o.out, file=sys.stderr)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
