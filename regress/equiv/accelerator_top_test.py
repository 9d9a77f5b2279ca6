#!/usr/bin/env python3
"""The all-Verilog accelerator (rtl/src/accelerator.v) against the TLM model.

Usage: accelerator_top_test.py MRCA_BINARY [TEST_NAME ...]
with ACCELERATOR_TOP naming the top's executable (regress/equiv/accelerator.cmake
sets it; otherwise it is looked for in the build tree next to the mrca binary).

Each seeded random step (regress/common/random_steps.py) runs through
`mrca eval step --impl tlm --policy P [--arch A]` and through the Verilated
top of the same micro-architecture (accelerator_top --model M); per line the
commands must be equal and the cycles (step handshake -> commands valid)
must be equal. Architectures: thesis_parallel (the default; both policies),
2 iterative collision units per robot (rvo: beats wait for a busy unit),
arch/serial_cordic.json (both policies), the shared pools of
arch/all_shared.json and arch/pipelined_shared.json (both policies) and one
pool of 2 iterative collision units shared by all robots (rvo),
arch/fast_3.json (both policies: 3-stage collision units, four
micro-rotations per CORDIC stage, the overlapped controller schedule) and all_shared with the overlapped schedule
(rvo); rvo make way (`--config` {"make_way": {"enabled": true}}, the top
built with MakeWay = 1) on thesis_parallel, all_shared and fast_3, over steps
in which parked robots stand in detouring robots' way. The TLM's
commands are the golden model's (regress/tlm checks that), and so is its
overflow counter, which the top reports as the commands beat's TUSER.
MRCA_EQUIV_SEED replays another seed. Python standard library only.
"""

import json
import math
import os
import random
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import mrca_unittest  # noqa: E402
from random_steps import random_steps  # noqa: E402

MRCA = ""
ARCH = os.path.join(HERE, "..", "..", "arch")
STEPS = 500  # per N, policy and architecture
SEED = int(os.environ.get("MRCA_EQUIV_SEED", "20261213"))


def top_binary():
    t = os.environ.get("ACCELERATOR_TOP", "")
    if t:
        return t
    return os.path.join(os.path.dirname(MRCA), "..", "regress", "equiv", "accelerator_top")


def run(cmd, text):
    p = subprocess.run(cmd, input=text, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise AssertionError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr))
    return [json.loads(l) for l in p.stdout.splitlines() if l.strip()]


# model -> (policy, architecture file, a key of INLINE, or None for the
# default thesis_parallel)
MODELS = {
    "rvo": ("rvo", None),
    "thesis": ("thesis", None),
    "rvo_cd2": ("rvo", "cd2"),
    "rvo_serial_cordic": ("rvo", os.path.join(ARCH, "serial_cordic.json")),
    "thesis_serial_cordic": ("thesis", os.path.join(ARCH, "serial_cordic.json")),
    "rvo_all_shared": ("rvo", os.path.join(ARCH, "all_shared.json")),
    "thesis_all_shared": ("thesis", os.path.join(ARCH, "all_shared.json")),
    "rvo_pipelined_shared": ("rvo", os.path.join(ARCH, "pipelined_shared.json")),
    "thesis_pipelined_shared": ("thesis", os.path.join(ARCH, "pipelined_shared.json")),
    "rvo_cd_pool2": ("rvo", "cd_pool2"),
    "rvo_fast_3": ("rvo", os.path.join(ARCH, "fast_3.json")),
    "thesis_fast_3": ("thesis", os.path.join(ARCH, "fast_3.json")),
    "rvo_all_shared_overlap": ("rvo", "all_shared_overlap"),
    "rvo_mw": ("rvo", None),
    "rvo_mw_all_shared": ("rvo", os.path.join(ARCH, "all_shared.json")),
    "rvo_mw_fast_3": ("rvo", os.path.join(ARCH, "fast_3.json")),
}
# Models whose TLM side takes a --config (the top is built to match).
CONFIGS = {m: {"make_way": {"enabled": True}} for m in ("rvo_mw", "rvo_mw_all_shared", "rvo_mw_fast_3")}
ONE_M = 2048  # Q5.11


def make_way_steps(seed, n, count):
    """`count` steps of `n` robots in which make way has work: about a third
    of the robots parked at their targets (1.6 m apart), each other robot
    0.15..0.7 m from one of them heading past it (its target 0.1..1.5 m
    beyond, up to 0.4 m off the line), half of those on a detour
    (free_steps 5..14), now and then one at its own target."""
    rng = random.Random(seed)

    def m(v):
        return int(round(v * ONE_M))

    lines = []
    for _ in range(count):
        parked = rng.sample(range(n), max(1, n // 3))
        robots = [None] * n
        for k, p in enumerate(parked):
            x, y = 1.6 * k - 1.6, rng.uniform(-0.3, 0.3)
            still = rng.random() < 0.5
            robots[p] = {"x": m(x), "y": m(y), "vx": 0 if still else rng.randint(-100, 100),
                         "vy": 0 if still else rng.randint(-100, 100), "ax": 0, "ay": 0,
                         "tx": m(x) + rng.randint(-50, 50), "ty": m(y) + rng.randint(-50, 50),
                         "free_steps": rng.randint(0, 15)}
        for j in range(n):
            if robots[j] is not None:
                continue
            c = robots[rng.choice(parked)]
            cx, cy = c["x"] / ONE_M, c["y"] / ONE_M
            a = rng.uniform(-math.pi, math.pi)
            d = rng.uniform(0.15, 0.7)
            ux, uy = -math.cos(a), -math.sin(a)  # towards the parked robot
            beyond, off = rng.uniform(0.1, 1.5), rng.uniform(-0.4, 0.4)
            sp = rng.uniform(0.0, 0.35)
            r = {"x": m(cx - d * ux), "y": m(cy - d * uy), "vx": m(sp * ux), "vy": m(sp * uy),
                 "ax": rng.randint(-100, 100), "ay": rng.randint(-100, 100),
                 "tx": m(cx + beyond * ux - off * uy), "ty": m(cy + beyond * uy + off * ux),
                 "free_steps": rng.randint(5, 14) if rng.random() < 0.5 else rng.randint(0, 4)}
            if rng.random() < 0.1:
                r["tx"], r["ty"] = r["x"], r["y"]
            robots[j] = r
        lines.append(json.dumps({"robots": robots}) + "\n")
    return "".join(lines)


def _arch(name, cd_mapping, cd_count):
    return {"name": name, "clock_ns": 10,
            "update_unit": {"mapping": "per_robot", "count": 1, "micro_architecture": "iterative"},
            "collision_unit": {"mapping": cd_mapping, "count": cd_count, "micro_architecture": "iterative"},
            "velocity_selector": {"mapping": "per_robot", "count": 1, "micro_architecture": "fsm"},
            "cordic": {"mapping": "per_robot", "count": 1, "micro_architecture": "parallel"}}


# thesis_parallel with two iterative collision units per robot, and with one
# pool of two iterative collision units shared by all robots.
INLINE = {"cd2": _arch("cd2", "per_robot", 2), "cd_pool2": _arch("cd-pool2", "shared", 2)}
# arch/all_shared.json with the overlapped controller schedule.
with open(os.path.join(ARCH, "all_shared.json")) as _f:
    INLINE["all_shared_overlap"] = dict(json.load(_f), name="all-shared-overlapped", controller_schedule="overlapped")


def tlm(model, text):
    policy, arch = MODELS[model]
    cmd = [MRCA, "eval", "step", "--impl", "tlm", "--policy", policy]
    if model in CONFIGS:
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"),
                            "mrca-accelerator-top-config-%s-%d.json" % (model, os.getpid()))
        with open(path, "w") as f:
            json.dump(CONFIGS[model], f)
        try:
            return tlm_run(cmd + ["--config", path], arch, text)
        finally:
            os.remove(path)
    return tlm_run(cmd, arch, text)


def tlm_run(cmd, arch, text):
    if arch in INLINE:
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), "mrca-accelerator-top-%s-%d.json" % (arch, os.getpid()))
        with open(path, "w") as f:
            json.dump(INLINE[arch], f)
        try:
            return run(cmd + ["--arch", path], text)
        finally:
            os.remove(path)
    if arch:
        cmd += ["--arch", arch]
    return run(cmd, text)


def top(model, text):
    return run([top_binary(), "--model", model], text)


class AcceleratorTop(unittest.TestCase):
    def compare(self, model, n, seed, text):
        want = tlm(model, text)
        got = top(model, text)
        lines = text.splitlines()
        self.assertEqual(len(want), len(lines))
        self.assertEqual(len(got), len(lines))
        for i, (w, g) in enumerate(zip(want, got)):
            where = "model %s, N %d, seed %d, line %d: %s" % (model, n, seed, i + 1, lines[i])
            self.assertEqual(g["commands"], w["commands"], "commands differ: " + where)
            # counters.overflows = overflowed predictions + overflowed commands.
            self.assertEqual(g["overflows"] + sum(1 for c in g["commands"] if c["overflow"]),
                             w["counters"]["overflows"], "overflows differ: " + where)
            self.assertEqual(g["cycles"], w["cycles"],
                             "cycles differ (top %d, tlm %d): %s" % (g["cycles"], w["cycles"], where))
        return want

    def random(self, model):
        total = 0
        for n in (2, 3, 8):
            seed = SEED + n
            want = self.compare(model, n, seed, random_steps(seed, n, STEPS))
            total += len(want)
        self.assertEqual(total, 3 * STEPS)

    def make_way(self, model):
        # Parked robots in detouring robots' way: a good share of the
        # commands must make way (else the comparison proves nothing), and
        # the ordinary random steps must agree with make way on too.
        made = total = 0
        for n in (2, 3, 8):
            seed = SEED + 10 * n
            want = self.compare(model, n, seed, make_way_steps(seed, n, 150))
            for w in want:
                made += sum(1 for c in w["commands"] if c.get("made_way"))
                total += len(w["commands"])
            self.compare(model, n, seed + 1, random_steps(seed + 1, n, 50))
        self.assertGreater(made, total // 12, "too few make-way commands: %d of %d" % (made, total))

    def test_rvo_make_way_thesis_parallel_cycles_and_commands_equal_tlm(self):
        self.make_way("rvo_mw")

    def test_rvo_make_way_all_shared_pools_cycles_and_commands_equal_tlm(self):
        self.make_way("rvo_mw_all_shared")

    def test_rvo_make_way_fast_3_overlapped_schedule_cycles_and_commands_equal_tlm(self):
        self.make_way("rvo_mw_fast_3")

    def test_rvo_cycles_and_commands_equal_tlm(self):
        self.random("rvo")

    def test_thesis_cycles_and_commands_equal_tlm(self):
        self.random("thesis")

    def test_rvo_two_iterative_collision_units(self):
        self.random("rvo_cd2")

    def test_rvo_serial_cordic_architecture(self):
        self.random("rvo_serial_cordic")

    def test_thesis_serial_cordic_architecture(self):
        self.random("thesis_serial_cordic")

    def test_rvo_all_shared_architecture(self):
        self.random("rvo_all_shared")

    def test_thesis_all_shared_architecture(self):
        self.random("thesis_all_shared")

    def test_rvo_pipelined_shared_architecture(self):
        self.random("rvo_pipelined_shared")

    def test_thesis_pipelined_shared_architecture(self):
        self.random("thesis_pipelined_shared")

    def test_rvo_shared_pool_of_two_collision_units(self):
        self.random("rvo_cd_pool2")

    def test_rvo_fast_3_overlapped_schedule_three_stage_cd_and_four_rotations_per_stage(self):
        self.random("rvo_fast_3")

    def test_thesis_fast_3_overlapped_schedule_three_stage_cd_and_four_rotations_per_stage(self):
        self.random("thesis_fast_3")

    def test_rvo_overlapped_schedule_behind_shared_pools(self):
        self.random("rvo_all_shared_overlap")

    def test_known_step_cycles(self):
        # Three robots, seed 1 of random_steps: the TLM's cycles for its
        # first three steps (checked by hand against `mrca eval step --impl tlm`;
        # the third was 179 before rvo's detour, which its random free_steps start).
        got = top("rvo", random_steps(1, 3, 3))
        self.assertEqual([g["cycles"] for g in got], [2951, 89, 134])

    def test_all_at_targets(self):
        # Every robot at its target: prediction, barrier, command; the cycle
        # count is the fixed part of the TLM's timing (docs/rtl_robot_controller.md "The TLM mirror").
        for model in MODELS:
            for n in (1, 2, 5, 8):
                robots = [{"x": 4096 * k, "y": -2048 * k, "vx": 100, "vy": -100, "ax": 0, "ay": 0,
                           "tx": 4096 * k, "ty": -2048 * k, "free_steps": 3} for k in range(n)]
                text = json.dumps({"robots": robots}) + "\n"
                want = self.compare(model, n, 0, text)
                self.assertTrue(all(c["reached"] for c in want[0]["commands"]))
        # Prediction request at A+3, UM latency 8 (result taken at A+12), the
        # barrier edge A+13: commands valid from just after A+13.
        self.assertEqual(top("rvo", text)[0]["cycles"], 13)

    def test_single_robot_and_mixed_sizes_in_one_run(self):
        # The top takes any N <= 8 step after step (the TLM one N per run).
        # Per-robot models only: a shared pool's round-robin pointer carries
        # over from step to step (in the TLM as in the RTL), so after the N = 1
        # steps it is not where a fresh TLM run of N = 4 starts it.
        for model in (m for m in MODELS if "shared" not in m and "pool" not in m):
            parts = [random_steps(SEED + 100 + n, n, 20) for n in (1, 4, 7)]
            got = top(model, "".join(parts))
            for n, part in zip((1, 4, 7), parts):
                want = tlm(model, part)
                mine, got = got[:len(want)], got[len(want):]
                self.assertEqual([g["commands"] for g in mine], [w["commands"] for w in want],
                                 "%s N %d" % (model, n))
                self.assertEqual([g["cycles"] for g in mine], [w["cycles"] for w in want], "%s N %d" % (model, n))


if __name__ == "__main__":
    mrca_unittest.main(__name__)
