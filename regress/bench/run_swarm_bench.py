#!/usr/bin/env python3
"""Benchmark: 256 robots on arch/swarm_256.json, or another architecture
with --arch (arch/swarm_256_grid.json: its neighbour selection as the
spatial grid; sub-millisecond steps in a DSP budget). The timed accelerator (`mrca accel`, 200 MHz) replays
crowded random steps (three seeds) and the crowded moments of a circle of
256 (explore/mrca_explore/workload.py, the generators of `mrca explore`),
with neighbour selection (each robot's 8 nearest within 2 m) and, on the
same units, without it. Per workload: step latency min/p50/p99/max in
cycles and us, deadline misses at a 1 ms period, collision-unit operations
per step, simulation wall time. Area: each unit variant through `mrca synth`
(Yosys, cached), times its count; the control plane is listed apart (see
`limits` in the output).

    python3 regress/bench/run_swarm_bench.py --mrca build/app/mrca [--steps 10] [--out FILE]

Writes JSON (the configuration and machine with it) and prints a Markdown table.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "explore"))
sys.path.insert(0, HERE)
from mrca_explore.workload import circle_steps, random_steps  # noqa: E402
import bench_host  # noqa: E402

SELECT = {"max_neighbours": 8, "neighbour_radius": 4096}  # 2 m in Q5.11
PERIOD_S = 0.001
UNITS = ("update_unit", "collision_unit", "cordic_translate", "cordic_rotate", "velocity_selector")


def progress(text):
    print(text, file=sys.stderr, flush=True)


def accel(mrca, arch, states, config, tmp, tag):
    out = os.path.join(tmp, tag)
    cmd = [mrca, "accel", "--states", states, "--arch", arch, "--period", str(PERIOD_S), "--out", out]
    if config:
        cmd += ["--config", config]
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit("run_swarm_bench: %s: %s" % (" ".join(cmd), p.stderr.strip()))
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    return report, wall


def cd_ops_per_step(mrca, states, config):
    """The golden step's collision-unit operations (eval step counters)."""
    cmd = [mrca, "eval", "step"] + (["--config", config] if config else [])
    with open(states) as f:
        p = subprocess.run(cmd, stdin=f, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("run_swarm_bench: eval step: " + p.stderr.strip())
    ops = [json.loads(l)["counters"]["cd_ops"] for l in p.stdout.splitlines()]
    return sum(ops) / len(ops)


def area(mrca, arch, config, robots, cache):
    blocks = {}
    for b in UNITS + ("neighbour_select",):
        cmd = [mrca, "synth", b, "--arch", arch, "--config", config, "--robots", str(robots), "--cache", cache]
        progress("  synth " + b)
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("run_swarm_bench: %s: %s" % (" ".join(cmd), p.stderr.strip()))
        (blk,) = json.loads(p.stdout)["blocks"]
        blocks[b] = blk
    with open(arch) as f:
        a = json.load(f)
    counts = {"update_unit": a["update_unit"]["count"], "collision_unit": a["collision_unit"]["count"],
              "cordic_translate": a["cordic"]["count"], "cordic_rotate": a["cordic"]["count"],
              "velocity_selector": a["velocity_selector"]["count"], "neighbour_select": 1}
    keys = ("lut", "lutram", "ff", "dsp", "bram")  # lutram: LUTs used as distributed RAM, beside lut
    total = {k: sum(counts[b] * blocks[b][k] for b in blocks) for k in keys}
    return {"blocks": {b: {k: blocks[b][k] for k in ("parameters",) + keys} for b in blocks},
            "counts": counts, "total": total}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"))
    ap.add_argument("--arch", default=os.path.join(ROOT, "arch", "swarm_256.json"))
    ap.add_argument("--robots", type=int, default=256)
    ap.add_argument("--steps", type=int, default=10, help="steps per workload with selection")
    ap.add_argument("--steps-all", type=int, default=2,
                    help="steps per workload without selection (slow; 0: none, they do not use the block)")
    ap.add_argument("--synth-cache", default=os.path.join(ROOT, "build", "synth"))
    ap.add_argument("--no-synth", action="store_true", help="skip the area")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    n = args.robots
    results = []
    with tempfile.TemporaryDirectory(prefix="mrca-swarm-") as tmp:
        config = os.path.join(tmp, "select.json")
        with open(config, "w") as f:
            json.dump(SELECT, f)
        workloads = [("random seed %d" % s, random_steps(s, n, args.steps)) for s in (1, 2, 3)]
        workloads.append(("circle", circle_steps(1, n, args.steps)))
        for name, text in workloads:
            for selection in (True, False) if args.steps_all > 0 else (True,):
                lines = text.splitlines(keepends=True)[: (args.steps if selection else args.steps_all)]
                states = os.path.join(tmp, "states.jsonl")
                with open(states, "w") as f:
                    f.writelines(lines)
                progress("%s, %s: %d steps of %d robots" % (name, "selection" if selection else "every robot",
                                                            len(lines), n))
                cfg = config if selection else None
                report, wall = accel(args.mrca, args.arch, states, cfg, tmp, "r%d" % len(results))
                lat, ns = report["latency_cycles"], report["latency_ns"]
                results.append({"workload": name, "selection": SELECT if selection else "every robot",
                                "steps": len(lines), "latency_cycles": lat,
                                "latency_us": {k: ns[k] / 1000.0 for k in ("min", "p50", "p99", "max")},
                                "deadline_misses": report["deadline_misses"],
                                "cd_ops_per_step": cd_ops_per_step(args.mrca, states, cfg),
                                "wall_s": wall, "wall_s_per_step": wall / len(lines)})
        synth = None
        if not args.no_synth:
            progress("area (Yosys, cached in %s)" % args.synth_cache)
            synth = area(args.mrca, args.arch, config, n, args.synth_cache)
    with open(args.arch) as f:
        arch = json.load(f)
    record = {
        "benchmark": "swarm_256", "robots": n, "architecture": arch, "period_s": PERIOD_S,
        "machine": bench_host.machine_info(), "results": results, "area": synth,
        "limits": ("the units and the neighbour-selection block are counted; the control plane is not: the RTL "
                   "scheduler holds at most 255 robots, its target checker takes 2 DSPs per robot and each robot "
                   "has a controller of its own (about 1,000 LUTs), so 256 robots need the states in memory and "
                   "shared controllers; the pools' 256-client arbiters are left out (no DSP)"),
    }
    out = args.out or os.path.join(ROOT, "build", "regress", "bench", "swarm_256.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
    print("| workload | selection | steps | p50 / p99 / max cycles | p99 us | misses at 1 ms | CD ops/step | wall s/step |")
    print("|---|---|---|---|---|---|---|---|")
    for r in results:
        lat = r["latency_cycles"]
        sel = "k 8, 2 m" if isinstance(r["selection"], dict) else "every robot"
        print("| %s | %s | %d | %s / %s / %s | %.1f | %d | %s | %.1f |" % (
            r["workload"], sel, r["steps"], format(lat["p50"], ","), format(lat["p99"], ","),
            format(lat["max"], ","), r["latency_us"]["p99"], r["deadline_misses"],
            format(round(r["cd_ops_per_step"]), ","), r["wall_s_per_step"]))
    if synth:
        t = synth["total"]
        print("\nunits + neighbour_select: %s LUT (and %s as memory), %s FF, %d DSP, %d BRAM" % (
            format(t["lut"], ","), format(t["lutram"], ","), format(t["ff"], ","), t["dsp"], t["bram"]))
    print("wrote " + out)


if __name__ == "__main__":
    main()
