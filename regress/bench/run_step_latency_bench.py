#!/usr/bin/env python3
"""Benchmark (not a test): closed-loop step latency and area, per architecture.

For each architecture (arch/*.json names or files) and each scene (the
thesis scenes by default): `mrca run SCENE --arch A` (ODE, the timed
accelerator) records the step latency min/p50/p99/max in cycles and ns and
what the robots did (arrivals, contacts); `mrca synth all --robots N --arch
A` the accelerator's area (Yosys synth_xilinx, the scheduler holding N
controllers). Simulated cycles are deterministic, so one run each. Writes
one JSON document (default build/bench/step_latency.json, the command that
made it recorded repository-relative) and prints a Markdown table; the
README's fast_3 table quotes regress/bench/results/step_latency_3.json.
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
import bench_host  # noqa: E402
import peer_orca  # noqa: E402  (recorded_command)


# The README's fast_3 table: the shipped architectures and what each of
# fast_3's three changes buys on its own, and more rotations per stage.
DEFAULT_ARCHS = [
    "thesis_parallel", "serial_cordic",
    "fast_3@cordic.rotations_per_stage=1@name=fast-3-r1",
    "fast_3@controller_schedule=sequential@name=fast-3-sequential",
    "fast_3@collision_unit.stages=6@name=fast-3-cd6",
    "fast_3@collision_unit.stages=4@name=fast-3-cd4",
    "fast_3",
    "fast_3@cordic.rotations_per_stage=8@name=fast-3-r8",
    "fast_3@cordic.rotations_per_stage=16@name=fast-3-r16",
]


def fail(msg):
    sys.exit("run_step_latency_bench: " + msg)


def load_arch(spec):
    """An --archs entry: an arch/*.json name or a file, then any number of
    @KEY=VALUE changes (KEY a dotted path, VALUE JSON or a plain string),
    e.g. fast_3@cordic.rotations_per_stage=1@name=fast-3-r1. Returns the
    architecture and how to record it (the repository-relative file, or the
    entry itself when it changes the file)."""
    base, *changes = spec.split("@")
    path = base if os.path.isfile(base) else os.path.join(ROOT, "arch", base + ".json")
    if not os.path.isfile(path):
        fail("--archs: %s: neither a file nor a name of arch/*.json" % base)
    try:
        with open(path) as f:
            arch = json.load(f)
    except (OSError, ValueError) as e:
        fail("--archs: %s: %s" % (base, e))
    for c in changes:
        key, eq, text = c.partition("=")
        if not eq or not key:
            fail("--archs: %s: expected @KEY=VALUE, got @%s" % (spec, c))
        try:
            value = json.loads(text)
        except ValueError:
            value = text
        node = arch
        keys = key.split(".")
        for k in keys[:-1]:
            node = node.setdefault(k, {})
            if not isinstance(node, dict):
                fail("--archs: %s: %s is not an object" % (spec, k))
        node[keys[-1]] = value
    inside = os.path.commonpath([ROOT, os.path.abspath(path)]) == ROOT
    if changes or not inside:
        # No machine path in a record: the entry, with its file repository-relative.
        label = (os.path.relpath(os.path.abspath(path), ROOT) if inside else arch.get("name", "architecture"))
        return arch, "@".join([label] + changes) if inside else arch
    return arch, os.path.relpath(os.path.abspath(path), ROOT)


def run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail("%s: exit %d: %s" % (what, p.returncode, p.stderr.strip().splitlines()[-1:] or ""))
    return p


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mrca", default=os.path.join(ROOT, "build", "app", "mrca"), help="the mrca binary")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "bench", "step_latency.json"))
    ap.add_argument("--archs", default=",".join(DEFAULT_ARCHS),
                    help="comma-separated arch/*.json names or files, each with optional @KEY=VALUE changes")
    ap.add_argument("--scenes", default="thesis1,thesis2", help="comma-separated `mrca scenario` kinds")
    ap.add_argument("--robots", type=int, default=3, help="robots of the generated scenes and of the synthesis")
    ap.add_argument("--no-synth", action="store_true", help="latency only")
    a = ap.parse_args()
    if not os.access(a.mrca, os.X_OK):
        fail("--mrca %s: not an executable (build it first)" % a.mrca)
    if a.robots < 1:
        fail("--robots %d: expected at least 1" % a.robots)
    archs = [load_arch(n) for n in a.archs.split(",") if n]  # so no value may hold a comma
    scenes = [s for s in a.scenes.split(",") if s]
    if not archs or not scenes:
        fail("--archs and --scenes need at least one entry each")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        files = {}
        for s in scenes:
            files[s] = os.path.join(tmp, s + ".json")
            args = [a.mrca, "scenario", s, "-o", files[s]]
            if s in ("circle", "random"):
                args += ["--robots", str(a.robots)]
            run(args, "mrca scenario " + s)
        for k, (doc_arch, recorded) in enumerate(archs):
            name = doc_arch.get("name", "architecture %d" % (k + 1))
            arch = os.path.join(tmp, "arch-%d.json" % k)
            with open(arch, "w") as f:
                json.dump(doc_arch, f)
            row = {"architecture": recorded, "name": name, "scenes": {}}
            for s in scenes:
                print("run_step_latency_bench: [%d/%d] %s on %s ..." % (k + 1, len(archs), name, s), file=sys.stderr)
                out = os.path.join(tmp, "run")
                run([a.mrca, "run", files[s], "--arch", arch, "--out", out, "--no-plot", "--trace-steps", "0",
                     "--log-level", "error"], "mrca run %s --arch %s" % (s, name))
                summary = json.load(open(os.path.join(out, "summary.json")))
                acc = summary["accelerator"]
                row["scenes"][s] = {"latency_cycles": acc["latency_cycles"], "latency_us": acc["latency_us"],
                                    "steps": acc["steps"], "deadline_misses": acc["deadline_misses"],
                                    "reached": summary["reached_count"], "robots": summary["robot_count"],
                                    "contacts": summary["safety"]["physical_contacts"]}
            if not a.no_synth:
                print("run_step_latency_bench: [%d/%d] %s: mrca synth all --robots %d ..."
                      % (k + 1, len(archs), name, a.robots), file=sys.stderr)
                t0 = time.time()
                p = run([a.mrca, "synth", "all", "--robots", str(a.robots), "--arch", arch], "mrca synth " + name)
                total = json.loads(p.stdout)["accelerator"]
                row["area"] = {x: total[x] for x in ("lut", "ff", "dsp", "bram")}
                row["synth_wall_s"] = round(time.time() - t0, 1)
            rows.append(row)
    doc = {"benchmark": "step_latency", "command": peer_orca.recorded_command(os.path.basename(__file__), sys.argv[1:]),
           "source": peer_orca.source_commit(), "robots": a.robots,
           "scenes": scenes, "machine": bench_host.machine_info(), "architectures": rows}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    head = "| architecture | " + " | ".join("%s p50 / p99 (cycles)" % s for s in scenes) + " | LUT | FF | DSP |"
    print(head)
    print("|---" * (head.count("|") - 1) + "|")
    for r in rows:
        lat = " | ".join("%d / %d" % (r["scenes"][s]["latency_cycles"]["p50"], r["scenes"][s]["latency_cycles"]["p99"])
                         for s in scenes)
        area = r.get("area")
        cells = ("{:,} | {:,} | {}".format(area["lut"], area["ff"], area["dsp"]) if area else "- | - | -")
        print("| %s | %s | %s |" % (r["name"], lat, cells))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
