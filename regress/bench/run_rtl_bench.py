#!/usr/bin/env python3
"""Benchmark (not a test): simulation speed TLM vs RTL.

1. `mrca run` on the same scene all-TLM (no --rtl), with each --rtl mix of
   BASE_CONFIGS (every unit alone, um,cd, the four units, the control plane
   controller,scheduler, and all: the whole accelerator Verilated) and any
   --configs: median wall time and real-time factor per
   configuration, and the ratio to all-TLM measured in the same run. The
   configurations are interleaved in every repetition (one run of each, the
   order rotated per repetition), so that a machine whose load drifts slows
   them alike; the ratio is the median over repetitions of config / all-TLM
   of that repetition. Scenes: the built-in default scene (six robots) and a
   circle of 8 (`mrca scenario circle --robots 8`), rvo, thesis-parallel.
   Each configuration's trajectories.csv must be byte-identical to all-TLM's
   ("identical": true), as regress/scenarios/rtl_swap_test.py requires.
2. rtl_block_rate (regress/bench/rtl_block_rate.cpp): per block with an RTL
   twin, evaluations per second of golden, TLM and RTL; its JSON is merged
   under "block_rate".

Writes one JSON document (default build/bench/rtl_bench.json) and prints a
table. wall_s is summary.json's (the simulation, not the file writing);
cpu_s is the mrca process's user+system time.

Usage: run_rtl_bench.py [--mrca PATH] [--block-rate PATH] [--reps 3] [--duration S]
                        [--circle N] [--configs 'cordic,vs;all'] [--only 'controller,scheduler']
                        [--arch A.json] [--param-config P.json] [--vectors M] [--block-reps R]
                        [--no-block-rate] [--out FILE.json]

--arch / --param-config go to every run (another architecture, e.g. shared
controllers, and its parameters); --only replaces BASE_CONFIGS by all-TLM
and the given mixes.
"""

import argparse
import hashlib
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

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BASE_CONFIGS = ["", "um", "cd", "um,cd", "cordic", "vs", "um,cd,cordic,vs", "controller,scheduler", "all"]  # "" = all-TLM
ENV = dict(os.environ, SYSTEMC_DISABLE_COPYRIGHT_MESSAGE="1")


def source_state():
    """The commit the binaries were presumably built from, and whether the tree had local changes."""
    def git(*args):
        p = subprocess.run(["git", "-C", ROOT] + list(args), capture_output=True, text=True)
        return p.stdout.strip() if p.returncode == 0 else None
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": git("rev-parse", "HEAD"), "modified_files": len(status.splitlines()) if status else 0}


def config_name(rtl):
    return rtl if rtl else "tlm"


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_once(mrca, scene, rtl, out_dir, duration, extra=()):
    """One mrca run; returns (result dict, None) or (None, error line)."""
    args = [mrca, "run"] + ([scene] if scene else []) + [
        "--out", out_dir, "--no-plot", "--trace-steps", "0", "--log-level", "error"] + list(extra)
    if duration:
        args += ["--duration", str(duration)]
    if rtl:
        args += ["--rtl", rtl]
    cpu0 = children_cpu_s()
    t0 = time.monotonic()
    p = subprocess.run(args, capture_output=True, text=True, env=ENV)
    wall = time.monotonic() - t0
    cpu = children_cpu_s() - cpu0
    if p.returncode != 0:
        err = (p.stderr.strip().splitlines() or ["(no message)"])[-1]
        return None, "mrca run exited %d: %s" % (p.returncode, err)
    with open(os.path.join(out_dir, "summary.json")) as f:
        s = json.load(f)
    return {
        "wall_s": s["wall_s"],
        "real_time_factor": s["real_time_factor"],
        "process_wall_s": wall,
        "cpu_s": cpu,
        "cpu_rtf": s["end_s"] / cpu if cpu > 0 else None,
        "robot_s": s["end_s"],
        "reached": s["reached_count"],
        "all_reached": s["all_reached"],
        "steps": s["accelerator"]["steps"],
        "latency_p99_cycles": s["accelerator"]["latency_cycles"]["p99"],
        "impl": s.get("impl"),
        "trajectories_sha256": sha256(os.path.join(out_dir, "trajectories.csv")),
    }, None


def median_or_none(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def run_block_rate(exe, vectors, reps, seed, out_json):
    args = [exe, "--vectors", str(vectors), "--reps", str(reps), "--seed", str(seed), "--out", out_json]
    print("  rtl_block_rate --vectors %d --reps %d ..." % (vectors, reps), file=sys.stderr, flush=True)
    p = subprocess.run(args, capture_output=True, text=True, env=ENV)
    if p.returncode != 0:
        sys.exit("run_rtl_bench.py: rtl_block_rate failed (%d): %s" % (p.returncode, p.stderr.strip()))
    with open(out_json) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"), help="the mrca binary")
    ap.add_argument("--block-rate", default="",
                    help="the rtl_block_rate binary (default: regress/bench/rtl_block_rate next to --mrca's build)")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench", "rtl_bench.json"))
    ap.add_argument("--reps", type=int, default=3, help="repetitions of every (scene, configuration)")
    ap.add_argument("--duration", type=float, default=20.0,
                    help="robot-time limit, s (default 20; both scenes end earlier, everyone home)")
    ap.add_argument("--circle", type=int, default=8, help="robots of the circle scene")
    ap.add_argument("--configs", default="",
                    help="more --rtl lists, ';'-separated (e.g. 'cordic,vs;all'), run after tlm, um, cd, um,cd")
    ap.add_argument("--vectors", type=int, default=20000, help="rtl_block_rate --vectors")
    ap.add_argument("--block-reps", type=int, default=5, help="rtl_block_rate --reps")
    ap.add_argument("--seed", type=int, default=1, help="rtl_block_rate --seed")
    ap.add_argument("--no-block-rate", action="store_true", help="skip rtl_block_rate")
    ap.add_argument("--only", default="", help="';'-separated --rtl mixes instead of BASE_CONFIGS (all-TLM stays)")
    ap.add_argument("--arch", default="", help="architecture file for every run (default: mrca's)")
    ap.add_argument("--param-config", default="", help="parameter file (--config) for every run")
    o = ap.parse_args()
    if not os.path.isfile(o.mrca):
        sys.exit("run_rtl_bench.py: %s not found: build first, or give --mrca PATH" % o.mrca)
    block_rate = o.block_rate or os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(o.mrca))),
                                              "regress", "bench", "rtl_block_rate")
    if not o.no_block_rate and not os.path.isfile(block_rate):
        sys.exit("run_rtl_bench.py: %s not found: build the rtl_block_rate target, or give --block-rate PATH"
                 % block_rate)
    configs = [""] + [c.strip() for c in o.only.split(";") if c.strip()] if o.only else list(BASE_CONFIGS)
    extra = (["--arch", o.arch] if o.arch else []) + (["--config", o.param_config] if o.param_config else [])
    for c in o.configs.split(";"):
        c = c.strip()
        if c and c not in configs:
            configs.append(c)

    tmp = tempfile.mkdtemp(prefix="mrca-rtl-bench-")
    try:
        machine = machine_info()
        circle = os.path.join(tmp, "circle%d.json" % o.circle)
        p = subprocess.run([o.mrca, "scenario", "circle", "--robots", str(o.circle), "-o", circle],
                           capture_output=True, text=True, env=ENV)
        if p.returncode != 0:
            sys.exit("run_rtl_bench.py: mrca scenario failed: " + p.stderr.strip())
        scenes = [("default", ""), ("circle%d" % o.circle, circle)]

        runs = {(s, c): [] for s, _ in scenes for c in configs}
        errors = {}  # (scene, config) -> the refusal: not run again
        for rep in range(o.reps):
            for scene, path in scenes:
                for k in range(len(configs)):
                    cfg = configs[(k + rep) % len(configs)]
                    if (scene, cfg) in errors:
                        continue
                    out_dir = os.path.join(tmp, "%s_%s_%d" % (scene, config_name(cfg).replace(",", "+"), rep))
                    r, err = run_once(o.mrca, path, cfg, out_dir, o.duration, extra)
                    shutil.rmtree(out_dir, ignore_errors=True)
                    if err:
                        if not cfg:
                            sys.exit("run_rtl_bench.py: the all-TLM run failed: " + err)
                        errors[(scene, cfg)] = err
                        print("  %s, %s: %s" % (scene, config_name(cfg), err), file=sys.stderr, flush=True)
                        continue
                    r["repetition"] = rep
                    runs[(scene, cfg)].append(r)
                    print("  %s, %-6s run %d: %.2f s wall, RTF %.2f" % (scene, config_name(cfg), rep + 1,
                                                                      r["wall_s"], r["real_time_factor"]),
                          file=sys.stderr, flush=True)

        results = []
        for scene, _ in scenes:
            base = {r["repetition"]: r for r in runs[(scene, "")]}
            ref = runs[(scene, "")][0]["trajectories_sha256"]
            for cfg in configs:
                entry = {"scene": scene, "config": config_name(cfg), "rtl": cfg or None}
                if (scene, cfg) in errors:
                    entry["error"] = errors[(scene, cfg)]
                    results.append(entry)
                    continue
                rs = runs[(scene, cfg)]
                paired = [(r, base[r["repetition"]]) for r in rs if r["repetition"] in base]
                entry.update({
                    "repetitions": len(rs),
                    "median_wall_s": median_or_none(r["wall_s"] for r in rs),
                    "median_real_time_factor": median_or_none(r["real_time_factor"] for r in rs),
                    "median_cpu_s": median_or_none(r["cpu_s"] for r in rs),
                    # > 1: slower than all-TLM (wall of this config / wall of all-TLM, same repetition)
                    "median_wall_ratio_vs_tlm": median_or_none(r["wall_s"] / b["wall_s"] for r, b in paired),
                    "median_cpu_ratio_vs_tlm": median_or_none(r["cpu_s"] / b["cpu_s"] for r, b in paired
                                                              if b["cpu_s"] > 0),
                    # < 1: slower than all-TLM (RTF of this config / RTF of all-TLM)
                    "median_rtf_ratio_vs_tlm": median_or_none(r["real_time_factor"] / b["real_time_factor"]
                                                              for r, b in paired),
                    "identical": all(r["trajectories_sha256"] == ref for r in rs),
                    "robot_s": rs[0]["robot_s"],
                    "reached": rs[0]["reached"],
                    "steps": rs[0]["steps"],
                    "latency_p99_cycles": rs[0]["latency_p99_cycles"],
                    "impl": rs[0]["impl"],
                    "runs": rs,
                })
                results.append(entry)

        doc = {
            "benchmark": "simulation speed TLM vs RTL (mrca run all-TLM / --rtl ..., rvo, %s; "
                         "rtl_block_rate per block)" % (os.path.basename(o.arch) if o.arch else "thesis-parallel"),
            "arch": o.arch or None,
            "param_config": o.param_config or None,
            "machine": machine,
            "source": source_state(),
            "repetitions": o.reps,
            "duration_limit_s": o.duration,
            "configs": [config_name(c) for c in configs],
            "results": results,
        }
        if not o.no_block_rate:
            doc["block_rate"] = run_block_rate(block_rate, o.vectors, o.block_reps, o.seed,
                                               os.path.join(tmp, "block_rate.json"))
        machine["loadavg_at_end"] = list(os.getloadavg())
        os.makedirs(os.path.dirname(os.path.abspath(o.out)), exist_ok=True)
        with open(o.out, "w") as f:
            f.write(json.dumps(doc, indent=2) + "\n")

        print("\n%-9s %-20s %8s %8s %9s %9s %10s" % ("scene", "config", "wall s", "RTF", "wall/TLM", "cpu/TLM",
                                                  "identical"), file=sys.stderr)
        for e in results:
            if "error" in e:
                print("%-9s %-20s %s" % (e["scene"], e["config"], e["error"]), file=sys.stderr)
                continue
            print("%-9s %-20s %8.2f %8.2f %9.3f %9.3f %10s"
                  % (e["scene"], e["config"], e["median_wall_s"], e["median_real_time_factor"],
                     e["median_wall_ratio_vs_tlm"], e["median_cpu_ratio_vs_tlm"] or 0.0,
                     "true" if e["identical"] else "FALSE"), file=sys.stderr)
        if "block_rate" in doc:
            br = doc["block_rate"]
            print("\n%-25s %12s %12s %12s %8s %10s %10s" % ("block", "golden/s", "tlm/s", "rtl/s", "tlm/rtl",
                                                          "golden/rtl", "sim cycles"), file=sys.stderr)
            for b in br["blocks"]:
                e, r = b["median_evals_per_s"], b["median_ratio"]
                print("%-25s %12.4g %12.4g %12.4g %8.2f %10.1f %10d"
                      % (b["block"] + " " + b["micro_architecture"], e["golden"], e["tlm"], e["rtl"],
                         r["tlm_over_rtl"], r["golden_over_rtl"], b["simulated_cycles"]), file=sys.stderr)
            print("(%d vectors, medians of %d repetitions)" % (br["vectors"], br["repetitions"]), file=sys.stderr)
        print("(mrca run: medians of %d repetitions; %d CPUs, %s; load %.1f -> %.1f)"
              % (o.reps, machine["nproc"], machine["cpu_model"], machine["loadavg_at_start"][0],
                 machine["loadavg_at_end"][0]), file=sys.stderr)
        print("wrote " + o.out, file=sys.stderr)
        if any(not e.get("identical", True) for e in results):
            sys.exit("run_rtl_bench.py: a configuration's trajectories.csv differs from all-TLM's")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
