#!/usr/bin/env python3
"""Tests of `mrca eval` (docs/eval.md) through the real binary.

Usage: eval_cli_test.py MRCA_BINARY [TEST_NAME ...]
       (or MRCA_BIN=... eval_cli_test.py [TEST_NAME ...])

A TEST_NAME is a test method name (e.g. test_um_thesis_table_4_1); ctest runs
each one as its own test (regress/unit/cli.cmake), so a failure is named.
Python standard library only.
"""

import json
import math
import os
import random
import selectors
import subprocess
import sys
import tempfile
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

HERE = os.path.dirname(os.path.realpath(__file__))
VECTORS = os.path.join(HERE, "..", "vectors")
MRCA = os.environ.get("MRCA_BIN", "")

# Thesis inputs (docs/design.md, Number formats: raw Q5.11 / Q10.22).
UM_4_1 = {"x": 4096, "y": 6144, "vx": 819, "vy": 819, "ax": 20, "ay": 20, "t": 1}
CD_4_2 = {"x1": 4096, "y1": 4096, "vx1": -409, "vy1": -409,
          "x2": 0, "y2": 0, "vx2": 409, "vy2": 409, "r2": 203004}
CD_4_4 = {"x1": 204, "y1": 409, "vx1": 204, "vy1": 819,
          "x2": 1024, "y2": 204, "vx2": 204, "vy2": 409, "r2": 203004}
ROBOT = {"x": 0, "y": 0, "vx": 0, "vy": 0, "ax": 0, "ay": 0, "tx": 4096, "ty": 0}

Q5_11 = 2048.0
FIX14 = 16384.0
FIX13 = 8192.0


def run(args, lines=(), stdin_text=None, timeout=60):
    """Runs mrca with the given JSON objects (or raw text) on stdin."""
    if stdin_text is None:
        stdin_text = "".join(
            (l if isinstance(l, str) else json.dumps(l)) + "\n" for l in lines)
    return subprocess.run([MRCA] + args, input=stdin_text, capture_output=True,
                          text=True, timeout=timeout)


def outputs(proc):
    return [json.loads(l) for l in proc.stdout.splitlines()]


write_temp = mrca_unittest.write_temp


class EvalTestCase(unittest.TestCase):
    # A parameter file holding `text`, removed after the test.
    def config(self, text):
        path = write_temp(text)
        self.addCleanup(os.unlink, path)
        return path

    def eval_ok(self, block, lines, *args):
        p = run(["eval", block] + list(args), lines)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stderr, "")
        out = outputs(p)
        self.assertEqual(len(out), len(lines))
        return out

    def assert_one_error_line(self, p, *needles):
        self.assertNotEqual(p.returncode, 0)
        self.assertNotIn("Traceback", p.stderr)
        err = p.stderr.splitlines()
        self.assertEqual(len(err), 1, "stderr must be exactly one line: %r" % p.stderr)
        for n in needles:
            self.assertIn(n, err[0])
        return err[0]

    def assert_bad_line(self, block, good, bad, field, *args):
        """`good` lines, then `bad` (object or raw text), then one more good line:
        exit 2, one stderr line naming the line number and field, and stdout
        holding exactly the outputs of the lines before the bad one."""
        p = run(["eval", block] + list(args), list(good) + [bad] + list(good[:1]))
        self.assertEqual(p.returncode, 2, p.stderr)
        line = self.assert_one_error_line(p)
        prefix = "mrca eval: line %d: %s" % (len(good) + 1, field)
        self.assertTrue(line.startswith(prefix), "%r does not start with %r" % (line, prefix))
        self.assertEqual(len(p.stdout.splitlines()), len(good))
        return line


# ----------------------------------------------------------------- um ----

class UpdateUnit(EvalTestCase):
    def test_um_thesis_table_4_1_gives_4925_6973_839_839(self):
        (o,) = self.eval_ok("um", [UM_4_1], "--policy", "thesis")
        self.assertEqual(list(o), ["xnew", "ynew", "vxnew", "vynew", "overflow"])
        self.assertEqual((o["xnew"], o["ynew"], o["vxnew"], o["vynew"]), (0x133D, 0x1B3D, 0x347, 0x347))
        self.assertIs(o["overflow"], False)

    def test_um_saturation_raises_overflow_flag_instead_of_wrapping(self):
        (o,) = self.eval_ok("um", [dict(UM_4_1, x=32767, vx=32767)], "--policy", "thesis")
        self.assertEqual(o["xnew"], 32767)
        self.assertIs(o["overflow"], True)

    def test_um_vector_file_matches_expected(self):
        self.check_vector_file("um", "thesis_um")

    def check_vector_file(self, block, name):
        with open(os.path.join(VECTORS, name + ".jsonl")) as f:
            inp = f.read()
        with open(os.path.join(VECTORS, name + ".expected.jsonl")) as f:
            expected = f.read()
        p = run(["eval", block, "--policy", "thesis"], stdin_text=inp)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout, expected)


# ----------------------------------------------------------------- cd ----

class CollisionUnit(EvalTestCase):
    KEYS = ["r_sq", "vab_sq", "dot", "dot_sq", "lhs", "rhs",
            "in_cone", "overlap", "approaching", "within_horizon", "collision"]

    def test_cd_thesis_tables_4_2_4_3_collision(self):
        (o,) = self.eval_ok("cd", [CD_4_2], "--policy", "thesis")
        self.assertEqual(list(o), self.KEYS)
        self.assertEqual(o["r_sq"], 0x2000000)
        self.assertEqual(o["vab_sq"], 0x146B88)
        self.assertEqual(o["dot_sq"], 0x28D710000000)
        self.assertEqual(o["lhs"], 0)
        self.assertEqual(o["rhs"], 0x3F40C699E0)
        self.assertIs(o["in_cone"], True)
        self.assertIs(o["collision"], True)

    def test_cd_thesis_tables_4_4_4_5_no_collision(self):
        (o,) = self.eval_ok("cd", [CD_4_4], "--policy", "thesis")
        self.assertEqual(o["r_sq"], 0xAE6B9)
        self.assertEqual(o["vab_sq"], 0x290A4)
        self.assertEqual(o["dot_sq"], 0x1A5123A44)
        self.assertEqual(o["lhs"], 0x1A5123A440)
        self.assertEqual(o["rhs"], 0x7F201C170)
        self.assertIs(o["in_cone"], False)
        self.assertIs(o["overlap"], False)
        self.assertIs(o["collision"], False)

    def test_cd_vector_file_matches_expected(self):
        UpdateUnit.check_vector_file(self, "cd", "thesis_cd")

    def test_cd_products_beyond_64_bits_are_exact_json_integers(self):
        # Extreme int16 inputs: dot_sq and lhs need 68 bits (docs/design.md, Number formats).
        i = {"x1": 32767, "y1": 32767, "vx1": 32767, "vy1": -32768,
             "x2": -32768, "y2": -32768, "vx2": -32768, "vy2": 32767, "r2": 4294967295}
        (o,) = self.eval_ok("cd", [i])
        a, b = i["x1"] - i["x2"], i["y1"] - i["y2"]
        c, d = i["vx1"] - i["vx2"], i["vy1"] - i["vy2"]
        r_sq, vab_sq, dot = a * a + b * b, c * c + d * d, a * c + b * d
        self.assertEqual((o["r_sq"], o["vab_sq"], o["dot"]), (r_sq, vab_sq, dot))
        self.assertEqual(o["dot_sq"], dot * dot)
        self.assertEqual(o["lhs"], r_sq * vab_sq - dot * dot)
        self.assertEqual(o["rhs"], vab_sq * i["r2"])
        self.assertGreater(o["lhs"], 2 ** 64)

    def test_cd_rvo_policy_needs_approach_within_horizon(self):
        # Table 4.2's pair meets after 5 s: beyond the rvo default horizon of 4 s.
        (o,) = self.eval_ok("cd", [CD_4_2], "--policy", "rvo")
        self.assertIs(o["approaching"], True)
        self.assertIs(o["within_horizon"], False)
        self.assertIs(o["collision"], False)


# ------------------------------------------------------------- cordic ----

class Cordic(EvalTestCase):
    def test_cordic_translate_unit_x_gives_magnitude_one_phase_zero(self):
        (o,) = self.eval_ok("cordic", [{"mode": "translate", "x": 16384, "y": 0}])
        self.assertEqual(list(o), ["magnitude", "phase", "overflow"])
        self.assertLessEqual(abs(o["magnitude"] - 16384), 2)
        self.assertLessEqual(abs(o["phase"]), 2)
        self.assertIs(o["overflow"], False)

    def test_cordic_translate_matches_hypot_and_atan2_within_2_lsb(self):
        points = [(16384, 0), (0, 16384), (-16384, 0), (0, -16384), (11585, 11585),
                  (-8000, 3000), (1234, -15000), (-16384, -16384), (100, 5)]
        out = self.eval_ok("cordic", [{"mode": "translate", "x": x, "y": y} for x, y in points])
        for (x, y), o in zip(points, out):
            with self.subTest(x=x, y=y):
                self.assertLessEqual(abs(o["magnitude"] - math.hypot(x, y)), 2)
                phase = math.atan2(y, x) * FIX13
                # Signed, modulo 2 pi (-pi and pi are the same direction): a
                # phase of the wrong sign is wrong.
                err = abs(math.remainder(o["phase"] - phase, 2 * math.pi * FIX13))
                self.assertLessEqual(err, 2, "phase %d for atan2 %.2f" % (o["phase"], phase))

    def test_cordic_rotate_matches_cos_and_sin_within_2_lsb(self):
        phases = [0, 6434, 12868, -12868, 25736, -25736, 1000, -20000]
        out = self.eval_ok("cordic", [{"mode": "rotate", "x": 16384, "y": 0, "phase": ph} for ph in phases])
        for ph, o in zip(phases, out):
            with self.subTest(phase=ph):
                self.assertEqual(list(o), ["x", "y", "overflow"])
                self.assertLessEqual(abs(o["x"] - 16384 * math.cos(ph / FIX13)), 2)
                self.assertLessEqual(abs(o["y"] - 16384 * math.sin(ph / FIX13)), 2)


# ----------------------------------------------------------------- vs ----

class VelocitySelector(EvalTestCase):
    def test_vs_thesis_steps_0_4_0_3_0_2_then_1_0_at_minus_15_degrees(self):
        # 0.5 m/s at 30 degrees, fed back three times: the magnitude drops by
        # 0.1 each call; below 0.2 it resets to 1.0 and turns by -pi/4.
        v = {"vx": 887, "vy": 512}
        expected = [(0.4, 30.0), (0.3, 30.0), (0.2, 30.0), (1.0, -15.0)]
        for mag, deg in expected:
            (o,) = self.eval_ok("vs", [v], "--policy", "thesis")
            self.assertEqual(list(o), ["vx", "vy", "overflow"])
            with self.subTest(magnitude=mag):
                self.assertLessEqual(abs(math.hypot(o["vx"], o["vy"]) - mag * Q5_11), 3)
                self.assertLessEqual(abs(math.degrees(math.atan2(o["vy"], o["vx"])) - deg), 0.5)
                self.assertIs(o["overflow"], False)
            v = {"vx": o["vx"], "vy": o["vy"]}

    def test_vs_thesis_above_1_m_per_s_saturates_and_flags(self):
        (o,) = self.eval_ok("vs", [{"vx": 4096, "vy": 0}], "--policy", "thesis")
        self.assertIs(o["overflow"], True)

    def test_vs_rvo_index_0_is_the_preferred_velocity_and_past_the_table_is_invalid(self):
        lines = [{"speed": 8192, "phase": 6434, "index": 0}, {"speed": 8192, "phase": 0, "index": 65535}]
        first, last = self.eval_ok("vs", lines, "--policy", "rvo")
        self.assertEqual(list(first), ["vx", "vy", "overflow", "valid"])
        self.assertLessEqual(abs(first["vx"] - 1024 * math.cos(math.pi / 4)), 2)
        self.assertLessEqual(abs(first["vy"] - 1024 * math.sin(math.pi / 4)), 2)
        self.assertIs(first["valid"], True)
        self.assertIs(last["valid"], False)


# --------------------------------------------------------------- step ----

class Step(EvalTestCase):
    def test_step_two_far_robots_head_straight_for_their_targets(self):
        robots = [dict(ROBOT, x=0, y=0, tx=4096, ty=0),        # 2 m east
                  dict(ROBOT, x=0, y=20480, tx=0, ty=16384)]   # 10 m away, 2 m south
        (o,) = self.eval_ok("step", [{"robots": robots}])
        self.assertEqual(list(o), ["commands", "counters"])
        self.assertEqual(len(o["commands"]), 2)
        self.assertEqual(list(o["commands"][0]), ["vx", "vy", "reached", "avoided", "fallback",
                                                  "biased", "overflow", "iterations", "free_steps"])
        self.assertEqual(list(o["counters"]), ["iterations", "fallbacks", "overflows", "reached", "avoided",
                                               "um_ops", "cd_ops", "vs_ops", "cordic_ops"])
        for r, c in zip(robots, o["commands"]):
            with self.subTest(robot=r):
                heading = math.atan2(r["ty"] - r["y"], r["tx"] - r["x"])
                self.assertLessEqual(abs(math.atan2(c["vy"], c["vx"]) - heading), 0.01)
                self.assertGreater(math.hypot(c["vx"], c["vy"]), 0.3 * Q5_11)
                self.assertFalse(c["fallback"] or c["avoided"] or c["reached"])
        self.assertEqual(o["counters"]["fallbacks"], 0)

    def test_step_robot_at_its_target_is_reached_and_stopped(self):
        (o,) = self.eval_ok("step", [{"robots": [dict(ROBOT, x=4096, tx=4096, free_steps=3)]}])
        c = o["commands"][0]
        self.assertIs(c["reached"], True)
        self.assertEqual((c["vx"], c["vy"]), (0, 0))
        self.assertEqual(o["counters"]["reached"], 1)


# ------------------------------------------------------ input framing ----

class Framing(EvalTestCase):
    def test_blank_lines_are_skipped_but_counted_in_line_numbers(self):
        text = "\n" + json.dumps(UM_4_1) + "\n   \n\r\n" + json.dumps(UM_4_1) + "\n\n{}\n"
        p = run(["eval", "um", "--policy", "thesis"], stdin_text=text)
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stdout.splitlines()), 2)
        self.assertTrue(p.stderr.startswith("mrca eval: line 7: "), p.stderr)

    def test_last_line_without_newline_and_crlf_are_accepted(self):
        p = run(["eval", "um", "--policy", "thesis"], stdin_text=json.dumps(UM_4_1) + "\r\n" + json.dumps(UM_4_1))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual([o["xnew"] for o in outputs(p)], [4925, 4925])

    def test_empty_input_gives_empty_output(self):
        p = run(["eval", "cd"], stdin_text="")
        self.assertEqual((p.returncode, p.stdout, p.stderr), (0, "", ""))

    def test_each_output_line_is_flushed_before_the_next_input_arrives(self):
        # A driver may talk to the block through a pipe, one line at a time.
        proc = subprocess.Popen([MRCA, "eval", "um", "--policy", "thesis"], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            sel = selectors.DefaultSelector()
            sel.register(proc.stdout, selectors.EVENT_READ)
            for _ in range(3):
                proc.stdin.write(json.dumps(UM_4_1) + "\n")
                proc.stdin.flush()
                self.assertTrue(sel.select(timeout=20), "no output line while stdin stays open")
                self.assertEqual(json.loads(proc.stdout.readline())["xnew"], 4925)
        finally:
            proc.stdin.close()
            self.assertEqual(proc.wait(timeout=20), 0)
            proc.stdout.close()
            proc.stderr.close()

    def test_random_garbage_never_crashes_or_hangs(self):
        rng = random.Random(1234)
        seeds = [json.dumps(UM_4_1), json.dumps({"robots": [ROBOT]}), json.dumps(CD_4_2)]
        alphabet = '{}[]":,-0123456789.eE truefalsnul\\x\u00e9'
        for trial in range(60):
            s = list(rng.choice(seeds))
            for _ in range(rng.randint(1, 6)):
                pos = rng.randrange(len(s) + 1)
                if rng.random() < 0.5 and s:
                    del s[min(pos, len(s) - 1)]
                else:
                    s.insert(pos, rng.choice(alphabet))
            line = "".join(s)
            for block in ("um", "cd", "cordic", "vs", "step"):
                p = run(["eval", block], stdin_text=line + "\n", timeout=30)
                with self.subTest(block=block, line=line):
                    self.assertIn(p.returncode, (0, 2), p.stderr)
                    if p.returncode == 2:
                        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                        self.assertTrue(p.stderr.startswith("mrca eval: line 1: "), p.stderr)
                        self.assertEqual(p.stdout, "")
                    else:
                        self.assertEqual(len(p.stdout.splitlines()), 1)


# ---------------------------------------------------------- bad lines ----

class BadLines(EvalTestCase):
    def test_error_not_json(self):
        line = self.assert_bad_line("um", [UM_4_1, UM_4_1], "{x: 1}", "not valid JSON", "--policy", "thesis")
        self.assertIn("parse error", line)

    def test_error_line_is_not_an_object(self):
        self.assert_bad_line("um", [UM_4_1], "[1, 2]", "expected a JSON object")

    def test_error_unknown_field(self):
        self.assert_bad_line("um", [UM_4_1], dict(UM_4_1, z=1), "z: unknown key")

    def test_error_missing_field(self):
        bad = dict(UM_4_1)
        del bad["t"]
        self.assert_bad_line("um", [UM_4_1, UM_4_1, UM_4_1], bad, "t: missing")

    def test_error_float_value_is_not_a_raw_integer(self):
        self.assert_bad_line("cd", [CD_4_2], dict(CD_4_2, vx1=-409.0), "vx1: expected an integer")

    def test_error_string_and_boolean_values_are_not_integers(self):
        self.assert_bad_line("um", [UM_4_1], dict(UM_4_1, ax="20"), "ax: expected an integer")
        self.assert_bad_line("um", [UM_4_1], dict(UM_4_1, ax=True), "ax: expected an integer")

    def test_error_value_40000_outside_int16(self):
        line = self.assert_bad_line("um", [UM_4_1], dict(UM_4_1, vy=40000), "vy: ")
        self.assertIn("[-32768, 32767]", line)
        self.assertIn("40000", line)

    def test_error_r2_outside_uint32(self):
        self.assert_bad_line("cd", [CD_4_2], dict(CD_4_2, r2=2 ** 32), "r2: expected an integer in [0, 4294967295]")

    def test_error_duplicate_key(self):
        self.assert_bad_line("um", [UM_4_1], json.dumps(UM_4_1)[:-1] + ', "x": 1}', "x: duplicate key")

    def test_error_cordic_x_20000_outside_unit_range(self):
        good = {"mode": "translate", "x": 100, "y": 100}
        line = self.assert_bad_line("cordic", [good], {"mode": "translate", "x": 20000, "y": 0}, "x: ")
        self.assertIn("[-16384, 16384]", line)

    def test_error_cordic_phase_outside_pi(self):
        good = {"mode": "rotate", "x": 100, "y": 0, "phase": 0}
        self.assert_bad_line("cordic", [good], dict(good, phase=25737), "phase: expected an integer in [-25736, 25736]")

    def test_error_cordic_unknown_mode(self):
        self.assert_bad_line("cordic", [], {"mode": "spin", "x": 0, "y": 0}, "mode: ")

    def test_error_vs_field_of_the_other_policy(self):
        self.assert_bad_line("vs", [{"speed": 100, "phase": 0, "index": 0}], {"vx": 1, "vy": 1},
                             "vx: unknown key", "--policy", "rvo")

    def test_error_step_names_the_robot_index(self):
        robots = [ROBOT, ROBOT, dict(ROBOT, vx=1.5)]
        self.assert_bad_line("step", [{"robots": [ROBOT]}], {"robots": robots}, "robots[2].vx: expected an integer")

    def test_error_step_needs_1_to_1024_robots(self):
        self.assert_bad_line("step", [], {"robots": []}, "robots: ")
        self.assert_bad_line("step", [], {"robots": [ROBOT] * 1025}, "robots: ")


# --------------------------------------------------------- bad usage ----

class BadUsage(EvalTestCase):
    def test_error_unknown_block(self):
        p = run(["eval", "warp"], [UM_4_1])
        self.assert_one_error_line(p, "warp")
        self.assertEqual(p.stdout, "")

    def test_error_no_block(self):
        self.assert_one_error_line(run(["eval"], [UM_4_1]), "BLOCK")

    def test_error_bad_policy(self):
        self.assert_one_error_line(run(["eval", "um", "--policy", "orca"], [UM_4_1]), "--policy", "orca")

    def test_error_bad_impl(self):
        self.assert_one_error_line(run(["eval", "um", "--impl", "fpga"], [UM_4_1]), "--impl", "fpga")

    def test_error_impl_tlm_is_for_step_and_rtl_step_reads_step_lines(self):
        p = run(["eval", "um", "--impl", "tlm"], [UM_4_1])
        self.assert_one_error_line(p, "--impl tlm", "step")
        self.assertEqual(p.stdout, "")
        # --impl rtl runs the whole step in RTL: a unit's line is not a step.
        p = run(["eval", "step", "--impl", "rtl"], [UM_4_1])
        self.assert_one_error_line(p, "line 1", "unknown key (expected one of: robots)")
        self.assertEqual(p.stdout, "")

    def test_error_unreadable_config(self):
        missing = os.path.join(tempfile.gettempdir(), "mrca-no-such-dir", "params.json")
        self.assert_one_error_line(run(["eval", "um", "--config", missing], [UM_4_1]), missing, "cannot read")
        self.assert_one_error_line(run(["eval", "um", "--config", tempfile.gettempdir()], [UM_4_1]),
                                   "is a directory")

    def test_error_config_unknown_key(self):
        path = write_temp('{"cordic": {"iterations": 16, "stages": 3}}')
        try:
            self.assert_one_error_line(run(["eval", "um", "--config", path], [UM_4_1]),
                                       path, "cordic.stages: unknown key")
        finally:
            os.unlink(path)

    def test_error_config_value_out_of_range(self):
        path = write_temp('{"cordic": {"iterations": 99}}')
        try:
            self.assert_one_error_line(run(["eval", "um", "--config", path], [UM_4_1]),
                                       "cordic.iterations: expected an integer in [1, 48], got 99")
        finally:
            os.unlink(path)

    def test_error_config_not_json(self):
        path = write_temp('{"t": 1,}')
        try:
            self.assert_one_error_line(run(["eval", "um", "--config", path], [UM_4_1]), path, "not valid JSON")
        finally:
            os.unlink(path)

    def test_error_unknown_command(self):
        self.assert_one_error_line(run(["simulate"]), "simulate")


# ---------------------------------------------------------------- nbr ----

def nbr_robots(*xy):
    return {"robots": [{"x": x, "y": y} for x, y in xy]}


class NeighbourSelect(EvalTestCase):
    def test_nbr_defaults_list_every_other_robot_nearest_first(self):
        (o,) = self.eval_ok("nbr", [nbr_robots((0, 0), (3000, 4000), (100, 0), (-4000, 3000))])
        self.assertEqual(list(o), ["neighbours"])
        self.assertEqual(o["neighbours"][0], {"count": 3, "ids": [2, 1, 3]})  # 1 and 3 tie: by id
        self.assertEqual([list(n) for n in o["neighbours"]], [["count", "ids"]] * 4)
        self.assertEqual(o["neighbours"][2]["ids"], [0, 1, 3])

    def test_nbr_radius_boundary_is_in_range_and_k_keeps_the_nearest(self):
        line = nbr_robots((0, 0), (2048, 0), (2049, 0), (0, -1000))
        (o,) = self.eval_ok("nbr", [line], "--config", self.config('{"neighbour_radius": 2048}'))
        self.assertEqual(o["neighbours"][0], {"count": 2, "ids": [3, 1]})
        (o,) = self.eval_ok("nbr", [line], "--config", self.config('{"max_neighbours": 1}'))
        self.assertEqual([n["ids"] for n in o["neighbours"]], [[3], [2], [1], [0]])

    def test_nbr_parameters_are_dumped_when_they_select_and_round_trip(self):
        for text, want in (('{"max_neighbours": 3}', ("none", 3)), ('{"neighbour_radius": 2048}', (2048, "all")),
                           ('{"neighbour_radius": 0, "max_neighbours": 65535}', (0, 65535))):
            with self.subTest(config=text):
                p = run(["eval", "--dump-config", "--config", self.config(text)])
                self.assertEqual(p.returncode, 0, p.stderr)
                cfg = json.loads(p.stdout)
                keys = list(cfg)
                self.assertEqual(keys[keys.index("near_r2") + 1:keys.index("near_r2") + 3],
                                 ["neighbour_radius", "max_neighbours"])
                self.assertEqual((cfg["neighbour_radius"], cfg["max_neighbours"]), want)
                again = run(["eval", "--dump-config", "--config", self.config(p.stdout)])
                self.assertEqual(again.stdout, p.stdout)
        # At the defaults they are not written: files stay as they were.
        p = run(["eval", "--dump-config", "--config", self.config('{"neighbour_radius": "none", "max_neighbours": "all"}')])
        self.assertNotIn("neighbour", p.stdout)

    def test_nbr_one_robot_has_no_neighbours(self):
        (o,) = self.eval_ok("nbr", [nbr_robots((5, 5))], "--config", self.config('{"max_neighbours": 1}'))
        self.assertEqual(o, {"neighbours": [{"count": 0, "ids": []}]})

    def test_nbr_bad_input_names_the_field(self):
        self.assert_bad_line("nbr", [nbr_robots((0, 0))], {"robots": [{"x": 0, "y": 40000}]}, "robots[0].y")
        self.assert_bad_line("nbr", [nbr_robots((0, 0))], {"robots": [{"x": 0, "y": 0, "vx": 1}]}, "robots[0]")
        self.assert_bad_line("nbr", [nbr_robots((0, 0))], {"robots": []}, "robots")

    def test_nbr_bad_parameters_name_the_field(self):
        for text, field in (('{"max_neighbours": 0}', "max_neighbours"), ('{"max_neighbours": "none"}', "max_neighbours"),
                            ('{"neighbour_radius": -1}', "neighbour_radius"),
                            ('{"neighbour_radius": "all"}', "neighbour_radius"),
                            ('{"neighbour_radius": 1.5}', "neighbour_radius")):
            with self.subTest(config=text):
                p = run(["eval", "nbr", "--config", self.config(text)], [nbr_robots((0, 0))])
                self.assertEqual(p.returncode, 2)
                self.assertIn(": " + field + ": ", self.assert_one_error_line(p))
                self.assertEqual(p.stdout, "")

    def test_nbr_impl_tlm_is_refused(self):
        p = run(["eval", "nbr", "--impl", "tlm"], [nbr_robots((0, 0))])
        self.assertEqual(p.returncode, 2)
        self.assert_one_error_line(p, "--impl tlm")

    def test_nbr_impl_rtl_equals_golden_at_the_blocks_latency_and_ii(self):
        # Packets of 1..64 robots (the bridge variant's NMax), each line with
        # its own k and radius, crowded and spread, some on one spot (ties
        # by id): the Verilated block's lists are golden's; its latency is
        # n^2 + n + 2 and its II n^2 + n + 4, as docs/rtl_neighbour_select.md.
        rng = random.Random(0x4eb)
        lines = []
        for t in range(160):
            n = 64 if t < 4 else (1 if t == 4 else rng.randint(2, 64))
            spread = rng.choice((0, 400, 4096, 32767))
            line = {"robots": [{"x": rng.randint(-spread, spread), "y": rng.randint(-spread, spread)}
                               for _ in range(n)]}
            line["max_neighbours"] = rng.randint(1, 8)
            if t % 3:
                line["neighbour_radius"] = rng.choice((0, 1, 2048, 4096, rng.randint(0, 32767)))
            lines.append(line)
        rtl = self.eval_ok("nbr", lines, "--impl", "rtl")
        gold = self.eval_ok("nbr", lines)
        self.assertEqual(len(rtl), len(lines))
        for k, (r, g, line) in enumerate(zip(rtl, gold, lines)):
            n = len(line["robots"])
            self.assertEqual((r.pop("cycles"), r.pop("ii_cycles")), (n * n + n + 2, n * n + n + 4), "line %d" % (k + 1))
            self.assertEqual(r, g, "line %d: RTL lists differ from golden" % (k + 1))

    def test_nbr_impl_rtl_with_eight_lanes_equals_golden_eight_times_sooner(self):
        # arch/swarm_256.json's 8 distance lanes: the same lists as golden,
        # latency (n - 1) + 3 + G n + l_last with G = ceil(n / 8) rows of n
        # pairs and l_last the last robot's lane, II two more
        # (docs/rtl_neighbour_select.md); 64 robots 585 instead of 4,162.
        arch = os.path.join(HERE, "..", "..", "arch", "swarm_256.json")
        rng = random.Random(0x4eb8)
        lines = []
        for t in range(60):
            n = (64, 1, 8, 9, 16, 17)[t] if t < 6 else rng.randint(2, 64)
            spread = rng.choice((0, 400, 4096, 32767))
            line = {"robots": [{"x": rng.randint(-spread, spread), "y": rng.randint(-spread, spread)}
                               for _ in range(n)], "max_neighbours": rng.randint(1, 8)}
            if t % 2:
                line["neighbour_radius"] = rng.choice((0, 2048, 4096, rng.randint(0, 32767)))
            lines.append(line)
        rtl = self.eval_ok("nbr", lines, "--impl", "rtl", "--arch", arch)
        gold = self.eval_ok("nbr", lines)
        self.assertEqual(len(rtl), len(lines))
        self.assertEqual(rtl[0]["cycles"], 585)
        for k, (r, g, line) in enumerate(zip(rtl, gold, lines)):
            n = len(line["robots"])
            groups = (n + 7) // 8
            latency = (n - 1) + 3 + groups * n + (n - 1 - (groups - 1) * 8)
            self.assertEqual((r.pop("cycles"), r.pop("ii_cycles")), (latency, latency + 2), "line %d" % (k + 1))
            self.assertEqual(r, g, "line %d: RTL lists differ from golden" % (k + 1))

    def test_nbr_impl_rtl_refuses_lanes_it_was_not_built_with(self):
        arch = write_temp(json.dumps({"neighbour_select": {"lanes": 3}}))
        self.addCleanup(os.unlink, arch)
        p = run(["eval", "nbr", "--impl", "rtl", "--arch", arch], [nbr_robots((0, 0))])
        self.assertEqual(p.returncode, 2)
        self.assert_one_error_line(p, "neighbour_select.lanes 3")

    def test_nbr_impl_rtl_refuses_what_the_block_cannot_hold(self):
        too_many = {"robots": [{"x": i, "y": 0} for i in range(65)]}
        self.assert_bad_line("nbr", [nbr_robots((0, 0))], too_many, "robots", "--impl", "rtl")
        self.assert_bad_line("nbr", [nbr_robots((0, 0))], dict(nbr_robots((0, 0)), max_neighbours=9),
                             "max_neighbours", "--impl", "rtl")



# ----------------------------------------------- neighbour defaults ----

class StepNeighbours(EvalTestCase):
    def test_step_with_every_robot_selected_reproduces_the_recorded_commands(self):
        # steps_random.*expected.jsonl were recorded before neighbour selection
        # existed, and before rvo had its own radius against parked robots
        # (r2_reached: the rvo file holds r2_reached = r2), its radii by
        # speed level (r2_levels: the file holds one radius) and its detour
        # (wait_steps 0: none, and free_steps the collision-free count); the default
        # neighbour parameters and parameters that select every robot through
        # the selection path must both reproduce them.
        with open(os.path.join(VECTORS, "steps_random.jsonl")) as f:
            inp = f.read()
        for policy, name, radius in (("rvo", "steps_random.expected.jsonl",
                                      {"r2_reached": 429496, "r2_levels": [], "wait_steps": 0}),
                                     ("thesis", "steps_random.thesis.expected.jsonl", {})):
            with open(os.path.join(VECTORS, name)) as f:
                expected = f.read()
            for cfg in ({}, {"max_neighbours": 65535}, {"neighbour_radius": 32767}):
                with self.subTest(policy=policy, config=cfg):
                    doc = json.dumps(dict(cfg, **radius))
                    p = run(["eval", "step", "--policy", policy, "--config", self.config(doc)], stdin_text=inp)
                    self.assertEqual(p.returncode, 0, p.stderr)
                    self.assertEqual(p.stdout, expected)

    def test_step_with_fewer_neighbours_checks_fewer_pairs(self):
        with open(os.path.join(VECTORS, "steps_random.jsonl")) as f:
            lines = [json.loads(l) for l in f.read().splitlines()[:40]]
        full = self.eval_ok("step", lines)
        fewer = self.eval_ok("step", lines, "--config", self.config('{"max_neighbours": 2}'))
        pairs = lambda out: sum(o["counters"]["cd_ops"] for o in out)
        self.assertLess(pairs(fewer), pairs(full))


# ------------------------------------------------------------ config ----

class Config(EvalTestCase):
    def dump(self, *args):
        p = run(["eval", "--dump-config"] + list(args))
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout

    def test_dump_config_round_trips_through_config(self):
        for policy in ("thesis", "rvo"):
            with self.subTest(policy=policy):
                text = self.dump("--policy", policy)
                cfg = json.loads(text)
                self.assertEqual(cfg["policy"], policy)
                path = write_temp(text)
                try:
                    self.assertEqual(self.dump("--config", path), text)
                finally:
                    os.unlink(path)

    def test_dump_config_lists_every_documented_key(self):
        cfg = json.loads(self.dump())
        self.assertEqual(list(cfg), ["policy", "t", "t_frac_bits", "r2", "r2_reached", "r2_levels", "tau_q8_8",
                                     "target_tolerance",
                                     "free_steps_k", "max_iterations", "candidates_per_batch",
                                     "wait_steps", "detour_steps",
                                     "right_hand_rule", "near_r2", "cordic", "velocity_selector",
                                     "path_planner"])
        self.assertEqual(list(cfg["cordic"]), ["iterations", "guard_bits", "coarse_rotation", "gain_compensation"])
        self.assertEqual(list(cfg["velocity_selector"]), ["magnitude_step", "magnitude_min", "magnitude_reset",
                                                          "phase_step", "speeds", "headings"])
        self.assertEqual(list(cfg["path_planner"]), ["v_max", "gain_q8_8", "bias", "detour_bias"])

    def test_detour_keys_out_of_range_are_refused_naming_the_key(self):
        for doc, needle in (('{"detour_steps": 0}', "detour_steps"), ('{"wait_steps": 65536}', "wait_steps"),
                            ('{"wait_steps": -1}', "wait_steps"),
                            ('{"path_planner": {"detour_bias": 30000}}', "path_planner.detour_bias")):
            p = run(["eval", "um", "--config", self.config(doc)], [UM_4_1])
            self.assertEqual(p.returncode, 2, doc)
            self.assert_one_error_line(p, needle)
        cfg = json.loads(self.dump())
        self.assertEqual((cfg["wait_steps"], cfg["detour_steps"], cfg["path_planner"]["detour_bias"]), (5, 10, 12868))

    def test_r2_levels_of_another_length_than_the_speed_levels_is_refused_naming_both(self):
        for doc, needles in (('{"r2_levels": [1, 2]}', ["r2_levels", "2 entries", "velocity_selector.speeds 4"]),
                             ('{"velocity_selector": {"speeds": 8}}', ["r2_levels", "4 entries", "speeds 8"]),
                             ('{"r2_levels": [1, 2, -3, 4]}', ["r2_levels[2]"]),
                             ('{"r2_levels": 5}', ["r2_levels", "array"])):
            p = run(["eval", "um", "--config", self.config(doc)], [UM_4_1])
            self.assertEqual(p.returncode, 2, doc)
            self.assert_one_error_line(p, *needles)
        # [] is one radius at every speed; with 8 speed levels, 8 entries.
        for doc in ('{"r2_levels": []}', '{"velocity_selector": {"speeds": 8}, "r2_levels": [1,2,3,4,5,6,7,8]}'):
            self.assertEqual(json.loads(self.dump("--config", self.config(doc)))["r2_levels"],
                             json.loads(doc)["r2_levels"])

    def test_config_file_policy_sets_defaults_unless_policy_is_given(self):
        path = write_temp('{"policy": "thesis", "tau_q8_8": 512}')
        try:
            cfg = json.loads(self.dump("--config", path))
            self.assertEqual((cfg["policy"], cfg["r2"], cfg["tau_q8_8"]), ("thesis", 203004, 512))
            cfg = json.loads(self.dump("--config", path, "--policy", "rvo"))
            self.assertEqual((cfg["policy"], cfg["r2"], cfg["tau_q8_8"]), ("rvo", 429496, 512))
        finally:
            os.unlink(path)

    def test_config_is_applied_to_the_blocks(self):
        # The thesis table with t = 1 s; with 8 fractional bits t = 256 is 1 s again.
        path = write_temp('{"t_frac_bits": 8}')
        try:
            (o,) = self.eval_ok("um", [dict(UM_4_1, t=256)], "--policy", "thesis", "--config", path)
            self.assertEqual((o["xnew"], o["ynew"]), (4925, 6973))
        finally:
            os.unlink(path)


# --------------------------------------------------------------- make way ----

MAKE_WAY = '{"make_way": {"enabled": true}}'
# Robot 0 on a detour (free_steps = wait_steps 5) towards 3 m east; robot 1
# parked 0.4 m ahead of it, 0.1 m left of its line.
DETOUR_PAST_PARKED = {"robots": [dict(ROBOT, tx=6144, free_steps=5), dict(ROBOT, x=819, y=205, tx=819, ty=205)]}


class MakeWay(EvalTestCase):
    def test_make_way_parked_robot_steps_left_for_the_detouring_robot_in_golden_and_every_timed_schedule(self):
        cfg = self.config(MAKE_WAY)
        (g,) = self.eval_ok("step", [DETOUR_PAST_PARKED], "--config", cfg)
        c = g["commands"][1]
        self.assertIs(c.get("made_way"), True)
        self.assertFalse(c["reached"])
        self.assertEqual(c["free_steps"], 0)  # unchanged
        self.assertAlmostEqual(c["vy"], 410, delta=8)  # 0.2 m/s, square to robot 0's line, to its left
        self.assertAlmostEqual(c["vx"], 0, delta=8)
        # The timed model runs the same calls: the same commands and counters
        # in the parallel, the shared (next-free) and the overlapped schedules.
        for arch in ("thesis_parallel", "all_shared", "swarm_256_16_controllers", "fast_3"):
            with self.subTest(arch=arch):
                (t,) = self.eval_ok("step", [DETOUR_PAST_PARKED], "--config", cfg, "--impl", "tlm", "--arch",
                                    os.path.join(HERE, "..", "..", "arch", arch + ".json"))
                self.assertEqual(t["commands"], g["commands"])
                self.assertEqual(t["counters"], g["counters"])
        # Off (the default) the parked robot idles, and no made_way key appears.
        (o,) = self.eval_ok("step", [DETOUR_PAST_PARKED])
        self.assertTrue(o["commands"][1]["reached"])
        self.assertNotIn("made_way", json.dumps(o))
        # On, the sensing batch, the side call and one pair check per candidate tried.
        self.assertEqual(o["counters"]["cd_ops"] + 2 + c["iterations"] + 1, g["counters"]["cd_ops"])

    def test_make_way_parameters_are_dumped_when_enabled_and_round_trip(self):
        p = run(["eval", "--dump-config", "--config", self.config(MAKE_WAY)])
        self.assertEqual(p.returncode, 0, p.stderr)
        cfg = json.loads(p.stdout)
        self.assertEqual(cfg["make_way"], {"enabled": True, "reach_r2": 1509949, "line_r2": 513802, "offset": 410})
        again = run(["eval", "--dump-config", "--config", self.config(p.stdout)])
        self.assertEqual(again.stdout, p.stdout)
        off = run(["eval", "--dump-config", "--config", self.config('{"make_way": {"enabled": false, "offset": 300}}')])
        self.assertNotIn("make_way", off.stdout)  # off: files stay as they were

    def test_make_way_bad_values_are_refused_naming_the_key(self):
        for doc, needle in (('{"make_way": {"enabled": 1}}', "make_way.enabled"),
                            ('{"make_way": {"offset": 0}}', "make_way.offset"),
                            ('{"make_way": {"offset": 4096}}', "make_way.offset"),
                            ('{"make_way": {"reach_r2": -1}}', "make_way.reach_r2"),
                            ('{"make_way": {"line": 5}}', "make_way"),
                            ('{"make_way": true}', "make_way")):
            with self.subTest(doc=doc):
                p = run(["eval", "um", "--config", self.config(doc)], [UM_4_1])
                self.assertEqual(p.returncode, 2, doc)
                self.assert_one_error_line(p, needle)


class Help(EvalTestCase):
    def test_version_prints_project_version(self):
        p = run(["--version"])
        self.assertEqual(p.returncode, 0)
        self.assertRegex(p.stdout.strip(), r"^mrca \d+\.\d+\.\d+$")

    def test_help_lists_eval_and_eval_help_lists_every_block(self):
        p = run(["--help"])
        self.assertEqual(p.returncode, 0)
        self.assertIn("eval", p.stdout)
        p = run(["eval", "--help"])
        self.assertEqual(p.returncode, 0)
        for word in ("um", "cd", "cordic", "vs", "step", "--impl", "--policy", "--config", "--dump-config"):
            self.assertIn(word, p.stdout)


class Docs(EvalTestCase):
    def test_docs_eval_md_examples_are_real_outputs(self):
        # Every "$ command" of a console block in docs/eval.md, run by sh from
        # the repository root, must print exactly the lines below it.
        root = os.path.normpath(os.path.join(HERE, "..", ".."))
        examples = self.console_examples(os.path.join(root, "docs", "eval.md"))
        self.assertGreater(len(examples), 10)
        with tempfile.TemporaryDirectory() as bindir:
            os.symlink(MRCA, os.path.join(bindir, "mrca"))
            env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
            for command, expected in examples:
                with self.subTest(command=command):
                    p = subprocess.run(["/bin/sh", "-c", command], cwd=root, env=env,
                                       capture_output=True, text=True, timeout=60)
                    self.assertEqual(p.stdout.splitlines(), expected, p.stderr)

    @staticmethod
    def console_examples(path):
        examples, in_block = [], False
        with open(path) as f:
            for line in f.read().splitlines():
                if line.startswith("```"):
                    in_block = line.strip() == "```console"
                elif in_block and line.startswith("$ "):
                    examples.append((line[2:], []))
                elif in_block and examples:
                    examples[-1][1].append(line)
        return examples


if __name__ == "__main__":
    mrca_unittest.main(__name__)
