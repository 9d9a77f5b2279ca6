#!/usr/bin/env python3
"""The ORCA comparison (regress/bench/peer_orca.py, docs/peer_orca.md): its
--quick scenes produce every row, and every number in the table is what the
run's own summary.json says; --keep-rows joins an earlier run's rows. The
policy sweep (regress/bench/policy_sweep.py) scores each value from its own
runs. The bench at scale (regress/bench/scale_arrival.py) counts robots home
by the scene's own duration and by its longer limit from the runs.

Usage: peer_orca_test.py MRCA_BINARY [TEST_NAME ...]
"""
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "bench"))
import mrca_unittest  # noqa: E402
import peer_orca  # noqa: E402
import scale_arrival  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
SCRIPT = os.path.join(HERE, "..", "bench", "peer_orca.py")
SWEEP = os.path.join(HERE, "..", "bench", "policy_sweep.py")
CLOSED_LOOP = os.path.join(HERE, "..", "bench", "run_closed_loop_bench.py")
SCALE = os.path.join(HERE, "..", "bench", "scale_arrival.py")
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))


def bench(*args, script=SCRIPT):
    return subprocess.run([sys.executable, script, "--mrca", MRCA] + list(args), capture_output=True, text=True,
                          timeout=600)


class PeerOrcaTest(mrca_unittest.SceneCase):
    tmp_prefix = "mrca-peer-orca-"

    def orca_or_skip(self):
        p = subprocess.run([MRCA, "run", self.scene("head_on"), "--policy", "orca", "--duration", "0.1", "--out",
                            os.path.join(self.tmp, "probe"), "--no-plot"], capture_output=True, text=True)
        if p.returncode == 2 and "RVO2" in p.stderr:
            self.skipTest("this mrca has no RVO2: " + p.stderr.strip())

    def test_quick_comparison_has_every_world_policy_row_and_its_numbers_come_from_the_runs(self):
        self.orca_or_skip()
        out = os.path.join(self.tmp, "out")
        p = bench("--quick", "--out", out, "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "peer_orca.csv")) as f:
            rows = list(csv.DictReader(f))
        keys = {(r["scene"], r["world"], r["policy"]) for r in rows}
        want = {(s, w, pol) for s in ("head_on", "circle-4") for w in peer_orca.WORLDS for pol in peer_orca.POLICIES}
        self.assertEqual(keys, want)
        for r in rows:
            with open(os.path.join(out, "runs", r["scene"], "%s-%s" % (r["world"], r["policy"]), "summary.json")) as f:
                s = json.load(f)
            self.assertEqual(int(r["arrived"]), s["reached_count"], r)
            self.assertEqual(int(r["contacts"]), s["safety"]["physical_contacts"], r)
            self.assertAlmostEqual(float(r["closest_m"]), s["safety"]["min_separation_m"], places=4)
            if s["all_reached"]:
                self.assertAlmostEqual(float(r["makespan_s"]), max(x["arrival_s"] for x in s["robots"]), places=3)
            else:
                self.assertEqual(r["makespan_s"], "", "no makespan when someone did not arrive: %s" % r)
        by = {(r["scene"], r["world"], r["policy"]): r for r in rows}
        # What the comparison exists to show: pure ORCA deadlocks on the
        # exactly symmetric head-on pair of discs, the accelerator does not.
        self.assertEqual(by[("head_on", "kinematic", "orca-none")]["arrived"], "0")
        self.assertEqual(by[("head_on", "kinematic", "rvo")]["arrived"], "2")
        with open(os.path.join(out, "peer_orca.md")) as f:
            md = f.read()
        self.assertIn("| head_on | 2 | kinematic | rvo | 2/2 |", md)
        with open(os.path.join(out, "config.json")) as f:
            self.assertEqual(json.load(f)["runs"], len(want))

    def test_makespan_ideal_is_the_longest_straight_line_at_v_max(self):
        robots = [{"reached": True, "arrival_s": 12.0, "straight_line_m": 4.0, "path_ratio": 1.1},
                  {"reached": True, "arrival_s": 9.0, "straight_line_m": 2.0, "path_ratio": 1.3}]
        summary = {"robots": robots, "safety": {"min_separation_m": 0.3, "physical_contacts": 0},
                   "end_s": 12.1, "wall_s": 1.0}
        m = peer_orca.metrics(summary, {"accelerator": {"path_planner": {"v_max": 819}}, "run": {}})
        self.assertAlmostEqual(m["ideal_s"], 4.0 / (819 / 2048.0))
        self.assertAlmostEqual(m["makespan_ratio"], 12.0 / m["ideal_s"])
        self.assertAlmostEqual(m["path_ratio"], 1.2)
        robots[1]["reached"] = False
        m = peer_orca.metrics(summary, {"run": {"software_policy": {"max_speed_m_s": 0.4}}})
        self.assertIsNone(m["makespan_s"])
        self.assertEqual(m["arrival_pct"], 50.0)
        self.assertAlmostEqual(m["ideal_s"], 10.0)

    def test_scale_arrival_quick_runs_each_scene_to_its_limit_and_counts_home_by_the_scenes_duration(self):
        out = os.path.join(self.tmp, "scale")
        p = bench("--quick", "--out", out, "--jobs", "2", script=SCALE)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "scale_arrival.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual({(r["scene"], r["world"]) for r in rows},
                         {(s, w) for s in ("circle-8", "random-dense-16-s1") for w in peer_orca.WORLDS})
        for r in rows:
            with open(os.path.join(out, "scenes", r["scene"] + ".json")) as f:
                scene_duration = json.load(f)["duration_s"]
            with open(os.path.join(out, "runs", r["scene"], r["world"], "summary.json")) as f:
                s = json.load(f)
            self.assertEqual(s["duration_s"], 60.0, "the run was given the limit, not the scene's duration")
            self.assertEqual(float(r["duration_s"]), scene_duration)
            self.assertEqual(int(r["home"]), s["reached_count"], r)
            self.assertEqual(int(r["home_by_duration"]),
                             sum(1 for x in s["robots"] if x["reached"] and x["arrival_s"] <= scene_duration), r)
            self.assertEqual(int(r["contacts"]), s["safety"]["physical_contacts"], r)
            self.assertEqual(r["not_home"], " ".join(str(x["id"]) for x in s["robots"] if not x["reached"]))
            # What users read it for: small scenes are all home, without contacts.
            self.assertEqual(int(r["home"]), int(r["robots"]), r)
            self.assertEqual(int(r["contacts"]), 0, r)
            self.assertAlmostEqual(float(r["makespan_s"]), max(x["arrival_s"] for x in s["robots"]), places=3)
        with open(os.path.join(out, "scale_arrival.md")) as f:
            self.assertIn("| circle-8 | 8 | kinematic | 8/8 (", f.read())

    def test_scale_arrival_row_counts_a_late_arrival_only_by_the_limit(self):
        robots = [{"id": 0, "reached": True, "arrival_s": 10.0, "straight_line_m": 4.0, "path_ratio": 1.0},
                  {"id": 1, "reached": True, "arrival_s": 50.0, "straight_line_m": 4.0, "path_ratio": 1.2},
                  {"id": 2, "reached": False, "arrival_s": None, "straight_line_m": 4.0, "path_ratio": 2.0}]
        summary = {"robots": robots, "safety": {"min_separation_m": 0.3, "physical_contacts": 0},
                   "end_s": 100.0, "wall_s": 1.0, "real_time_factor": 100.0}
        config = {"run": {"software_policy": {"max_speed_m_s": 0.4}}}
        r = scale_arrival.row_of("s", "kinematic", summary, config, 30.0, 100.0)
        self.assertEqual((r["home_by_duration"], r["home"], r["not_home"]), (1, 2, "2"))
        self.assertIsNone(r["makespan_s"])
        # Percentiles over every robot (nearest rank): the median is the
        # second arrival, the 90th the robot that never came.
        self.assertAlmostEqual(r["p50_ratio"], 50.0 / 10.0)
        self.assertIsNone(r["p90_ratio"])
        robots[2].update(reached=True, arrival_s=80.0)
        r = scale_arrival.row_of("s", "kinematic", summary, config, 30.0, 100.0)
        self.assertEqual((r["home"], r["not_home"]), (3, ""))
        self.assertAlmostEqual(r["makespan_ratio"], 80.0 / 10.0)
        self.assertAlmostEqual(r["p90_ratio"], 80.0 / 10.0)

    def test_scale_arrival_bad_options_rejected_naming_the_option(self):
        for args, option in ((["--seeds", "1,x"], "--seeds"), (["--ode-seeds", ""], "--ode-seeds"),
                             (["--limit", "0"], "--limit"), (["--worlds", "moon"], "--worlds")):
            with self.subTest(args=args):
                p = bench("--out", os.path.join(self.tmp, "bad"), *args, script=SCALE)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                self.assertIn(option, p.stderr)

    def test_keep_rows_joins_an_earlier_runs_rows_of_what_is_not_run_again(self):
        out = os.path.join(self.tmp, "kept")
        old = os.path.join(self.tmp, "old.csv")
        rows = [{"scene": "head_on", "family": "head_on", "robots": 2, "world": "kinematic", "policy": "orca-turn",
                 "arrived": 2, "arrival_pct": 100.0, "makespan_s": 11.0, "ideal_s": 10.0, "makespan_ratio": 1.1,
                 "path_ratio": 1.01, "closest_m": 0.3, "contacts": 0, "end_s": 11.1, "wall_s": 0.5}]
        rows.append(dict(rows[0], policy="rvo", arrived=1, makespan_s=None, makespan_ratio=None))  # run again
        rows.append(dict(rows[0], scene="circle-99"))  # not a scene of this run: left out
        with open(old, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=peer_orca.COLUMNS)
            w.writeheader()
            for r in rows:
                w.writerow({k: "" if v is None else v for k, v in r.items()})
        p = bench("--quick", "--out", out, "--policies", "rvo", "--worlds", "kinematic", "--keep-rows", old)
        self.assertEqual(p.returncode, 0, p.stderr)
        got = peer_orca.read_rows(os.path.join(out, "peer_orca.csv"))
        by = {(r["scene"], r["world"], r["policy"]): r for r in got}
        self.assertEqual(set(by), {("head_on", "kinematic", "rvo"), ("circle-4", "kinematic", "rvo"),
                                   ("head_on", "kinematic", "orca-turn")})
        self.assertEqual(by[("head_on", "kinematic", "orca-turn")], rows[0])
        self.assertEqual(by[("head_on", "kinematic", "rvo")]["arrived"], 2)  # this run's, not the kept one
        with open(os.path.join(out, "peer_orca.md")) as f:
            self.assertIn("| head_on | kinematic | 2/2, ", f.read())  # the verdict row: rvo against the kept ORCA
        with open(os.path.join(out, "config.json")) as f:
            kept = json.load(f)["kept_rows"]
        self.assertEqual((kept["rows"], kept["policies"]), (1, ["orca-turn"]))

    def test_policy_sweep_scores_each_value_from_its_own_runs_and_marks_the_default(self):
        out = os.path.join(self.tmp, "sweep")
        p = bench("--out", out, "--key", "r2_reached", "--values", "429496,352741", "--worlds", "kinematic",
                  "--families", "head_on,crossing", "--jobs", "2", script=SWEEP)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "policy_sweep.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual({(r["scene"], r["value"]) for r in rows},
                         {(s, v) for s in ("head_on", "crossing") for v in ("429496", "352741")})
        for r in rows:
            run = os.path.join(out, "runs", r["scene"], "kinematic-r2_reached-" + r["value"])
            with open(os.path.join(run, "summary.json")) as f:
                s = json.load(f)
            with open(os.path.join(run, "config.json")) as f:
                self.assertEqual(json.load(f)["accelerator"]["r2_reached"], int(r["value"]))
            self.assertEqual(int(r["arrived"]), s["reached_count"], r)
            self.assertEqual(int(r["contacts"]), s["safety"]["physical_contacts"], r)
        with open(os.path.join(out, "policy_sweep.md")) as f:
            md = f.read()
        self.assertIn("| 352741 (default) | 6/6 (100.0%) | 0 | 2/2 |", md)
        self.assertIn("| 429496 | 6/6 (100.0%) | 0 | 2/2 |", md)

    def test_policy_sweep_sets_a_nested_key_by_its_dotted_path(self):
        out = os.path.join(self.tmp, "sweep")
        p = bench("--out", out, "--key", "path_planner.bias", "--values", "2860,4290", "--worlds", "kinematic",
                  "--families", "head_on", "--jobs", "2", script=SWEEP)
        self.assertEqual(p.returncode, 0, p.stderr)
        for v in (2860, 4290):
            with open(os.path.join(out, "runs", "head_on", "kinematic-path_planner.bias-%d" % v, "config.json")) as f:
                self.assertEqual(json.load(f)["accelerator"]["path_planner"]["bias"], v)
        with open(os.path.join(out, "policy_sweep.md")) as f:
            self.assertIn("| 2860 (default) |", f.read())

    def test_recorded_commands_carry_no_machine_path(self):
        # as a CMake target calls the bench: absolute paths into the checkout
        out = os.path.join(self.tmp, "rtf.json")
        p = bench("--robots", "3", "--reps", "1", "--duration", "0.5",
                  "--arch", os.path.join(REPO, "arch", "swarm_256.json"),
                  "--config=" + os.path.join(REPO, "regress", "bench", "select_8_within_2m.json"),
                  "--out", out, script=CLOSED_LOOP)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            doc = json.load(f)
        self.assertEqual(doc["command"], "python3 regress/bench/run_closed_loop_bench.py --robots 3 --reps 1 "
                         "--duration 0.5 --arch arch/swarm_256.json "
                         "--config=regress/bench/select_8_within_2m.json")
        self.assertEqual(doc["config"], {"max_neighbours": 8, "neighbour_radius": 4096})
        self.assertEqual(doc["results"][0]["robots"], 3)
        # a path outside the checkout is kept as given
        self.assertIn("--scenes /elsewhere/s.json",
                      peer_orca.recorded_command("peer_orca.py", ["--mrca", MRCA, "--scenes", "/elsewhere/s.json"]))

    def test_policy_sweep_unknown_key_and_out_of_range_value_rejected_naming_the_option(self):
        for args, option in ((["--key", "radius", "--values", "1"], "--key"),
                             (["--key", "r2_reached", "--values", "1,-1"], "--values"),
                             (["--key", "policy", "--values", "1"], "--key"),
                             (["--key", "path_planner", "--values", "1"], "--key"),
                             (["--key", "path_planner.colour", "--values", "1"], "--key")):
            with self.subTest(args=args):
                p = bench("--out", os.path.join(self.tmp, "bad"), *args, script=SWEEP)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                self.assertIn(option, p.stderr)

    def test_config_reaches_every_run_accelerator_and_orca_alike(self):
        # A faster approach to the target (the preferred speed's gain, which
        # the path planner and ORCA share) shortens both policies' head-on.
        self.orca_or_skip()
        cfg = os.path.join(self.tmp, "gain.json")
        with open(cfg, "w") as f:
            json.dump({"path_planner": {"gain_q8_8": 1024}}, f)
        common = ("--quick", "--worlds", "kinematic", "--policies", "rvo,orca-turn", "--jobs", "2")
        makespan = {}
        for name, extra in (("default", ()), ("gain", ("--config", cfg))):
            out = os.path.join(self.tmp, name)
            p = bench(*common, "--out", out, *extra)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "peer_orca.csv")) as f:
                rows = list(csv.DictReader(f))
            makespan[name] = {r["policy"]: float(r["makespan_s"]) for r in rows if r["scene"] == "head_on"}
            for r in rows:
                with open(os.path.join(out, "runs", r["scene"], "kinematic-%s" % r["policy"], "config.json")) as f:
                    run = json.load(f)
                self.assertEqual(run["accelerator"]["path_planner"]["gain_q8_8"], 1024 if extra else 256, r)
            with open(os.path.join(out, "config.json")) as f:
                self.assertEqual(json.load(f)["config"], {"path_planner": {"gain_q8_8": 1024}} if extra else None)
        for policy in ("rvo", "orca-turn"):
            self.assertLess(makespan["gain"][policy], makespan["default"][policy] - 0.5, policy)
        # A parameter mrca refuses stops the comparison before any run.
        with open(cfg, "w") as f:
            json.dump({"path_planner": {"gian": 1}}, f)
        p = bench("--quick", "--out", os.path.join(self.tmp, "bad"), "--config", cfg)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--config", p.stderr)
        self.assertIn("path_planner.gian", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "bad", "runs")))

    def test_unknown_policy_rejected_in_one_line_naming_the_option(self):
        p = bench("--policies", "rvo,orca-magic", "--out", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--policies", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "bad")))


if __name__ == "__main__":
    mrca_unittest.main(__name__)
