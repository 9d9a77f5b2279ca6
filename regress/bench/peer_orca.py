#!/usr/bin/env python3
"""mrca beside ORCA (RVO2): the same scenes, worlds and metrics, one table.

Runs `mrca run` for every scene x world x policy and writes, under --out:
  peer_orca.csv        one row per run (the columns of the tables below)
  peer_orca.md         a table per scene, then the wins/losses of rvo against
                       the best ORCA row in the same world
  makespan_vs_n.png    makespan against N for the circles and random scenes
  config.json          what produced them (mrca commit, options, settings)
  runs/<scene>/<world>-<policy>/   each run's summary.json and config.json

Policies: the accelerator's `rvo` and `thesis` (the timed accelerator, the
default architecture) and ORCA three ways: `orca-none` (pure ORCA, RVO2's
usual settings matched to our robot), `orca-noise` (RVO2's examples'
symmetry-breaking perturbation, seeded) and `orca-turn` (mrca's deterministic
0.05 rad turn). Worlds: kinematic (holonomic discs) and ode.

Metrics (docs/peer_orca.md): arrival %, makespan (last arrival; only when all
arrive), makespan against the straight-line ideal (the longest start-target
distance at v_max), mean path length against the straight line (robots that
arrived), closest approach (centre distance, footprint 0.2195 m), contacts
(ODE) or disc overlaps (kinematic), wall time.

The accelerator's policies run on the golden model (`--accelerator-model
golden`): the same commands as the timed accelerator, and the same motion
while its answers take under one 1 ms physics step, which the default
architecture's do up to 256 robots (docs/closed_loop.md "The golden
accelerator"); --timed runs the timed model instead (minutes per run at 32
robots). ODE costs about 8 us per robot and 1 ms step, so ODE scenes stop at
--ode-max-robots.

--config FILE gives every run a parameter file (docs/config.md): the
accelerator's policies take all of it, ORCA the parameters it shares with
them (v_max, the preferred speed's gain path_planner.gain_q8_8, the target
tolerance), so both sides see the same change.

  python3 regress/bench/peer_orca.py --mrca build/app/mrca --out out/peer_orca
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import time

POLICIES = {
    # name: (mrca run arguments, accelerator?); the accelerator's get
    # --accelerator-model (golden unless --timed)
    "rvo": (["--policy", "rvo"], True),
    "thesis": (["--policy", "thesis"], True),
    "orca-none": (["--policy", "orca", "--orca-symmetry", "none"], False),
    "orca-noise": (["--policy", "orca", "--orca-symmetry", "noise", "--seed", "1"], False),
    "orca-turn": (["--policy", "orca", "--orca-symmetry", "turn"], False),
}
WORLDS = ["kinematic", "ode"]
COLUMNS = ["scene", "family", "robots", "world", "policy", "arrived", "arrival_pct", "makespan_s", "ideal_s",
           "makespan_ratio", "path_ratio", "closest_m", "contacts", "end_s", "wall_s"]
Q5_11 = 2048.0           # the accelerator's v_max is Q5.11 (docs/config.md)


def scene_specs(max_robots, quick):
    """(name, family, robots, mrca scenario arguments) of the comparison."""
    if quick:
        return [("head_on", "head_on", 2, ["head_on"]), ("circle-4", "circle", 4, ["circle", "--robots", "4"])]
    specs = [("thesis1", "thesis", 3, ["thesis1"]), ("thesis2", "thesis", 3, ["thesis2"]),
             ("head_on", "head_on", 2, ["head_on"]), ("crossing", "crossing", 4, ["crossing"])]
    for n in (4, 8, 16, 24, 32, 64, 128, 256):
        if n > max_robots:
            continue
        specs.append((f"circle-{n}", "circle", n, ["circle", "--robots", str(n)]))  # the default ring
    for n in (8, 16, 32, 64, 128, 256):
        if n > max_robots:
            continue
        specs += [random_spec(density, n, seed) for density in ("sparse", "dense") for seed in (1, 2, 3)]
    return specs


def random_spec(density, n, seed):
    """The comparison's random scene: sparse (mrca scenario's defaults) or
    dense (starts and targets 0.35 m apart in a square of half side 0.35 sqrt(n))."""
    extra = ["--spacing", "0.35", "--box", f"{max(1.0, 0.35 * math.sqrt(n)):.3f}"] if density == "dense" else []
    return (f"random-{density}-{n}-s{seed}", f"random-{density}", n,
            ["random", "--robots", str(n), "--seed", str(seed)] + extra)


def v_max_of(config):
    sp = config.get("run", {}).get("software_policy")
    if sp:
        return sp["max_speed_m_s"]
    return config["accelerator"]["path_planner"]["v_max"] / Q5_11


def metrics(summary, config):
    """The table's numbers from one run's summary.json and config.json."""
    robots = summary["robots"]
    n = len(robots)
    arrived = [r for r in robots if r["reached"]]
    v_max = v_max_of(config)
    ideal = max(r["straight_line_m"] for r in robots) / v_max
    makespan = max(r["arrival_s"] for r in robots) if len(arrived) == n else None
    paths = [r["path_ratio"] for r in arrived if r["straight_line_m"] > 0]
    return {
        "robots": n,
        "arrived": len(arrived),
        "arrival_pct": 100.0 * len(arrived) / n,
        "makespan_s": makespan,
        "ideal_s": ideal,
        "makespan_ratio": makespan / ideal if makespan is not None else None,
        "path_ratio": sum(paths) / len(paths) if paths else None,
        "closest_m": summary["safety"]["min_separation_m"],
        "contacts": summary["safety"]["physical_contacts"],
        "end_s": summary["end_s"],
        "wall_s": summary["wall_s"],
    }


def run_one(mrca, out, spec, world, policy, resume, model, extra=(), tag=None):
    """One `mrca run`, as a table row; extra: more run arguments (e.g.
    --config), tag: the run directory's name when it is not world-policy."""
    name, family, _, _ = spec
    summary, config = run_mrca(mrca, out, spec, world, policy, resume, model, extra, tag)
    row = {"scene": name, "family": family, "world": world, "policy": policy}
    row.update(metrics(summary, config))
    return row


def run_mrca(mrca, out, spec, world, policy, resume, model, extra=(), tag=None):
    """One `mrca run` (run_one's arguments); returns its summary.json and config.json."""
    name = spec[0]
    scene_file = os.path.join(out, "scenes", name + ".json")
    rundir = os.path.join(out, "runs", name, tag or f"{world}-{policy}")
    done = os.path.join(rundir, "done")
    if not (resume and os.path.exists(done)):
        cmd = [mrca, "run", scene_file, "--world", world, "--out", rundir, "--no-plot", "--trace-steps", "0",
               "--log-level", "warning"] + POLICIES[policy][0]
        if POLICIES[policy][1]:
            cmd += ["--accelerator-model", model]
        cmd += list(extra)
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
        # Only the summaries are kept: trajectories of 256 robots are megabytes.
        os.remove(os.path.join(rundir, "trajectories.csv"))
        with open(done, "w") as f:
            f.write(" ".join(cmd) + "\n")
    with open(os.path.join(rundir, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(rundir, "config.json")) as f:
        config = json.load(f)
    return summary, config


def run_parallel(tool, jobs, run, progress, workers, t0):
    """run(job) for every job, `workers` at a time, as the benches share it:
    a line per finished run (progress(job, row), after "[k/n t s] "), a
    failed run (RuntimeError) reported and the others go on. Returns the
    rows in the order the runs finished and the number that failed."""
    rows, failed = [], 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run, j): j for j in jobs}
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            try:
                r = fut.result()
            except RuntimeError as e:  # exit status 1 at the end
                print(f"{tool}: run failed: {e}", file=sys.stderr, flush=True)
                failed += 1
                continue
            rows.append(r)
            print(f"[{k}/{len(jobs)} {time.monotonic() - t0:.0f} s] {progress(futures[fut], r)}",
                  file=sys.stderr, flush=True)
    return rows, failed


def bad_option(tool, field, problem):
    """A bad command-line value: one line naming the option, exit 2."""
    print(f"{tool}: {field}: {problem}", file=sys.stderr)
    sys.exit(2)


def checked_options(tool, mrca, worlds_text, jobs):
    """The options peer_orca.py and policy_sweep.py share: the binary, the worlds, --jobs."""
    if not os.access(mrca, os.X_OK):
        bad_option(tool, "--mrca", f"{mrca} is not an executable (build it: cmake --build build --target mrca)")
    worlds = [w for w in worlds_text.split(",") if w]
    for w in worlds:
        if w not in WORLDS:
            bad_option(tool, "--worlds", f"unknown world '{w}' ({', '.join(WORLDS)})")
    if jobs < 1:
        bad_option(tool, "--jobs", "must be at least 1")
    return worlds


def recorded_command(script, argv):
    """The command line for a record, without --mrca and --out and their
    values (machine paths: the binary is the build's app/mrca; the output is
    wherever the record is), and with absolute paths inside the repository
    (an --arch or --config given by a CMake target) from its root."""
    repo = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    keep, skip = [], False
    for x in argv:
        if skip:
            skip = False
        elif x in ("--mrca", "--out"):
            skip = True
        elif not x.startswith(("--mrca=", "--out=")):
            option, eq, value = x.partition("=") if x.startswith("--") and "=" in x else ("", "", x)
            if os.path.isabs(value) and os.path.commonpath([repo, os.path.normpath(value)]) == repo:
                x = option + eq + os.path.relpath(value, repo)
            keep.append(x)
    return " ".join(["python3", "regress/bench/" + script] + keep)


def source_commit():
    """The checkout's short commit, marked when it has uncommitted changes; None outside git."""
    here = os.path.dirname(os.path.abspath(__file__))
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                            cwd=here).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True,
                           cwd=here).stdout.strip()
    if commit and dirty:
        commit += " with uncommitted changes"
    return commit or None


def write_scenes(mrca, out, specs):
    """Generates every scene of specs into OUT/scenes/<name>.json."""
    os.makedirs(os.path.join(out, "scenes"), exist_ok=True)
    for name, _, _, args in specs:
        subprocess.run([mrca, "scenario", *args, "--name", name, "-o", os.path.join(out, "scenes", name + ".json")],
                       check=True, stdout=subprocess.DEVNULL)


def write_rows(path, rows, fields=COLUMNS):
    """The rows as CSV: floats to 4 decimals, None as empty (read_rows reads them back)."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else ("" if v is None else v)) for k, v in r.items()})


def read_rows(path):
    """The rows of a peer_orca.csv, with the types metrics() gives them."""
    ints = ("robots", "arrived", "contacts")
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["policy"] not in POLICIES or r["world"] not in WORLDS:
                raise ValueError(f"unknown policy or world in row {r['scene']}/{r['world']}/{r['policy']}")
            row = {}
            for k in COLUMNS:
                v = r[k]
                if k in ("scene", "family", "world", "policy"):
                    row[k] = v
                elif k in ints:
                    row[k] = int(v)
                else:
                    row[k] = float(v) if v != "" else None
            rows.append(row)
    return rows


def fmt(v, digits=2):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def markdown(rows, specs):
    by_scene = {}
    for r in rows:
        by_scene.setdefault(r["scene"], []).append(r)
    lines = []
    lines.append("| scene | N | world | policy | arrived | makespan s | x ideal | path x | closest m | contacts | wall s |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, _, _, _ in specs:
        for r in sorted(by_scene.get(name, []), key=lambda r: (WORLDS.index(r["world"]), list(POLICIES).index(r["policy"]))):
            lines.append(f"| {name} | {r['robots']} | {r['world']} | {r['policy']} | {r['arrived']}/{r['robots']} | "
                         f"{fmt(r['makespan_s'], 1)} | {fmt(r['makespan_ratio'])} | {fmt(r['path_ratio'])} | "
                         f"{fmt(r['closest_m'], 3)} | {r['contacts']} | {fmt(r['wall_s'], 1)} |")
    return "\n".join(lines) + "\n"


def best_orca(orcas):
    """The best ORCA row of a scene and world: most arrivals, then fewest contacts, then the shortest makespan."""
    return max(orcas, key=lambda r: (r["arrived"], -r["contacts"], -(r["makespan_s"] or 1e9)))


def verdict(rvo, best):
    """rvo against the best ORCA row of the same scene and world."""
    if rvo["arrived"] < rvo["robots"]:
        if rvo["arrived"] < best["arrived"]:
            return "loses: arrival"
        if rvo["arrived"] > best["arrived"]:
            return "ahead: more arrive, not all"
        return "ties: as many arrive, not all"
    if rvo["contacts"] > 0:
        return "loses: contacts"
    if best["arrived"] < best["robots"]:
        return "wins: ORCA does not arrive"
    if best["contacts"] > 0:
        return "wins: ORCA overlaps"
    if rvo["makespan_s"] <= best["makespan_s"]:
        return "wins: makespan"
    return f"loses: makespan x{rvo['makespan_s'] / best['makespan_s']:.2f}"


def wins_table(rows, specs):
    lines = ["| scene | world | rvo | best ORCA | verdict |", "|---|---|---|---|---|"]
    index = {(r["scene"], r["world"], r["policy"]): r for r in rows}
    counts = {}
    for name, _, _, _ in specs:
        for world in WORLDS:
            rvo = index.get((name, world, "rvo"))
            orcas = [index[k] for k in ((name, world, p) for p in POLICIES if p.startswith("orca")) if k in index]
            if rvo is None or not orcas:
                continue
            best = best_orca(orcas)
            v = verdict(rvo, best)
            counts[v.split(":")[0]] = counts.get(v.split(":")[0], 0) + 1
            lines.append(f"| {name} | {world} | {rvo['arrived']}/{rvo['robots']}, {fmt(rvo['makespan_s'], 1)} s, "
                         f"{rvo['contacts']} contacts | {best['policy']}: {best['arrived']}/{best['robots']}, "
                         f"{fmt(best['makespan_s'], 1)} s, {best['contacts']} contacts | {v} |")
    return "\n".join(lines) + "\n", counts


def family_table(rows, specs):
    """One row per scene family, N and world; per policy: arrivals over all
    its scenes (seeds), contacts summed, and the median makespan / ideal of
    the scenes where everyone arrived (with how many did, when not all)."""
    groups = []
    for name, family, n, _ in specs:
        if (family, n) not in groups:
            groups.append((family, n))
    policies = [p for p in POLICIES if any(r["policy"] == p for r in rows)]
    lines = ["| scenes | N | world | " + " | ".join(policies) + " |", "|---|---|---|" + "---|" * len(policies)]
    for family, n in groups:
        for world in WORLDS:
            cells = []
            for policy in policies:
                sel = [r for r in rows if r["family"] == family and r["robots"] == n and r["world"] == world
                       and r["policy"] == policy]
                if not sel:
                    cells.append("")
                    continue
                arrived = sum(r["arrived"] for r in sel)
                total = sum(r["robots"] for r in sel)
                contacts = sum(r["contacts"] for r in sel)
                ratios = sorted(r["makespan_ratio"] for r in sel if r["makespan_ratio"] is not None)
                median = f"{ratios[len(ratios) // 2]:.2f}" if ratios else "-"
                if ratios and len(ratios) < len(sel):
                    median += f" ({len(ratios)}/{len(sel)})"
                cells.append(f"{100.0 * arrived / total:.0f}%, {contacts} c, x{median}")
            if any(cells):
                lines.append(f"| {family} | {n} | {world} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    colour = {p: f"C{k}" for k, p in enumerate(POLICIES)}  # one colour per policy in both panels
    for ax, family in zip(axes, ("circle", "random-sparse")):
        for world, style in (("kinematic", "--"), ("ode", "-")):
            for policy in POLICIES:
                pts = {}
                for r in rows:
                    if r["family"] == family and r["world"] == world and r["policy"] == policy and r["makespan_ratio"]:
                        pts.setdefault(r["robots"], []).append(r["makespan_ratio"])
                if pts:
                    ns = sorted(pts)
                    ax.plot(ns, [sorted(pts[n])[len(pts[n]) // 2] for n in ns], style, color=colour[policy],
                            marker="o" if world == "kinematic" else "s", label=f"{policy} ({world})")
        ax.set_xscale("log", base=2)
        ax.set_title(f"{family}: makespan / straight-line ideal (all arrived)")
        ax.set_xlabel("robots")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("makespan / ideal")
    # One legend for both panels: every policy and world that has a point in either.
    handles = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=5, fontsize=7)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(path, dpi=110)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default="build/app/mrca", help="the mrca binary")
    ap.add_argument("--out", default="out/peer_orca", help="output directory")
    ap.add_argument("--max-robots", type=int, default=256, help="largest scene (ORCA)")
    ap.add_argument("--mrca-max-robots", type=int, default=256, help="largest scene for the accelerator's policies")
    ap.add_argument("--ode-max-robots", type=int, default=64, help="largest scene in the ODE world")
    ap.add_argument("--timed", action="store_true",
                    help="the accelerator's policies on the timed model, not the golden one (slow beyond 16 robots)")
    ap.add_argument("--worlds", default=",".join(WORLDS), help="comma-separated of kinematic, ode")
    ap.add_argument("--policies", default=",".join(POLICIES), help="comma-separated of " + ", ".join(POLICIES))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs in parallel")
    ap.add_argument("--quick", action="store_true", help="two small scenes (the regression's check)")
    ap.add_argument("--keep-rows", metavar="CSV",
                    help="a previous run's peer_orca.csv: its rows of the scenes, worlds and policies not run now "
                         "join the tables (e.g. --policies rvo after a change of the rvo policy)")
    ap.add_argument("--resume", action="store_true",
                    help="reuse the runs that a previous, interrupted call completed in --out")
    ap.add_argument("--config", metavar="FILE",
                    help="parameter file for every run (docs/config.md; ORCA takes v_max, the planner gain and the "
                         "tolerance from it)")
    a = ap.parse_args()

    def bad(field, problem):
        bad_option("peer_orca", field, problem)

    worlds = checked_options("peer_orca", a.mrca, a.worlds, a.jobs)
    policies = [p for p in a.policies.split(",") if p]
    for p in policies:
        if p not in POLICIES:
            bad("--policies", f"unknown policy '{p}' ({', '.join(POLICIES)})")

    config, extra = None, []
    if a.config:
        try:
            with open(a.config) as f:
                config = json.load(f)
        except (OSError, ValueError) as e:
            bad("--config", f"{a.config}: {e}")
        if not isinstance(config, dict):
            bad("--config", f"{a.config}: expected a JSON object of parameters")
        # mrca's own check, before any run: one line naming the field.
        p = subprocess.run([a.mrca, "eval", "--dump-config", "--config", a.config], capture_output=True, text=True)
        if p.returncode != 0:
            bad("--config", (p.stderr.strip().splitlines() or ["refused by mrca"])[-1])
        extra = ["--config", os.path.abspath(a.config)]

    specs = scene_specs(a.max_robots, a.quick)
    kept = []
    if a.keep_rows:
        try:
            kept = read_rows(a.keep_rows)
        except (OSError, KeyError, ValueError) as e:
            bad("--keep-rows", f"{a.keep_rows}: {e}")
    write_scenes(a.mrca, a.out, specs)
    jobs = [(s, w, p) for s in specs for w in worlds for p in policies
            if not (POLICIES[p][1] and s[2] > a.mrca_max_robots) and not (w == "ode" and s[2] > a.ode_max_robots)]
    # Largest first, so the long runs do not finish last on one core.
    jobs.sort(key=lambda j: -j[0][2] * (1 + 5 * (j[1] == "ode")))
    print(f"peer_orca: {len(jobs)} runs ({len(specs)} scenes x {worlds} x {policies}), {a.jobs} at a time",
          file=sys.stderr)
    t0 = time.monotonic()
    model = "timed" if a.timed else "golden"
    rows, failed = run_parallel(
        "peer_orca", jobs, lambda j: run_one(a.mrca, a.out, *j, a.resume, model, extra),
        lambda j, r: f"{j[0][0]} {j[1]} {j[2]}: {r['arrived']}/{r['robots']} arrived, makespan "
                     f"{fmt(r['makespan_s'], 1)} s, {r['contacts']} contacts ({r['wall_s']:.1f} s)", a.jobs, t0)
    ran = {(s[0], w, p) for s, w, p in jobs}
    names = {s[0] for s in specs}
    kept = [r for r in kept if r["scene"] in names and (r["scene"], r["world"], r["policy"]) not in ran]
    rows += kept
    order = {s[0]: i for i, s in enumerate(specs)}
    rows.sort(key=lambda r: (order[r["scene"]], WORLDS.index(r["world"]), list(POLICIES).index(r["policy"])))
    write_rows(os.path.join(a.out, "peer_orca.csv"), rows)
    wins, counts = wins_table(rows, specs)
    with open(os.path.join(a.out, "peer_orca.md"), "w") as f:
        f.write("# mrca beside ORCA (RVO2)\n\nMade by `regress/bench/peer_orca.py` (its config.json says how).\n\n")
        f.write("## By scene family\n\nPer policy: robots arrived (all seeds), contacts or overlaps summed, "
                "median makespan over the straight-line ideal where everyone arrived (in how many scenes, when "
                "not all).\n\n" + family_table(rows, specs) + "\n")
        f.write("## rvo against the best ORCA row, same scene and world\n\n" + wins + "\n")
        f.write("Verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) + "\n\n")
        f.write("## Every run\n\n" + markdown(rows, specs))
    commit = source_commit()
    with open(os.path.join(a.out, "config.json"), "w") as f:
        json.dump({"commit": commit, "command": recorded_command("peer_orca.py", sys.argv[1:]),
                   "accelerator_model": model, "config": config,
                   "worlds": worlds, "policies": {p: POLICIES[p][0] for p in policies},
                   "max_robots": a.max_robots, "mrca_max_robots": a.mrca_max_robots,
                   "ode_max_robots": a.ode_max_robots,
                   "scenes": {s[0]: s[3] for s in specs}, "runs": len(rows),
                   "wall_s": round(time.monotonic() - t0, 1), "runs_wall_s": round(sum(r["wall_s"] for r in rows), 1),
                   "resumed": a.resume, "jobs": a.jobs,
                   "kept_rows": {"from": os.path.relpath(a.keep_rows), "rows": len(kept),
                                 "policies": sorted({r["policy"] for r in kept})} if a.keep_rows else None},
                  f, indent=2)
        f.write("\n")
    drew = not a.quick and plot(rows, os.path.join(a.out, "makespan_vs_n.png"))
    print(f"peer_orca: wrote {a.out}/peer_orca.md, peer_orca.csv, config.json" + (", makespan_vs_n.png" if drew else "")
          + "; verdicts " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), file=sys.stderr)
    if failed:
        print(f"peer_orca: {failed} of {len(jobs)} runs failed (above); the tables leave them out", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
