#!/usr/bin/env python3
"""How many controllers do 256 robots need? The timed accelerator (`mrca
accel`, 200 MHz) replays the swarm workloads (3 random seeds and the circle of
256, explore/mrca_explore/workload.py) with each robot's 8 nearest within 2 m
on arch/swarm_256.json's units, once with a controller per robot (the states
on wires) and once per count of shared controllers (the states in the
scheduler's state memory, read in --read-cycles) under each --dispatch
("interleaved": robot r on controller r mod C; "next_free": the next robot to
the first free controller), and tabulates step latency per count: p50 / p99 /
max cycles, the p99 in microseconds, deadline misses at a 1 ms period, and
simulation wall time.

    python3 regress/bench/run_shared_controllers_bench.py --mrca build/app/mrca [--steps 10] [--out FILE]

Writes JSON (the configuration and machine with it) and prints a Markdown table.
"""
import argparse
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "explore"))
sys.path.insert(0, HERE)
from mrca_explore.workload import circle_steps, random_steps  # noqa: E402
import bench_host  # noqa: E402
from run_swarm_bench import PERIOD_S, SELECT, accel, progress  # noqa: E402


def counts(text):
    try:
        out = [int(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError("expected comma-separated controller counts (0: one per robot), got %r"
                                         % text)
    if not out or any(c < 0 or c > 1024 for c in out):
        raise argparse.ArgumentTypeError("controller counts lie in 0..1024, got %r" % text)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"))
    ap.add_argument("--arch", default=os.path.join(ROOT, "arch", "swarm_256.json"),
                    help="the units (its own \"controllers\" are replaced)")
    ap.add_argument("--robots", type=int, default=256)
    ap.add_argument("--steps", type=int, default=10, help="steps per workload")
    ap.add_argument("--controllers", type=counts, default=counts("0,128,64,32,16,8,4"),
                    help="comma-separated counts; 0 is one controller per robot")
    ap.add_argument("--read-cycles", type=int, default=1, help="state_read_cycles of the shared controllers")
    ap.add_argument("--dispatch", default="interleaved,next_free",
                    help="comma-separated controller_dispatch values for the shared controllers")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if args.robots < 2 or args.steps < 1 or args.read_cycles < 0:
        sys.exit("run_shared_controllers_bench: --robots >= 2, --steps >= 1 and --read-cycles >= 0")
    dispatches = args.dispatch.split(",")
    if not dispatches or any(d not in ("interleaved", "next_free") for d in dispatches):
        sys.exit("run_shared_controllers_bench: --dispatch: expected interleaved and/or next_free, got %r"
                 % args.dispatch)
    with open(args.arch) as f:
        base = json.load(f)
    base.pop("controllers", None)
    base.pop("state_read_cycles", None)
    n = args.robots
    results = []
    with tempfile.TemporaryDirectory(prefix="mrca-ctrl-") as tmp:
        config = os.path.join(tmp, "select.json")
        with open(config, "w") as f:
            json.dump(SELECT, f)
        workloads = [("random seed %d" % s, random_steps(s, n, args.steps)) for s in (1, 2, 3)]
        workloads.append(("circle", circle_steps(1, n, args.steps)))
        runs = [(c, d) for c in args.controllers for d in (dispatches if c else ["-"])]
        for c, dispatch in runs:
            arch = dict(base)
            if c:
                arch["controllers"] = c
                arch["state_read_cycles"] = args.read_cycles
                arch["controller_dispatch"] = dispatch
            arch_file = os.path.join(tmp, "arch.json")
            with open(arch_file, "w") as f:
                json.dump(arch, f)
            for name, text in workloads:
                states = os.path.join(tmp, "states.jsonl")
                with open(states, "w") as f:
                    f.writelines(text.splitlines(keepends=True)[: args.steps])
                progress("%s controllers (%s), %s: %d steps of %d robots"
                         % (c or "one per robot", dispatch, name, args.steps, n))
                report, wall = accel(args.mrca, arch_file, states, config, tmp, "r%d" % len(results))
                lat, ns = report["latency_cycles"], report["latency_ns"]
                results.append({"controllers": c, "dispatch": dispatch, "workload": name, "steps": args.steps,
                                "latency_cycles": lat,
                                "latency_us": {k: ns[k] / 1000.0 for k in ("min", "p50", "p99", "max")},
                                "deadline_misses": report["deadline_misses"], "wall_s": wall})
    record = {
        "benchmark": "shared_controllers", "robots": n, "units": base, "selection": SELECT,
        "state_read_cycles": args.read_cycles, "period_s": PERIOD_S, "machine": bench_host.machine_info(),
        "results": results,
        "notes": ("controllers 0: one controller per robot, the states on wires (no read latency); C: C shared "
                  "controllers, robot r on controller r mod C, the states in the scheduler's state memory. Timed "
                  "model only: the RTL scheduler has one controller per robot"),
    }
    out = args.out or os.path.join(ROOT, "build", "regress", "bench", "shared_controllers_256.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
    print("| controllers | dispatch | workload | p50 / p99 / max cycles | p99 us | misses at 1 ms | wall s |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        lat = r["latency_cycles"]
        print("| %s | %s | %s | %s / %s / %s | %.1f | %d | %.1f |" % (
            r["controllers"] or "one per robot", r["dispatch"], r["workload"], format(lat["p50"], ","),
            format(lat["p99"], ","),
            format(lat["max"], ","), r["latency_us"]["p99"], r["deadline_misses"], r["wall_s"]))
    print("wrote " + out)


if __name__ == "__main__":
    main()
