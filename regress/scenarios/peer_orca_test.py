#!/usr/bin/env python3
"""The ORCA comparison (regress/bench/peer_orca.py, docs/peer_orca.md): its
--quick scenes produce every row, and every number in the table is what the
run's own summary.json says.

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

MRCA = os.environ.get("MRCA_BIN", "")
SCRIPT = os.path.join(HERE, "..", "bench", "peer_orca.py")


def bench(*args):
    return subprocess.run([sys.executable, SCRIPT, "--mrca", MRCA] + list(args), capture_output=True, text=True,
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

    def test_unknown_policy_rejected_in_one_line_naming_the_option(self):
        p = bench("--policies", "rvo,orca-magic", "--out", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--policies", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "bad")))


if __name__ == "__main__":
    mrca_unittest.main(__name__)
