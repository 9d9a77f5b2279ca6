#!/usr/bin/env python3
"""RTL swap in the closed loop (docs/bridge.md "Swapping RTL into a run").

Usage: rtl_swap_test.py MRCA_BINARY [TEST_NAME ...]
       (or MRCA_BIN=... rtl_swap_test.py [TEST_NAME ...])

`mrca run --rtl um,cd,cordic,vs,controller,scheduler` (or `all`) runs the
update and collision units, the CORDIC channels and the velocity selectors
as their Verilated twins behind the AT transactor (rtl::RtlUnit), and the
scheduler with its robot controllers as the Verilated rtl/src/scheduler.v
behind the initiator-side transactor (rtl::RtlControlPlane). The RTL is bit-
and cycle-exact with the TLM, so the closed loop must not see the swap at all:
all-TLM, each block alone and the mixes give the same
trajectories.csv bytes (positions, commands and the time each answer came
back), the same summary.json but for impl and the wall-clock fields, and
the same transaction trace (every unit transaction's start and duration).
Python standard library only.
"""

import csv
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402
import random_steps  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
HERE = os.path.dirname(os.path.abspath(__file__))
ARCH = os.path.join(HERE, "..", "..", "arch")
WALL_FIELDS = ("wall_s", "real_time_factor")
BLOCKS = {"um": "update_unit", "cd": "collision_unit", "cordic": "cordic", "vs": "velocity_selector",
          "controller": "robot_controller", "scheduler": "scheduler"}
CONTROL = "controller,scheduler"
MIXES = ("um", "cd", "cordic", "vs", "um,cd", "cordic,vs", "um,cd,cordic,vs", CONTROL, "um,cd," + CONTROL, "all")
# A shared CORDIC pool: the RTL selector (own cores) is refused there.
SHARED_MIXES = ("um,cd", "um,cd,cordic", CONTROL, "um,cd,cordic," + CONTROL)


def rtl_blocks(mix):
    return list(BLOCKS) if mix == "all" else mix.split(",")


def mrca(args, timeout=300):
    return subprocess.run([MRCA] + args, capture_output=True, text=True, timeout=timeout)


def trace_events(path):
    """The trace's transactions, thread ids replaced by unit names (ids are
    handed out in order of first record, which is not part of the timing)."""
    with open(path) as f:
        ev = json.load(f)["traceEvents"]
    names = {(e["pid"], e["tid"]): e["args"]["name"] for e in ev if e.get("name") == "thread_name"}
    procs = {e["pid"]: e["args"]["name"] for e in ev if e.get("name") == "process_name"}
    out = []
    for e in ev:
        if e.get("ph") == "M":
            continue
        e = dict(e)
        e["tid"] = names.get((e["pid"], e["tid"]))
        e["pid"] = procs.get(e["pid"], e["pid"])
        out.append(e)
    return out


def without_selector_cordic_calls(events):
    """The TLM selector calls the robot's CORDIC pool; the RTL one its own cores,
    which the trace does not see. Drops the CORDIC transactions inside a
    selection of the same robot (per-robot pools: "r<i>_cordic...",
    "r<i>_velocity_selector...")."""
    def robot(e):
        return e["tid"].split(".")[-1].split("_")[0]
    spans = [(robot(e), e["ts"], e["ts"] + e["dur"]) for e in events if "velocity_selector" in e["tid"]]
    eps = 1e-6  # us; the trace's times are decimal microseconds

    def inside(e):
        return any(r == robot(e) and a - eps <= e["ts"] and e["ts"] + e["dur"] <= b + eps for r, a, b in spans)
    return [e for e in events if not ("_cordic" in e["tid"] and inside(e))]


def canonical(events):
    # Which of a pool's identical units took one of several requests granted
    # at the same edge follows SystemC's delta order, which a swap may change;
    # the time, duration, robot and unit kind of every transaction may not.
    def strip(e):
        return {k: v for k, v in e.items() if k != "tid"} if e.get("ph") == "X" else e
    return sorted(json.dumps(strip(e), sort_keys=True) for e in events)


class RtlSwapTest(mrca_unittest.SceneCase):
    tmp_prefix = "mrca-rtl-swap-"

    def run_one(self, tag, scene, extra):
        out = os.path.join(self.tmp, tag.replace(",", "_"))
        args = ["run"] + ([scene] if scene else []) + ["--out", out, "--no-plot", "--log-level", "error"] + extra
        p = mrca(args)
        self.assertEqual(p.returncode, 0, "mrca %s: %s" % (" ".join(args), p.stderr))
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(out, "trajectories.csv"), "rb") as f:
            csv = f.read()
        events = trace_events(os.path.join(out, "trace.json"))
        return summary, csv, events

    def assert_swap_invisible(self, scene=None, extra=(), mixes=MIXES):
        extra = list(extra)
        ref_sum, ref_csv, ref_trace = self.run_one("tlm", scene, extra)
        self.assertEqual(set(ref_sum["impl"].values()), {"tlm"})
        self.assertGreater(len(ref_trace), 0)
        for mix in mixes:
            s, csv, trace = self.run_one("rtl_" + mix, scene, extra + ["--rtl", mix])
            blocks = rtl_blocks(mix)
            for opt, block in BLOCKS.items():
                self.assertEqual(s["impl"][block], "rtl" if opt in blocks else "tlm", mix)
            self.assertTrue(csv == ref_csv, "--rtl %s: trajectories.csv differs from all-TLM" % mix)
            expected_trace = without_selector_cordic_calls(ref_trace) if "vs" in blocks else ref_trace
            a = {k: v for k, v in ref_sum.items() if k not in WALL_FIELDS + ("impl",)}
            b = {k: v for k, v in s.items() if k not in WALL_FIELDS + ("impl",)}
            a["trace"] = dict(a["trace"], events=len(expected_trace))
            self.assertEqual(a, b, "--rtl %s: summary.json differs from all-TLM" % mix)
            self.assertTrue(canonical(trace) == canonical(expected_trace),
                            "--rtl %s: transaction trace differs from all-TLM" % mix)

    # ------------------------------------------------------------ equivalence

    def test_rtl_swap_default_scene_identical_trajectories(self):
        self.assert_swap_invisible()

    def test_rtl_swap_circle_8_rvo_identical_trajectories(self):
        self.assert_swap_invisible(self.scene("circle", "--robots", "8"), ["--policy", "rvo"])

    def test_rtl_swap_circle_4_thesis_identical_trajectories(self):
        self.assert_swap_invisible(self.scene("circle", "--robots", "4"), ["--policy", "thesis"])

    # Neighbour selection: the built rvo_nbr scheduler (rtl/variants.cmake),
    # each robot's 4 nearest within 2 m.
    NEIGHBOURS = {"max_neighbours": 4, "neighbour_radius": 4096}

    # A JSON file `name` in the test's directory holding `doc`.
    def write_json(self, name, doc):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def neighbour_config(self):
        return self.write_json("neighbours.json", self.NEIGHBOURS)

    def test_rtl_swap_circle_8_neighbour_selection_identical_trajectories(self):
        self.assert_swap_invisible(self.scene("circle", "--robots", "8"), ["--config", self.neighbour_config()],
                                   mixes=(CONTROL, "all"))

    def test_rtl_swap_eval_step_neighbour_selection_equals_golden_with_tlm_cycles(self):
        # The RTL scheduler's neighbour_select and the controllers' masks: the
        # golden commands and counters (fewer CD operations than without
        # selection), the TLM's cycles; seed 9000 + n.
        cfg = self.neighbour_config()
        for n in (2, 3, 8):
            lines = self.random_steps(9000 + n, n, 300)
            out = {}
            for impl, extra in (("golden", []), ("tlm", []), ("control", ["--rtl", CONTROL]), ("rtl", []),
                                ("all-robots", [])):
                args = ["eval", "step", "--impl", "tlm" if impl == "control" else
                        ("golden" if impl == "all-robots" else impl)] + extra
                if impl != "all-robots":
                    args += ["--config", cfg]
                p = subprocess.run([MRCA] + args, input=lines, capture_output=True, text=True, timeout=600)
                self.assertEqual(p.returncode, 0, impl + ": " + p.stderr)
                out[impl] = p.stdout.splitlines()
                self.assertEqual(len(out[impl]), 300, impl)
            fewer = 0
            for k in range(300):
                where = "n=%d seed %d step line %d" % (n, 9000 + n, k + 1)
                self.assertEqual(out["control"][k], out["tlm"][k], where + ": --rtl controller,scheduler differs")
                self.assertEqual(out["rtl"][k], out["tlm"][k], where + ": --impl rtl differs from --impl tlm")
                r = json.loads(out["rtl"][k])
                r.pop("cycles")
                r.pop("latency_ns")
                self.assertEqual(r, json.loads(out["golden"][k]), where + ": --impl rtl differs from golden")
                every = json.loads(out["all-robots"][k])
                fewer += r["counters"]["cd_ops"] < every["counters"]["cd_ops"]
            if n == 8:
                self.assertGreater(fewer, 0, "selection never saved a collision-unit check at n=8")

    def test_rtl_swap_error_neighbour_selection_not_built(self):
        cfg = self.write_json("k3.json", {"max_neighbours": 3, "neighbour_radius": 4096})
        self.assert_bad(["--config", cfg, "--rtl", CONTROL], "--rtl controller,scheduler:",
                        "max_neighbours 3, neighbour_radius 4096", "Policy=1 NMax=8 NbrSelect=1 NbrMaxNeighbours=4")

    def test_rtl_swap_pipelined_shared_pools_identical_trajectories(self):
        # Shared pools of II-1 units: the arbiter sees END_REQ in the same delta as with TLM.
        self.assert_swap_invisible(self.scene("circle", "--robots", "8"),
                                   ["--arch", os.path.join(ARCH, "pipelined_shared.json")], mixes=SHARED_MIXES)

    def test_rtl_swap_word_serial_cordic_pipelined_units_identical_trajectories(self):
        # Per-robot pools of the other micro-architectures: pipelined UM, two
        # pipelined CDs per robot (more pairs than units), word-serial CORDIC
        # (the selector's own cores word-serial too).
        self.assert_swap_invisible(self.scene("circle", "--robots", "6"),
                                   ["--arch", os.path.join(ARCH, "serial_cordic.json")],
                                   mixes=("um,cd", "cordic,vs", "um,cd,cordic,vs", CONTROL, "all"))

    def test_rtl_swap_fast_3_three_stage_cd_four_rotations_per_stage_identical_trajectories(self):
        # arch/fast_3.json: 3-stage collision units, the CORDIC cores (the
        # selectors' too) with four micro-rotations per register stage under
        # the overlapped controller schedule; the Verilated schedulers are sequential, so the control
        # plane stays TLM here (the accelerator top checks it in RTL).
        self.assert_swap_invisible(self.scene("circle", "--robots", "4"),
                                   ["--arch", os.path.join(ARCH, "fast_3.json")],
                                   mixes=("um,cd", "cordic,vs", "um,cd,cordic,vs"))
        self.assert_bad(["--arch", os.path.join(ARCH, "fast_3.json"), "--rtl", CONTROL],
                        "--rtl controller,scheduler:", "controller_schedule overlapped")

    def test_rtl_swap_all_shared_identical_trajectories(self):
        self.assert_swap_invisible(self.scene("circle", "--robots", "8"),
                                   ["--arch", os.path.join(ARCH, "all_shared.json")], mixes=SHARED_MIXES)

    # Shared controllers (rtl/src/scheduler_shared.v): 4 controllers read 12
    # robots' states from the state memory; contended shared pools.
    SHARED_CONTROLLERS = {"name": "shared-controllers-4", "clock_ns": 5, "controllers": 4, "state_read_cycles": 1,
                          "update_unit": {"mapping": "shared", "count": 2, "micro_architecture": "pipelined"},
                          "collision_unit": {"mapping": "shared", "count": 4, "micro_architecture": "pipelined"},
                          "velocity_selector": {"mapping": "shared", "count": 2, "micro_architecture": "fsm"},
                          "cordic": {"mapping": "shared", "count": 2, "micro_architecture": "parallel"}}

    def write_arch(self, arch):
        return self.write_json(arch["name"] + ".json", arch)

    def test_rtl_swap_shared_controllers_circle_12_identical_trajectories(self):
        self.assert_swap_invisible(self.scene("circle", "--robots", "12"),
                                   ["--arch", self.write_arch(self.SHARED_CONTROLLERS)],
                                   mixes=[CONTROL, "um,cd," + CONTROL])

    def eval_lines(self, lines, args):
        p = subprocess.run([MRCA, "eval", "step", "--impl", "tlm"] + args, input=lines, capture_output=True,
                           text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout.splitlines()

    def test_rtl_swap_eval_step_contended_shared_pools_identical_cycles(self):
        # Two selectors for 8 robots (a controller each) or for 4 shared
        # controllers of 16: a unit freed by a result taken at an edge must be
        # free for that edge's grant with the RTL controllers too (the bridge
        # annotates END_RESP as the TLM controller does; sent after the edge's
        # other activity, some steps took 19 cycles more or less).
        wired = dict(self.SHARED_CONTROLLERS, name="contended-pools")
        del wired["controllers"], wired["state_read_cycles"]
        for arch, n in ((wired, 8), (self.SHARED_CONTROLLERS, 16)):
            lines = self.random_steps(7100 + n, n, 60)
            args = ["--arch", self.write_arch(arch)]
            ref, got = self.eval_lines(lines, args), self.eval_lines(lines, args + ["--rtl", CONTROL])
            self.assertEqual(len(ref), 60)
            for k, (x, y) in enumerate(zip(ref, got)):
                self.assertEqual(x, y, "%s n=%d: step line %d differs" % (arch["name"], n, k + 1))

    def test_rtl_swap_shared_controllers_next_free_and_neighbours_circle_12_identical_trajectories(self):
        # next_free dispatch; and each robot's 4 nearest within 2 m (interleaved).
        self.assert_swap_invisible(self.scene("circle", "--robots", "12"),
                                   ["--arch", self.write_arch(dict(self.SHARED_CONTROLLERS, name="next-free",
                                                                   controller_dispatch="next_free"))],
                                   mixes=[CONTROL])
        self.assert_swap_invisible(self.scene("circle", "--robots", "12"),
                                   ["--arch", self.write_arch(self.SHARED_CONTROLLERS), "--config",
                                    self.neighbour_config()], mixes=[CONTROL])

    def test_rtl_swap_swarm_256_16_controllers_equal_tlm_cycles_and_golden_commands(self):
        # arch/swarm_256_16_controllers.json as shipped (next_free, 8 lanes),
        # each robot's 8 nearest within 2 m: a crowded random step and the
        # circle's crowded moment, through the Verilated 256-robot scheduler.
        sys.path.insert(0, os.path.join(HERE, "..", "..", "explore"))
        from mrca_explore.workload import circle_steps, random_steps as crowd
        lines = crowd(1, 256, 1) + circle_steps(1, 256, 10).splitlines(keepends=True)[-1]
        cfg = self.write_json("k8.json", {"max_neighbours": 8, "neighbour_radius": 4096})
        args = ["--arch", os.path.join(ARCH, "swarm_256_16_controllers.json"), "--config", cfg]
        gold = subprocess.run([MRCA, "eval", "step", "--config", cfg], input=lines, capture_output=True, text=True,
                              timeout=600)
        self.assertEqual(gold.returncode, 0, gold.stderr)
        ref, got = self.eval_lines(lines, args), self.eval_lines(lines, args + ["--rtl", CONTROL])
        self.assertEqual(len(got), 2)
        for x, y, g in zip(ref, got, gold.stdout.splitlines()):
            self.assertEqual(x, y)
            self.assertEqual(json.loads(y)["commands"], json.loads(g)["commands"])
            self.assertLess(json.loads(y)["cycles"], 200000)

    # Make way (the rvo_mw scheduler, n16c4_mw with shared controllers;
    # make_way's defaults): regress/unit's ring scene, a robot outside a
    # ring of five parked robots at 0.45 m round its target. After its wait
    # it detours (6.9 s) and the parked robot in its way steps aside; 8 s of
    # robot time hold the first steps aside.
    MAKE_WAY = {"make_way": {"enabled": True}}

    def ring_scene(self):
        robots = [{"id": 0, "start": [-1.5, 0.02], "target": [0, 0]}]
        for k in range(5):
            a = 2 * math.pi * k / 5
            p = [0.45 * math.cos(a), 0.45 * math.sin(a)]
            robots.append({"id": k + 1, "start": p, "target": p})
        return self.write_json("ring.json", {"name": "make-way-ring", "duration_s": 8, "control_period_s": 0.1,
                                             "robots": robots})

    def parked_moved(self, trajectories):
        # Whether some parked robot (ids 1..5) left its start by over 1 cm.
        rows = list(csv.DictReader(io.StringIO(trajectories.decode())))
        start = {}
        moved = False
        for r in rows:
            rid = r["robot"]
            if rid == "0":
                continue
            pos = (float(r["x_m"]), float(r["y_m"]))
            start.setdefault(rid, pos)
            moved |= math.hypot(pos[0] - start[rid][0], pos[1] - start[rid][1]) > 0.01
        return moved

    def test_rtl_swap_make_way_ring_identical_trajectories_and_parked_robots_step_aside(self):
        scene, cfg = self.ring_scene(), self.write_json("make_way.json", self.MAKE_WAY)
        self.assert_swap_invisible(scene, ["--config", cfg], mixes=(CONTROL, "all"))
        # Not vacuous: with make way the parked robots move, without it they do not.
        _, on, _ = self.run_one("mw_on", scene, ["--config", cfg])
        _, off, _ = self.run_one("mw_off", scene, [])
        self.assertTrue(self.parked_moved(on), "no parked robot made way")
        self.assertFalse(self.parked_moved(off), "a parked robot moved without make way")

    def test_rtl_swap_make_way_shared_controllers_ring_identical_trajectories(self):
        extra = ["--arch", self.write_arch(self.SHARED_CONTROLLERS), "--config",
                 self.write_json("make_way.json", self.MAKE_WAY)]
        self.assert_swap_invisible(self.ring_scene(), extra, mixes=(CONTROL,))
        _, on, _ = self.run_one("mw_shared", self.ring_scene(), extra + ["--rtl", CONTROL])
        self.assertTrue(self.parked_moved(on), "no parked robot made way")

    def test_rtl_swap_error_make_way_not_built(self):
        # Make way at other parameters, or with neighbour selection: no built scheduler has it.
        for doc, needle in (({"make_way": {"enabled": True, "offset": 300}}, "make_way.offset 300"),
                            ({"make_way": {"enabled": True, "reach_r2": 1000000}}, "make_way.reach_r2 1000000"),
                            (dict(self.MAKE_WAY, **self.NEIGHBOURS), "with make_way")):
            cfg = self.write_json("mw_bad.json", doc)
            self.assert_bad(["--config", cfg, "--rtl", CONTROL], "--rtl controller,scheduler:", needle)
        nf = self.write_arch(dict(self.SHARED_CONTROLLERS, name="next-free-mw", controller_dispatch="next_free"))
        self.assert_bad(["--arch", nf, "--config", self.write_json("mw.json", self.MAKE_WAY), "--rtl", CONTROL],
                        "--rtl controller,scheduler:", "make_way", "no Verilated shared scheduler")

    # ------------------------------------------------------------ eval step, accel

    random_steps = staticmethod(random_steps.random_steps)

    def test_rtl_swap_eval_step_identical_results_and_cycles(self):
        # Each line: the step's commands and counters and its cycles; seed 5000 + n replays.
        for policy in ("rvo", "thesis"):
            for n in (2, 3, 8):
                lines = self.random_steps(5000 + n, n, 150)
                ref = subprocess.run([MRCA, "eval", "step", "--impl", "tlm", "--policy", policy], input=lines,
                                     capture_output=True, text=True, timeout=300)
                self.assertEqual(ref.returncode, 0, ref.stderr)
                for mix in ("um,cd", "cordic", "vs", "um,cd,cordic,vs", CONTROL):
                    p = subprocess.run([MRCA, "eval", "step", "--impl", "tlm", "--policy", policy, "--rtl", mix],
                                       input=lines, capture_output=True, text=True, timeout=300)
                    self.assertEqual(p.returncode, 0, p.stderr)
                    a, b = ref.stdout.splitlines(), p.stdout.splitlines()
                    self.assertEqual(len(a), 150)
                    for k, (x, y) in enumerate(zip(a, b)):
                        self.assertEqual(x, y, "%s n=%d seed %d --rtl %s: step line %d differs" %
                                         (policy, n, 5000 + n, mix, k + 1))

    def eval_step_impl_rtl_equals_golden_and_tlm(self, policy):
        # The whole accelerator in RTL (every block, TLM arbiters): its commands
        # and counters are the golden step's, its cycles the TLM's; seed 7000 + n.
        for n in (2, 3, 8):
            lines = self.random_steps(7000 + n, n, 1000)
            out = {}
            for impl in ("golden", "tlm", "rtl"):
                p = subprocess.run([MRCA, "eval", "step", "--impl", impl, "--policy", policy], input=lines,
                                   capture_output=True, text=True, timeout=600)
                self.assertEqual(p.returncode, 0, p.stderr)
                out[impl] = p.stdout.splitlines()
                self.assertEqual(len(out[impl]), 1000, impl)
            for k, (g, t, r) in enumerate(zip(out["golden"], out["tlm"], out["rtl"])):
                where = "%s n=%d seed %d step line %d" % (policy, n, 7000 + n, k + 1)
                self.assertEqual(r, t, where + ": --impl rtl differs from --impl tlm")
                rj = json.loads(r)
                self.assertGreater(rj.pop("cycles"), 0, where)
                rj.pop("latency_ns")
                self.assertEqual(rj, json.loads(g), where + ": --impl rtl differs from golden")

    def test_rtl_eval_step_impl_rtl_rvo_1000_random_steps_per_n_equal_golden_with_tlm_cycles(self):
        self.eval_step_impl_rtl_equals_golden_and_tlm("rvo")

    def test_rtl_eval_step_impl_rtl_thesis_1000_random_steps_per_n_equal_golden_with_tlm_cycles(self):
        self.eval_step_impl_rtl_equals_golden_and_tlm("thesis")

    def test_rtl_swap_accel_identical_report(self):
        states = os.path.join(self.tmp, "states.jsonl")
        with open(states, "w") as f:
            f.write(self.random_steps(77, 4, 100))
        outs = {}
        mix = "um,cd,cordic,vs"
        for m in ("", mix):
            p = mrca(["accel", "--states", states] + (["--rtl", m] if m else []))
            self.assertEqual(p.returncode, 0, p.stderr)
            lines = p.stdout.splitlines()
            report = json.loads(lines[-1])["report"]
            rtl = "rtl" if m else "tlm"
            self.assertEqual(report["impl"], {"update_unit": rtl, "collision_unit": rtl, "cordic": rtl,
                                              "velocity_selector": rtl, "robot_controller": "tlm",
                                              "scheduler": "tlm"})
            del report["impl"]
            # The RTL selector's CORDIC calls stay inside it: the CORDIC pools
            # see only the path planners' (compared in the closed-loop tests).
            report["units"] = [u for u in report["units"] if "cordic" not in u["instance"]]
            report["arbiters"] = [a for a in report["arbiters"] if "cordic" not in a["arbiter"]]
            outs[m] = (lines[:-1], report)
        self.assertEqual(outs[""], outs[mix])

    def test_rtl_swap_error_eval_and_accel(self):
        p = subprocess.run([MRCA, "eval", "step", "--impl", "tlm", "--rtl", "controller"], input="",
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.strip(),
                         "mrca eval: --rtl controller: the RTL robot controllers sit inside the RTL scheduler "
                         "(rtl/src/scheduler.v); swap both: --rtl controller,scheduler")
        p = subprocess.run([MRCA, "eval", "step", "--rtl", "um"], input="", capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--rtl needs --impl tlm", p.stderr)
        states = os.path.join(self.tmp, "states.jsonl")
        with open(states, "w") as f:
            f.write(self.random_steps(1, 2, 1))
        p = mrca(["accel", "--states", states, "--rtl", "all", "--arch", os.path.join(ARCH, "all_shared.json")])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--rtl vs:", p.stderr)
        # More robots than the verilated scheduler holds: the line's field.
        p = subprocess.run([MRCA, "eval", "step", "--impl", "rtl"], input=self.random_steps(1, 9, 1),
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.strip(), "mrca eval: line 1: robots: --rtl controller,scheduler: 9 robots; the RTL "
                                           "scheduler holds at most 8 (rtl/variants.cmake NMax)")

    # ------------------------------------------------------------ waveforms

    def assert_fst(self, path, active):
        """An FST file; with gtkwave's fst2vcd installed, its signals too (an
        active unit was clocked: many time steps)."""
        with open(path, "rb") as f:
            head = f.read(9)
        self.assertEqual(len(head), 9, path)
        self.assertEqual(head[0], 0, "%s: not an FST file (header block)" % path)
        fst2vcd = shutil.which("fst2vcd")  # gtkwave, when installed: the signals themselves
        if fst2vcd:
            vcd = subprocess.run([fst2vcd, path], capture_output=True, text=True, timeout=60).stdout
            self.assertIn("aclk", vcd)
            if active:
                self.assertGreater(vcd.count("\n#"), 10, path)

    def test_rtl_swap_run_says_which_blocks_ran_as_rtl(self):
        out = os.path.join(self.tmp, "say")
        p = mrca(["run", "--out", out, "--no-plot", "--duration", "0.5", "--rtl", "cd,vs"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("as Verilated RTL    collision_unit, velocity_selector (the rest TLM)", p.stdout)
        p = mrca(["run", "--out", out, "--no-plot", "--duration", "0.5", "--rtl", "all"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("as Verilated RTL    all blocks", p.stdout)
        p = mrca(["run", "--out", out, "--no-plot", "--duration", "0.5"])
        self.assertNotIn("Verilated", p.stdout)

    def test_rtl_swap_run_help_lists_every_block_the_build_swaps(self):
        # The help once said "this build has um, cd, cordic and vs" while
        # controller and scheduler swapped too: it must name exactly the
        # blocks whose swap this suite checks (BLOCKS, all of them in `all`).
        p = mrca(["run", "--help"])
        self.assertEqual(p.returncode, 0, p.stderr)
        text = " ".join(p.stdout.split())
        m = re.search(r"this build has ([a-z, ]+?);", text)
        self.assertIsNotNone(m, "no 'this build has ...;' in: " + text)
        listed = re.split(r", | and ", m.group(1))
        self.assertEqual(sorted(listed), sorted(BLOCKS), m.group(0))
        m = re.search(r"comma-separated of ([a-z, ]+?),? or all", text)
        self.assertIsNotNone(m, text)
        self.assertEqual(sorted(m.group(1).split(", ")), sorted(BLOCKS), m.group(0))
        # accel and eval step take the same list (test_rtl_swap_eval_step_... swaps CONTROL).
        for command in (["accel", "--help"], ["eval", "--help"]):
            p = mrca(command)
            self.assertEqual(p.returncode, 0, p.stderr)
            text = " ".join(p.stdout.split())
            m = re.search(r"RTL twins \(([a-z, ]+); as mrca run --rtl\)", text)
            self.assertIsNotNone(m, " ".join(command) + ": " + text)
            self.assertEqual(sorted(m.group(1).split(", ")), sorted(BLOCKS), " ".join(command))

    def test_rtl_swap_trace_rtl_one_fst_per_unit_and_same_trajectories(self):
        scene = self.scene("circle", "--robots", "3")
        base = self.run_one("plain", scene, ["--rtl", "um,cd,cordic,vs", "--duration", "1"])
        waves = os.path.join(self.tmp, "w.fst")
        traced = self.run_one("traced", scene, ["--rtl", "um,cd,cordic,vs", "--duration", "1", "--trace-rtl", waves])
        self.assertTrue(base[1] == traced[1], "--trace-rtl changed trajectories.csv")
        files = sorted(f for f in os.listdir(self.tmp) if f.startswith("w.") and f.endswith(".fst"))
        # 3 robots: per robot 1 UM, n-1 = 2 CDs, one CORDIC (two channels), 1 selector.
        self.assertEqual(len(files), 3 * (1 + 2 + 2 + 1), files)
        self.assertIn("w.accelerator.r0_update_unit0.fst", files)
        self.assertIn("w.accelerator.r2_cordic0_rotate.fst", files)
        for f in files:  # every robot predicts on its update unit every step
            self.assert_fst(os.path.join(self.tmp, f), active="update_unit" in f)

    def test_rtl_swap_trace_rtl_writes_the_scheduler_with_its_controllers(self):
        scene = self.scene("circle", "--robots", "3")
        waves = os.path.join(self.tmp, "c.fst")
        base = self.run_one("plain", scene, ["--duration", "1"])
        traced = self.run_one("traced", scene, ["--rtl", CONTROL, "--duration", "1", "--trace-rtl", waves])
        self.assertTrue(base[1] == traced[1], "--trace-rtl changed trajectories.csv")
        files = sorted(f for f in os.listdir(self.tmp) if f.startswith("c.") and f.endswith(".fst"))
        self.assertEqual(files, ["c.accelerator.scheduler.fst"])
        self.assert_fst(os.path.join(self.tmp, files[0]), active=True)

    def test_rtl_swap_eval_trace_rtl_writes_the_block(self):
        waves = os.path.join(self.tmp, "e.fst")
        p = subprocess.run([MRCA, "eval", "cordic", "--impl", "rtl", "--trace-rtl", waves],
                           input='{"mode":"rotate","x":16384,"y":0,"phase":6434}\n', capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assert_fst(os.path.join(self.tmp, "e.cordic_translate.fst"), active=False)
        self.assert_fst(os.path.join(self.tmp, "e.cordic_rotate.fst"), active=True)

    def test_rtl_swap_error_trace_rtl(self):
        self.assert_bad(["--trace-rtl", os.path.join(self.tmp, "w.fst")], "--trace-rtl needs --rtl")
        self.assert_bad(["--rtl", "um", "--trace-rtl", os.path.join(self.tmp, "w.vcd")], "expected FILE.fst")
        self.assert_bad(["--rtl", "um", "--trace-rtl", os.path.join(self.tmp, "no", "w.fst")], "does not exist")

    # ------------------------------------------------------------ errors

    def assert_bad(self, args, *needles):
        out = os.path.join(self.tmp, "bad")
        p = mrca(["run", "--out", out, "--no-plot", "--log-level", "error"] + args)
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        for n in needles:
            self.assertIn(n, lines[0])

    def test_rtl_swap_error_controller_without_scheduler(self):
        # One Verilated model holds both: swapping one alone is refused, naming the fix.
        self.assert_bad(["--rtl", "scheduler"], "--rtl scheduler: the RTL robot controllers sit inside the RTL "
                                                "scheduler", "--rtl controller,scheduler")
        self.assert_bad(["--rtl", "um,controller"], "--rtl controller:", "swap both")

    def test_rtl_swap_error_control_plane_limits(self):
        scene9 = self.scene("circle", "--robots", "9")
        self.assert_bad([scene9, "--rtl", CONTROL], "9 robots", "at most 8")
        arch = {"name": "slow-decisions", "controller_cycles": 2}
        path = self.write_json("slow_decisions.json", arch)
        self.assert_bad(["--arch", path, "--rtl", "all"], "--rtl controller,scheduler:", "controller_cycles 2")
        # The bridge's schedulers have a target checker per robot.
        shared = self.write_json("shared_checkers.json", {"name": "shared-checkers", "target_checkers": 2})
        self.assert_bad(["--arch", shared, "--rtl", CONTROL], "--rtl controller,scheduler:", "target_checkers 2")
        # Shared controllers: a Verilated shape (C, state_read_cycles, policy,
        # neighbour selection, dispatch), at most its NMax robots.
        ctrl = self.write_arch({"name": "shared-controllers", "controllers": 2})
        self.assert_bad(["--arch", ctrl, "--rtl", CONTROL], "--rtl controller,scheduler:", "controllers 2",
                        "no Verilated shared scheduler")
        four = dict(self.SHARED_CONTROLLERS)
        self.assert_bad(["--arch", self.write_arch(dict(four, name="read-2", state_read_cycles=2)),
                         "--rtl", CONTROL], "--rtl controller,scheduler:", "state_read_cycles 2")
        self.assert_bad(["--arch", self.write_arch(dict(four, neighbour_select={"lanes": 2})), "--config",
                         self.neighbour_config(), "--rtl", CONTROL], "--rtl controller,scheduler:",
                        "neighbour selection max_neighbours 4, neighbour_radius 4096, lanes 2")
        self.assert_bad([self.scene("circle", "--robots", "17"), "--arch", self.write_arch(four), "--rtl", CONTROL],
                        "17 robots", "at most 16")
        cfg = self.write_json("iters.json", {"max_iterations": 40})
        self.assert_bad(["--config", cfg, "--rtl", CONTROL], "--rtl controller,scheduler:", "max_iterations 40")
        # Radii by speed level other than the ones the models are verilated with.
        levels = self.write_json("levels.json", {"r2_levels": []})
        self.assert_bad(["--config", levels, "--rtl", CONTROL], "--rtl controller,scheduler:", "r2_levels")
        # A detour other than the one the models are verilated with.
        for key, doc in (("wait_steps", {"wait_steps": 3}), ("detour_steps", {"detour_steps": 20}),
                         ("detour_bias", {"path_planner": {"detour_bias": 6434}})):
            path = self.write_json(key + ".json", doc)
            self.assert_bad(["--config", path, "--rtl", CONTROL], "--rtl controller,scheduler:", key)

    def test_rtl_swap_error_selector_with_shared_cordic(self):
        # The RTL selector's CORDIC cores are its own; where TLM selectors share
        # CORDIC units the two would not agree in time, so it is refused.
        for arch in ("all_shared.json", "pipelined_shared.json"):
            self.assert_bad(["--arch", os.path.join(ARCH, arch), "--rtl", "vs"], "--rtl vs:", "own CORDIC cores")

    def test_rtl_swap_error_unknown_block(self):
        self.assert_bad(["--rtl", "alu"], "--rtl alu: unknown block")
        self.assert_bad(["--rtl", ","], "--rtl")

    def test_rtl_swap_error_unsupported_parameters(self):
        # latency/ii overrides: the RTL has the micro-architecture's own timing.
        arch = {"name": "slow-um", "update_unit": {"micro_architecture": "iterative", "latency": 12, "ii": 12}}
        path = self.write_json("slow.json", arch)
        self.assert_bad(["--arch", path, "--rtl", "um"], "--rtl um:", "latency 12", "overrides")
        # collision-unit stages this build has no Verilated model of (6 and 3 only).
        arch = {"name": "cd-4", "collision_unit": {"micro_architecture": "pipelined", "stages": 4}}
        path = self.write_json("slow.json", arch)
        self.assert_bad(["--arch", path, "--rtl", "cd"], "--rtl cd:", "stages 4", "Stages=3")
        # tau not 1024, t_frac_bits not 0/8: no Verilated variant for them.
        for doc, opt, needle in (({"tau_q8_8": 512}, "cd", "tau 512"), ({"t_frac_bits": 4}, "um", "t_frac_bits 4"),
                                 ({"cordic": {"iterations": 12}}, "cordic", "iterations 12"),
                                 ({"cordic": {"guard_bits": 4}}, "vs", "velocity_selector RTL")):
            cfg = self.write_json("params.json", doc)
            self.assert_bad(["--config", cfg, "--rtl", opt], "--rtl %s:" % opt, needle)
            # the same parameters run all-TLM
            p = mrca(["run", "--out", os.path.join(self.tmp, "ok"), "--no-plot", "--log-level", "error",
                      "--config", cfg, "--duration", "0.5"])
            self.assertEqual(p.returncode, 0, p.stderr)


if __name__ == "__main__":
    mrca_unittest.main(__name__)
