#!/usr/bin/env python3
"""`mrca explore`: what an architect relies on when a sweep answers the
question instead of a spreadsheet.

    explore_cli_test.py MRCA_BINARY [TEST_NAME ...]

Every sweep here is small (3 robots, a handful of points); the per-block
syntheses are shared through one cache (MRCA_EXPLORE_SYNTH_CACHE, warmed by
test_warm_synth_cache_returns_what_yosys_returns, the fixture of the others).
"""

import csv
import glob
import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "regress", "common"))
import mrca_unittest  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
ARCH = os.path.join(ROOT, "arch")
CACHE = os.environ.get("MRCA_EXPLORE_SYNTH_CACHE") or os.path.join(tempfile.gettempdir(), "mrca-explore-test-cache")
IDENTICAL = ("points.csv", "points.json", "pareto.csv", "report.md")

# 3 robots: 1 or 2 collision units, per robot or shared, x both selector
# mappings x both CORDIC mappings (16); the model refuses the 4 per-robot
# CORDICs with shared selectors.
MAPPINGS = {
    "name": "mappings3",
    "base": os.path.join(ARCH, "thesis_parallel.json"),
    "robots": 3,
    "axes": {"collision_unit.mapping": ["per_robot", "shared"],
             "collision_unit.count": [1, 2],
             "velocity_selector.mapping": ["per_robot", "shared"],
             "cordic.mapping": ["per_robot", "shared"]},
    "workload": {"generate": "random", "steps": 40, "seed": 5},
    "constraints": {"dsp": 90},
}


def run(args, **kw):
    return subprocess.run([MRCA] + args, capture_output=True, text=True, **kw)


def write_space(doc, folder):
    path = os.path.join(folder, doc.get("name", "space") + ".json")
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
    return path


def explore(space_path, out, *extra):
    return run(["explore", space_path, "--out", out, "--synth-cache", CACHE, "--no-progress"] + list(extra))


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(v):
    return None if v == "" else float(v)


class ExploreTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mrca-explore-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def sweep(self, doc=MAPPINGS, out_name="out", *extra):
        space = write_space(doc, self.tmp)
        out = os.path.join(self.tmp, out_name)
        p = explore(space, out, *extra)
        self.assertEqual(p.returncode, 0, p.stderr)
        return space, out, p

    # -- the fixture -----------------------------------------------------------
    def test_warm_synth_cache_returns_what_yosys_returns(self):
        # Fills the suite's cache with every block variant of MAPPINGS (its
        # arbiters and dispatchers included), so the other tests measure fast.
        _, out, p = self.sweep()
        self.assertIn("12 points measured", p.stderr)
        arch = os.path.join(ARCH, "thesis_parallel.json")
        cold = run(["synth", "all", "--robots", "3", "--arch", arch, "--cache", CACHE])
        self.assertEqual(cold.returncode, 0, cold.stderr)
        warm = run(["synth", "all", "--robots", "3", "--arch", arch, "--cache", CACHE])
        self.assertEqual(warm.returncode, 0, warm.stderr)
        self.assertNotIn(" done", warm.stderr, "every block variant comes from the cache the second time")
        self.assertEqual(json.loads(cold.stdout), json.loads(warm.stdout))
        # The cache holds what Yosys says: one block, synthesised afresh.
        fresh = run(["synth", "update_unit", "--arch", arch])
        self.assertEqual(fresh.returncode, 0, fresh.stderr)
        want = json.loads(fresh.stdout)["blocks"][0]
        got = next(b for b in json.loads(warm.stdout)["blocks"] if b["block"] == "update_unit")
        self.assertEqual(want, got)

    # -- the space file ----------------------------------------------------------
    def test_space_errors_name_the_field_on_one_line_with_exit_2(self):
        base = dict(MAPPINGS)
        states = os.path.join(self.tmp, "s.jsonl")
        with open(states, "w") as f:
            f.write(json.dumps({"robots": [{"x": 0, "y": 0, "vx": 0, "vy": 0, "ax": 0, "ay": 0, "tx": 9, "ty": 9,
                                            "free_steps": 0}] * 2}) + "\n")
        cases = [
            (dict(base, colour="red"), "colour: unknown key"),
            ({k: v for k, v in base.items() if k != "base"}, "base: missing"),
            (dict(base, axes={"collision_unit.mapping": ["per_robot", "pooled"]}), "axes.collision_unit.mapping[1]"),
            (dict(base, axes={"collision_unit.colour": [1]}), "axes.collision_unit.colour: unknown key"),
            (dict(base, axes={"cordic": [1]}), "axes.cordic: 'cordic' is a group"),
            (dict(base, axes={"robots": [3, 0]}), "axes.robots[1]"),
            (dict(base, axes={"neighbour_select.lanes": [1, 65]}), "axes.neighbour_select.lanes[1]"),
            (dict(base, axes={"neighbour_select.colour": [1]}), "axes.neighbour_select.colour: unknown key"),
            (dict(base, axes={"cordic.rotations_per_stage": [4, 0]}), "axes.cordic.rotations_per_stage[1]"),
            (dict(base, axes={"collision_unit.stages": [3, 7]}), "axes.collision_unit.stages[1]"),
            (dict(base, axes={"controller_schedule": ["sequential", "eager"]}), "axes.controller_schedule[1]"),
            (dict(base, axes={"target_checkers": [0, -2]}), "axes.target_checkers[1]"),
            (dict(base, axes={"collision_unit.count": []}), "axes.collision_unit.count: expected a non-empty list"),
            (dict(base, axes={"policy": ["rvo", "rvo"]}), "axes.policy: a value is listed twice"),
            (dict(base, workload={"generate": "spiral"}), "workload.generate"),
            (dict(base, workload={"states": "nope.jsonl"}), "workload.states: no such file"),
            (dict(base, workload={"states": states}, axes={"robots": [2, 3]}), "axes.robots: the robots come from"),
            (dict(base, objectives=["speed"]), "objectives[0]: unknown metric"),
            (dict(base, objectives=["makespan_s"]), "objectives[0]: makespan_s needs a scenario workload"),
            (dict(base, constraints={"dsp": -1}), "constraints.dsp"),
            (dict(base, constraints={"period": 1}), "constraints.period: unknown key"),
            (dict(base, search={"kind": "annealing"}), "search.kind"),
            (dict(base, search={"kind": "random"}), "search.samples: missing"),
            ({k: v for k, v in base.items() if k != "robots"}, "robots: a generated workload needs robots"),
        ]
        for doc, field in cases:
            space = write_space(dict(doc, name="bad"), self.tmp)
            p = explore(space, os.path.join(self.tmp, "bad-out"))
            self.assertEqual(p.returncode, 2, (field, p.stderr))
            lines = p.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, (field, p.stderr))
            self.assertIn(field, lines[0])
            self.assertTrue(lines[0].startswith("mrca explore: "), lines[0])
        with open(os.path.join(self.tmp, "dup.json"), "w") as f:
            f.write('{"name": "a", "name": "b"}')
        p = explore(os.path.join(self.tmp, "dup.json"), os.path.join(self.tmp, "bad-out"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("name: duplicate key", p.stderr)

    def test_dry_run_counts_the_grid_and_lists_refusals_with_the_models_reason(self):
        space = write_space(MAPPINGS, self.tmp)
        p = run(["explore", space, "--dry-run"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("16 combinations, 16 to evaluate", p.stdout)
        self.assertIn("12 points, 4 skipped", p.stdout)
        skipped = [l for l in p.stdout.splitlines() if l.startswith("skipped: ")]
        self.assertEqual(len(skipped), 4)
        for l in skipped:
            self.assertIn('"velocity_selector.mapping": "shared"', l)
            self.assertIn("cordic.mapping: per_robot CORDIC needs per_robot velocity selectors", l)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "out")), "a dry run measures and writes nothing")

    def test_random_search_takes_the_same_seeded_sample_every_time(self):
        doc = dict(MAPPINGS, search={"kind": "random", "samples": 5, "seed": 2})
        space = write_space(doc, self.tmp)
        a = run(["explore", space, "--dry-run"])
        b = run(["explore", space, "--dry-run"])
        self.assertEqual(a.returncode, 0, a.stderr)
        self.assertIn("16 combinations, 5 to evaluate", a.stdout)
        self.assertEqual(a.stdout, b.stdout)

    # -- measured, not estimated -------------------------------------------------
    def test_every_point_latency_equals_mrca_accel_and_area_equals_mrca_synth(self):
        _, out, p = self.sweep()
        rows = read_csv(os.path.join(out, "points.csv"))
        self.assertEqual(len(rows), 16)
        measured = [r for r in rows if not r["reason"].startswith("refused")]
        self.assertEqual(len(measured), 12)
        steps = glob.glob(os.path.join(out, "work", "steps-*.jsonl"))
        self.assertEqual(len(steps), 1)
        for r in measured:
            folder = os.path.join(out, "points", r["point"])
            cfg = json.load(open(os.path.join(folder, "config.json")))
            self.assertEqual(cfg["architecture"]["collision_unit"]["mapping"], r["collision_unit.mapping"])
            arch, params = os.path.join(folder, "arch.json"), os.path.join(folder, "params.json")
            a = run(["accel", "--states", steps[0], "--arch", arch, "--config", params])
            self.assertEqual(a.returncode, 0, a.stderr)
            lat = json.loads(a.stdout.splitlines()[-1])["report"]["latency_cycles"]
            self.assertEqual((int(r["latency_p50_cycles"]), int(r["latency_p99_cycles"]), int(r["latency_max_cycles"])),
                             (lat["p50"], lat["p99"], lat["max"]), r["point"])
            s = run(["synth", "all", "--robots", "3", "--arch", arch, "--config", params, "--cache", CACHE])
            self.assertEqual(s.returncode, 0, s.stderr)
            total = json.loads(s.stdout)["accelerator"]
            for k in ("lut", "ff", "dsp", "bram"):
                self.assertEqual(int(r[k]), total[k], (r["point"], k))
        # A shared pool is smaller than per-robot units and slower (the thesis' trade-off).
        per_robot = next(r for r in measured if r["collision_unit.mapping"] == "per_robot" and
                         r["collision_unit.count"] == "1" and r["velocity_selector.mapping"] == "per_robot" and r["cordic.mapping"] == "per_robot")
        shared = next(r for r in measured if r["collision_unit.mapping"] == "shared" and
                      r["collision_unit.count"] == "1" and r["velocity_selector.mapping"] == "shared" and r["cordic.mapping"] == "shared")
        self.assertLess(int(shared["lut"]), int(per_robot["lut"]))
        self.assertGreater(int(shared["latency_p50_cycles"]), int(per_robot["latency_p50_cycles"]))
        # A shared pool's arbiter is counted: its clients are the 3 controllers.
        blocks = {b["block"]: b for b in json.load(open(os.path.join(out, "points", shared["point"],
                                                                      "synth.json")))["blocks"]}
        self.assertEqual(blocks["arbiter_collision_unit"]["parameters"]["Clients"], 3)
        self.assertGreater(blocks["arbiter_collision_unit"]["lut"], 100)
        self.assertEqual(per_robot["feasible"], "false", "dsp budget 90 excludes three of everything")
        self.assertIn("dsp", per_robot["reason"])

    def test_neighbour_lanes_axis_trades_dsp_for_the_selections_cycles(self):
        # 3 robots, each keeping its 1 nearest within 1 m: the scheduler's
        # selection block walks 3 rows with one lane, all 3 at once with
        # three (the one-lane point is the grid test's all_pairs point: one
        # synthesis for both)
        doc = {"name": "lanes3", "base": os.path.join(ARCH, "thesis_parallel.json"), "robots": 3,
               "params": {"max_neighbours": 1, "neighbour_radius": 2048}, "axes": {"neighbour_select.lanes": [1, 3]},
               "workload": {"generate": "random", "steps": 20, "seed": 5}}
        _, out, _ = self.sweep(doc)
        rows = {r["neighbour_select.lanes"]: r for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(sorted(rows), ["1", "3"])
        one, three = rows["1"], rows["3"]
        cfg = json.load(open(os.path.join(out, "points", three["point"], "arch.json")))
        self.assertEqual(cfg["neighbour_select"], {"lanes": 3})
        # the timed model's selection, (n - 1) + 3 + ceil(n / L) n + l_last + 2 cycles
        # before the controllers start: 2 + 3 + 9 + 0 + 2 = 16 with one lane,
        # 2 + 3 + 3 + 2 + 2 = 12 with three; the rest of a step is the same
        for k in ("latency_p50_cycles", "latency_p99_cycles", "latency_max_cycles"):
            self.assertEqual(int(one[k]) - int(three[k]), 4, k)
        # each lane past the first: its two squarers' DSPs
        self.assertEqual(int(three["dsp"]) - int(one["dsp"]), 4)
        self.assertGreater(int(three["lut"]), int(one["lut"]))

    def test_neighbour_grid_axis_points_time_and_synthesise_the_grid_as_mrca_accel_and_synth_say(self):
        # 3 robots, each keeping its nearest within 1 m, all pairs against
        # the spatial grid (16 x 16 cells): each point's arch.json names its
        # micro-architecture, its latencies are `mrca accel`'s on that file
        # (the grid's depend on where the robots are), and its scheduler is
        # synthesised with the grid (more LUTs used as memory: its lists).
        doc = {"name": "grid3", "base": os.path.join(ARCH, "thesis_parallel.json"), "robots": 3,
               "params": {"max_neighbours": 1, "neighbour_radius": 2048},
               "axes": {"neighbour_select.micro_architecture": ["all_pairs", "grid"]},
               "workload": {"generate": "random", "steps": 20, "seed": 5}}
        _, out, _ = self.sweep(doc)
        rows = {r["neighbour_select.micro_architecture"]: r for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(sorted(rows), ["all_pairs", "grid"])
        steps = glob.glob(os.path.join(out, "work", "steps-*.jsonl"))
        self.assertEqual(len(steps), 1, steps)
        lutram = {}
        for micro, row in rows.items():
            arch = os.path.join(out, "points", row["point"], "arch.json")
            cfg = json.load(open(arch))
            want = {"micro_architecture": "grid", "grid_bits": 4} if micro == "grid" else None
            self.assertEqual(cfg.get("neighbour_select"), want, micro)
            params = os.path.join(out, "points", row["point"], "params.json")
            p = run(["accel", "--states", steps[0], "--arch", arch, "--config", params])
            self.assertEqual(p.returncode, 0, p.stderr)
            report = json.loads(p.stdout.splitlines()[-1])["report"]
            for k in ("p50", "p99", "max"):
                self.assertEqual(report["latency_cycles"][k], int(row["latency_%s_cycles" % k]), (micro, k))
            blocks = {b["block"]: b for b in json.load(open(os.path.join(out, "points", row["point"],
                                                                          "synth.json")))["blocks"]}
            self.assertEqual(blocks["scheduler"]["parameters"].get("NbrGridBits"), 4 if micro == "grid" else None)
            lutram[micro] = blocks["scheduler"]["lutram"]
        # the grid's positions, cells and lists in LUT memory, beside the
        # controllers' own (shift registers)
        self.assertGreater(lutram["grid"], lutram["all_pairs"])
        # a bad value names its axis
        bad = dict(doc, name="grid3bad", axes={"neighbour_select.micro_architecture": ["all_pairs", "bins"]})
        p = explore(write_space(bad, self.tmp), os.path.join(self.tmp, "bad-out"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("axes.neighbour_select.micro_architecture[1]", p.stderr)

    def test_collision_unit_stages_axis_shortens_the_step_and_lands_in_each_points_arch(self):
        # fast_3 with its pipelined collision units at 6, 4 and 3 register
        # stages: each stage fewer is a cycle less on every pair check.
        base = dict(json.load(open(os.path.join(ARCH, "fast_3.json"))), name="cd-stages")
        doc = {"name": "cd-stages", "base": base, "robots": 3, "axes": {"collision_unit.stages": [6, 4, 3]},
               "workload": {"generate": "random", "steps": 20, "seed": 5}}
        _, out, _ = self.sweep(doc)
        rows = {int(r["collision_unit.stages"]): r for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(sorted(rows), [3, 4, 6])
        p50 = {k: int(r["latency_p50_cycles"]) for k, r in rows.items()}
        self.assertLess(p50[4], p50[6])
        self.assertLess(p50[3], p50[4])
        for stages, row in rows.items():
            cfg = json.load(open(os.path.join(out, "points", row["point"], "arch.json")))
            self.assertEqual(cfg["collision_unit"].get("stages", 6), stages)
        # the model refuses what the file lets through: a refused point that
        # names the key, the sweep goes on
        bad = dict(doc, name="cd-stages-bad", axes={"collision_unit.stages": [2, 3]})
        _, out, _ = self.sweep(bad, "bad-out")
        rows = {int(r["collision_unit.stages"]): r for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(rows[2]["feasible"], "false")
        self.assertIn("refused: collision_unit.stages", rows[2]["reason"])
        self.assertEqual(int(rows[3]["latency_p50_cycles"]), p50[3])

    def test_cordic_stages_and_overlapped_schedule_axes_shorten_the_step_as_mrca_accel_says(self):
        # 3 robots on serial_cordic's units with a parallel CORDIC: four
        # micro-rotations per stage (16 / 4 + 2 = 6 cycles, not 18) and the
        # planner beside the prediction each shorten a step; every point's
        # latencies are the ones `mrca accel` gives its arch.json.
        base = dict(json.load(open(os.path.join(ARCH, "serial_cordic.json"))), name="stages")
        base["cordic"] = dict(base["cordic"], micro_architecture="parallel")
        doc = {"name": "stages", "base": base, "robots": 3,
               "axes": {"cordic.rotations_per_stage": [1, 4], "controller_schedule": ["sequential", "overlapped"]},
               "workload": {"generate": "random", "steps": 20, "seed": 5}}
        _, out, _ = self.sweep(doc)
        rows = {(r["cordic.rotations_per_stage"], r["controller_schedule"]): r
                for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(len(rows), 4)
        p50 = {k: int(r["latency_p50_cycles"]) for k, r in rows.items()}
        self.assertLess(p50[("4", "sequential")], p50[("1", "sequential")])
        self.assertLess(p50[("1", "overlapped")], p50[("1", "sequential")])
        self.assertLess(p50[("4", "overlapped")], min(p50[("4", "sequential")], p50[("1", "overlapped")]))
        steps = glob.glob(os.path.join(out, "work", "steps-*.jsonl"))
        self.assertEqual(len(steps), 1, steps)
        for (r, sched), row in rows.items():
            arch = os.path.join(out, "points", row["point"], "arch.json")
            cfg = json.load(open(arch))
            self.assertEqual(cfg["cordic"].get("rotations_per_stage", 1), int(r))
            self.assertEqual(cfg.get("controller_schedule", "sequential"), sched)
            params = os.path.join(out, "points", row["point"], "params.json")
            p = run(["accel", "--states", steps[0], "--arch", arch, "--config", params])
            self.assertEqual(p.returncode, 0, p.stderr)
            report = json.loads(p.stdout.splitlines()[-1])["report"]
            self.assertEqual(report["latency_cycles"]["p50"], p50[(r, sched)], (r, sched))
        # fewer registers in the CORDIC cores: fewer flip-flops
        self.assertLess(int(rows[("4", "sequential")]["ff"]), int(rows[("1", "sequential")]["ff"]))

    def test_shared_controllers_axis_trades_luts_for_cycles_as_mrca_accel_and_synth_say(self):
        # 3 robots of thesis_parallel: a controller each (the fixture's own
        # point, from the cache), 2 or 1 shared ones (rtl/src/scheduler_shared.v,
        # with fewer controllers than its default 4). Fewer controllers: fewer
        # LUTs in the control plane, more cycles; each point's figures are
        # mrca accel's and mrca synth's for its arch.json.
        doc = {"name": "controllers", "base": os.path.join(ARCH, "thesis_parallel.json"), "robots": 3,
               "axes": {"controllers": [0, 2, 1]}, "workload": {"generate": "random", "steps": 10, "seed": 5}}
        _, out, _ = self.sweep(doc)
        rows = {int(r["controllers"]): r for r in read_csv(os.path.join(out, "points.csv"))}
        self.assertEqual(sorted(rows), [0, 1, 2])
        lut = {k: int(r["lut"]) for k, r in rows.items()}
        p99 = {k: int(r["latency_p99_cycles"]) for k, r in rows.items()}
        self.assertLess(lut[2], lut[0])
        self.assertLess(lut[1], lut[2])
        self.assertGreater(p99[2], p99[0])
        self.assertGreater(p99[1], p99[2])
        steps = glob.glob(os.path.join(out, "work", "steps-*.jsonl"))
        arch = os.path.join(out, "points", rows[2]["point"], "arch.json")
        self.assertEqual(json.load(open(arch))["controllers"], 2)
        p = run(["accel", "--states", steps[0], "--arch", arch])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(json.loads(p.stdout.splitlines()[-1])["report"]["latency_cycles"]["p99"], p99[2])

    def test_pareto_csv_holds_exactly_the_non_dominated_feasible_points(self):
        _, out, _ = self.sweep()
        rows = read_csv(os.path.join(out, "points.csv"))
        front = {r["point"] for r in read_csv(os.path.join(out, "pareto.csv"))}
        objectives = ("lut", "dsp", "latency_p99_cycles")
        feasible = [r for r in rows if r["feasible"] == "true"]
        self.assertTrue(feasible)

        def vec(r):
            return [num(r[m]) for m in objectives]

        def dominated(r):
            return any(all(x <= y for x, y in zip(vec(o), vec(r))) and vec(o) != vec(r) for o in feasible)
        want = {r["point"] for r in feasible if not dominated(r)}
        self.assertEqual(front, want)
        self.assertTrue(front <= {r["point"] for r in feasible}, "only feasible points on the front")
        report = open(os.path.join(out, "report.md")).read()
        for h in front:
            self.assertIn(h, report)
        self.assertIn("Combinations the model refused", report)
        for name in ("pareto.png", "pareto.svg", "utilisation.png", "points.json", "run.json"):
            self.assertTrue(os.path.getsize(os.path.join(out, name)) > 0, name)

    def test_second_run_measures_no_point_and_writes_identical_files(self):
        space, out, first = self.sweep()
        self.assertIn("12 points measured, 0 reused", first.stderr)
        before = {n: open(os.path.join(out, n), "rb").read() for n in IDENTICAL}
        p = explore(space, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("0 points measured", p.stderr)
        for n in IDENTICAL:
            self.assertEqual(open(os.path.join(out, n), "rb").read(), before[n], n)
        # Another budget measures nothing and judges every reused point again.
        infeasible = {r["point"] for r in read_csv(os.path.join(out, "points.csv"))
                      if r["feasible"] == "false" and not r["reason"].startswith("refused")}
        self.assertTrue(infeasible, "dsp budget 90 excludes some points")
        os.makedirs(os.path.join(self.tmp, "budget"))
        p = explore(write_space(dict(MAPPINGS, constraints={"dsp": 100000}), os.path.join(self.tmp, "budget")), out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("0 points measured", p.stderr)
        rows = {r["point"]: r for r in read_csv(os.path.join(out, "points.csv"))}
        for h in infeasible:
            self.assertEqual((rows[h]["feasible"], rows[h]["reason"]), ("true", ""), h)
        p = explore(space, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        for n in IDENTICAL:
            self.assertEqual(open(os.path.join(out, n), "rb").read(), before[n], n)
        # Extended by one more axis value: only the new points are measured.
        doc = json.loads(json.dumps(MAPPINGS))
        doc["axes"]["collision_unit.count"] = [1, 2, 3]
        p = explore(write_space(doc, self.tmp), out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("6 points measured, 12 reused", p.stderr)

    def test_killed_sweep_resumes_losing_nothing_and_equals_an_uninterrupted_one(self):
        doc = dict(MAPPINGS, workload={"generate": "random", "steps": 400, "seed": 5})  # a point takes a while
        _, ref, _ = self.sweep(doc, "reference")
        space = write_space(doc, self.tmp)
        out = os.path.join(self.tmp, "killed")
        p = subprocess.Popen([MRCA, "explore", space, "--out", out, "--synth-cache", CACHE, "--no-progress",
                              "-j", "1", "--grace-period", "4"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        db = os.path.join(out, "study.db")
        deadline = time.time() + 400
        killed_running = False
        while time.time() < deadline and p.poll() is None:
            time.sleep(0.05)
            if not os.path.exists(db):
                continue
            try:
                with sqlite3.connect(db, timeout=1) as c:
                    done = c.execute("select count(*) from trials where state in ('COMPLETE','PRUNED')").fetchone()[0]
                    running = c.execute("select count(*) from trials where state='RUNNING'").fetchone()[0]
            except sqlite3.Error:
                continue
            if done >= 2 and running >= 1:
                os.killpg(p.pid, signal.SIGKILL)  # the whole worker: Python and its mrca
                killed_running = True
                break
        p.wait()
        self.assertTrue(killed_running, "the sweep was killed in the middle of a point")
        r = explore(space, out, "--grace-period", "4")
        self.assertEqual(r.returncode, 0, r.stderr)
        with sqlite3.connect(db) as c:
            failed = c.execute("select count(*) from trials where state='FAIL'").fetchone()[0]
        self.assertEqual(failed, 1, "the killed point's trial was failed by its heartbeat, then retried")
        self.assertEqual(open(os.path.join(out, "points.csv")).read(), open(os.path.join(ref, "points.csv")).read())

    def test_scenario_workload_reports_arrival_contacts_and_makespan(self):
        scene = os.path.join(self.tmp, "c3.json")
        p = run(["scenario", "circle", "--robots", "3", "-o", scene])
        self.assertEqual(p.returncode, 0, p.stderr)
        doc = {"name": "scene3", "base": os.path.join(ARCH, "thesis_parallel.json"),
               "axes": {"collision_unit.count": [1, 2]},
               "workload": {"scenario": scene}, "objectives": ["lut", "makespan_s"]}
        _, out, _ = self.sweep(doc)
        rows = read_csv(os.path.join(out, "points.csv"))
        self.assertEqual(len(rows), 2)
        for r in rows:
            self.assertEqual((r["all_reached"], r["contacts"], r["feasible"]), ("true", "0", "true"), r)
            summary = json.load(open(os.path.join(out, "points", r["point"], "summary.json")))
            self.assertAlmostEqual(num(r["makespan_s"]), max(x["arrival_s"] for x in summary["robots"]), places=4)
            self.assertEqual(int(r["latency_p99_cycles"]), summary["accelerator"]["latency_cycles"]["p99"])

    def test_nsga2_search_spends_its_trial_budget_on_points_of_the_space(self):
        doc = dict(MAPPINGS, search={"kind": "nsga2", "trials": 6, "seed": 3})
        _, out, _ = self.sweep(doc)
        rows = read_csv(os.path.join(out, "points.csv"))
        self.assertGreaterEqual(len(rows), 1)
        self.assertLessEqual(len(rows), 6)
        combos = {(r["collision_unit.mapping"], r["collision_unit.count"], r["velocity_selector.mapping"],
                   r["cordic.mapping"]) for r in rows}
        self.assertEqual(len(combos), len(rows), "one row per distinct point")
        self.assertTrue(os.path.exists(os.path.join(out, "pareto.csv")))

    # -- beyond one machine --------------------------------------------------------
    def test_two_workers_sharing_a_postgresql_server_equal_one_process(self):
        # The coordinator only queues the points (-j 0) and two workers,
        # started before it (they wait for the queue), share them: which
        # worker gets which point is a race, but between them they take all
        # 16, and the coordinator's table is the one process's.
        doc = dict(MAPPINGS, workload={"generate": "random", "steps": 150, "seed": 5})
        _, ref, _ = self.sweep(doc, "single")
        with PostgreSQL(self.tmp) as pg:
            space = write_space(doc, self.tmp)
            common = ["--synth-cache", CACHE, "--no-progress", "--storage", pg.url]
            workers = [subprocess.Popen([MRCA, "explore", space, "--out", os.path.join(self.tmp, "worker%d" % k),
                                         "--worker", "-j", "1"] + common,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                       for k in range(2)]
            coord = subprocess.Popen([MRCA, "explore", space, "--out", os.path.join(self.tmp, "coord"), "-j", "0"]
                                     + common, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            werrs = [w.communicate(timeout=600)[1] for w in workers]
            _, cerr = coord.communicate(timeout=600)
            for w, werr in zip(workers, werrs):
                self.assertEqual(w.returncode, 0, werr)
            self.assertEqual(coord.returncode, 0, cerr)
        taken = 0
        for werr in werrs:
            summary = werr.split("mrca explore: ")[-1]
            taken += int(summary.split(" points measured")[0]) + int(summary.split(" reused, ")[1].split(" refused")[0])
        self.assertEqual(taken, 16, "the workers took every point between them: " + " | ".join(werrs))
        self.assertEqual(open(os.path.join(self.tmp, "coord", "points.csv")).read(),
                         open(os.path.join(ref, "points.csv")).read())

    def test_jobs_0_is_for_a_coordinator_with_a_storage_only(self):
        space = write_space(dict(MAPPINGS, workload={"generate": "random", "steps": 10, "seed": 5}), self.tmp)
        for extra in (["-j", "0"], ["-j", "0", "--worker", "--storage", "sqlite:///x.db"], ["-j", "-1"]):
            p = subprocess.run([MRCA, "explore", space, "--out", os.path.join(self.tmp, "o")] + extra,
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("--jobs", p.stderr)

    def test_a_process_that_loses_the_race_to_create_the_tables_retries(self):
        # Two processes on one new PostgreSQL database both CREATE TABLE; the
        # loser's error is a ProgrammingError (DuplicateTable), not an
        # IntegrityError. It retries; any other error goes through at once.
        sys.path.insert(0, os.path.join(ROOT, "explore"))
        from mrca_explore import study
        import psycopg2.errors
        import sqlalchemy.exc
        calls = []

        def lose_once():
            calls.append(1)
            if len(calls) == 1:
                raise sqlalchemy.exc.ProgrammingError("CREATE TABLE studies", {}, psycopg2.errors.DuplicateTable(
                    'relation "studies" already exists'))
            return "storage"

        self.assertEqual(study._retry(lose_once), "storage")
        self.assertEqual(len(calls), 2)
        calls.clear()

        def broken():
            calls.append(1)
            raise sqlalchemy.exc.ProgrammingError("SELECT", {}, psycopg2.errors.UndefinedTable("no such table"))

        with self.assertRaises(sqlalchemy.exc.ProgrammingError):
            study._retry(broken)
        self.assertEqual(len(calls), 1)

    def test_shipped_spaces_are_valid(self):
        spaces = sorted(glob.glob(os.path.join(ARCH, "spaces", "*.json")))
        self.assertGreaterEqual(len(spaces), 2)
        for s in spaces:
            p = run(["explore", s, "--dry-run"])
            self.assertEqual(p.returncode, 0, (s, p.stderr))
            self.assertIn(" points, ", p.stdout)


class PostgreSQL:
    """A real PostgreSQL server of Debian's package, on localhost, for one test."""

    def __init__(self, tmp):
        bins = sorted(glob.glob("/usr/lib/postgresql/*/bin/pg_ctl"))
        if not bins:
            raise unittest.SkipTest("PostgreSQL is not installed (Debian: postgresql)")
        self.bin = os.path.dirname(bins[-1])
        self.dir = os.path.join(tmp, "pg")
        self.port = free_port()
        self.url = "postgresql://mrca@127.0.0.1:%d/mrca" % self.port

    def _as_owner(self, args):
        if os.geteuid() == 0:  # the server refuses to run as root
            return ["runuser", "-u", "postgres", "--"] + args
        return args

    def __enter__(self):
        os.makedirs(self.dir)
        if os.geteuid() == 0:
            shutil.chown(self.dir, "postgres")
            os.chmod(os.path.dirname(self.dir), 0o755)
        subprocess.run(self._as_owner([os.path.join(self.bin, "initdb"), "-D", self.dir, "-U", "mrca",
                                       "--auth=trust"]), check=True, capture_output=True)
        subprocess.run(self._as_owner([os.path.join(self.bin, "pg_ctl"), "-D", self.dir, "-w", "-l",
                                       os.path.join(self.dir, "log"), "-o",
                                       "-p %d -k %s -c listen_addresses=127.0.0.1" % (self.port, self.dir),
                                       "start"]), check=True, capture_output=True)
        subprocess.run([os.path.join(self.bin, "createdb"), "-h", "127.0.0.1", "-p", str(self.port), "-U", "mrca",
                        "mrca"], check=True, capture_output=True)
        return self

    def __exit__(self, *exc):
        subprocess.run(self._as_owner([os.path.join(self.bin, "pg_ctl"), "-D", self.dir, "-m", "fast", "stop"]),
                       capture_output=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


if __name__ == "__main__":
    mrca_unittest.main(__name__)
