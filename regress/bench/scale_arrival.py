#!/usr/bin/env python3
"""The closed loop at scale, given time: how many robots the rvo policy brings
home, and how long it takes against the straight-line ideal.

The scenes' own duration (1.5 x the longest trip at top speed + 10 s, the
one the ORCA comparison uses) says whether a scene is done in good time;
this bench runs each scene for --limit seconds of robot time instead (the
run stops when everyone is home), so that the tables also say when the last
robot arrives, or who never does. Scenes: the circles of 64, 128 and 256
(`mrca scenario circle --robots N`, the default ring) and random dense scenes of
128 and 256 (peer_orca.py's dense ones: starts and targets 0.35 m apart in
a square of half side 0.35 sqrt(N)), seeds --seeds (--ode-seeds in ODE),
each world of --worlds, the rvo policy on the golden accelerator (the same
commands as the timed one). Writes under --out:
  scale_arrival.md   one row per run: robots home by the scene's duration and
                     by the limit, makespan and its ratio to the ideal, the
                     median and 90th-percentile robot's arrival over the
                     ideal (over every robot: "-" when it is not home),
                     contacts or overlaps, closest approach, wall time, RTF
  scale_arrival.csv  the same
  config.json        the command, the mrca commit, the scenes
  runs/<scene>/<world>/   each run's summary.json and config.json

  python3 regress/bench/scale_arrival.py --mrca build/app/mrca --out out/scale_arrival
  python3 regress/bench/scale_arrival.py --mrca build/app/mrca --out out/sa --quick   # seconds
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_orca  # noqa: E402

COLUMNS = ["scene", "world", "robots", "duration_s", "limit_s", "home_by_duration", "home", "makespan_s",
           "ideal_s", "makespan_ratio", "p50_ratio", "p90_ratio", "contacts", "closest_m", "end_s", "wall_s",
           "rtf", "not_home"]


def scene_specs(seeds, quick):
    """(name, family, robots, mrca scenario arguments) of the bench."""
    if quick:
        return [("circle-8", "circle", 8, ["circle", "--robots", "8"]), peer_orca.random_spec("dense", 16, 1)]
    specs = [(f"circle-{n}", "circle", n, ["circle", "--robots", str(n)]) for n in (64, 128, 256)]
    specs += [peer_orca.random_spec("dense", n, seed) for n in (128, 256) for seed in seeds]
    return specs


def percentile(sorted_values, q):
    """Nearest-rank percentile of a non-empty sorted list."""
    return sorted_values[min(len(sorted_values) - 1, max(0, math.ceil(q * len(sorted_values)) - 1))]


def row_of(name, world, summary, config, scene_duration, limit):
    """The table's numbers from one run's summary.json and config.json."""
    m = peer_orca.metrics(summary, config)
    robots = summary["robots"]
    # Over every robot: one not home (never arrived) ranks last.
    arrivals = sorted(r["arrival_s"] if r["reached"] else math.inf for r in robots)
    ideal = m["ideal_s"]

    def ratio(q):
        t = percentile(arrivals, q) if arrivals else math.inf
        return t / ideal if math.isfinite(t) else None

    return {
        "scene": name, "world": world, "robots": m["robots"], "duration_s": scene_duration, "limit_s": limit,
        # First arrival by the scene's own duration, and still home at the end.
        "home_by_duration": sum(1 for r in robots if r["reached"] and r["arrival_s"] <= scene_duration),
        "home": m["arrived"], "makespan_s": m["makespan_s"], "ideal_s": ideal, "makespan_ratio": m["makespan_ratio"],
        "p50_ratio": ratio(0.5), "p90_ratio": ratio(0.9),
        "contacts": m["contacts"], "closest_m": m["closest_m"], "end_s": m["end_s"], "wall_s": m["wall_s"],
        "rtf": summary["real_time_factor"],
        "not_home": " ".join(str(r["id"]) for r in robots if not r["reached"]),
    }


def run_one(mrca, out, spec, world, limit, extra):
    """One run of spec for the limit (at least the scene's duration), as a table row."""
    with open(os.path.join(out, "scenes", spec[0] + ".json")) as f:
        scene_duration = json.load(f)["duration_s"]
    limit = max(limit, scene_duration)
    summary, config = peer_orca.run_mrca(mrca, out, spec, world, "rvo", False, "golden",
                                         ["--duration", f"{limit:g}"] + list(extra), tag=world)
    return row_of(spec[0], world, summary, config, scene_duration, limit)


def markdown(rows):
    f = peer_orca.fmt
    lines = ["| scene | N | world | home by the scene's duration | home by the limit | makespan s | x ideal | "
             "median x ideal | p90 x ideal | contacts | closest m | wall s | RTF |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['robots']} | {r['world']} | {r['home_by_duration']}/{r['robots']} "
                     f"({f(r['duration_s'], 0)} s) | {r['home']}/{r['robots']} ({f(r['limit_s'], 0)} s) | "
                     f"{f(r['makespan_s'], 1)} | {f(r['makespan_ratio'])} | {f(r['p50_ratio'])} | "
                     f"{f(r['p90_ratio'])} | {r['contacts']} | {f(r['closest_m'], 3)} | {f(r['wall_s'], 0)} | "
                     f"{f(r['rtf'])} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default="build/app/mrca", help="the mrca binary")
    ap.add_argument("--out", default="out/scale_arrival", help="output directory")
    ap.add_argument("--worlds", default=",".join(peer_orca.WORLDS), help="comma-separated of kinematic, ode")
    ap.add_argument("--seeds", default="1,2,3", help="random scenes' seeds (comma-separated)")
    ap.add_argument("--ode-seeds", help="the random scenes' seeds in ODE (default: --seeds)")
    ap.add_argument("--limit", type=float, default=400.0, help="robot time of every run, s (at least the scene's)")
    ap.add_argument("--config", metavar="FILE", help="parameter file for every run (docs/config.md)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs in parallel")
    ap.add_argument("--quick", action="store_true", help="two small scenes and a 60 s limit (the regression's check)")
    a = ap.parse_args()

    def bad(field, problem):
        peer_orca.bad_option("scale_arrival", field, problem)

    worlds = peer_orca.checked_options("scale_arrival", a.mrca, a.worlds, a.jobs)

    def seeds_of(field, text):
        try:
            seeds = [int(s) for s in text.split(",") if s]
        except ValueError:
            bad(field, f"'{text}' is not a comma-separated list of integers")
        if not seeds or any(s < 0 for s in seeds):
            bad(field, "needs at least one seed, none negative")
        return seeds

    seeds = seeds_of("--seeds", a.seeds)
    ode_seeds = seeds_of("--ode-seeds", a.ode_seeds) if a.ode_seeds is not None else seeds
    if not (math.isfinite(a.limit) and 0 < a.limit <= 3600):
        bad("--limit", f"{a.limit} is outside (0, 3600] s")
    limit = 60.0 if a.quick else a.limit
    extra = []
    if a.config:
        p = subprocess.run([a.mrca, "eval", "--dump-config", "--config", a.config], capture_output=True, text=True)
        if p.returncode != 0:
            bad("--config", (p.stderr.strip().splitlines() or ["refused by mrca"])[-1])
        extra = ["--config", os.path.abspath(a.config)]

    specs = scene_specs(sorted(set(seeds) | set(ode_seeds)), a.quick)
    peer_orca.write_scenes(a.mrca, a.out, specs)

    def wanted(spec, world):
        if a.quick or spec[1] != "random-dense":
            return True
        seed = int(spec[0].rsplit("-s", 1)[1])
        return seed in (ode_seeds if world == "ode" else seeds)

    jobs = [(s, w) for s in specs for w in worlds if wanted(s, w)]
    jobs.sort(key=lambda j: -j[0][2] * (1 + 10 * (j[1] == "ode")))  # the longest first
    print(f"scale_arrival: {len(jobs)} runs, up to {limit:g} s of robot time each, {a.jobs} at a time",
          file=sys.stderr, flush=True)
    t0 = time.monotonic()
    rows, failed = peer_orca.run_parallel(
        "scale_arrival", jobs, lambda j: run_one(a.mrca, a.out, *j, limit, extra),
        lambda j, r: f"{j[0][0]} {j[1]}: {r['home_by_duration']} home by {r['duration_s']:g} s, "
                     f"{r['home']}/{r['robots']} by {r['end_s']:.1f} s, {r['contacts']} contacts ({r['wall_s']:.0f} s)",
        a.jobs, t0)
    order = {s[0]: i for i, s in enumerate(specs)}
    rows.sort(key=lambda r: (order[r["scene"]], peer_orca.WORLDS.index(r["world"])))
    peer_orca.write_rows(os.path.join(a.out, "scale_arrival.csv"), rows, COLUMNS)
    with open(os.path.join(a.out, "scale_arrival.md"), "w") as f:
        f.write("# rvo at scale, given time\n\nMade by `regress/bench/scale_arrival.py` (its config.json says how): "
                "the rvo policy on the golden accelerator, each run up to the limit of robot time (it stops when "
                "everyone is home). x ideal: over the longest straight line at v_max.\n\n" + markdown(rows))
    with open(os.path.join(a.out, "config.json"), "w") as f:
        json.dump({"commit": peer_orca.source_commit(), "command": peer_orca.recorded_command("scale_arrival.py",
                                                                                              sys.argv[1:]),
                   "limit_s": limit, "worlds": worlds, "seeds": seeds, "ode_seeds": ode_seeds,
                   "scenes": {s[0]: s[3] for s in specs}, "runs": len(rows),
                   "wall_s": round(time.monotonic() - t0, 1)}, f, indent=1)
        f.write("\n")
    print(f"scale_arrival: wrote {a.out}/scale_arrival.md, scale_arrival.csv, config.json", file=sys.stderr)
    if failed:
        print(f"scale_arrival: {failed} of {len(jobs)} runs failed (above); the tables leave them out", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
