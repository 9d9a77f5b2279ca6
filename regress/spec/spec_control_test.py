"""`mrca spec`'s control plane: the accelerator top over whole control steps
(docs/spec.md "The control plane").

    spec_control_test.py MRCA_BINARY [TEST_NAME ...]

Each test writes a small package (2,000 vectors per datapath set, a few dozen
steps, NMax 3 unless it says otherwise, to keep the label's run time short)
and checks one promise of the accelerator's testbench and datasheet: it
passes on Icarus Verilog and on Verilator (per-robot and shared
architectures, both policies), mutated RTL and corrupted vectors fail naming
the step, the expected lines and the datasheet's latency statistics are the
timed model's (`mrca eval step --impl tlm`), bad options are one line.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402
import spec_packages  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
STEPS = 30
# the datapath's datasheets' resources: spec_test.py's synth cache
CACHE = os.environ.get("MRCA_SPEC_SYNTH_CACHE") or os.path.join(tempfile.gettempdir(), "mrca-spec-test-cache")
ROBOTS = 3


class ControlCase(mrca_unittest.SceneCase):
    tmp_prefix = "mrca-spec-control-test-"

    def spec(self, *options, out="pkg", steps=STEPS, robots=ROBOTS):
        path = os.path.join(self.tmp, out)
        args = ["--vectors", "2000", "--synth-cache", CACHE, "--steps", str(steps), "--robots", str(robots)]
        rc, err = spec_packages.package(MRCA, args + list(options), path)
        self.assertEqual(rc, 0, err)
        return path

    def run_tests(self, pkg, sims, *blocks):
        env = dict(os.environ, MRCA_SPEC_SIMS=sims, MRCA_SPEC_BUILD=os.path.join(self.tmp, "build"))
        p = subprocess.run([os.path.join(pkg, "run_tests.sh")] + list(blocks or ["accelerator"]), capture_output=True,
                           text=True, timeout=900, env=env)
        return p.returncode, p.stdout

    def icarus(self, pkg, block="accelerator", params=None):
        """One control block's testbench on Icarus: (passed, log)."""
        vvp = os.path.join(self.tmp, "tb_%s.vvp" % block)
        cmd = ["iverilog", "-g2005", "-Irtl", "-yrtl", "-s", "tb_" + block, "-o", vvp]
        cmd += ["-Ptb_%s.%s=%s" % (block, k, v) for k, v in (params or {}).items()]
        p = subprocess.run(cmd + ["tb/tb_%s.v" % block], cwd=pkg, capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = subprocess.run(["vvp", "-n", vvp], cwd=pkg, capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL)
        steps = len(open(os.path.join(pkg, "vectors", "accelerator", "cycles.hex")).read().split())
        return r.returncode == 0 and ("PASS %s %d/%d" % (block, steps, steps)) in r.stdout.splitlines(), r.stdout


class SimulatorTest(ControlCase):
    def test_control_testbenches_pass_on_icarus_and_verilator(self):
        pkg = self.spec("--icarus-steps", "12")
        rc, out = self.run_tests(pkg, "icarus verilator", "accelerator", "scheduler", "robot_controller")
        self.assertEqual(rc, 0, out)
        for sim in ["icarus", "verilator"]:
            for block, variant in [("accelerator", "thesis-parallel"), ("scheduler", "responders"),
                                   ("robot_controller", "index0"), ("robot_controller", "index%d" % (ROBOTS - 1))]:
                # Icarus runs the first --icarus-steps steps of the whole top only
                n = 12 if (sim, block) == ("icarus", "accelerator") else STEPS
                self.assertRegex(out, r"(?m)^PASS %s +%s +%s +%d/%d$" % (sim, block, variant, n, n))
        self.assertEqual(len(out.splitlines()), 8, out)

    def test_other_architectures_and_the_thesis_policy_pass_on_icarus(self):
        shared = os.path.join(self.tmp, "shared_checkers.json")
        with open(shared, "w") as f:
            json.dump({"name": "shared-checkers", "target_checkers": 2}, f)
        for name, options in [("serial_cordic", ["--arch", os.path.join(REPO, "arch", "serial_cordic.json")]),
                              ("all_shared", ["--arch", os.path.join(REPO, "arch", "all_shared.json")]),
                              # 3-stage collision units, four micro-rotations per CORDIC stage, the
                              # overlapped controller schedule
                              ("fast_3", ["--arch", os.path.join(REPO, "arch", "fast_3.json")]),
                              # two target checkers for the three robots: the controllers start 2 cycles later
                              ("shared_checkers", ["--arch", shared]),
                              ("thesis", ["--policy", "thesis"])]:
            pkg = self.spec(*options, out="pkg_" + name)
            ok, log = self.icarus(pkg)
            self.assertTrue(ok, name + ":\n" + log)
        pkg = os.path.join(self.tmp, "pkg_shared_checkers")
        ok, log = self.icarus(pkg, "scheduler")
        self.assertTrue(ok, log)
        self.assertIn("ceil(n / 2) with the shared target checkers", open(os.path.join(pkg, "blocks", "accelerator.md")).read())
        # The testbench checks each step's cycles: the one-checker-per-robot top fails them.
        ok, _ = self.icarus(pkg, params={"TargetCheckers": 0})
        self.assertFalse(ok)
        # the shared pools' steps come grouped by N, the top reset before each group
        resets = open(os.path.join(self.tmp, "pkg_all_shared", "vectors", "accelerator", "reset.hex")).read().split()
        self.assertEqual(resets.count("1"), ROBOTS - 1)

    def test_mutated_rtl_fails_naming_the_step(self):
        pkg = self.spec()
        mutations = [
            # the target checker not inclusive: a robot exactly on the tolerance is not at its target
            ("scheduler_target_check.v", "assign reached = (sum <= TolSq);", "assign reached = (sum < TolSq);",
             ["accelerator", "scheduler"]),
            # rvo's detour counter counts two
            ("robot_controller.v", "{1'b0, me_fs} + 17'd1;", "{1'b0, me_fs} + 17'd2;",
             ["accelerator", "scheduler", "robot_controller"]),
        ]
        for f, old, new, blocks in mutations:
            path = os.path.join(pkg, "rtl", f)
            text = open(path).read()
            self.assertIn(old, text)
            open(path, "w").write(text.replace(old, new))
            for block in blocks:
                ok, log = self.icarus(pkg, block)
                self.assertFalse(ok, (f, block, log))
                self.assertRegex(log, r"MISMATCH %s step \d+: " % block, (f, block))
                self.assertIn("FAIL " + block, log)
            open(path, "w").write(text)

    def test_corrupted_vectors_fail_naming_the_step(self):
        pkg = self.spec()
        d = os.path.join(pkg, "vectors", "accelerator")
        index = 17
        for name, message in [("m_axis_commands.hex", "commands TDATA"), ("m_axis_commands_tuser.hex", "commands TUSER"),
                              ("cycles.hex", "latency")]:
            path = os.path.join(d, name)
            original = open(path).read()
            lines = original.splitlines()
            lines[index] = lines[index][:-1] + ("1" if lines[index][-1] == "0" else "0")
            open(path, "w").write("\n".join(lines) + "\n")
            ok, log = self.icarus(pkg)
            self.assertFalse(ok, log)
            self.assertIn("MISMATCH accelerator step %d: %s" % (index, message), log)
            open(path, "w").write(original)
        # a request the scheduler's and the controller's units expect, changed
        path = os.path.join(d, "..", "scheduler", "r0_um_req.hex")
        original = open(path).read()
        lines = original.splitlines()
        lines[3] = lines[3][:-1] + ("1" if lines[3][-1] == "0" else "0")
        open(path, "w").write("\n".join(lines) + "\n")
        for block in ["scheduler", "robot_controller"]:
            ok, log = self.icarus(pkg, block)
            self.assertFalse(ok, log)
            self.assertRegex(log, r"MISMATCH %s step \d+: robot 0 um request 3: TDATA" % block)
        open(path, "w").write(original)
        # run_tests.sh reports it and fails
        open(os.path.join(d, "cycles.hex"), "w").write("\n".join(["00000001"] * STEPS) + "\n")
        rc, out = self.run_tests(pkg, "icarus")
        self.assertNotEqual(rc, 0, out)
        self.assertRegex(out, r"(?m)^FAIL icarus +accelerator +thesis-parallel")


class DatasheetTest(ControlCase):
    def test_expected_lines_and_latency_statistics_are_the_timed_models(self):
        for policy in ["rvo", "thesis"]:
            pkg = self.spec("--policy", policy, out="pkg_" + policy, steps=40)
            d = os.path.join(pkg, "vectors", "accelerator")
            steps = open(os.path.join(d, "steps.jsonl")).read().splitlines()
            expected = open(os.path.join(d, "expected.jsonl")).read().splitlines()
            by_n = {}
            for s, e in zip(steps, expected):
                by_n.setdefault(len(json.loads(s)["robots"]), []).append((s, e))
            cycles = {}
            for n, pairs in by_n.items():  # the timed model elaborates one N per run
                p = subprocess.run([MRCA, "eval", "step", "--impl", "tlm", "--policy", policy],
                                   input="".join(s + "\n" for s, _ in pairs), capture_output=True, text=True,
                                   timeout=300)
                self.assertEqual(p.returncode, 0, p.stderr)
                got = p.stdout.splitlines()
                self.assertEqual([json.loads(l) for l in got], [json.loads(e) for _, e in pairs], (policy, n))
                cycles[n] = [json.loads(l)["cycles"] for l in got]
            hexes = [int(l, 16) for l in open(os.path.join(d, "cycles.hex")).read().split()]
            self.assertEqual(hexes, [json.loads(e)["cycles"] for e in expected])
            text = open(os.path.join(pkg, "blocks", "accelerator.md")).read()
            rows = dict((r[0], r[1:]) for r in re.findall(r"^\| (\w+) \| (\d+) \| (\d+) \| (\d+) \| (\d+) \|$",
                                                          text.split("## Timing", 1)[1].split("\n## ", 1)[0], re.M))

            def stats(v):
                v = sorted(v)
                return (str(len(v)), str(v[0]), str(v[(len(v) - 1) // 2]), str(v[-1]))
            for n, v in cycles.items():
                self.assertEqual(rows[str(n)], stats(v), (policy, n))
            self.assertEqual(rows["all"], stats(sum(cycles.values(), [])), policy)
            m = json.load(open(os.path.join(pkg, "manifest.json")))
            all_cycles = sorted(sum(cycles.values(), []))
            self.assertEqual(m["control_blocks"]["accelerator"]["cycles"]["max"], all_cycles[-1])

    def test_datasheet_maps_ports_and_links(self):
        pkg = self.spec()
        text = open(os.path.join(pkg, "blocks", "accelerator.md")).read()
        ports = dict(re.findall(r"^\| `(\w+)` \| (?:input|output) \| (\d+) \|$", text, re.M))
        # Yosys at the RTL's default NMax 8
        self.assertEqual(ports["s_axis_step_tdata"], str(8 * 144))
        self.assertEqual(ports["m_axis_commands_tdata"], str(8 * 80))
        self.assertEqual(ports["m_axis_commands_tuser"], "16")
        # the unit channels: the scheduler's NMax-wide, the controller's one robot's, as the field tables' widths
        units = {"um": (112, 72), "cd": (160, 344), "vs": (80, 40), "translate": (32, 40), "rotate": (48, 40)}
        for block, k in [("scheduler", 8), ("robot_controller", 1)]:
            sheet = open(os.path.join(pkg, "blocks", block + ".md")).read()
            ports = dict(re.findall(r"^\| `(\w+)` \| (?:input|output) \| (\d+) \|$", sheet, re.M))
            for ch, (q, r) in units.items():
                self.assertEqual((ports["m_axis_%s_tdata" % ch], ports["s_axis_%s_tdata" % ch]), (str(k * q), str(k * r)),
                                 (block, ch))
                self.assertRegex(sheet, r"\| `m_axis_%s_\*` / `s_axis_%s_\*` \| (NMax\*)?%d \| (NMax\*)?%d \|" % (ch, ch, q, r))
        # the maps tile the robot's 144 / 80 bits
        for channel, bits in [("s_axis_step", 144), ("m_axis_commands", 80)]:
            section = text.split("**%s**" % channel, 1)[1].split("\n\n", 2)[1]
            covered = 0
            for hi, lo in re.findall(r"^\| (\d+)(?::(\d+))? \|", section, re.M):
                covered += int(hi) - int(lo or hi) + 1
            self.assertEqual(covered, bits, channel)
        self.assertIn("| 68 | `overflow` | 1 |", text)
        self.assertIn("| 69 | `made_way` | 1 |", text)  # rvo make way's flag
        for page in ["README.md", "index.html"] + [os.path.join("blocks", b + ".md")
                                                   for b in ["accelerator", "scheduler", "robot_controller"]]:
            body = open(os.path.join(pkg, page)).read()
            links = re.findall(r'href="([^"#]+)"', body) + re.findall(r"\]\(([^)#]+)\)", body)
            links += re.findall(r"`(\.\./[^`]+)`", body)
            self.assertTrue(any("accelerator" in l for l in links) or page.startswith("blocks"), page)
            for link in links:
                self.assertTrue(os.path.exists(os.path.normpath(os.path.join(pkg, os.path.dirname(page), link))),
                                "%s: %s" % (page, link))

    def test_bad_steps_and_robots_are_one_line_and_exit_2(self):
        # Shared controllers have no RTL top yet: the package refuses them too.
        ctrl = ["--arch", os.path.join(REPO, "arch", "swarm_256_16_controllers.json"), "--robots", "16"]
        for args, field in [(["--steps", "0"], "--steps"), (["--robots", "300"], "--robots"),
                            (ctrl, "controllers")]:
            p = subprocess.run([MRCA, "spec", "--out", os.path.join(self.tmp, "x")] + args, capture_output=True,
                               text=True, timeout=60)
            self.assertEqual(p.returncode, 2, (args, p.stderr))
            lines = p.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, (args, p.stderr))
            self.assertTrue(lines[0].startswith("mrca spec: ") and field in lines[0], (args, lines[0]))
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))


if __name__ == "__main__":
    mrca_unittest.main(__name__)
