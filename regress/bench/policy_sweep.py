#!/usr/bin/env python3
"""Score values of one accelerator parameter in closed loop: the rvo policy's tuning bench.

For each value of --key (an integer key of the parameter file, docs/config.md;
a nested one by its dotted path, e.g. path_planner.bias),
runs the rvo policy on the ORCA comparison's scenes (peer_orca.py's, filtered
by --families and --max-robots) in each world, on the golden accelerator, and
writes under --out:
  policy_sweep.md    one table per world: per value, arrivals, contacts, the
                     scenes where everyone arrived and their median makespan
                     over the straight-line ideal; then per scene family
  policy_sweep.csv   one row per run (peer_orca.py's columns plus the value)
  config.json        the command, the mrca commit, the scenes and values
The value the build's defaults use is marked. One run is seconds in the
kinematic world and up to a minute in ODE at 64 robots.

  python3 regress/bench/policy_sweep.py --key r2_reached --values 429496,283535 --out out/sweep
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_orca  # noqa: E402

FAMILIES = ("thesis", "head_on", "crossing", "circle", "random-sparse", "random-dense")


def summarise(rows):
    """(arrived, robots, contacts, scenes all home, scenes, median makespan ratio of those)."""
    arrived = sum(r["arrived"] for r in rows)
    robots = sum(r["robots"] for r in rows)
    contacts = sum(r["contacts"] for r in rows)
    ratios = sorted(r["makespan_ratio"] for r in rows if r["makespan_ratio"] is not None)
    median = ratios[len(ratios) // 2] if ratios else None
    return arrived, robots, contacts, len(ratios), len(rows), median


def tables(rows, values, default, worlds, families):
    out = []
    for world in worlds:
        out.append(f"## {world}\n")
        out.append("| value | arrived | contacts | scenes all home | median x ideal (those) |")
        out.append("|---|---|---|---|---|")
        for v in values:
            a, n, c, home, scenes, med = summarise([r for r in rows if r["world"] == world and r["value"] == v])
            mark = " (default)" if v == default else ""
            out.append(f"| {v}{mark} | {a}/{n} ({100.0 * a / max(n, 1):.1f}%) | {c} | {home}/{scenes} | "
                       f"{peer_orca.fmt(med)} |")
        out.append("")
        out.append("| family | " + " | ".join(str(v) for v in values) + " |")
        out.append("|---|" + "---|" * len(values))
        for fam in families:
            cells = []
            for v in values:
                sel = [r for r in rows if r["world"] == world and r["value"] == v and r["family"] == fam]
                if not sel:
                    cells.append("")
                    continue
                a, n, c, home, scenes, med = summarise(sel)
                cells.append(f"{100.0 * a / n:.0f}%, {c} c, {home}/{scenes} home")
            if any(cells):
                out.append(f"| {fam} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default="build/app/mrca", help="the mrca binary")
    ap.add_argument("--out", default="out/policy_sweep", help="output directory")
    ap.add_argument("--key", required=True, help="integer parameter key, e.g. r2_reached or path_planner.bias "
                    "(docs/config.md)")
    ap.add_argument("--values", required=True, help="comma-separated raw integers of the key")
    ap.add_argument("--worlds", default="kinematic,ode", help="comma-separated of kinematic, ode")
    ap.add_argument("--families", default=",".join(FAMILIES), help="comma-separated of " + ", ".join(FAMILIES))
    ap.add_argument("--max-robots", type=int, default=64, help="largest scene")
    ap.add_argument("--ode-max-robots", type=int, default=32, help="largest scene in the ODE world")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs in parallel")
    a = ap.parse_args()

    def bad(field, problem):
        peer_orca.bad_option("policy_sweep", field, problem)

    worlds = peer_orca.checked_options("policy_sweep", a.mrca, a.worlds, a.jobs)
    try:
        values = [int(v) for v in a.values.split(",") if v != ""]
    except ValueError:
        bad("--values", f"expected comma-separated integers, got '{a.values}'")
    if not values:
        bad("--values", "no value given")
    families = [f for f in a.families.split(",") if f]
    for f in families:
        if f not in FAMILIES:
            bad("--families", f"unknown family '{f}' ({', '.join(FAMILIES)})")

    dump = subprocess.run([a.mrca, "eval", "--dump-config", "--policy", "rvo"], capture_output=True, text=True)
    node = json.loads(dump.stdout)
    for k in a.key.split("."):
        node = node.get(k) if isinstance(node, dict) else None
    if not isinstance(node, int) or isinstance(node, bool):
        bad("--key", f"'{a.key}' is not an integer key of the parameter file (docs/config.md)")
    default = node

    def config_of(v):
        """The parameter file that sets the key to v ({"path_planner": {"bias": v}} for a dotted key)."""
        doc = v
        for k in reversed(a.key.split(".")):
            doc = {k: doc}
        return doc
    os.makedirs(a.out, exist_ok=True)
    configs = {}
    for v in values:  # mrca checks each value's range and names the field if it is out of it
        path = os.path.join(a.out, f"config-{a.key}-{v}.json")
        with open(path, "w") as f:
            json.dump(config_of(v), f)
        configs[v] = path
        check = subprocess.run([a.mrca, "eval", "--dump-config", "--config", path], capture_output=True, text=True)
        if check.returncode != 0:
            bad("--values", check.stderr.strip().splitlines()[-1] if check.stderr.strip() else f"{v} refused")

    specs = [s for s in peer_orca.scene_specs(a.max_robots, False) if s[1] in families]
    peer_orca.write_scenes(a.mrca, a.out, specs)
    jobs = [(s, w, v) for s in specs for w in worlds for v in values if not (w == "ode" and s[2] > a.ode_max_robots)]
    jobs.sort(key=lambda j: -j[0][2] * (1 + 5 * (j[1] == "ode")))  # long runs first
    print(f"policy_sweep: {len(jobs)} runs ({len(specs)} scenes x {worlds} x {len(values)} values of {a.key}), "
          f"{a.jobs} at a time", file=sys.stderr)
    def run(job):
        s, w, v = job
        r = peer_orca.run_one(a.mrca, a.out, s, w, "rvo", False, "golden", ["--config", configs[v]], f"{w}-{a.key}-{v}")
        r["value"] = v
        return r

    t0 = time.monotonic()
    rows, failed = peer_orca.run_parallel(
        "policy_sweep", jobs, run,
        lambda j, r: f"{j[0][0]} {j[1]} {a.key}={j[2]}: {r['arrived']}/{r['robots']} arrived, {r['contacts']} contacts",
        a.jobs, t0)
    order = {s[0]: i for i, s in enumerate(specs)}
    rows.sort(key=lambda r: (values.index(r["value"]), peer_orca.WORLDS.index(r["world"]), order[r["scene"]]))
    peer_orca.write_rows(os.path.join(a.out, "policy_sweep.csv"), rows, ["value"] + peer_orca.COLUMNS)
    with open(os.path.join(a.out, "policy_sweep.md"), "w") as f:
        f.write(f"# rvo in closed loop against `{a.key}`\n\nMade by `regress/bench/policy_sweep.py` (its "
                "config.json says how): the rvo policy on the golden accelerator, the ORCA comparison's scenes.\n\n")
        f.write(tables(rows, values, default, worlds, families))
    with open(os.path.join(a.out, "config.json"), "w") as f:
        json.dump({"commit": peer_orca.source_commit(), "command": peer_orca.recorded_command("policy_sweep.py", sys.argv[1:]),
                   "key": a.key, "values": values, "default": default, "worlds": worlds,
                   "scenes": {s[0]: s[3] for s in specs}, "runs": len(rows),
                   "wall_s": round(time.monotonic() - t0, 1)}, f, indent=2)
        f.write("\n")
    print(f"policy_sweep: wrote {a.out}/policy_sweep.md, policy_sweep.csv, config.json", file=sys.stderr)
    if failed:
        print(f"policy_sweep: {failed} of {len(jobs)} runs failed (above); the tables leave them out", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
