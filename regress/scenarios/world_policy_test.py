#!/usr/bin/env python3
"""The kinematic world (`mrca run --world kinematic`) and the software policies
(`--policy orca`, `--policy direct`) in the closed loop (docs/closed_loop.md,
docs/world.md "The kinematic world").

Usage: world_policy_test.py MRCA_BINARY [TEST_NAME ...]

Every run goes through closed_loop_test.py's honesty check (check_report).
Python standard library only; every test takes a few seconds at most.
"""

import csv
import json
import math
import os
import sys
import unittest
sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import closed_loop_test  # noqa: E402
from closed_loop_test import WALL_FIELDS, mrca, num  # noqa: E402
import mrca_unittest  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
FOOTPRINT_M = 0.21954
PHYSICS_STEP_S = 0.001


class WorldPolicyTest(closed_loop_test.ClosedLoopTestCase):
    """Uses ClosedLoopTestCase's helpers (scenes, runs, check_report), not its tests."""

    def orca_or_skip(self, scene):
        out = os.path.join(self.tmp, "probe")
        p = mrca(["run", scene, "--policy", "orca", "--duration", "0.1", "--out", out, "--no-plot"])
        if p.returncode == 2 and "RVO2" in p.stderr:
            self.skipTest("this mrca has no RVO2: " + p.stderr.strip())

    # ------------------------------------------------------------ contacts

    def test_kinematic_discs_driven_through_each_other_count_one_contact_episode_per_pair(self):
        # direct ignores the other robot: the discs meet head on, overlap,
        # pass through each other and separate: one episode, not one per step.
        run = self.run_ok(self.scene("head_on"), "--world", "kinematic", "--policy", "direct")
        s = run.summary
        self.assertEqual(s["world"], "kinematic")
        self.assertTrue(s["all_reached"])
        self.assertEqual(s["safety"]["physical_contacts"], 1, s["safety"]["contact_events"])
        e = s["safety"]["contact_events"][0]
        self.assertEqual(sorted(e["pair"]), [0, 1])
        # Overlapping while closer than the footprint: 2 x 0.22 m at a closing
        # speed of 0.8 m/s, ~0.55 s of 1 ms steps, one "joint" per step.
        self.assertGreater(e["joints"], 400)
        self.assertLess(e["last_s"] - e["start_s"], 0.7)
        self.assertGreater(e["max_depth_m"], 0.2)
        self.assertLess(s["safety"]["min_separation_m"], 0.01)

    def test_kinematic_three_discs_through_one_point_count_each_pair_once(self):
        # Three robots whose straight paths cross at the origin at once: three
        # pairs, each one episode.
        robots = []
        for k in range(3):
            a = 2 * math.pi * k / 3
            robots.append({"id": k + 1, "start": [2 * math.cos(a), 2 * math.sin(a)],
                           "target": [-2 * math.cos(a), -2 * math.sin(a)]})
        scene = self.write_scene({"name": "three", "duration_s": 20, "control_period_s": 0.1, "robots": robots})
        run = self.run_ok(scene, "--world", "kinematic", "--policy", "direct")
        pairs = sorted(tuple(sorted(e["pair"])) for e in run.summary["safety"]["contact_events"])
        self.assertEqual(pairs, [(1, 2), (1, 3), (2, 3)])

    # ------------------------------------------------------------ timing

    def test_kinematic_command_applies_after_the_accelerator_latency_and_holds_for_the_period(self):
        # A 100 us accelerator clock: answers take ~1-22 ms, so most periods
        # start with several 1 ms steps on the previous command. A disc moves
        # exactly at its command, so the displacement over a period is
        # old command x (steps before the answer) + new command x (the rest).
        arch = self.write_scene({"name": "slowish", "clock_ns": 100000}, "slowish.json")
        run = self.run_ok(self.scene("head_on"), "--world", "kinematic", "--arch", arch)
        period = run.summary["control_period_s"]
        steps = round(period / PHYSICS_STEP_S)
        checked = late = 0
        for index in (0, 1):
            mine = run.robot_rows(index)
            for prev, cur, nxt in zip(mine, mine[1:], mine[2:]):
                if cur["answered_s"] == "" or prev["answered_s"] == "":
                    continue
                latency = num(cur, "answered_s") - num(cur, "t_s")
                self.assertLess(latency, period)
                # Installed by the first 1 ms step that starts strictly after the answer.
                old = math.floor(latency / PHYSICS_STEP_S + 1e-9) + 1
                late += old >= 5
                for axis in ("x", "y"):
                    v_old = num(prev, "cmd_v%s_m_s" % axis)
                    v_new = num(cur, "cmd_v%s_m_s" % axis)
                    moved = num(nxt, "%s_m" % axis) - num(cur, "%s_m" % axis)
                    want = (v_old * old + v_new * (steps - old)) * PHYSICS_STEP_S
                    self.assertAlmostEqual(moved, want, places=9,
                                           msg="robot %d at t = %s: %s moved %.9f, want %.9f (latency %.4f s)"
                                           % (index, cur["t_s"], axis, moved, want, latency))
                    # And it holds to the end of the period: the velocity the
                    # next sample sees is this command.
                    self.assertEqual(num(nxt, "v%s_m_s" % axis), v_new)
                checked += 1
        self.assertGreater(checked, 100)
        self.assertGreater(late, 50)  # the latency really spans several physics steps
        self.assertEqual(run.summary["accelerator"]["deadline_misses"], 0)
        lat = run.summary["accelerator"]["latency_cycles"]
        print("[measured] kinematic, 100 us clock: %d periods checked (%d answered >= 5 ms late), latency %d-%d cycles"
              % (checked, late, lat["min"], lat["max"]))

    def test_software_policy_command_applies_one_physics_step_after_the_sample(self):
        # orca/direct answer at the sample instant; the answer is installed by
        # the next 1 ms step, like the default architecture's (< 1 ms) answers.
        run = self.run_ok(self.scene("head_on"), "--world", "kinematic", "--policy", "direct")
        steps = round(run.summary["control_period_s"] / PHYSICS_STEP_S)
        mine = run.robot_rows(0)
        for prev, cur, nxt in zip(mine, mine[1:], mine[2:]):
            if cur["answered_s"] == "":
                continue
            self.assertAlmostEqual(num(cur, "answered_s"), num(cur, "t_s"), places=12)
            self.assertEqual(cur["q_x"], "")  # nothing is quantised
            moved = num(nxt, "x_m") - num(cur, "x_m")
            want = (num(prev, "cmd_vx_m_s") + num(cur, "cmd_vx_m_s") * (steps - 1)) * PHYSICS_STEP_S
            self.assertAlmostEqual(moved, want, places=9)
        acc = run.summary["accelerator"]
        self.assertIsNone(acc["latency_cycles"])
        self.assertIsNone(run.summary["architecture"])
        self.assertIsNone(run.summary["quantisation_saturations"])
        self.assertFalse(os.path.exists(os.path.join(run.dir, "trace.json")))

    # ------------------------------------------------------------ determinism

    def test_kinematic_same_scenario_twice_gives_identical_summary_trajectory_and_trace_bytes(self):
        scene = self.scene("random", "--robots", "12", "--seed", "4")
        for policy in ("rvo", "direct"):
            a = self.run_ok(scene, "--world", "kinematic", "--policy", policy, trace_steps=20)
            b = self.run_ok(scene, "--world", "kinematic", "--policy", policy, trace_steps=20)
            sa = {k: v for k, v in a.summary.items() if k not in WALL_FIELDS}
            sb = {k: v for k, v in b.summary.items() if k not in WALL_FIELDS}
            self.assertEqual(sa, sb)
            names = ("trajectories.csv", "config.json") + (("trace.json",) if policy == "rvo" else ())
            for name in names:
                with open(os.path.join(a.dir, name), "rb") as f:
                    ba = f.read()
                with open(os.path.join(b.dir, name), "rb") as f:
                    bb = f.read()
                self.assertEqual(ba, bb, "%s: %s differs between two identical runs" % (policy, name))

    # ------------------------------------------------------------ head-on pair

    def test_head_on_rvo_kinematic_world_both_reach_no_contact(self):
        self.assert_success(self.run_ok(self.scene("head_on"), "--world", "kinematic"), "head_on rvo kinematic")

    def test_head_on_orca_kinematic_world_both_reach_no_contact(self):
        scene = self.scene("head_on")
        self.orca_or_skip(scene)
        run = self.run_ok(scene, "--world", "kinematic", "--policy", "orca")
        self.assertEqual(run.summary["policy"], "orca")
        self.assert_orca_success(run, "head_on orca kinematic")

    def test_head_on_orca_ode_world_both_reach_no_contact(self):
        scene = self.scene("head_on")
        self.orca_or_skip(scene)
        run = self.run_ok(scene, "--policy", "orca")
        self.assertNotIn("world", run.summary)  # ODE, the default
        self.assert_orca_success(run, "head_on orca ode")

    def test_kinematic_discs_are_sampled_with_zero_acceleration_because_they_hold_their_velocity(self):
        # A disc moves at exactly its command: at a sample its acceleration is
        # 0. The velocity change over the last period is a command step, which
        # the update unit would extrapolate as if it went on. ODE robots
        # accelerate for real: there the finite difference is sent when asked
        # for (rvo's default sends 0 there too: docs/closed_loop.md "Sampling").
        scene = self.scene("head_on")
        discs = self.trajectories(self.run_ok(scene, "--world", "kinematic"))
        moved = [r for r in discs if float(r["vx_m_s"]) != 0.0]
        self.assertGreater(len(moved), 20)
        self.assertTrue(all(float(r["ax_m_s2"]) == 0.0 and float(r["ay_m_s2"]) == 0.0 for r in discs))
        self.assertTrue(all(r["q_ax"] in ("", "0") and r["q_ay"] in ("", "0") for r in discs))
        ode = self.trajectories(self.run_ok(scene, "--sampled-acceleration", "finite"))
        self.assertGreater(sum(1 for r in ode if float(r["ax_m_s2"]) != 0.0), 20)
        discs_asked = self.trajectories(self.run_ok(scene, "--world", "kinematic", "--sampled-acceleration", "finite"))
        self.assertTrue(all(float(r["ax_m_s2"]) == 0.0 for r in discs_asked))  # discs hold their velocity

    # ------------------------------------------------------------ the golden accelerator model

    def trajectories(self, run):
        with open(os.path.join(run.dir, "trajectories.csv")) as f:
            return list(csv.DictReader(f))

    def test_golden_accelerator_moves_robots_exactly_as_the_timed_one_when_answers_take_under_a_physics_step(self):
        # The default architecture answers in microseconds, the golden model at
        # the sample instant: both are installed by the next 1 ms physics step,
        # so every pose, velocity and command is the same; only answered_s
        # (sample + latency against the sample itself) differs.
        scene = self.scene("circle", "--robots", "8")
        for world in ("kinematic", "ode"):
            timed = self.run_ok(scene, "--world", world)
            golden = self.run_ok(scene, "--world", world, "--accelerator-model", "golden")
            self.assertLess(timed.summary["accelerator"]["max_response_s"], PHYSICS_STEP_S)
            self.assertEqual(golden.summary["accelerator_model"], "golden")
            self.assertNotIn("accelerator_model", timed.summary)
            self.assertIsNone(golden.summary["architecture"])
            self.assertIsNone(golden.summary["accelerator"]["latency_cycles"])
            a, b = self.trajectories(timed), self.trajectories(golden)
            self.assertEqual(len(a), len(b))
            for ra, rb in zip(a, b):
                ra.pop("answered_s")
                rb.pop("answered_s")
                self.assertEqual(ra, rb, world)
            for key in ("robots", "safety", "end_s", "all_reached"):
                self.assertEqual(timed.summary[key], golden.summary[key], "%s: %s" % (world, key))
            for key in ("steps", "overflows", "fallbacks", "avoided", "selector_iterations", "unit_ops"):
                self.assertEqual(timed.summary["accelerator"][key], golden.summary["accelerator"][key], key)

    def test_golden_accelerator_differs_from_timed_when_answers_take_longer_than_a_physics_step(self):
        # A 100 us clock: answers take several 1 ms steps, which the golden
        # model does not model, so the motion differs (its documented limit).
        scene = self.scene("head_on")
        arch = self.write_scene({"name": "slowish", "clock_ns": 100000}, "slowish.json")
        timed = self.run_ok(scene, "--world", "kinematic", "--arch", arch)
        golden = self.run_ok(scene, "--world", "kinematic", "--accelerator-model", "golden")
        self.assertGreater(timed.summary["accelerator"]["max_response_s"], PHYSICS_STEP_S)
        self.assertNotEqual([r["x_m"] for r in self.trajectories(timed)],
                            [r["x_m"] for r in self.trajectories(golden)])

    def test_golden_accelerator_with_arch_rtl_or_software_policy_rejected_naming_the_option(self):
        scene = self.scene("head_on")
        arch = self.write_scene({"name": "any", "clock_ns": 10}, "any_arch.json")
        self.assert_rejected(scene, "--arch", "no architecture", args=["--accelerator-model", "golden", "--arch", arch])
        self.assert_rejected(scene, "--rtl", "no RTL", args=["--accelerator-model", "golden", "--rtl", "um"])
        self.assert_rejected(scene, "--accelerator-model", "direct",
                             args=["--accelerator-model", "golden", "--policy", "direct"])

    # ------------------------------------------------------------ orca's symmetry breaking

    def test_pure_orca_head_on_in_discs_is_a_deadlock_that_turn_and_noise_break(self):
        # An exactly symmetric head-on pair is a fixed point of ORCA: without
        # symmetry breaking the discs stop face to face and never arrive; the
        # deterministic turn (the default) and RVO2's seeded noise both pass.
        scene = self.scene("head_on")
        self.orca_or_skip(scene)
        none = self.run_ok(scene, "--world", "kinematic", "--policy", "orca", "--orca-symmetry", "none")
        self.assertEqual(none.summary["reached_count"], 0)
        self.assertEqual(none.summary["safety"]["physical_contacts"], 0)
        with open(os.path.join(none.dir, "config.json")) as f:
            sp = json.load(f)["run"]["software_policy"]
        self.assertEqual(sp["symmetry"], "none")
        for args in (["--orca-symmetry", "turn"], ["--orca-symmetry", "noise", "--seed", "5"]):
            run = self.run_ok(scene, "--world", "kinematic", "--policy", "orca", *args)
            self.assert_orca_success(run, "head_on orca " + " ".join(args))

    def test_orca_noise_is_reproducible_from_the_seed_and_changes_with_it(self):
        scene = self.scene("circle", "--robots", "6")
        self.orca_or_skip(scene)

        def rows(seed):
            run = self.run_ok(scene, "--world", "kinematic", "--policy", "orca", "--orca-symmetry", "noise",
                              "--seed", str(seed))
            with open(os.path.join(run.dir, "trajectories.csv"), "rb") as f:
                return f.read()
        a, b, c = rows(3), rows(3), rows(4)
        self.assertEqual(a, b, "the same seed must give the same trajectories")
        self.assertNotEqual(a, c, "a different seed must perturb the preferred velocities differently")

    def test_orca_symmetry_without_orca_rejected_naming_the_option(self):
        scene = self.scene("head_on")
        self.assert_rejected(scene, "--orca-symmetry", "orca only", args=["--policy", "rvo", "--orca-symmetry", "none"])

    def assert_orca_success(self, run, what):
        s = run.summary
        self.assertTrue(s["all_reached"], what)
        self.assertEqual(s["safety"]["physical_contacts"], 0, what)
        # ORCA's radius is the footprint radius: it may come as close as the
        # footprint, not closer (RVO2 computes in float: 0.1 mm slack).
        self.assertGreater(s["safety"]["min_separation_m"], FOOTPRINT_M - 1e-4, what)
        self.assertGreater(s["accelerator"]["avoided"], 0, what)
        print("[measured] %s: arrivals %s s, min separation %.4f m, contacts 0, RTF %.1f"
              % (what, ", ".join("%.2f" % r["arrival_s"] for r in s["robots"]), s["safety"]["min_separation_m"],
                 s["real_time_factor"]))

    # ------------------------------------------------------------ bad input

    def test_bad_world_and_rtl_with_software_policy_rejected_naming_the_option(self):
        scene = self.scene("head_on")
        out = os.path.join(self.tmp, "bad")
        p = mrca(["run", scene, "--world", "mujoco", "--out", out, "--no-plot"])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--world", p.stderr)
        self.assert_rejected(scene, "--rtl", "no accelerator", args=["--policy", "direct", "--rtl", "um"])


# The helpers are inherited, the closed-loop tests are not (they run in their own suite).
for _name in dir(closed_loop_test.ClosedLoopTestCase):
    if _name.startswith("test_"):
        setattr(WorldPolicyTest, _name, None)


if __name__ == "__main__":
    if len(sys.argv) > 1 and os.path.isfile(sys.argv[1]):
        closed_loop_test.MRCA = os.path.abspath(sys.argv[1])
    elif MRCA:
        closed_loop_test.MRCA = MRCA
    mrca_unittest.main(__name__)
