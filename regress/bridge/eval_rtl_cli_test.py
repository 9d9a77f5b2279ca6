#!/usr/bin/env python3
"""`mrca eval um|cd|cordic|vs --impl rtl` (docs/eval.md, docs/bridge.md) through the binary.

Usage: eval_rtl_cli_test.py MRCA_BINARY [TEST_NAME ...]
The output of a line is the golden line plus "cycles", the latency seen at the
RTL's pins. Python standard library only.
"""

import json
import os
import subprocess
import sys
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

HERE = os.path.dirname(os.path.realpath(__file__))
VECTORS = os.path.join(HERE, "..", "vectors")
ARCH = os.path.join(HERE, "..", "..", "arch")
MRCA = ""

UM_4_1 = {"x": 4096, "y": 6144, "vx": 819, "vy": 819, "ax": 20, "ay": 20, "t": 1}


def run(args, text):
    return subprocess.run([MRCA] + args, input=text, capture_output=True, text=True, timeout=60)


def read(name):
    with open(os.path.join(VECTORS, name)) as f:
        return f.read()


def with_cycles(expected_text, cycles):
    return [dict(json.loads(l), cycles=cycles) for l in expected_text.splitlines() if l.strip()]


class EvalRtl(unittest.TestCase):
    def check(self, args, vectors, expected, cycles):
        p = run(args, read(vectors))
        self.assertEqual(p.returncode, 0, p.stderr)
        got = [json.loads(l) for l in p.stdout.splitlines()]
        self.assertEqual(got, with_cycles(read(expected), cycles))
        # Key order too: the golden keys, then cycles.
        self.assertEqual(list(got[0].keys())[-1], "cycles")

    def test_um_thesis_table_4_1_through_the_rtl(self):
        p = run(["eval", "um", "--impl", "rtl", "--policy", "thesis"], json.dumps(UM_4_1) + "\n")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(),
                         '{"xnew":4925,"ynew":6973,"vxnew":839,"vynew":839,"overflow":false,"cycles":8}')

    def test_um_thesis_vectors_iterative(self):
        self.check(["eval", "um", "--impl", "rtl", "--policy", "thesis"], "thesis_um.jsonl",
                   "thesis_um.expected.jsonl", 8)

    def test_cd_thesis_vectors_iterative(self):
        self.check(["eval", "cd", "--impl", "rtl", "--policy", "thesis"], "thesis_cd.jsonl",
                   "thesis_cd.expected.jsonl", 10)

    def test_um_and_cd_pipelined_through_arch(self):
        arch = os.path.join(ARCH, "pipelined_shared.json")
        self.check(["eval", "um", "--impl", "rtl", "--policy", "thesis", "--arch", arch], "thesis_um.jsonl",
                   "thesis_um.expected.jsonl", 4)
        self.check(["eval", "cd", "--impl", "rtl", "--policy", "thesis", "--arch", arch], "thesis_cd.jsonl",
                   "thesis_cd.expected.jsonl", 6)

    def test_rtl_equals_golden_on_many_lines(self):
        import random
        rng = random.Random(5)
        lines = []
        for _ in range(300):
            lines.append({k: rng.randint(-32768, 32767) for k in ("x", "y", "vx", "vy", "ax", "ay")})
            lines[-1]["t"] = rng.randint(0, 7)
        text = "".join(json.dumps(l) + "\n" for l in lines)
        g = run(["eval", "um"], text)
        r = run(["eval", "um", "--impl", "rtl"], text)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual([dict(json.loads(l), cycles=8) for l in g.stdout.splitlines()],
                         [json.loads(l) for l in r.stdout.splitlines()])

    def random_against_golden(self, block, lines, cycles_of, args=(), rtl_args=()):
        text = "".join(json.dumps(l) + "\n" for l in lines)
        g = run(["eval", block] + list(args), text)
        self.assertEqual(g.returncode, 0, g.stderr)
        r = run(["eval", block, "--impl", "rtl"] + list(args) + list(rtl_args), text)
        self.assertEqual(r.returncode, 0, r.stderr)
        got = [json.loads(l) for l in r.stdout.splitlines()]
        want = [dict(json.loads(o), cycles=cycles_of(i, json.loads(o))) for i, o in zip(lines, g.stdout.splitlines())]
        self.assertEqual(len(got), len(lines))
        for k, (a, b) in enumerate(zip(got, want)):
            self.assertEqual(a, b, "%s line %d: %s" % (block, k + 1, json.dumps(lines[k])))

    def test_cordic_translate_and_rotate_equal_golden_with_latency_18(self):
        import random
        rng = random.Random(11)
        lines = []
        for k in range(400):
            x, y = rng.randint(-16384, 16384), rng.randint(-16384, 16384)
            if k % 2:
                lines.append({"mode": "rotate", "x": x, "y": y, "phase": rng.randint(-25736, 25736)})
            else:
                lines.append({"mode": "translate", "x": x, "y": y})
        self.random_against_golden("cordic", lines, lambda i, o: 18)
        # The word-serial core: the same latency (its II is 16).
        arch = os.path.join(os.environ.get("TMPDIR", "/tmp"), "mrca-eval-rtl-serial.json")
        with open(arch, "w") as f:
            json.dump({"name": "serial", "cordic": {"micro_architecture": "word_serial"}}, f)
        try:
            self.random_against_golden("cordic", lines[:60], lambda i, o: 18, rtl_args=["--arch", arch])
            self.random_against_golden("vs", [{"speed": 9000, "phase": 100, "index": 3}], lambda i, o: 20,
                                       rtl_args=["--arch", arch])
        finally:
            os.remove(arch)

    def test_vs_equal_golden_rvo_latency_20_or_2_without_cordic(self):
        import random
        rng = random.Random(12)
        lines = [{"speed": rng.randint(0, 16384), "phase": rng.randint(-25736, 25736), "index": rng.randint(0, 70)}
                 for _ in range(300)]
        # Past the 65-entry table, and the stop entry (0, 0): no CORDIC call.
        # (speed >= 4: a moving candidate's scaled speed is not 0.)
        def cycles(i, o):
            stop = o["vx"] == 0 and o["vy"] == 0 and i["speed"] >= 4
            return 2 if i["index"] >= 65 or stop else 20
        lines = [l for l in lines if l["speed"] >= 4 or l["index"] >= 65]
        self.random_against_golden("vs", lines, cycles)

    def test_vs_equal_golden_thesis_latency_38(self):
        import random
        rng = random.Random(13)
        lines = [{"vx": rng.randint(-3000, 3000), "vy": rng.randint(-3000, 3000)} for _ in range(300)]
        self.random_against_golden("vs", lines, lambda i, o: 38, ["--policy", "thesis"])

    def test_unsupported_block_and_parameters_are_refused(self):
        p = run(["eval", "step", "--impl", "rtl", "--arch", os.path.join(ARCH, "all_shared.json")],
                '{"robots":[]}\n')
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("--impl rtl (step: every block, as --impl tlm --rtl all): --rtl vs:", p.stderr)
        self.assertEqual(p.stdout, "")
        cfg = os.path.join(os.environ.get("TMPDIR", "/tmp"), "mrca-eval-rtl-cordic12.json")
        with open(cfg, "w") as f:
            json.dump({"cordic": {"iterations": 12}}, f)
        p = run(["eval", "cordic", "--impl", "rtl", "--config", cfg], '{"mode":"translate","x":1,"y":1}\n')
        os.remove(cfg)
        self.assertEqual(p.returncode, 2)
        self.assertIn("iterations 12", p.stderr)
        p = run(["eval", "um", "--impl", "rtl", "--trace", "x.json"], json.dumps(UM_4_1) + "\n")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--trace", p.stderr)

    def test_rtl_scheduler_refuses_neighbour_lanes_it_was_not_built_with(self):
        # The Verilated schedulers' selection block has one lane: a swap
        # with another lane count would not take the timed model's cycles.
        tmp = os.environ.get("TMPDIR", "/tmp")
        cfg, arch = os.path.join(tmp, "mrca-eval-rtl-k4.json"), os.path.join(tmp, "mrca-eval-rtl-lanes2.json")
        with open(cfg, "w") as f:
            json.dump({"max_neighbours": 4, "neighbour_radius": 4096}, f)
        with open(arch, "w") as f:
            json.dump({"neighbour_select": {"lanes": 2}}, f)
        try:
            robot = {"x": 0, "y": 0, "vx": 0, "vy": 0, "ax": 0, "ay": 0, "tx": 2048, "ty": 0}
            step = json.dumps({"robots": [robot, dict(robot, x=4096, tx=-2048)]}) + "\n"
            p = run(["eval", "step", "--impl", "tlm", "--rtl", "controller,scheduler", "--config", cfg,
                     "--arch", arch], step)
            one = run(["eval", "step", "--impl", "tlm", "--rtl", "controller,scheduler", "--config", cfg], step)
        finally:
            os.remove(cfg)
            os.remove(arch)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("neighbour_select.lanes 2", p.stderr)
        self.assertEqual(one.returncode, 0, one.stderr)

    def test_rtl_scheduler_refuses_the_grid_it_was_not_built_with_and_eval_nbr_runs_the_grid(self):
        # The bridge's Verilated schedulers walk all pairs: the grid's steps
        # would not take the timed model's cycles there. `mrca eval nbr
        # --impl rtl` has a grid model of its own: its cycles are the timed
        # block's for the same packet ((n - 1) + 3 + the rows' start cycles
        # and cell robots), here 4 robots in two far-apart pairs, 2 m cells.
        # k 4 within 2 m: the selection the bridge's rvo_nbr scheduler has.
        tmp = os.environ.get("TMPDIR", "/tmp")
        cfg = os.path.join(tmp, "mrca-eval-rtl-grid-k4.json")
        with open(cfg, "w") as f:
            json.dump({"max_neighbours": 4, "neighbour_radius": 4096}, f)
        grid = os.path.join(ARCH, "swarm_256_grid.json")
        try:
            robot = {"x": 0, "y": 0, "vx": 0, "vy": 0, "ax": 0, "ay": 0, "tx": 2048, "ty": 0}
            step = json.dumps({"robots": [robot, dict(robot, x=4096, tx=-2048)]}) + "\n"
            p = run(["eval", "step", "--impl", "tlm", "--rtl", "controller,scheduler", "--config", cfg,
                     "--arch", grid], step)
            packet = json.dumps({"robots": [{"x": 0, "y": 0}, {"x": 1000, "y": 0},
                                            {"x": 20000, "y": 20000}, {"x": 21000, "y": 20000}]}) + "\n"
            nbr = run(["eval", "nbr", "--impl", "rtl", "--config", cfg, "--arch", grid], packet)
        finally:
            os.remove(cfg)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("neighbour_select.micro_architecture grid", p.stderr)
        self.assertEqual(nbr.returncode, 0, nbr.stderr)
        out = json.loads(nbr.stdout)
        # rows of 1 + 2 cycles each (a robot and its partner in its cells)
        self.assertEqual(out["cycles"], 3 + 3 + 4 * 3)
        self.assertEqual(out["ii_cycles"], out["cycles"] + 2)

    def test_bad_line_names_the_field(self):
        p = run(["eval", "um", "--impl", "rtl"], json.dumps(UM_4_1) + "\n" + '{"x":1}\n')
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stdout.splitlines()), 1)
        self.assertIn("line 2", p.stderr)


if __name__ == "__main__":
    mrca_unittest.main(__name__)
