#!/usr/bin/env python3
"""Tests of the timed model through the real binary: `mrca eval step --impl tlm`
and `mrca accel` (docs/timing.md).

Usage: timed_cli_test.py MRCA_BINARY [TEST_NAME ...]
Python standard library only; ctest runs each test method on its own
(regress/unit/cli.cmake).
"""

import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

HERE = os.path.dirname(os.path.realpath(__file__))
ARCH = os.path.join(HERE, "..", "..", "arch")
MRCA = os.environ.get("MRCA_BIN", "")


# The regression's synth cache (regress/unit/cli.cmake): the synth tests'
# variants are the explore fixture's, which fills it with what Yosys gives
# (and checks that a cached result equals a fresh one). Unset: Yosys runs.
SYNTH_CACHE = os.environ.get("MRCA_TEST_SYNTH_CACHE", "")


def run(args, stdin_text="", timeout=120):
    return subprocess.run([MRCA] + args, input=stdin_text, capture_output=True, text=True, timeout=timeout)


def synth(args, timeout=900):
    return run(["synth"] + args + (["--cache", SYNTH_CACHE] if SYNTH_CACHE else []), timeout=timeout)


def random_step(rng, n):
    side = int((1.0 + 1.2 * n ** 0.5) * 2048)
    def r(lo, hi):
        return rng.randint(lo, hi)
    return {"robots": [{"x": r(-side // 2, side // 2), "y": r(-side // 2, side // 2),
                        "vx": r(-819, 819), "vy": r(-819, 819), "ax": r(-200, 200), "ay": r(-200, 200),
                        "tx": r(-side // 2, side // 2), "ty": r(-side // 2, side // 2),
                        "free_steps": r(0, 11)} for _ in range(n)]}


def lines_of(steps):
    return "".join(json.dumps(s) + "\n" for s in steps)


def write_temp(text, suffix=".jsonl"):
    return mrca_unittest.write_temp(text, suffix)


class TimedCli(unittest.TestCase):
    def test_eval_step_tlm_equals_golden_and_adds_cycles(self):
        rng = random.Random(5)
        steps = [random_step(rng, 4) for _ in range(40)]
        for policy in ("rvo", "thesis"):
            g = run(["eval", "step", "--policy", policy], lines_of(steps))
            t = run(["eval", "step", "--impl", "tlm", "--policy", policy], lines_of(steps))
            self.assertEqual(g.returncode, 0, g.stderr)
            self.assertEqual(t.returncode, 0, t.stderr)
            gl, tl = g.stdout.splitlines(), t.stdout.splitlines()
            self.assertEqual(len(gl), len(tl))
            for a, b in zip(gl, tl):
                a, b = json.loads(a), json.loads(b)
                self.assertGreater(b.pop("cycles"), 0)
                self.assertGreater(b.pop("latency_ns"), 0)
                self.assertEqual(a, b, "timed step differs from the golden step (%s)" % policy)

    def test_eval_step_tlm_shared_architecture_is_slower_with_same_commands(self):
        rng = random.Random(6)
        steps = lines_of([random_step(rng, 5) for _ in range(10)])
        par = [json.loads(l) for l in run(["eval", "step", "--impl", "tlm"], steps).stdout.splitlines()]
        one = [json.loads(l) for l in run(["eval", "step", "--impl", "tlm", "--arch",
                                           os.path.join(ARCH, "all_shared.json")], steps).stdout.splitlines()]
        self.assertEqual(len(par), 10)
        for a, b in zip(par, one):
            self.assertEqual(a["commands"], b["commands"])
            self.assertLess(a["cycles"], b["cycles"], "one shared unit of each kind must be slower")

    def test_neighbour_selection_adds_its_packet_time_and_keeps_the_golden_commands(self):
        rng = random.Random(7)
        for n in (2, 9):
            steps = lines_of([random_step(rng, n) for _ in range(20)])
            # k = 8 = N - 1 for 9 robots: every list is everyone, so the
            # commands and the controllers' work are today's; the step waits
            # for the block's packet instead of the target checker: one edge
            # to the first beat, n^2 + n + 2 cycles to the last list, one edge
            # to take it, in place of 2.
            k8 = write_temp(json.dumps({"max_neighbours": 8}), ".json")
            try:
                base = [json.loads(l) for l in run(["eval", "step", "--impl", "tlm"], steps).stdout.splitlines()]
                sel = run(["eval", "step", "--impl", "tlm", "--config", k8], steps)
                self.assertEqual(sel.returncode, 0, sel.stderr)
                sel = [json.loads(l) for l in sel.stdout.splitlines()]
                gold = [json.loads(l) for l in run(["eval", "step", "--config", k8], steps).stdout.splitlines()]
            finally:
                os.remove(k8)
            self.assertEqual(len(sel), 20)
            for a, b, g in zip(base, sel, gold):
                self.assertEqual(a["commands"], b["commands"])
                self.assertEqual(b["commands"], g["commands"])
                self.assertEqual(b["cycles"] - a["cycles"], n * n + n + 4 - 2, n)
        # fewer neighbours than robots: the golden commands still, fewer checks
        steps = lines_of([random_step(rng, 12) for _ in range(20)])
        k3 = write_temp(json.dumps({"max_neighbours": 3, "neighbour_radius": 4096}), ".json")
        try:
            sel = [json.loads(l) for l in run(["eval", "step", "--impl", "tlm", "--config", k3], steps).stdout.splitlines()]
            gold = [json.loads(l) for l in run(["eval", "step", "--config", k3], steps).stdout.splitlines()]
        finally:
            os.remove(k3)
        base = [json.loads(l) for l in run(["eval", "step", "--impl", "tlm"], steps).stdout.splitlines()]
        self.assertEqual([b["commands"] for b in sel], [g["commands"] for g in gold])
        self.assertLess(sum(b["counters"]["cd_ops"] for b in sel), sum(a["counters"]["cd_ops"] for a in base))

    def test_neighbour_selection_beyond_the_blocks_slots_is_refused_naming_the_field(self):
        steps = lines_of([random_step(random.Random(8), 4)])
        for cfg in ({"max_neighbours": 9}, {"neighbour_radius": 2048}):
            f = write_temp(json.dumps(cfg), ".json")
            try:
                p = run(["eval", "step", "--impl", "tlm", "--config", f], steps)
            finally:
                os.remove(f)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("max_neighbours", p.stderr)

    def test_eval_step_tlm_rejects_a_line_with_another_robot_count(self):
        rng = random.Random(7)
        p = run(["eval", "step", "--impl", "tlm"], lines_of([random_step(rng, 3), random_step(rng, 4)]))
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stdout.splitlines()), 1, "the first line's output stays written")
        err = p.stderr.splitlines()
        self.assertEqual(len(err), 1, p.stderr)
        self.assertIn("line 2", err[0])
        self.assertIn("robots", err[0])

    def test_eval_bad_architecture_file_names_the_field(self):
        bad = write_temp('{"collision_unit": {"mapping": "everywhere"}}', ".json")
        p = run(["eval", "step", "--impl", "tlm", "--arch", bad], "")
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("collision_unit.mapping", p.stderr)
        unknown = write_temp('{"colision_unit": {}}', ".json")
        p = run(["eval", "step", "--impl", "tlm", "--arch", unknown], "")
        self.assertEqual(p.returncode, 2)
        self.assertIn("colision_unit", p.stderr)
        for text, field in (('{"neighbour_select": {"lanes": 0}}', "neighbour_select.lanes"),
                            ('{"neighbour_select": {"lanes": 65}}', "neighbour_select.lanes"),
                            ('{"neighbour_select": {"lane": 2}}', "lane"),
                            ('{"cordic": {"rotations_per_stage": 0}}', "cordic.rotations_per_stage"),
                            ('{"cordic": {"rotations_per_stage": 17}}', "cordic.rotations_per_stage"),
                            ('{"cordic": {"micro_architecture": "word_serial", "rotations_per_stage": 2}}',
                             "cordic.rotations_per_stage"),
                            ('{"collision_unit": {"rotations_per_stage": 2}}', "rotations_per_stage"),
                            ('{"collision_unit": {"micro_architecture": "pipelined", "stages": 2}}',
                             "collision_unit.stages"),
                            ('{"collision_unit": {"micro_architecture": "pipelined", "stages": 7}}',
                             "collision_unit.stages"),
                            ('{"collision_unit": {"micro_architecture": "iterative", "stages": 4}}',
                             "collision_unit.stages"),
                            ('{"cordic": {"stages": 4}}', "stages")):
            bad = write_temp(text, ".json")
            p = run(["eval", "step", "--impl", "tlm", "--arch", bad], "")
            self.assertEqual(p.returncode, 2, text)
            self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
            self.assertIn(field, p.stderr)

    def test_arch_needs_impl_tlm(self):
        p = run(["eval", "step", "--arch", os.path.join(ARCH, "all_shared.json")], "")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--impl tlm", p.stderr)

    def test_accel_replays_states_and_reports_latency_and_utilisation(self):
        rng = random.Random(8)
        states = write_temp(lines_of([random_step(rng, 3) for _ in range(25)]))
        out = tempfile.mkdtemp()
        p = run(["accel", "--states", states, "--arch", os.path.join(ARCH, "all_shared.json"), "--out", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = [json.loads(l) for l in p.stdout.splitlines()]
        self.assertEqual(len(lines), 26)
        self.assertEqual([l["step"] for l in lines[:-1]], list(range(25)))
        report = lines[-1]["report"]
        self.assertEqual(report["steps"], 25)
        lat = report["latency_cycles"]
        self.assertLessEqual(lat["min"], lat["p50"])
        self.assertLessEqual(lat["p50"], lat["p99"])
        self.assertLessEqual(lat["p99"], lat["max"])
        self.assertEqual(lat["max"], max(l["cycles"] for l in lines[:-1]))
        self.assertEqual(report["deadline_misses"], 0)
        for u in report["units"]:
            self.assertLessEqual(u["utilisation_in_steps"], 1.0 + 1e-9, u["instance"])
        for name in ("report.json", "config.json", "trace.json"):
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        cfg = json.load(open(os.path.join(out, "config.json")))
        self.assertEqual(cfg["architecture"]["name"], "all-shared")
        self.assertIn("cordic", cfg["accelerator"])
        trace = json.load(open(os.path.join(out, "trace.json")))
        events = [e for e in trace["traceEvents"] if e["ph"] == "X"]
        self.assertEqual(len(events), report["steps"] + sum(u["transactions"] for u in report["units"]))

    def test_accel_beat_level_gives_the_closed_form_lines_report_and_trace(self):
        # thesis_parallel: every pool private, so the default run times them
        # all in closed form; --beat-level must not change one output byte.
        rng = random.Random(11)
        states = write_temp(lines_of([random_step(rng, 7) for _ in range(30)]))
        outs = []
        for extra in ([], ["--beat-level"]):
            out = tempfile.mkdtemp()
            p = run(["accel", "--states", states, "--arch", os.path.join(ARCH, "thesis_parallel.json"), "--out", out]
                    + extra)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "trace.json"), "rb") as f:
                outs.append((p.stdout, f.read()))
        self.assertEqual(outs[0][0], outs[1][0], "step lines or report differ")
        self.assertEqual(outs[0][1], outs[1][1], "trace.json differs")
        self.assertGreater(json.loads(outs[0][0].splitlines()[-1])["report"]["latency_cycles"]["max"], 0)

    def test_accel_counts_a_deadline_miss_when_the_period_is_too_short(self):
        rng = random.Random(9)
        states = write_temp(lines_of([random_step(rng, 6) for _ in range(10)]))
        p = run(["accel", "--states", states, "--arch", os.path.join(ARCH, "all_shared.json"), "--period", "1e-7"])
        self.assertEqual(p.returncode, 0, p.stderr)
        report = json.loads(p.stdout.splitlines()[-1])["report"]
        self.assertGreater(report["deadline_misses"], 0, "100 ns periods cannot be met by one shared unit")

    def test_accel_bad_states_file_names_line_and_field(self):
        rng = random.Random(10)
        states = write_temp(json.dumps(random_step(rng, 2)) + "\n" + '{"robots": [{"x": 1}]}\n')
        p = run(["accel", "--states", states])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("line 2", p.stderr)
        self.assertIn("robots[0]", p.stderr)
        p = run(["accel", "--states", "/no/such/states.jsonl"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("cannot read", p.stderr)

    def test_unbuildable_architecture_is_refused_naming_the_field_not_an_internal_error(self):
        # A shared selector serves no one robot, so it cannot call a robot's own CORDIC.
        arch = write_temp(json.dumps({"velocity_selector": {"mapping": "shared", "count": 1,
                                                            "micro_architecture": "fsm"},
                                      "cordic": {"mapping": "per_robot", "count": 1,
                                                 "micro_architecture": "parallel"}}), ".json")
        states = write_temp(json.dumps(random_step(random.Random(4), 3)) + "\n")
        for cmd in (["accel", "--states", states], ["accel", "--check", "--states", states], ["run", "--duration", "1"]):
            p = run(cmd + ["--arch", arch])
            self.assertEqual(p.returncode, 2, (cmd, p.stderr))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertIn("cordic.mapping: per_robot CORDIC needs per_robot velocity selectors", p.stderr)

    def test_accel_check_prints_the_effective_configuration_without_simulating(self):
        states = write_temp("".join(json.dumps(random_step(random.Random(6), 4)) + "\n" for _ in range(3)))
        p = run(["accel", "--check", "--states", states, "--arch", os.path.join(ARCH, "all_shared.json"),
                 "--policy", "thesis"])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.strip().splitlines()
        self.assertEqual(len(lines), 1, "one JSON line, no step results")
        c = json.loads(lines[0])
        self.assertEqual((c["robots"], c["steps"]), (4, 3))
        self.assertEqual(c["accelerator"]["policy"], "thesis")
        self.assertEqual(c["architecture"]["collision_unit"]["mapping"], "shared")
        self.assertEqual(c["architecture"]["collision_unit"]["latency"], 10, "iterative CD: 10 cycles")

    def test_synth_update_unit_reports_area_from_yosys(self):
        p = run(["synth", "update_unit", "--policy", "thesis"], timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        r = json.loads(p.stdout)
        self.assertEqual(r["target"], "xilinx")
        (b,) = r["blocks"]
        self.assertEqual(b["block"], "update_unit")
        self.assertEqual(b["parameters"], {"Pipelined": 0, "TFracBits": 0})
        self.assertGreater(b["lut"], 50)
        self.assertGreater(b["ff"], 50)
        self.assertEqual(b["dsp"], 2, "the iterative update unit reuses two multipliers")

    def test_synth_all_every_block_synthesises_and_totals_for_n_robots(self):
        p = synth(["all", "--robots", "3"])
        self.assertEqual(p.returncode, 0, p.stderr)
        r = json.loads(p.stdout)
        blocks = {b["block"]: b for b in r["blocks"]}
        # dispatch_collision_unit: each robot's two collision units behind rtl/src/unit_dispatch.v.
        self.assertEqual(set(blocks), {"update_unit", "collision_unit", "cordic_translate", "cordic_rotate",
                                       "velocity_selector", "robot_controller", "scheduler",
                                       "dispatch_collision_unit"})
        for b in blocks.values():
            # A dispatcher is a small mux and a queue; every other block has a datapath.
            floor = 0 if b["block"].startswith("dispatch_") else 50
            self.assertGreater(b["lut"], floor, b["block"])
            self.assertGreater(b["ff"], floor, b["block"])
        # The scheduler holds the 3 robots' controllers: more than 3 of them.
        self.assertEqual(r["scheduler_slots"], 3)
        self.assertEqual(blocks["scheduler"]["parameters"]["NMax"], 3)
        self.assertGreater(blocks["scheduler"]["lut"], 3 * blocks["robot_controller"]["lut"])
        t = r["accelerator"]
        # thesis-parallel, 3 robots: per robot 1 UM, n-1 = 2 CDs, 1 CORDIC (both channels), 1 selector;
        # one scheduler, its controllers inside it.
        self.assertEqual(t["units"], {"update_unit": 3, "collision_unit": 6, "cordic_translate": 3,
                                      "cordic_rotate": 3, "velocity_selector": 3, "robot_controller": 0,
                                      "scheduler": 1, "dispatch_collision_unit": 3})
        self.assertEqual(blocks["dispatch_collision_unit"]["parameters"],
                         {"Units": 2, "InW": 160, "OutW": 344, "Depth": 2})
        for k in ("lut", "ff", "dsp", "bram"):
            self.assertEqual(t[k], sum(t["units"][n] * blocks[n][k] for n in blocks), k)
        # The pools' arbiters and interconnect are blocks now: nothing left out.
        self.assertEqual(t["excludes"], [])

    def test_synth_scheduler_with_neighbour_selection_holds_the_block(self):
        # --config selecting neighbours: the scheduler is synthesised with
        # NbrSelect and the block inside it (docs/rtl_scheduler.md). The
        # nearest within 1 m: the explore suite's one-lane variant.
        cfg = write_temp(json.dumps({"max_neighbours": 1, "neighbour_radius": 2048}), ".json")
        try:
            p = synth(["scheduler", "--robots", "3", "--config", cfg])
            q = synth(["neighbour_select", "--robots", "3"])
        finally:
            os.remove(cfg)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(q.returncode, 0, q.stderr)
        (sched,) = json.loads(p.stdout)["blocks"]
        (nbr,) = json.loads(q.stdout)["blocks"]
        params = sched["parameters"]
        self.assertEqual((params["NMax"], params["NbrSelect"], params["NbrMaxNeighbours"], params["NbrRadius"],
                          params["NbrRadiusNone"]), (3, 1, 1, 2048, 0))
        self.assertEqual(nbr["parameters"], {"NMax": 3, "MaxNeighbours": 8})
        for k in ("lut", "ff", "dsp"):
            self.assertGreaterEqual(sched[k], nbr[k], k)

    def test_synth_refuses_more_neighbours_than_the_block_keeps(self):
        cfg = write_temp(json.dumps({"max_neighbours": 9}), ".json")
        try:
            p = run(["synth", "all", "--config", cfg])
        finally:
            os.remove(cfg)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("max_neighbours 9", p.stderr)

    def test_swarm_256_answers_256_robots_within_a_millisecond_at_200_mhz(self):
        # arch/swarm_256.json (8 distance lanes) and swarm_256_grid.json (the
        # spatial grid) with each robot's 8 nearest within 2 m: a crowded
        # random step and the circle's crowded moment (every robot near the
        # centre), the golden commands, under 200,000 cycles (1 ms at their
        # 5 ns clock). On the random step, spread over the floor, the grid
        # answers sooner. regress/bench/run_swarm_bench.py measures more.
        sys.path.insert(0, os.path.join(HERE, "..", "..", "explore"))
        from mrca_explore.workload import circle_steps, random_steps
        steps = random_steps(1, 256, 1) + circle_steps(1, 256, 10).splitlines(keepends=True)[-1]
        cfg = write_temp(json.dumps({"max_neighbours": 8, "neighbour_radius": 4096}), ".json")
        cycles = {}
        try:
            gold = run(["eval", "step", "--config", cfg], steps, timeout=600)
            self.assertEqual(gold.returncode, 0, gold.stderr)
            for arch in ("swarm_256.json", "swarm_256_grid.json"):
                timed = run(["eval", "step", "--impl", "tlm", "--arch", os.path.join(ARCH, arch),
                             "--config", cfg], steps, timeout=600)
                self.assertEqual(timed.returncode, 0, timed.stderr)
                for t, g, what in zip(timed.stdout.splitlines(), gold.stdout.splitlines(), ("random", "circle")):
                    t, g = json.loads(t), json.loads(g)
                    self.assertEqual(t["commands"], g["commands"], (arch, what))
                    self.assertLess(t["cycles"], 200000, (arch, what))
                    self.assertEqual(t["latency_ns"], 5 * t["cycles"], (arch, what))
                    cycles[(arch, what)] = t["cycles"]
        finally:
            os.remove(cfg)
        self.assertLess(cycles[("swarm_256_grid.json", "random")], cycles[("swarm_256.json", "random")])

    def test_sixteen_shared_controllers_answer_256_robots_within_a_millisecond(self):
        # arch/swarm_256_16_controllers.json: swarm_256's units, but 16
        # controllers reading the robots' states from the state memory
        # instead of one per robot. The golden commands, under 200,000 cycles
        # on the crowded random step and the circle's crowded moment.
        sys.path.insert(0, os.path.join(HERE, "..", "..", "explore"))
        from mrca_explore.workload import circle_steps, random_steps
        steps = random_steps(1, 256, 1) + circle_steps(1, 256, 10).splitlines(keepends=True)[-1]
        cfg = write_temp(json.dumps({"max_neighbours": 8, "neighbour_radius": 4096}), ".json")
        try:
            gold = run(["eval", "step", "--config", cfg], steps, timeout=600)
            self.assertEqual(gold.returncode, 0, gold.stderr)
            timed = run(["eval", "step", "--impl", "tlm", "--arch", os.path.join(ARCH, "swarm_256_16_controllers.json"),
                         "--config", cfg], steps, timeout=600)
            self.assertEqual(timed.returncode, 0, timed.stderr)
            for t, g, what in zip(timed.stdout.splitlines(), gold.stdout.splitlines(), ("random", "circle")):
                t, g = json.loads(t), json.loads(g)
                self.assertEqual(t["commands"], g["commands"], what)
                self.assertLess(t["cycles"], 200000, what)
        finally:
            os.remove(cfg)

    def test_synth_scheduler_with_shared_controllers_is_the_state_memory_scheduler(self):
        # 3 robots on 2 shared controllers: rtl/src/scheduler_shared.v, whose
        # one target checker takes 2 DSPs (a controller per robot: 2 each).
        # The explore suite's point of thesis_parallel with 2 controllers:
        # one synthesis for both.
        doc = dict(json.load(open(os.path.join(ARCH, "thesis_parallel.json"))), controllers=2)
        arch = write_temp(json.dumps(doc), ".json")
        try:
            p = synth(["scheduler", "--arch", arch, "--robots", "3"])
            self.assertEqual(p.returncode, 0, p.stderr)
            blocks = {b["block"]: b for b in json.loads(p.stdout)["blocks"]}
            self.assertEqual(blocks["scheduler"]["dsp"], 2, blocks["scheduler"])
            self.assertGreater(blocks["scheduler"]["lut"], 1000)
            self.assertGreater(blocks["scheduler"]["lutram"], 0, "the prediction and command banks")
            bad = write_temp(json.dumps({"name": "four-checkers", "controllers": 4, "target_checkers": 4}), ".json")
            try:
                q = run(["synth", "scheduler", "--arch", bad, "--robots", "16"])
                self.assertEqual(q.returncode, 2, q.stderr)
                self.assertEqual(len(q.stderr.splitlines()), 1, q.stderr)
                self.assertIn("target_checkers 4", q.stderr)
            finally:
                os.remove(bad)
        finally:
            os.remove(arch)

    def test_synth_refuses_a_netlist_with_a_latch_naming_yosys_error(self):
        # mrca synth's own script, run by the real Yosys on a module with a
        # latch instead of the block: no area, one line with Yosys' error.
        tmp = tempfile.mkdtemp()
        try:
            latch = os.path.join(tmp, "latchy.v")
            with open(latch, "w") as f:
                f.write("module latchy(input en, input d, output reg q);\n"
                        "  always @* if (en) q = d;\nendmodule\n")
            wrapper = os.path.join(tmp, "yosys")
            with open(wrapper, "w") as f:
                # mrca calls `yosys -V`, then `yosys -q -l LOG -s SCRIPT`.
                f.write("#!/bin/sh\n"
                        "for a in \"$@\"; do s=\"$a\"; done\n"
                        f"case \"$s\" in *.ys) sed -i -e '1i read_verilog {latch}' -e '/^read_verilog -sv/d' "
                        "-e '/^chparam/d' -e 's/-top [a-z_]*/-top latchy/' \"$s\";; esac\n"
                        f"exec {shutil.which('yosys')} \"$@\"\n")
            os.chmod(wrapper, 0o755)
            p = run(["synth", "update_unit", "--yosys", wrapper], timeout=300)
            self.assertEqual(p.returncode, 2, p.stderr)
            progress, error = p.stderr.splitlines()
            self.assertEqual(progress, "mrca synth: update_unit (synth_xilinx) ... failed")
            self.assertIn("mrca synth: update_unit: yosys failed: ERROR: Assertion failed: selection is not empty: "
                          "t:LD*", error)
            self.assertEqual(p.stdout, "", "no area for a netlist that fails its checks")
        finally:
            shutil.rmtree(tmp)

    def test_synth_unknown_block_is_one_error_line(self):
        p = run(["synth", "warp_drive"])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("warp_drive", p.stderr)


if __name__ == "__main__":
    mrca_unittest.main(__name__)
