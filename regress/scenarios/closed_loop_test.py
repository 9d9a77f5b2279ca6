#!/usr/bin/env python3
"""Closed-loop scenario tests: `mrca run` on real scenes (docs/closed_loop.md).

Usage: closed_loop_test.py MRCA_BINARY [TEST_NAME ...]
       (or MRCA_BIN=... closed_loop_test.py [TEST_NAME ...])

ctest runs each test method as its own test (regress/scenarios/CMakeLists.txt),
so a failure is named by its reason. Every run goes through the same honesty
check (check_report): whatever the outcome, what summary.json claims must
agree with trajectories.csv and with itself. Python standard library only.
Durations are the scenes' defaults; runs end early once everyone is home.
"""

import csv
import json
import math
import os
import re
import subprocess
import sys
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
SUM_OF_RADII_M = 0.22   # thesis R: two robots closer than this may touch
# Chassis boxes are 11 cm wide: each holds a 5.5 cm disc about its pose
# point, so two pose points closer than 11 cm must have touched whatever the
# headings (between this and the footprint it depends on them).
CHASSIS_WIDTH_M = 0.11
R2_Q10_22_022 = 203004  # (0.22 m)^2: the thesis R, no rvo margin (docs/config.md)
R2_Q10_22_032 = 429496  # (0.32 m)^2: rvo's r2, the margin against moving robots
Q = 2048.0              # Q5.11: 1.0 = 2048
WALL_FIELDS = ("wall_s", "real_time_factor")


def mrca(args, timeout=300):
    return subprocess.run([MRCA] + args, capture_output=True, text=True, timeout=timeout)


def read_rows(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append(r)
    return rows


def num(row, key):
    return float(row[key])


class Run:
    """One `mrca run`: its summary, trajectory rows and files."""

    def __init__(self, out_dir, proc):
        self.dir = out_dir
        self.proc = proc
        with open(os.path.join(out_dir, "summary.json")) as f:
            self.summary = json.load(f)
        self.rows = read_rows(os.path.join(out_dir, "trajectories.csv"))

    def robot_rows(self, index):
        return [r for r in self.rows if int(r["index"]) == index]


class ClosedLoopTestCase(mrca_unittest.SceneCase):
    tmp_prefix = "mrca-scenarios-"

    # ------------------------------------------------------------ helpers

    def write_scene(self, doc, name="scene.json"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(doc if isinstance(doc, str) else json.dumps(doc))
        return path

    def run_ok(self, scenario, *args, out=None, trace_steps=0):
        out = out or os.path.join(self.tmp, "run%d" % len(os.listdir(self.tmp)))
        argv = ["run", scenario, "--out", out, "--no-plot", "--log-level", "warning",
                "--trace-steps", str(trace_steps)] + list(args)
        p = mrca(argv)
        self.assertEqual(p.returncode, 0, "mrca %s\n%s" % (" ".join(argv), p.stderr))
        run = Run(out, p)
        self.check_report(run)
        return run

    def check_report(self, run):
        """The summary never claims what the trajectories do not show."""
        s, rows = run.summary, run.rows
        robots = s["robots"]
        n = len(robots)
        period = s["control_period_s"]
        tol = s["arrival_rule"]["tolerance_m"]
        stopped_tol = s["arrival_rule"]["stopped_tolerance_m"]
        self.assertEqual(s["robot_count"], n)
        self.assertEqual(s["reached_count"], sum(r["reached"] for r in robots))
        self.assertEqual(s["all_reached"], all(r["reached"] for r in robots))
        # Rows: every control-period boundary from 0 to end_s, every robot.
        times = sorted({num(r, "t_s") for r in rows})
        self.assertEqual(len(rows), len(times) * n)
        self.assertAlmostEqual(times[0], 0.0)
        self.assertAlmostEqual(times[-1], s["end_s"], places=9)
        self.assertEqual(s["stopped_early"], s["end_s"] < s["duration_s"] - 1e-9)
        for r in robots:
            mine = run.robot_rows(r["index"])
            self.assertEqual(len(mine), len(times))
            last = mine[-1]
            d_final = math.hypot(num(last, "x_m") - r["target"][0], num(last, "y_m") - r["target"][1])
            self.assertAlmostEqual(d_final, r["final_distance_m"], places=9)
            self.assertAlmostEqual(num(last, "x_m"), r["final"][0], places=12)
            if r["reached"]:
                # Within the tolerance, or within twice it while told to stop.
                answered = [x for x in mine if x["answered_s"] != "" and num(x, "answered_s") < s["end_s"]]
                told_to_stop = bool(answered) and answered[-1]["reached"] == "1"
                self.assertTrue(d_final <= tol or (told_to_stop and d_final <= stopped_tol),
                                "robot %d claimed reached at %.4f m" % (r["id"], d_final))
                self.assertIsNotNone(r["arrival_s"])
                self.assertLessEqual(r["arrival_s"], s["end_s"] + 1e-9)
            else:
                self.assertGreater(d_final, tol, "robot %d within tolerance but not reached" % r["id"])
            # The rows are instants the physics checked: none before the
            # arrival time (or none at all, if it never arrived) is within tolerance.
            for x in mine:
                if r["arrival_s"] is None or num(x, "t_s") < r["arrival_s"] - 1e-9:
                    d = math.hypot(num(x, "x_m") - r["target"][0], num(x, "y_m") - r["target"][1])
                    self.assertGreater(d, tol, "robot %d at %.3f m from its target at t = %s before its arrival"
                                       % (r["id"], d, x["t_s"]))
            # The 1 ms path is at least the 100 ms polyline through the same points.
            poly = sum(math.hypot(num(b, "x_m") - num(a, "x_m"), num(b, "y_m") - num(a, "y_m"))
                       for a, b in zip(mine, mine[1:]))
            self.assertGreaterEqual(r["path_length_m"] + 1e-9, poly)
        # Separation measured every 1 ms is at most what the rows show.
        by_time = {}
        for x in rows:
            by_time.setdefault(x["t_s"], []).append((num(x, "x_m"), num(x, "y_m"), int(x["index"])))
        row_min = math.inf
        per_robot = [math.inf] * n
        for pts in by_time.values():
            for i in range(len(pts)):
                for j in range(i + 1, len(pts)):
                    d = math.hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1])
                    row_min = min(row_min, d)
                    per_robot[pts[i][2]] = min(per_robot[pts[i][2]], d)
                    per_robot[pts[j][2]] = min(per_robot[pts[j][2]], d)
        safety = s["safety"]
        if n > 1:
            self.assertLessEqual(safety["min_separation_m"], row_min + 1e-12)
            self.assertAlmostEqual(safety["min_separation_m"], min(r["min_separation_m"] for r in robots), places=12)
            for r in robots:
                self.assertLessEqual(r["min_separation_m"], per_robot[r["index"]] + 1e-12)
        # Contacts: the count is the events list; a pair never closer than the
        # footprint cannot have touched; one closer than the chassis width
        # must have. The events hold every robot-robot joint the contact
        # monitor logged, and its deepest penetration.
        self.assertEqual(safety["physical_contacts"], len(safety["contact_events"]))
        self.assertEqual(sum(e["joints"] for e in safety["contact_events"]), safety["robot_contact_joints"])
        self.assertEqual(safety["physical_contacts"] > 0, safety["robot_contact_joints"] > 0)
        self.assertAlmostEqual(max([e["max_depth_m"] for e in safety["contact_events"]] + [0.0]),
                               safety["max_contact_depth_m"], places=12)
        m = re.search(r"physical contacts +(\d+)", run.proc.stdout or "")
        if m:
            self.assertEqual(int(m.group(1)), safety["physical_contacts"], "stdout table and summary.json disagree")
        if n > 1 and safety["min_separation_m"] < CHASSIS_WIDTH_M:
            self.assertGreater(safety["physical_contacts"], 0, "pose points %.4f m apart and no contact"
                               % safety["min_separation_m"])
        ids = {r["id"] for r in robots}
        for e in safety["contact_events"]:
            self.assertIn(e["pair"][0], ids)
            self.assertIn(e["pair"][1], ids)
            self.assertGreaterEqual(e["last_s"], e["start_s"])
            self.assertGreater(e["joints"], 0)
        if n > 1 and safety["min_separation_m"] > safety["footprint_m"]:
            self.assertEqual(safety["physical_contacts"], 0)
        # Accelerator counters agree with the rows.
        acc = s["accelerator"]
        sent_steps = {x["t_s"] for x in rows if x["sent"] == "1"}
        answered_steps = {x["t_s"] for x in rows if x["answered_s"] != ""}
        self.assertEqual(acc["steps_sent"], len(sent_steps))
        self.assertEqual(acc["steps"], len(answered_steps))
        late = {x["t_s"] for x in rows if x["answered_s"] != ""
                and num(x, "answered_s") >= num(x, "t_s") + period - 1e-12}
        self.assertEqual(acc["deadline_misses"], len(late))
        unsent = {x["t_s"] for x in rows if x["sent"] == "0"}
        self.assertEqual(acc["skipped_periods"], len(unsent) - 1)  # the final boundary sends nothing
        if s["architecture"] is None:  # a software policy: no accelerator, answers at the sample instant
            self.assertIsNone(s["impl"])
            self.assertIsNone(s["accelerator"]["latency_cycles"])
            self.assertEqual(s["accelerator"]["deadline_misses"], 0)
        else:
            self.assertEqual(s["impl"]["update_unit"], "tlm")

    def assert_success(self, run, what):
        s = run.summary
        self.assertTrue(s["all_reached"], "%s: not every robot reached: %s" % (what, [
            (r["id"], r["final_distance_m"]) for r in s["robots"] if not r["reached"]]))
        self.assertEqual(s["safety"]["physical_contacts"], 0, "%s: contacts %s" % (what, s["safety"]["contact_events"]))
        self.assertGreater(s["safety"]["min_separation_m"], SUM_OF_RADII_M, what)
        for r in s["robots"]:
            self.assertLessEqual(r["arrival_s"], s["duration_s"])
        lat = s["accelerator"]["latency_cycles"]
        print("[measured] %s: arrivals %s s, min separation %.4f m, contacts %d, p99 latency %s cycles, RTF %.1f"
              % (what, ", ".join("%.2f" % r["arrival_s"] for r in s["robots"]), s["safety"]["min_separation_m"],
                 s["safety"]["physical_contacts"], "-" if lat is None else lat["p99"], s["real_time_factor"]))

    def assert_rejected(self, scenario, *needles, args=()):
        out = os.path.join(self.tmp, "rejected")
        p = mrca(["run", scenario, "--out", out, "--no-plot"] + list(args))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, "one error line expected: %r" % p.stderr)
        self.assertTrue(lines[0].startswith("mrca run: "), lines[0])
        for n in needles:
            self.assertIn(n, lines[0])
        self.assertFalse(os.path.exists(os.path.join(out, "summary.json")))
        return lines[0]

    # ------------------------------------------------------------ one robot

    def one_robot(self, controller):
        for heading, name in ((None, "facing its target"), (-90, "starting 125 degrees off")):
            robot = {"id": 7, "start": [-2, -1], "target": [1.5, 1.5]}
            if heading is not None:
                robot["heading_deg"] = heading
            scene = self.write_scene({"name": "alone", "duration_s": 30, "control_period_s": 0.1,
                                      "robots": [robot]}, "alone%s.json" % heading)
            run = self.run_ok(scene, "--controller", controller)
            r = run.summary["robots"][0]
            self.assertTrue(r["reached"])
            # Straight-line time: cruise at v_max, then the planner's v = d / 1 s
            # slow-down inside v_max metres (ln(v_max / tolerance) s instead of 1 s).
            v = 819 / Q
            ideal = (r["straight_line_m"] - v) / v + math.log(v / 0.05)
            self.assertLess(r["path_length_m"] / r["straight_line_m"], 1.2)
            self.assertGreater(r["arrival_s"], 0.95 * ideal)
            self.assertLess(r["arrival_s"], 1.15 * ideal)
            print("[measured] one robot, %s, %s: arrival %.3f s (straight-line %.3f s), path ratio %.4f"
                  % (controller, name, r["arrival_s"], ideal, r["path_length_m"] / r["straight_line_m"]))

    def test_one_robot_alone_smooth_reaches_target_in_straight_line_time_path_ratio_below_1_2(self):
        self.one_robot("smooth")

    def test_one_robot_alone_turn_then_drive_reaches_target_in_straight_line_time_path_ratio_below_1_2(self):
        self.one_robot("turn_then_drive")

    # ------------------------------------------------------------ rvo: success

    def test_head_on_rvo_both_reach_no_contact_separation_above_radii(self):
        self.assert_success(self.run_ok(self.scene("head_on"), "--policy", "rvo"), "head_on rvo")

    def test_crossing_four_rvo_all_reach_no_contact_separation_above_radii(self):
        self.assert_success(self.run_ok(self.scene("crossing"), "--policy", "rvo"), "crossing rvo")

    def test_circle_4_rvo_no_contacts_all_arrive_within_duration(self):
        self.assert_success(self.run_ok(self.scene("circle", "--robots", "4"), "--policy", "rvo"), "circle 4 rvo")

    def test_circle_8_rvo_no_contacts_all_arrive_within_duration(self):
        self.assert_success(self.run_ok(self.scene("circle", "--robots", "8"), "--policy", "rvo"), "circle 8 rvo")

    # A wall of 17 parked robots (start = target) 0.62 m apart, one robot
    # driving through the middle gap: 0.31 m from the two parked beside it.
    # rvo keeps (0.32 m)^2 from moving robots, which would not fit, but only
    # (0.29 m)^2 (r2_reached) from parked ones, which do not move, and less
    # at a slow candidate (r2_levels: 0.245 m at a quarter speed). Measured:
    # discs straight through in 11.1 s (3.97 m; the straight line is 10 s),
    # 0.31 m from the parked robots; ODE through the next gap down in 16.0 s
    # (4.27 m: the right-hand rule turned it there), 0.248 m at the closest,
    # slowly. Round the 10 m wall would be over 10.8 m (27 s). With one
    # radius (r2_reached = r2, no r2_levels) every gap is closed and the
    # robot is still on its way round at 18 s.
    def gap_scene(self):
        return self.parked_wall_scene("gap", 8, 0.62, 0.31, 18)

    # 2 * half + 1 robots parked on x = 0, `spacing` apart, and one more
    # (the last id) driving 4 m along y = lane across them.
    def parked_wall_scene(self, name, half, spacing, lane, duration_s):
        robots = [{"id": k + half, "start": [0.0, spacing * k], "target": [0.0, spacing * k]}
                  for k in range(-half, half + 1)]
        robots.append({"id": 2 * half + 1, "start": [-2.0, lane], "target": [2.0, lane]})
        return self.write_scene({"name": name, "duration_s": duration_s, "control_period_s": 0.1, "robots": robots},
                                name + ".json")

    def test_rvo_drives_through_a_gap_between_parked_robots_its_moving_margin_would_not_fit(self):
        for world in ("kinematic", "ode"):
            with self.subTest(world=world):
                run = self.run_ok(self.gap_scene(), "--world", world)
                self.assert_outcome(run, 18, 0)
                me = run.summary["robots"][-1]
                self.assertLess(me["path_length_m"], 5.0)  # through a gap, not round the wall
                self.assertGreater(me["min_separation_m"], SUM_OF_RADII_M + 0.02)  # the slowest level's 0.245 m

    def test_rvo_with_r2_reached_equal_to_r2_cannot_use_the_gap_and_misses_the_time_limit(self):
        # One radius against every robot at every speed (no r2_levels either:
        # a slow candidate's 0.27 m would fit the 0.31 m).
        config = self.write_scene({"r2_reached": R2_Q10_22_032, "r2_levels": []}, "r2_reached_032.json")
        run = self.run_ok(self.gap_scene(), "--world", "kinematic", "--config", config)
        self.assert_outcome(run, 17, 0)
        self.assertFalse(run.summary["robots"][-1]["reached"])

    # Seven robots parked 0.40 m apart across the way: the 0.18 m gaps are
    # too narrow for a 0.22 m robot, so robot 7 must go round the wall.
    # Without the detour it stops at the wall and waits there for good.
    def wall_scene(self):
        return self.parked_wall_scene("wall", 3, 0.4, 0.0, 30)

    def test_rvo_detour_leads_a_robot_round_a_wall_of_parked_robots_it_would_wait_at_for_good(self):
        for world in ("kinematic", "ode"):
            with self.subTest(world=world):
                run = self.run_ok(self.wall_scene(), "--world", world)
                self.assert_outcome(run, 8, 0)
                me = run.summary["robots"][-1]
                self.assertLess(me["arrival_s"], 26.0)  # measured 23.5 s (discs), 22.9 s (ODE)
                self.assertGreater(me["path_length_m"], 5.0)  # round the wall's end, 1.4 m off the line
        off = self.write_scene({"wait_steps": 0}, "no_detour.json")
        run = self.run_ok(self.wall_scene(), "--world", "kinematic", "--config", off)
        self.assert_outcome(run, 7, 0)
        me = run.summary["robots"][-1]
        self.assertFalse(me["reached"])
        self.assertLess(me["path_length_m"], 2.0)  # it got to the wall and stayed

    # Five robots parked on a 0.45 m ring round robot 5's target: the 0.31 m
    # gaps would fit a 0.22 m robot, but not the policy's margin against
    # parked robots (0.29 m from each centre), so robot 5 waits and detours
    # round the ring for good. With make way the parked robot in its way
    # steps aside and back. (Started level with the target instead, 0.02 m
    # off its line, ODE grazes once, 0.03 mm: a displaced ring robot and
    # robot 5 meet head-on at the slowest speed levels, whose 0.245 m margin
    # the wheels' lag can overrun; discs do not touch.)
    def ring_scene(self):
        robots = [{"id": k, "start": [0.45 * math.cos(k * 2 * math.pi / 5), 0.45 * math.sin(k * 2 * math.pi / 5)]}
                  for k in range(5)]
        for r in robots:
            r["target"] = r["start"]
        robots.append({"id": 5, "start": [-1.5, -0.2], "target": [0.0, 0.0]})
        return self.write_scene({"name": "ring", "duration_s": 30, "control_period_s": 0.1, "robots": robots},
                                "ring.json")

    def test_rvo_make_way_opens_a_ring_of_parked_robots_the_robot_could_not_enter(self):
        on = self.write_scene({"make_way": {"enabled": True}}, "make_way.json")
        for world in ("kinematic", "ode"):
            with self.subTest(world=world):
                run = self.run_ok(self.ring_scene(), "--world", world, "--config", on)
                self.assert_outcome(run, 6, 0)
                me = run.summary["robots"][-1]
                print("[measured] ring %s make way: robot 5 home at %.1f s, closest %.3f m" %
                      (world, me["arrival_s"], run.summary["safety"]["min_separation_m"]))
                self.assertLess(me["arrival_s"], 20.0)  # measured 14.0 s (discs), 14.4 s (ODE)
                self.assertGreater(run.summary["accelerator"]["made_way"], 0)
                made_way = [r for r in run.rows if r["made_way"] == "1"]
                self.assertTrue(made_way and all(int(r["robot"]) < 5 for r in made_way))  # only the parked ones
        run = self.run_ok(self.ring_scene(), "--world", "kinematic")
        self.assert_outcome(run, 5, 0)
        self.assertFalse(run.summary["robots"][-1]["reached"])
        self.assertNotIn("made_way", run.summary["accelerator"])

    def test_head_on_rvo_turn_then_drive_wheels_no_contact(self):
        # The thesis' wheel controller stops to turn at every command change:
        # measured 23.3 s against 11.7 s with the smooth one, so a longer limit.
        self.assert_success(self.run_ok(self.scene("head_on", "--duration", "40"), "--controller", "turn_then_drive"),
                            "head_on rvo turn_then_drive")

    # ------------------------------------------------------------ thesis: what it does

    def thesis(self, kind, *options, args=()):
        run = self.run_ok(self.scene(kind, *options), "--policy", "thesis", *args)
        s = run.summary
        self.assertEqual(s["policy"], "thesis")
        print("[measured] %s %s thesis: %d/%d reached, %d contacts, min separation %.4f m, fallbacks %d, "
              "wheel clips %d, ended at %.1f s" % (kind, " ".join(options), s["reached_count"], s["robot_count"],
                                                   s["safety"]["physical_contacts"], s["safety"]["min_separation_m"],
                                                   s["accelerator"]["fallbacks"], s["wheel_clips"], s["end_s"]))
        return run

    def assert_outcome(self, run, reached, contacts):
        s = run.summary
        self.assertEqual(s["reached_count"], reached, [(r["id"], r["reached"], r["final_distance_m"]) for r in s["robots"]])
        self.assertEqual(s["safety"]["physical_contacts"], contacts, s["safety"]["contact_events"])

    # Measured: 2/2 home at 14.2 s, never closer than 0.96 m.
    def test_head_on_thesis_both_reach_without_contact(self):
        run = self.thesis("head_on")
        self.assert_outcome(run, 2, 0)
        self.assertTrue(run.summary["stopped_early"])

    # Measured: 4/4 home at 26.8 s, 2 fallbacks, closest 0.47 m.
    def test_crossing_thesis_all_four_reach_without_contact(self):
        self.assert_outcome(self.thesis("crossing"), 4, 0)

    # Measured: 4/4 home at 19.1 s, closest 0.39 m.
    def test_circle_4_thesis_all_four_reach_without_contact(self):
        self.assert_outcome(self.thesis("circle", "--robots", "4"), 4, 0)

    # Measured: 0/8 home, 0 contacts, closest 0.42 m. Every robot's cone keeps
    # holding a neighbour, so its selector keeps turning it right: the eight
    # circle the centre about 2 m out (2-5 m short of their targets, paths
    # of 6.1-7.0 m for 5 m trips) until the 28 s limit.
    def test_circle_8_thesis_none_reach_robots_circle_the_centre_without_contact_until_time_limit(self):
        run = self.thesis("circle", "--robots", "8")
        self.assert_outcome(run, 0, 0)
        s = run.summary
        self.assertFalse(s["stopped_early"])
        self.assertAlmostEqual(s["end_s"], s["duration_s"])
        for r in s["robots"]:
            self.assertGreater(r["path_length_m"], r["straight_line_m"], r["id"])
            self.assertGreater(r["final_distance_m"], 1.0, r["id"])
        self.assertGreater(s["safety"]["min_separation_m"], SUM_OF_RADII_M)

    # Measured: robots 1 and 3 home, robot 2 stops 1.12 m short (19
    # fallbacks to stop) at the 16 s limit; closest 0.256 m, no contact.
    def test_thesis1_scene_thesis_two_of_three_reach_without_contact(self):
        run = self.thesis("thesis1")
        self.assert_outcome(run, 2, 0)
        self.assertEqual([r["reached"] for r in run.summary["robots"]], [True, False, True])

    # ------------------------------------------------------------ contacts

    # Dense (8 robots, 0.25 m apart, 0.8 m box): measured 2/8 home in 15 s,
    # 250 fallbacks; two pose points came within 0.2088 m, below the 0.2195 m
    # footprint, without touching (their headings kept the boxes apart): the
    # footprint is where contact becomes possible, not certain.
    def test_dense_random_thesis_passes_within_the_footprint_without_contact(self):
        run = self.thesis("random", "--robots", "8", "--box", "0.8", "--spacing", "0.25", "--seed", "1")
        self.assert_outcome(run, 2, 0)
        sep = run.summary["safety"]["min_separation_m"]
        self.assertLess(sep, run.summary["safety"]["footprint_m"])
        self.assertGreater(sep, CHASSIS_WIDTH_M)

    def assert_contacts_counted(self, run, what):
        safety = run.summary["safety"]
        self.assertIn("physical_contacts", safety)
        self.assertGreater(safety["physical_contacts"], 0, what + ": the physics saw contacts, the summary none")
        self.assertEqual(safety["physical_contacts"], len(safety["contact_events"]))
        self.assertGreater(safety["robot_contact_joints"], 0)
        self.assertLess(safety["min_separation_m"], safety["footprint_m"])
        print("[measured] %s: %d contacts (%s), %d joints, min separation %.4f m"
              % (what, safety["physical_contacts"], ", ".join("%s at %.3f s" % (e["pair"], e["start_s"])
                                                              for e in safety["contact_events"]),
                 safety["robot_contact_joints"], safety["min_separation_m"]))

    # r2 = 0: the collision unit never sees a conflict, so the thesis policy
    # drives both robots straight at each other. Measured: they meet at
    # 5.63 s and push against each other until the limit: one event.
    def test_head_on_thesis_without_collision_radius_collides_and_summary_counts_the_contact(self):
        config = self.write_scene({"r2": 0}, "r2zero.json")
        run = self.thesis("head_on", args=("--config", config, "--duration", "8"))
        self.assert_contacts_counted(run, "head_on thesis r2 = 0")
        self.assert_outcome(run, 0, 1)
        e = run.summary["safety"]["contact_events"][0]
        self.assertEqual(sorted(e["pair"]), sorted(r["id"] for r in run.summary["robots"]))
        self.assertGreater(e["start_s"], 5.0)
        self.assertLess(e["start_s"], 6.5)

    # rvo without its margin (R = 0.22 m, the thesis' radius) and with the
    # finite-difference acceleration: measured 16/16 home, but robots 8 and
    # 11 touch three times from 6.2 s (3 events: they part for longer than
    # the debounce between them).
    def test_random_16_rvo_without_margin_collides_and_summary_counts_every_contact(self):
        config = self.write_scene({"r2": R2_Q10_22_022, "r2_reached": R2_Q10_22_022}, "r2_022.json")
        run = self.run_ok(self.scene("random", "--robots", "16", "--seed", "2"), "--policy", "rvo", "--config", config,
                          "--sampled-acceleration", "finite")
        self.assert_contacts_counted(run, "random 16 seed 2 rvo R = 0.22 m")
        self.assert_outcome(run, 16, 3)
        self.assertEqual({tuple(sorted(e["pair"])) for e in run.summary["safety"]["contact_events"]}, {(8, 11)})

    # ------------------------------------------------------------ determinism

    def test_same_scenario_and_seed_give_identical_summary_and_trajectory_bytes(self):
        scene = self.scene("crossing")
        a = self.run_ok(scene, "--seed", "5", trace_steps=20)
        b = self.run_ok(scene, "--seed", "5", trace_steps=20)
        sa = {k: v for k, v in a.summary.items() if k not in WALL_FIELDS}
        sb = {k: v for k, v in b.summary.items() if k not in WALL_FIELDS}
        self.assertEqual(sa, sb)
        self.assertEqual(sa["seed"], 5)
        for name in ("trajectories.csv", "trace.json", "config.json"):
            with open(os.path.join(a.dir, name), "rb") as f:
                ba = f.read()
            with open(os.path.join(b.dir, name), "rb") as f:
                bb = f.read()
            self.assertEqual(ba, bb, name + " differs between two identical runs")

    def test_beat_level_run_gives_the_closed_form_runs_bytes_and_says_so_in_config(self):
        # Private pools are timed in closed form by default; --beat-level puts
        # every beat through the 4-phase protocol: the same steps, commands,
        # trajectories and transaction trace (serial_cordic: private pools of
        # two pipelined collision units and a word-serial CORDIC).
        scene = self.scene("circle", "--robots", "5")
        arch = ["--arch", os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "arch",
                                       "serial_cordic.json")]
        a = self.run_ok(scene, *arch, trace_steps=30)
        b = self.run_ok(scene, *arch, "--beat-level", trace_steps=30)
        sa = {k: v for k, v in a.summary.items() if k not in WALL_FIELDS}
        sb = {k: v for k, v in b.summary.items() if k not in WALL_FIELDS}
        self.assertEqual(sa, sb)
        self.assertGreater(sa["accelerator"]["steps"], 100)
        for name in ("trajectories.csv", "trace.json"):
            with open(os.path.join(a.dir, name), "rb") as f:
                ba = f.read()
            with open(os.path.join(b.dir, name), "rb") as f:
                bb = f.read()
            self.assertEqual(ba, bb, name + " differs between the closed form and the beat-level run")
        with open(os.path.join(b.dir, "config.json")) as f:
            self.assertIs(json.load(f)["run"]["beat_level"], True)
        with open(os.path.join(a.dir, "config.json")) as f:
            self.assertNotIn("beat_level", json.load(f)["run"])

    def test_two_shared_controllers_bring_a_circle_of_six_home_and_config_records_them(self):
        # Six robots on two controllers (states from the state memory, each
        # free controller takes the next robot): a closed loop runs on it like
        # any architecture,
        # everyone arrives without contact, and config.json says how many
        # controllers there were.
        arch = os.path.join(self.tmp, "two_controllers.json")
        with open(arch, "w") as f:
            json.dump({"name": "two-controllers", "controllers": 2, "state_read_cycles": 2,
                       "controller_dispatch": "next_free"}, f)
        run = self.run_ok(self.scene("circle", "--robots", "6"), "--arch", arch)
        self.assert_success(run, "circle of 6 on two controllers")
        with open(os.path.join(run.dir, "config.json")) as f:
            a = json.load(f)["architecture"]
        self.assertEqual((a["controllers"], a["state_read_cycles"], a["controller_dispatch"]), (2, 2, "next_free"))

    # ------------------------------------------------------------ quantisation

    def test_quantised_states_seen_by_accelerator_equal_ode_states_within_one_lsb(self):
        # The finite-difference acceleration too (rvo's default sends 0).
        run = self.run_ok(self.scene("crossing"), "--sampled-acceleration", "finite")
        self.assertTrue(any(x["sent"] == "1" and int(x["q_ax"]) != 0 for x in run.rows))
        worst = 0.0
        checked = 0
        for x in run.rows:
            if x["sent"] != "1":
                continue
            for q, f in (("q_x", "x_m"), ("q_y", "y_m"), ("q_vx", "vx_m_s"), ("q_vy", "vy_m_s"),
                         ("q_ax", "ax_m_s2"), ("q_ay", "ay_m_s2")):
                err = abs(int(x[q]) / Q - num(x, f)) * Q
                worst = max(worst, err)
                self.assertLessEqual(err, 1.0, "%s at t = %s: %s vs %s" % (q, x["t_s"], x[q], x[f]))
                checked += 1
        self.assertGreater(checked, 1000)
        self.assertEqual(run.summary["quantisation_saturations"], 0)
        print("[measured] %d quantised values, worst error %.3f LSB" % (checked, worst))

    def sent_accelerations(self, run):
        return [(int(x["q_ax"]), int(x["q_ay"])) for x in run.rows if x["sent"] == "1"]

    def test_rvo_sends_zero_acceleration_in_ode_thesis_the_velocity_change_and_config_says_which(self):
        # rvo's commands are velocities held for a period: the last change does not go on.
        rvo = self.run_ok(self.scene("crossing"))
        self.assertTrue(all(a == (0, 0) for a in self.sent_accelerations(rvo)))
        with open(os.path.join(rvo.dir, "config.json")) as f:
            self.assertEqual(json.load(f)["run"]["sampled_acceleration"], "zero")
        thesis = self.run_ok(self.scene("head_on"), "--policy", "thesis")
        self.assertTrue(any(a != (0, 0) for a in self.sent_accelerations(thesis)))
        with open(os.path.join(thesis.dir, "config.json")) as f:
            self.assertEqual(json.load(f)["run"]["sampled_acceleration"], "finite")
        zero = self.run_ok(self.scene("head_on"), "--policy", "thesis", "--sampled-acceleration", "zero")
        self.assertTrue(all(a == (0, 0) for a in self.sent_accelerations(zero)))
        p = mrca(["run", self.scene("head_on"), "--out", os.path.join(self.tmp, "bad"), "--sampled-acceleration", "x"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("--sampled-acceleration", p.stderr)

    # ------------------------------------------------------------ timing in the loop

    def test_slow_accelerator_deadline_misses_and_skipped_periods_are_counted(self):
        # A 1 ms accelerator clock: 76-154 cycle steps take 76-154 ms, longer
        # than the 100 ms period. The loop keeps running and counts.
        arch = self.write_scene({"name": "slow-clock", "clock_ns": 1000000}, "slow.json")
        run = self.run_ok(self.scene("head_on"), "--arch", arch)
        acc = run.summary["accelerator"]
        self.assertGreater(acc["deadline_misses"], 0)
        self.assertGreater(acc["skipped_periods"], 0)
        print("[measured] 1 ms clock: %d deadline misses, %d skipped periods of %d, max response %.3f s"
              % (acc["deadline_misses"], acc["skipped_periods"], len(run.rows) // 2, acc["max_response_s"]))

    # ------------------------------------------------------------ files

    def test_trace_stops_after_the_step_that_reaches_its_transaction_cap(self):
        # A large scene's default trace would be gigabytes: --trace-events
        # caps it (default 1,000,000), at a step boundary.
        out = os.path.join(self.tmp, "capped")
        p = mrca(["run", "--out", out, "--duration", "20", "--no-plot", "--trace-events", "500"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("transactions, --trace-events)", p.stdout)
        with open(os.path.join(out, "summary.json")) as f:
            t = json.load(f)["trace"]
        self.assertFalse(t["complete"])
        self.assertEqual(t["step_cap"], 100)
        self.assertGreater(t["steps_recorded"], 1)
        self.assertLess(t["steps_recorded"], 100)
        self.assertGreaterEqual(t["events"], 500)
        with open(os.path.join(out, "trace.json")) as f:
            events = [e for e in json.load(f)["traceEvents"] if e["ph"] == "X"]
        self.assertEqual(len(events), t["events"])
        steps = sorted(e["ts"] for e in events if e["name"] == "scheduler")
        self.assertEqual(len(steps), t["steps_recorded"], "whole steps only")
        self.assertLess(len([e for e in events if e["ts"] < steps[-1]]), 500, "it stops at the step that reached the cap")
        with open(os.path.join(out, "config.json")) as f:
            self.assertEqual(json.load(f)["run"]["trace_events"], 500)
        # 0: no cap, the first --trace-steps steps.
        out = os.path.join(self.tmp, "uncapped")
        p = mrca(["run", "--out", out, "--duration", "20", "--no-plot", "--trace-events", "0", "--trace-steps", "30"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            self.assertEqual(json.load(f)["trace"]["steps_recorded"], 30)
        p = mrca(["run", "--out", out, "--trace-events", "-1"])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--trace-events", p.stderr)

    def test_default_scene_writes_summary_config_trajectories_trace_and_plot(self):
        out = os.path.join(self.tmp, "default")
        p = mrca(["run", "--out", out, "--duration", "20", "--trace-steps", "5"])
        self.assertEqual(p.returncode, 0, p.stderr)
        run = Run(out, p)
        self.check_report(run)
        s = run.summary
        for field in ("all_reached", "robots", "safety", "accelerator", "impl", "policy", "wall_s",
                      "real_time_factor", "duration_s", "wheel_clips", "quantisation_saturations"):
            self.assertIn(field, s)
        for field in ("latency_cycles", "deadline_misses", "overflows", "fallbacks", "steps"):
            self.assertIn(field, s["accelerator"])
        self.assertEqual(set(s["accelerator"]["latency_cycles"]) >= {"min", "p50", "p99", "max"}, True)
        self.assertEqual(s["scenario"], "default")
        self.assertEqual(s["trace"]["steps_recorded"], 5)
        with open(os.path.join(out, "trace.json")) as f:
            trace = json.load(f)
        complete = [e for e in trace["traceEvents"] if e["ph"] == "X"]
        self.assertEqual(len(complete), s["trace"]["events"])
        self.assertEqual(len([e for e in complete if e["name"] == "scheduler"]), 5)
        with open(os.path.join(out, "config.json")) as f:
            config = json.load(f)
        self.assertEqual(set(config) >= {"accelerator", "architecture", "scenario"}, True)
        self.assertEqual(config["scenario"]["duration_s"], 20)
        png = os.path.join(out, "trajectories.png")
        if os.path.exists(png):
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertIn(png, p.stdout)
        else:
            self.assertIn("no plot:", p.stderr)  # said so, in one line
        self.assertIn(os.path.join(out, "summary.json"), p.stdout)

    # ------------------------------------------------------------ bad input

    def test_bad_scenario_unknown_field_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [0, 0], "target": [1, 0], '
                                              '"colour": "red"}]}'), "robots[0].colour", "unknown field")

    def test_bad_scenario_wrong_type_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": "ten", "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [0, 0], "target": [1, 0]}]}'),
                             "duration_s", "expected a number")

    def test_bad_scenario_start_off_floor_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [13.1, 0], "target": [1, 0]}]}'),
                             "robots[0].start[0]", "off the 25 m floor")

    def test_bad_scenario_overlapping_starts_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [0, 0], "target": [1, 0]}, '
                                              '{"id": 1, "start": [0.1, 0.1], "target": [-1, 0]}]}'),
                             "robots[1].start", "overlap")

    def test_bad_scenario_duplicate_ids_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 3, "start": [0, 0], "target": [1, 0]}, '
                                              '{"id": 3, "start": [0, 2], "target": [1, 2]}]}'),
                             "robots[1].id", "also the id")

    def test_bad_scenario_no_robots_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": []}'), "robots", "no robots")

    def test_bad_scenario_invalid_json_and_missing_file_rejected(self):
        self.assert_rejected(self.write_scene('{"name": "x", '), "not valid JSON")
        self.assert_rejected(os.path.join(self.tmp, "missing.json"), "missing.json", "cannot read")

    def test_bad_scenario_accelerator_parameter_rejected_naming_it(self):
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [0, 0], "target": [1, 0]}], '
                                              '"accelerator": {"r2": 1.5}}'), "accelerator.r2")
        self.assert_rejected(self.write_scene('{"name": "x", "duration_s": 5, "control_period_s": 0.1, '
                                              '"robots": [{"id": 0, "start": [0, 0], "target": [1, 0]}], '
                                              '"accelerator": {"cordic": {"stages": 3}}}'), "accelerator.cordic.stages")

    def test_bad_options_duration_arch_and_config_rejected_naming_them(self):
        scene = self.scene("head_on")
        self.assert_rejected(scene, "--duration", "must be > 0", args=["--duration", "0"])
        self.assert_rejected(scene, "--duration", "limit", args=["--duration", "7200"])
        arch = self.write_scene('{"clock_ns": -1}', "arch.json")
        self.assert_rejected(scene, "--arch", "clock_ns", args=["--arch", arch])
        config = self.write_scene('{"tau_q8_8": "long"}', "config.json")
        self.assert_rejected(scene, "--config", "tau_q8_8", args=["--config", config])

    def test_scenario_command_warns_when_robots_start_inside_the_collision_radius(self):
        # 256 robots on the ring the floor allows start 0.295 m apart, inside
        # r2's 0.32 m: the scene is written, with one warning line
        path = os.path.join(self.tmp, "c256.json")
        p = mrca(["scenario", "circle", "--robots", "256", "-o", path])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(json.load(open(path))["robots"]), 256)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertRegex(lines[0], r"^mrca scenario: warning: robots \d+ and \d+ start 0\.2945 m apart, inside "
                                   r"the rvo policy's collision radius of 0\.3200 m \(r2\)")
        # targets closer than r2_reached (0.29 m) get their own line; roomy scenes none
        p = mrca(["scenario", "random", "--robots", "64", "--spacing", "0.28"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual([l.split(" apart")[0].split()[-3] for l in p.stderr.splitlines()], ["start", "targets"],
                         p.stderr)
        self.assertIn("(r2_reached)", p.stderr)
        for kind in (["circle", "--robots", "200"], ["random", "--robots", "64"], ["thesis1"], ["default"]):
            p = mrca(["scenario"] + kind)
            self.assertEqual((p.returncode, p.stderr), (0, ""), kind)

    def test_scenario_command_rejects_option_that_does_not_apply(self):
        p = mrca(["scenario", "thesis1", "--robots", "5"])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--robots", p.stderr)
        self.assertEqual(p.stdout, "")
        p = mrca(["scenario", "spiral"])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)


if __name__ == "__main__":
    mrca_unittest.main(__name__)
