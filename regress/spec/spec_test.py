"""`mrca spec`: the hardware handoff package (docs/spec.md).

    spec_test.py MRCA_BINARY [TEST_NAME ...]

Each test generates a small package (2,000 vectors per set instead of the
default 10,000, to keep the label's run time short) in its own temporary
directory and checks one promise of it: the files and the manifest, the
vectors against `mrca eval`, every testbench on Icarus Verilog and on
Verilator, that a wrong variant, mutated RTL or a corrupted vector fails,
the datasheets against the timing tables and docs/interfaces.md, the links.
"""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402
import spec_packages  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
VECTORS = 2000
WAVE_BLOCKS = ["update_unit", "collision_unit", "cordic", "velocity_selector"]
PACKETS = VECTORS // 8  # neighbour_select: --vectors / 8 packets, about --vectors robot beats
# The suite's Yosys results (regress/spec/CMakeLists.txt): the datasheets' areas.
CACHE = os.environ.get("MRCA_SPEC_SYNTH_CACHE") or os.path.join(tempfile.gettempdir(), "mrca-spec-test-cache")
BLOCKS = ["update_unit", "collision_unit", "cordic", "velocity_selector", "neighbour_select"]
VARIANTS = {
    "update_unit": ["iterative", "pipelined"],
    "collision_unit": ["iterative", "pipelined"],
    "cordic": ["translate_parallel", "translate_word_serial", "rotate_parallel", "rotate_word_serial"],
    "velocity_selector": ["fsm_cordic_parallel", "fsm_cordic_word_serial"],
    "neighbour_select": ["nmax16", "nmax17", "nmax16_lanes4", "nmax17_lanes3", "nmax16_grid4"],
}
EVAL = {"update_unit": "um", "collision_unit": "cd", "cordic": "cordic", "velocity_selector": "vs",
        "neighbour_select": "nbr"}


class SpecCase(mrca_unittest.SceneCase):
    tmp_prefix = "mrca-spec-test-"

    def spec(self, *options, out="pkg", fresh=False):
        """A package in the test's directory: the suite's shared one for these options, or a new one."""
        path = os.path.join(self.tmp, out)
        # few control steps: spec_control_test.py checks those
        args = ["--vectors", str(VECTORS), "--synth-cache", CACHE, "--steps", "16"] + list(options)
        if fresh:
            p = subprocess.run([MRCA, "spec", "--out", path] + args, capture_output=True, text=True, timeout=300)
            self.assertEqual(p.returncode, 0, p.stderr)
        else:
            rc, err = spec_packages.package(MRCA, args, path)
            self.assertEqual(rc, 0, err)
        return path

    def run_tests(self, pkg, sims, *blocks):
        env = dict(os.environ, MRCA_SPEC_SIMS=sims, MRCA_SPEC_BUILD=os.path.join(self.tmp, "build"))
        p = subprocess.run([os.path.join(pkg, "run_tests.sh")] + list(blocks), capture_output=True, text=True,
                           timeout=1200, env=env)
        return p.returncode, p.stdout

    def icarus(self, pkg, block, params):
        """One testbench on Icarus with the given -P parameters: (passed, log)."""
        vvp = os.path.join(self.tmp, "tb_%s.vvp" % block)
        cmd = ["iverilog", "-g2005", "-Irtl", "-yrtl", "-s", "tb_" + block, "-o", vvp]
        cmd += ["-Ptb_%s.%s=%s" % (block, k, v) for k, v in params.items()]
        p = subprocess.run(cmd + ["tb/tb_%s.v" % block], cwd=pkg, capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = subprocess.run(["vvp", "-n", vvp], cwd=pkg, capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL)
        n = PACKETS if block == "neighbour_select" else VECTORS
        passed = r.returncode == 0 and ("PASS %s %d/%d" % (block, n, n)) in r.stdout.splitlines()
        return passed, r.stdout

    def assert_all_pass(self, sims):
        pkg = self.spec()
        rc, out = self.run_tests(pkg, sims, *BLOCKS)
        self.assertEqual(rc, 0, out)
        lines = out.splitlines()
        for sim in sims.split():
            for block in BLOCKS:
                for variant in VARIANTS[block]:
                    n = PACKETS if block == "neighbour_select" else VECTORS
                    want = re.compile(r"^PASS %s +%s +%s +%d/%d$" % (sim, block, variant, n, n))
                    self.assertTrue(any(want.match(l) for l in lines), "%s %s %s:\n%s" % (sim, block, variant, out))
        self.assertEqual(len(lines), len(sims.split()) * sum(len(v) for v in VARIANTS.values()), out)


class GenerationTest(SpecCase):
    def test_package_holds_every_promised_file_and_the_manifest_hashes_them(self):
        pkg = self.spec()
        for f in ["README.md", "index.html", "manifest.json", "run_tests.sh", "architecture.dot", "architecture.svg"]:
            self.assertTrue(os.path.isfile(os.path.join(pkg, f)), f)
        for b in BLOCKS:
            self.assertTrue(os.path.isfile(os.path.join(pkg, "blocks", b + ".md")), b)
            self.assertTrue(os.path.isfile(os.path.join(pkg, "tb", "tb_%s.v" % b)), b)
        # every markdown page has its HTML
        self.assertTrue(os.path.isfile(os.path.join(pkg, "README.html")))
        for page in os.listdir(os.path.join(pkg, "blocks")):
            if page.endswith(".md"):
                self.assertTrue(os.path.isfile(os.path.join(pkg, "blocks", page[:-3] + ".html")), page)
        m = json.load(open(os.path.join(pkg, "manifest.json")))
        for tool in ["yosys", "iverilog", "verilator"]:
            self.assertTrue(m["tools"][tool], tool)
        self.assertRegex(m["git_commit"], "^[0-9a-f]{40}$")
        self.assertEqual(m["configuration"]["policy"], "rvo")
        self.assertEqual(m["configuration"]["vectors_per_set"], VECTORS)
        listed = set(m["sha256"])
        on_disk = set()
        for root, _, files in os.walk(pkg):
            for f in files:
                rel = os.path.relpath(os.path.join(root, f), pkg)
                if rel != "manifest.json":
                    on_disk.add(rel)
        self.assertEqual(listed, on_disk)
        self.assertTrue(any(f.startswith("blocks/wave/") and f.endswith(".svg") for f in listed))
        self.assertIn("blocks/update_unit.html", listed)
        self.assertIn("style.css", listed)
        for rel, digest in m["sha256"].items():
            with open(os.path.join(pkg, rel), "rb") as f:
                self.assertEqual(hashlib.sha256(f.read()).hexdigest(), digest, rel)
        # regenerating into the package gives the same files (seeded)
        self.spec(fresh=True)
        again = json.load(open(os.path.join(pkg, "manifest.json")))
        self.assertEqual(again["sha256"], m["sha256"])

    def test_vector_files_have_one_line_per_beat_of_the_channel_width(self):
        pkg = self.spec()
        widths = channel_widths(open(os.path.join(REPO, "docs", "interfaces.md")).read())
        sets = {"update_unit": [("", "update_unit")], "collision_unit": [("", "collision_unit")],
                "cordic": [("translate", "cordic translate"), ("rotate", "cordic rotate")],
                "velocity_selector": [("", "velocity_selector")]}
        for block, entries in sets.items():
            for sub, section in entries:
                d = os.path.join(pkg, "vectors", block, sub)
                for channel, bits in widths[section].items():
                    lines = open(os.path.join(d, channel + ".hex")).read().split()
                    self.assertEqual(len(lines), VECTORS, (block, channel))
                    self.assertTrue(all(len(l) == bits // 4 and re.fullmatch("[0-9a-f]+", l) for l in lines),
                                    (block, channel))

    def test_jsonl_vectors_are_what_mrca_eval_prints_for_them(self):
        for policy in ["rvo", "thesis"]:
            # rvo is the default: the suite's shared package
            pkg = self.spec(*(["--policy", policy] if policy != "rvo" else []), out="pkg_" + policy)
            for block in BLOCKS:
                for sub in (["translate", "rotate"] if block == "cordic" else [""]):
                    d = os.path.join(pkg, "vectors", block, sub)
                    with open(os.path.join(d, "inputs.jsonl")) as f:
                        p = subprocess.run([MRCA, "eval", EVAL[block], "--policy", policy], stdin=f,
                                           capture_output=True, text=True, timeout=300)
                    self.assertEqual(p.returncode, 0, p.stderr)
                    self.assertEqual(p.stdout, open(os.path.join(d, "expected.jsonl")).read(), (policy, block, sub))

    def test_vectors_include_the_thesis_tables_and_saturating_corners(self):
        pkg = self.spec("--policy", "thesis")
        for name, block in [("thesis_um", "update_unit"), ("thesis_cd", "collision_unit")]:
            rows = [l for l in open(os.path.join(REPO, "regress", "vectors", name + ".jsonl")).read().splitlines() if l]
            expected = open(os.path.join(REPO, "regress", "vectors", name + ".expected.jsonl")).read().splitlines()
            inputs = open(os.path.join(pkg, "vectors", block, "inputs.jsonl")).read().splitlines()
            outputs = open(os.path.join(pkg, "vectors", block, "expected.jsonl")).read().splitlines()
            for row, exp in zip(rows, expected):
                i = [json.loads(l) for l in inputs].index(json.loads(row))
                self.assertEqual(json.loads(outputs[i]), json.loads(exp), name)
        um = [json.loads(l) for l in open(os.path.join(pkg, "vectors", "update_unit", "expected.jsonl"))]
        self.assertTrue(any(o["overflow"] for o in um) and not all(o["overflow"] for o in um))
        # the selector saturates above 1 m/s at its CORDIC boundary
        vs = [json.loads(l) for l in open(os.path.join(pkg, "vectors", "velocity_selector", "expected.jsonl"))]
        self.assertTrue(any(o["overflow"] for o in vs) and not all(o["overflow"] for o in vs))

    def test_bad_options_are_one_line_naming_the_field_and_exit_2(self):
        bad_arch = mrca_unittest.write_temp(json.dumps({"update_unit": {"micro_architecture": "iterative",
                                                                        "latency": 5}}))
        horizon = mrca_unittest.write_temp(json.dumps({"tau_q8_8": 512}))
        cases = [
            ([], "--out"),
            (["--out", os.path.join(self.tmp, "x"), "--vectors", "10"], "--vectors"),
            (["--out", os.path.join(self.tmp, "x"), "--arch", bad_arch], "--arch"),
            (["--out", os.path.join(self.tmp, "x"), "--arch", os.path.join(self.tmp, "missing.json")], "--arch"),
            (["--out", os.path.join(self.tmp, "x"), "--policy", "nope"], "--policy"),
            # a collision horizon mrca has no Verilated model of: no timing diagrams (--no-waves)
            (["--out", os.path.join(self.tmp, "x"), "--config", horizon], "--config"),
            # a directory that is not a package: nothing in it is replaced
            (["--out", os.path.join(self.tmp, "tree")], "--out"),
        ]
        os.makedirs(os.path.join(self.tmp, "tree", "rtl"))
        open(os.path.join(self.tmp, "tree", "rtl", "keep.v"), "w").write("module keep; endmodule\n")
        try:
            for args, field in cases:
                p = subprocess.run([MRCA, "spec"] + args, capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 2, (args, p.stderr))
                lines = p.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, (args, p.stderr))
                self.assertTrue(lines[0].startswith("mrca spec: ") and field in lines[0], (args, lines[0]))
            self.assertTrue(os.path.isfile(os.path.join(self.tmp, "tree", "rtl", "keep.v")))
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))
        finally:
            os.remove(bad_arch)
            os.remove(horizon)


class TimingDiagramTest(SpecCase):
    def test_every_datasheet_shows_valid_svgs_whose_measured_timing_is_the_tables(self):
        pkg = self.spec()
        for block in WAVE_BLOCKS:
            text = open(os.path.join(pkg, "blocks", block + ".md")).read()
            rows = timing_rows(text)
            images = re.findall(r"!\[[^]]*\]\((wave/[^)]+\.svg)\)", text)
            drawn = set()
            for image in images:
                svg = os.path.join(pkg, "blocks", image)
                self.assertGreater(os.path.getsize(svg), 2000, image)
                root = ET.parse(svg).getroot()
                self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg", image)
                self.assertGreater(len(list(root.iter())), 50, image)
                w = json.load(open(svg[:-4] + ".json"))["mrca"]
                self.assertEqual(w["block"], block)
                drawn.add((w["variant"], w["scenario"]))
                row = rows[w["variant"]]
                if block == "velocity_selector":
                    calls = [int(l, 16) for l in open(os.path.join(pkg, "vectors", block, "cordic_calls.hex"))]
                    own, per_call = int(row[1]), int(row[2])
                    want = [own + calls[k] * per_call for k in range(w["beats"])]
                    # one selection at a time: the next is accepted at the edge the result is taken
                    if w["scenario"] == "back_to_back":
                        self.assertEqual(w["accept_cycles"][1:], w["take_cycles"][:-1], image)
                else:
                    latency, ii = int(row[1]), int(row[2])
                    want = [latency] * w["beats"]
                    if w["scenario"] != "backpressure":
                        self.assertEqual(w["ii"], [ii] * (w["beats"] - 1), image)
                if w["scenario"] == "backpressure":
                    self.assertEqual(w["latency"][0], want[0], image)
                    self.assertTrue(all(a >= b for a, b in zip(w["latency"], want)), image)
                else:
                    self.assertEqual(w["latency"], want, image)
            # every variant has its three scenarios, drawn or the same waves as a drawn one
            for variant in VARIANTS[block]:
                for scenario in ["single", "back_to_back", "backpressure"]:
                    self.assertTrue((variant, scenario) in drawn or
                                    re.search(r"^\| %s \| [^|]+ \| \d+ \| [^|]+ \| [^|]+ \| as \w+ \|$" % variant,
                                              text, re.M), (block, variant, scenario))
            self.assertGreaterEqual(len(images), 3, block)

    def test_a_verilated_latency_that_disagrees_with_the_datasheet_is_refused(self):
        env = dict(os.environ, MRCA_SPEC_TEST_LATENCY_SKEW="collision_unit")
        out = os.path.join(self.tmp, "skewed")
        p = subprocess.run([MRCA, "spec", "--out", out, "--vectors", str(VECTORS), "--synth-cache", CACHE],
                           capture_output=True, text=True, timeout=300, env=env)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertRegex(p.stderr, r"timing diagram collision_unit iterative single: beat 0: the Verilated run's "
                                   r"latency is 10 cycles, the datasheet's 11")
        self.assertFalse(os.path.exists(os.path.join(out, "manifest.json")))
        # without WaveDrom: one line naming what is missing; --no-waves writes the package without diagrams
        env = dict(os.environ, MRCA_WAVEDROM=os.path.join(self.tmp, "no-such-wavedrom"))
        p = subprocess.run([MRCA, "spec", "--out", os.path.join(self.tmp, "w"), "--vectors", str(VECTORS),
                            "--synth-cache", CACHE], capture_output=True, text=True, timeout=300, env=env)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertRegex(p.stderr, r"^mrca spec: MRCA_WAVEDROM: .*--no-waves")
        p = subprocess.run([MRCA, "spec", "--out", os.path.join(self.tmp, "w"), "--vectors", str(VECTORS),
                            "--synth-cache", CACHE, "--no-waves"], capture_output=True, text=True, timeout=300,
                           env=env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "w", "blocks", "wave")))
        self.assertTrue(os.path.isfile(os.path.join(self.tmp, "w", "blocks", "cordic.html")))


class SimulatorTest(SpecCase):
    def test_every_testbench_passes_on_icarus(self):
        self.assert_all_pass("icarus")

    def test_every_testbench_passes_on_verilator(self):
        self.assert_all_pass("verilator")

    def test_another_micro_architectures_timing_fails_the_testbench(self):
        pkg = self.spec()
        # The pipelined update unit checked against the iterative unit's datasheet, and back.
        ok, log = self.icarus(pkg, "update_unit", {"Pipelined": 1, "Latency": 8, "II": 8})
        self.assertFalse(ok, log)
        self.assertRegex(log, r"MISMATCH update_unit vector \d+: (latency|II)")
        ok, log = self.icarus(pkg, "collision_unit", {"Pipelined": 0, "Latency": 6, "II": 1})
        self.assertFalse(ok, log)
        self.assertRegex(log, r"MISMATCH collision_unit vector \d+: (latency|II)")
        # A selector whose CORDIC is claimed one cycle faster.
        ok, log = self.icarus(pkg, "velocity_selector", {"CordicLatency": 17})
        self.assertFalse(ok, log)
        self.assertIn("latency", log)
        # The right ones pass.
        self.assertTrue(self.icarus(pkg, "update_unit", {"Pipelined": 1, "Latency": 4, "II": 1})[0])

    def test_mutated_rtl_fails_with_the_vector_index(self):
        pkg = self.spec()
        mutations = [
            # the update unit's saturation bound off by one
            ("update_unit", "update_unit.v", "sat16 = {1'b1, 16'h7fff};", "sat16 = {1'b1, 16'h7ffe};", {}),
            # the pipelined collision unit's cone test not strict (lhs == rhs: two identical robots)
            ("collision_unit", "collision_unit.v", "wire in_cone = e_lhs < {2'd0, e_rhs};",
             "wire in_cone = e_lhs <= {2'd0, e_rhs};", {"Pipelined": 1, "Latency": 6, "II": 1}),
        ]
        for block, f, old, new, params in mutations:
            path = os.path.join(pkg, "rtl", f)
            text = open(path).read()
            self.assertIn(old, text)
            open(path, "w").write(text.replace(old, new))
            ok, log = self.icarus(pkg, block, params)
            self.assertFalse(ok, log)
            self.assertRegex(log, r"MISMATCH %s vector \d+: TDATA [0-9a-f]+, expected [0-9a-f]+" % block)
            self.assertRegex(log, r"FAIL %s" % block)
            open(path, "w").write(text)

    def test_neighbour_select_packets_fail_on_mutated_rtl_and_a_corrupted_result(self):
        pkg = self.spec()
        # packets.hex: one line per packet; the beats add up
        sizes = [int(l, 16) for l in open(os.path.join(pkg, "vectors", "neighbour_select", "packets.hex")).read().split()]
        self.assertEqual(len(sizes), PACKETS)
        self.assertGreater(sum(sizes), VECTORS, "about --vectors robot beats")
        self.assertEqual(max(sizes), 16)
        self.assertIn(1, sizes)
        for ch in ["s_axis_robot", "m_axis_neighbours"]:
            beats = open(os.path.join(pkg, "vectors", "neighbour_select", ch + ".hex")).read().split()
            self.assertEqual(len(beats), sum(sizes), ch)
        self.assertTrue(self.icarus(pkg, "neighbour_select", {})[0])
        # ties by id broken the other way: the sorter's "ahead" not inclusive
        path = os.path.join(pkg, "rtl", "neighbour_select_lane.v")
        text = open(path).read()
        old = "(de <= s3_d2_q)"
        self.assertIn(old, text)
        open(path, "w").write(text.replace(old, "(de < s3_d2_q)"))
        ok, log = self.icarus(pkg, "neighbour_select", {})
        self.assertFalse(ok, log)
        self.assertRegex(log, r"MISMATCH neighbour_select packet \d+ robot \d+: TDATA")
        open(path, "w").write(text)
        # a corrupted result beat names its packet
        path = os.path.join(pkg, "vectors", "neighbour_select", "m_axis_neighbours.hex")
        lines = open(path).read().splitlines()
        pk = next(k for k in range(150, PACKETS) if sizes[k] >= 2)
        index = sum(sizes[:pk]) + 1
        lines[index] = ("1" if lines[index][0] == "0" else "0") + lines[index][1:]
        open(path, "w").write("\n".join(lines) + "\n")
        ok, log = self.icarus(pkg, "neighbour_select", {})
        self.assertFalse(ok, log)
        self.assertIn("MISMATCH neighbour_select packet %d robot 1: TDATA" % pk, log)

    def test_neighbour_select_lanes_testbench_fails_when_a_group_overwrites_held_lanes(self):
        pkg = self.spec()
        lanes = {"NMax": 16, "Lanes": 4}
        ok, log = self.icarus(pkg, "neighbour_select", lanes)
        self.assertTrue(ok, log)
        # a finished group loads although lanes of the group before still wait
        path = os.path.join(pkg, "rtl", "neighbour_select_pairs.v")
        text = open(path).read()
        old = "wire adv      = !finished || (out_en && !hold_busy);"
        self.assertIn(old, text)
        open(path, "w").write(text.replace(old, "wire adv      = !finished || out_en;"))
        try:
            ok, log = self.icarus(pkg, "neighbour_select", lanes)
            self.assertFalse(ok, log)
            self.assertRegex(log, r"MISMATCH neighbour_select packet \d+ robot \d+: (latency|TDATA)")
            # one lane has no held lanes: the same mutation changes nothing there
            self.assertTrue(self.icarus(pkg, "neighbour_select", {})[0])
        finally:
            open(path, "w").write(text)

    def test_neighbour_select_grid_testbench_checks_the_rows_timing_and_the_id_tie_break(self):
        pkg = self.spec()
        grid = {"NMax": 16, "GridBits": 4}
        ok, log = self.icarus(pkg, "neighbour_select", grid)
        self.assertTrue(ok, log)
        lane = os.path.join(pkg, "rtl", "neighbour_select_lane.v")
        grid_v = os.path.join(pkg, "rtl", "neighbour_select_grid.v")
        lane_text, grid_text = open(lane).read(), open(grid_v).read()
        # equal distances ordered by the larger id first: the lists differ
        old = "(de == s3_d2_q && ie < s3_j)"
        self.assertIn(old, lane_text)
        # robot 0's row ends at its first pair: robot 0 is early and
        # misses neighbours, the rows after start sooner than the model says
        self.assertIn("(mask_q == 9'd0)", grid_text)
        for path, text, mutated, what in (
                (lane, lane_text, lane_text.replace(old, "(de == s3_d2_q && ie > s3_j)"), "TDATA"),
                (grid_v, grid_text, grid_text.replace("(mask_q == 9'd0)", "(mask_q == 9'd0 || wi_q == 0)"),
                 "(latency|TDATA)")):
            open(path, "w").write(mutated)
            try:
                ok, log = self.icarus(pkg, "neighbour_select", grid)
                self.assertFalse(ok, log)
                self.assertRegex(log, r"MISMATCH neighbour_select packet \d+ robot \d+: " + what)
                # all pairs uses neither the grid nor the lane's id comparison
                self.assertTrue(self.icarus(pkg, "neighbour_select", {})[0])
            finally:
                open(path, "w").write(text)

    def test_corrupted_vector_fails_naming_its_index(self):
        pkg = self.spec()
        for block, sub, channel, params in [("update_unit", "", "m_axis_prediction", {}),
                                            ("cordic", "rotate", "m_axis_dout", {"Function": 1})]:
            path = os.path.join(pkg, "vectors", block, sub, channel + ".hex")
            lines = open(path).read().splitlines()
            index = 1234
            original = lines[index]
            lines[index] = ("1" if original[0] == "0" else "0") + original[1:]
            open(path, "w").write("\n".join(lines) + "\n")
            ok, log = self.icarus(pkg, block, params)
            self.assertFalse(ok, log)
            self.assertIn("MISMATCH %s vector %d: TDATA" % (block, index), log)
            self.assertIn("FAIL %s" % block, log)
        # run_tests.sh reports it and fails
        rc, out = self.run_tests(pkg, "icarus", "update_unit")
        self.assertNotEqual(rc, 0, out)
        self.assertRegex(out, r"(?m)^FAIL icarus +update_unit +iterative")


class DatasheetTest(SpecCase):
    def tlm_timing(self, micro):
        """Latency and II per block from the timed model's effective architecture (mrca accel's config.json)."""
        arch = {"name": "spec-test", "clock_ns": 10}
        for block, m in micro.items():
            arch[block] = {"mapping": "per_robot", "count": 1, "micro_architecture": m}
        arch_file = os.path.join(self.tmp, "arch.json")
        json.dump(arch, open(arch_file, "w"))
        states = os.path.join(self.tmp, "states.jsonl")
        robot = {"x": 0, "y": 0, "vx": 0, "vy": 0, "ax": 0, "ay": 0, "tx": 2048, "ty": 0}
        open(states, "w").write(json.dumps({"robots": [robot, dict(robot, x=4096, tx=0)]}) + "\n")
        out = os.path.join(self.tmp, "accel")
        p = subprocess.run([MRCA, "accel", "--states", states, "--arch", arch_file, "--out", out],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        return json.load(open(os.path.join(out, "config.json")))["architecture"]

    def test_datasheet_latency_and_ii_equal_the_timed_models(self):
        pkg = self.spec()
        rows = {b: timing_rows(open(os.path.join(pkg, "blocks", b + ".md")).read()) for b in BLOCKS}
        for m_ucd, m_cordic in [("iterative", "parallel"), ("pipelined", "word_serial")]:
            a = self.tlm_timing({"update_unit": m_ucd, "collision_unit": m_ucd, "cordic": m_cordic,
                                 "velocity_selector": "fsm"})
            for block in ["update_unit", "collision_unit"]:
                self.assertEqual(rows[block][m_ucd][1:3], [str(a[block]["latency"]), str(a[block]["ii"])], block)
            for f in ["translate", "rotate"]:
                r = rows["cordic"][f + "_" + m_cordic]
                self.assertEqual(r[1:3], [str(a["cordic"]["latency"]), str(a["cordic"]["ii"])])
            vs = rows["velocity_selector"]["fsm_cordic_" + m_cordic]
            self.assertEqual(vs[1:3], [str(a["velocity_selector"]["latency"]), str(a["cordic"]["latency"])])
            # rvo: one CORDIC call per candidate
            self.assertTrue(vs[3].startswith(str(a["velocity_selector"]["latency"] + a["cordic"]["latency"]) + " "))

    # -- the fixture: fills CACHE with every variant --------------------------------
    def test_datasheet_resources_are_what_yosys_gives_each_variant(self):
        pkg = self.spec()
        manifest = json.load(open(os.path.join(pkg, "manifest.json")))
        # Each variant's row is `mrca synth` of that block with that
        # micro-architecture (the same cache: this checks which variant is which).
        micro = {"update_unit": ("update_unit", None), "collision_unit": ("collision_unit", None)}
        checked = 0
        for block in BLOCKS:
            rows = resource_rows(open(os.path.join(pkg, "blocks", block + ".md")).read())
            self.assertEqual(sorted(rows), sorted(VARIANTS[block]), block)
            for variant, (module, area) in rows.items():
                entry = [v for v in manifest["blocks"][block]["variants"] if v["name"] == variant][0]
                self.assertEqual(entry["area"], area, (block, variant))
                if block == "neighbour_select":
                    nmax, _, grid = variant[4:].partition("_grid")
                    nmax, _, lanes = nmax.partition("_lanes")
                    arch = json.load(open(os.path.join(REPO, "arch", "thesis_parallel.json")))
                    arch["neighbour_select"] = ({"micro_architecture": "grid", "grid_bits": int(grid)} if grid
                                                else {"lanes": int(lanes or 1)})
                    arch_file = os.path.join(self.tmp, "area_nbr.json")
                    with open(arch_file, "w") as f:
                        json.dump(arch, f)
                    p = subprocess.run([MRCA, "synth", module, "--robots", nmax, "--arch", arch_file, "--cache", CACHE],
                                       capture_output=True, text=True, timeout=600)
                    self.assertEqual(p.returncode, 0, p.stderr)
                    got = [b for b in json.loads(p.stdout)["blocks"] if b["block"] == module][0]
                    self.assertEqual({k: got[k] for k in area}, area, (block, variant))
                    checked += 1
                    continue
                if block in micro:
                    unit, m = block, variant
                else:
                    unit, m = "cordic", variant.split("_", 1)[1].replace("cordic_", "")
                arch = {"name": "spec-area", "clock_ns": 10, unit: {"mapping": "per_robot", "count": 1,
                                                                    "micro_architecture": m}}
                arch_file = os.path.join(self.tmp, "area.json")
                json.dump(arch, open(arch_file, "w"))
                p = subprocess.run([MRCA, "synth", module, "--arch", arch_file, "--cache", CACHE],
                                   capture_output=True, text=True, timeout=600)
                self.assertEqual(p.returncode, 0, p.stderr)
                got = json.loads(p.stdout)["blocks"][0]
                self.assertEqual({k: got[k] for k in area}, area, (block, variant))
                checked += 1
        self.assertEqual(checked, sum(len(v) for v in VARIANTS.values()))
        # The cache holds what Yosys says: one variant synthesised afresh.
        fresh = subprocess.run([MRCA, "synth", "update_unit"], capture_output=True, text=True, timeout=600)
        self.assertEqual(fresh.returncode, 0, fresh.stderr)
        got = json.loads(fresh.stdout)["blocks"][0]
        want = resource_rows(open(os.path.join(pkg, "blocks", "update_unit.md")).read())["iterative"][1]
        self.assertEqual({k: got[k] for k in want}, want)
        self.assertGreater(want["lut"], 0)

    def test_cordic_datasheet_error_is_within_the_documented_bound(self):
        pkg = self.spec()
        text = open(os.path.join(pkg, "blocks", "cordic.md")).read()
        rows = re.findall(r"^\| (translate|rotate) \| ([^|]+) \| (\d+) \| ([\d.]+) \| ([\d.]+) \|", text, re.M)
        self.assertEqual([r[0] for r in rows], ["translate", "translate", "rotate"], text)
        for function, quantity, n, mx, mean in rows:
            self.assertGreater(int(n), VECTORS * 9 // 10, quantity)
            # docs/cordic.md: 2 LSB contract; rounding alone is 0.5 LSB, so a
            # correct core has a mean of a fraction of an LSB and a max above 0.5
            self.assertLessEqual(float(mx), 2.0, quantity)
            self.assertGreaterEqual(float(mx), 0.5, quantity)
            self.assertLess(float(mean), 0.5, quantity)

    def test_datasheet_fields_and_port_widths_equal_the_field_tables(self):
        pkg = self.spec()
        ref = channel_tables(open(os.path.join(REPO, "docs", "interfaces.md")).read())
        for block in BLOCKS:
            text = open(os.path.join(pkg, "blocks", block + ".md")).read()
            got = datasheet_tables(text, block)
            want = {k: v for k, v in ref.items() if k[0].split()[0] == block}
            self.assertEqual(set(got), set(want), block)
            for k in want:
                self.assertEqual(got[k], want[k], (block, k))
            ports = dict(re.findall(r"^\| `(\w+)` \| (?:input|output) \| (\d+) \|$", text, re.M))
            for (section, channel), (bits, _) in want.items():
                self.assertEqual(int(ports[channel + "_tdata"]), bits, (block, channel))
                if channel != "s_axis_phase":
                    self.assertEqual(ports[channel + "_tuser"], "16")
                    self.assertEqual(ports[channel + "_tlast"], "1")

    def test_block_diagram_draws_the_architectures_units(self):
        arch = os.path.join(REPO, "arch", "pipelined_shared.json")
        pkg = self.spec("--arch", arch, "--robots", "5")
        import xml.etree.ElementTree as ET
        svg = ET.parse(os.path.join(pkg, "architecture.svg")).getroot()
        text = " ".join(t.text or "" for t in svg.iter() if t.tag.endswith("text"))
        # shared pools behind arbiters with the file's counts and timing, private selectors per robot
        self.assertIn("2 x collision unit", text)
        self.assertIn("pipelined, latency 6, II 1", text)
        self.assertIn("5 clients, 2 units", text)
        self.assertIn("robot_controller 4", text)
        self.assertIn("... 2 more", text)
        self.assertEqual(text.count("velocity selector (own CORDIC cores)"), 3)
        # the default architecture: every unit private, n-1 collision units per robot
        pkg = self.spec("--robots", "3", out="pkg_default")
        svg = ET.parse(os.path.join(pkg, "architecture.svg")).getroot()
        text = " ".join(t.text or "" for t in svg.iter() if t.tag.endswith("text"))
        self.assertIn("2 x collision unit", text)
        self.assertNotIn("pool_arbiter", text)

    def test_an_architectures_own_lane_count_is_a_variant_marked_as_its(self):
        arch = json.load(open(os.path.join(REPO, "arch", "thesis_parallel.json")))
        # 5 lanes: no variant of the package's own (1, 3, 4), and a last
        # group of one lane
        arch["neighbour_select"] = {"lanes": 5}
        arch_file = os.path.join(self.tmp, "lanes5.json")
        with open(arch_file, "w") as f:
            json.dump(arch, f)
        pkg = self.spec("--arch", arch_file, out="pkg_lanes5")
        text = open(os.path.join(pkg, "blocks", "neighbour_select.md")).read()
        self.assertRegex(text, r"(?m)^\| nmax16_lanes5 \| 5 distance lanes, .* \| `NMax=16` `Lanes=5` \| yes \|$")
        self.assertRegex(text, r"(?m)^\| nmax16 \| .* \| `NMax=16` `Lanes=1` \|  \|$")
        self.assertRegex(text, r"(?m)^\| 16 \| 5 \| 19 \| 82 \| 84 \|$")  # (n - 1) + 3 + ceil(n / 5) n, + 2
        manifest = json.load(open(os.path.join(pkg, "manifest.json")))
        names = [v["name"] for v in manifest["blocks"]["neighbour_select"]["variants"]]
        self.assertEqual(names, VARIANTS["neighbour_select"] + ["nmax16_lanes5"])
        self.assertTrue(self.icarus(pkg, "neighbour_select", {"NMax": 16, "Lanes": 5})[0])

    def test_an_architectures_grid_is_its_variant(self):
        # arch/swarm_256_grid.json: the 16 x 16 grid, one of the package's own
        pkg = self.spec("--arch", os.path.join(REPO, "arch", "swarm_256_grid.json"), out="pkg_grid")
        text = open(os.path.join(pkg, "blocks", "neighbour_select.md")).read()
        self.assertRegex(text, r"(?m)^\| nmax16_grid4 \| spatial grid of 16 x 16 cells, .* \| `NMax=16` `Lanes=1` "
                               r"`GridBits=4` \| yes \|$")
        self.assertRegex(text, r"(?m)^\| nmax16 \| .* \| `NMax=16` `Lanes=1` \|  \|$")
        manifest = json.load(open(os.path.join(pkg, "manifest.json")))
        variants = manifest["blocks"]["neighbour_select"]["variants"]
        self.assertEqual([v["name"] for v in variants], VARIANTS["neighbour_select"])
        chosen = [v["name"] for v in variants if v["in_architecture"]]
        self.assertEqual(chosen, ["nmax16_grid4"])
        self.assertIn("3 x 3 cells", [v for v in variants if v["name"] == "nmax16_grid4"][0]["latency"])

    def test_an_architectures_cordic_and_collision_unit_stages_are_variants_marked_as_its(self):
        # arch/fast_3.json: parallel CORDICs of four micro-rotations per
        # stage, 16 / 4 + 2 = 6 cycles; its translate, rotate and selector
        # variants join the package and pass (values as one per stage). And
        # its collision units of 3 register stages: latency 3, II 1.
        pkg = self.spec("--arch", os.path.join(REPO, "arch", "fast_3.json"), out="pkg_fast3")
        text = open(os.path.join(pkg, "blocks", "collision_unit.md")).read()
        self.assertRegex(text, r"(?m)^\| pipelined_stages3 \| pipelined, 3 register stages \| 3 \| 1 \| "
                               r"`Pipelined=1` `Stages=3` `Latency=3` `II=1` \| yes \|$")
        self.assertRegex(text, r"(?m)^\| pipelined \| pipelined \| 6 \| 1 \| .* \|  \|$")
        self.assertRegex(text, r"(?m)^\| pipelined_stages3 \| one transfer \| 1 \| 3 \| - \| \[single\]")
        manifest = json.load(open(os.path.join(pkg, "manifest.json")))
        self.assertEqual([v["name"] for v in manifest["blocks"]["collision_unit"]["variants"]],
                         ["iterative", "pipelined", "pipelined_stages3"])
        ok, log = self.icarus(pkg, "collision_unit", {"Pipelined": 1, "Stages": 3, "Latency": 3, "II": 1})
        self.assertTrue(ok, log[-2000:])
        # The testbench checks the latency: six stages' timing fails on three.
        ok, _ = self.icarus(pkg, "collision_unit", {"Pipelined": 1, "Stages": 3, "Latency": 6, "II": 1})
        self.assertFalse(ok)
        text = open(os.path.join(pkg, "blocks", "cordic.md")).read()
        for f, fn in (("translate", 0), ("rotate", 1)):
            self.assertRegex(text, r"(?m)^\| %s_parallel_r4 \| CORDIC parallel, 4 micro-rotations per stage \| 6 \| 1 \| "
                                   r"`Function=%d` `Serial=0` `RotationsPerStage=4` `Latency=6` `II=1` \| yes \|$" % (f, fn))
            self.assertRegex(text, r"(?m)^\| %s_parallel \| parallel \| 18 \| 1 \| .* \|  \|$" % f)
        manifest = json.load(open(os.path.join(pkg, "manifest.json")))
        names = [v["name"] for v in manifest["blocks"]["cordic"]["variants"]]
        self.assertEqual(names, ["translate_parallel", "translate_word_serial", "translate_parallel_r4",
                                 "rotate_parallel", "rotate_word_serial", "rotate_parallel_r4"])
        vs = [v["name"] for v in manifest["blocks"]["velocity_selector"]["variants"]]
        self.assertEqual(vs, VARIANTS["velocity_selector"] + ["fsm_cordic_parallel_r4"])
        for f in (0, 1):
            ok, log = self.icarus(pkg, "cordic", {"Function": f, "Serial": 0, "RotationsPerStage": 4, "Latency": 6})
            self.assertTrue(ok, log[-2000:])
        ok, log = self.icarus(pkg, "velocity_selector",
                              {"Serial": 0, "RotationsPerStage": 4, "OwnCycles": 2, "CordicLatency": 6})
        self.assertTrue(ok, log[-2000:])
        # The testbench checks the latency: the one-per-stage timing fails on these cores.
        ok, _ = self.icarus(pkg, "cordic", {"Function": 1, "Serial": 0, "RotationsPerStage": 4, "Latency": 18})
        self.assertFalse(ok)

    def test_links_in_index_html_readme_and_datasheets_resolve(self):
        pkg = self.spec()
        pages = ["README.md", "index.html", "README.html"]
        for page in sorted(os.listdir(os.path.join(pkg, "blocks"))):
            if page.endswith(".md") or page.endswith(".html"):
                pages.append(os.path.join("blocks", page))
        self.assertGreaterEqual(len(pages), 3 + 2 * len(BLOCKS))
        # index.html links the HTML datasheets
        index = open(os.path.join(pkg, "index.html")).read()
        for b in BLOCKS:
            self.assertIn('href="blocks/%s.html"' % b, index)
        checked = 0
        for page in pages:
            text = open(os.path.join(pkg, page)).read()
            links = re.findall(r'(?:href|src)="([^"#]+)"', text) + re.findall(r"\]\(([^)#]+)\)", text)
            links += re.findall(r"`(\.\./[^`]+)`", text)
            for link in links:
                target = os.path.normpath(os.path.join(pkg, os.path.dirname(page), link))
                self.assertTrue(os.path.exists(target), "%s: %s" % (page, link))
                checked += 1
            if page.endswith(".html"):
                # the HTML pages link each other, not the markdown
                self.assertFalse([l for l in re.findall(r'href="([^"#]+)"', text) if l.endswith(".md")], page)
                if page.startswith("blocks"):
                    # timing diagrams: the one-beat datapath blocks (docs/spec.md)
                    if os.path.basename(page)[:-5] in WAVE_BLOCKS:
                        self.assertRegex(text, r'<img src="wave/\w+\.svg"', page)
                    self.assertIn("<table>", text, page)
        self.assertGreater(checked, 20)


# ---- parsing the generated pages and docs/interfaces.md ---------------------------------

def resource_rows(text):
    """The Resources table of a datasheet: {variant: (module, {lut, ff, dsp, bram})}."""
    sec = text.split("## Resources", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for v, module, lut, ff, dsp, bram in re.findall(r"^\| (\w+) \| (\w+) \| (\d+) \| (\d+) \| (\d+) \| (\d+) \|$",
                                                   sec, re.M):
        rows[v] = (module, {"lut": int(lut), "ff": int(ff), "dsp": int(dsp), "bram": int(bram)})
    return rows


def bit_tables(text, header, section_of):
    """{(section, channel): (tdata bits, [rows])}: the bit-map tables under the
    lines matching `header` (groups: channel, then bits as `bits`), in the
    section that section_of(current "## " heading, match) names."""
    out, heading, key = {}, None, None
    for line in text.splitlines():
        m = re.match(r"^## (.+)$", line)
        if m:
            heading, key = m.group(1), None
            continue
        m = re.match(header, line)
        if m and heading:
            key = (section_of(heading, m), m.group(1))
            out[key] = (int(m.group("bits")), [])
            continue
        if key and line.startswith("| ") and not line.startswith("| bits"):
            out[key][1].append(line)
        elif key and not line.startswith("|") and out[key][1]:
            key = None
    return out


def channel_tables(text):
    """{(section, channel): (tdata bits, [rows])} of docs/interfaces.md."""
    return bit_tables(text, r"^\*\*(\w+)\*\* \((in|out)\), TDATA (?P<bits>\d+) bits", lambda heading, m: heading)


def channel_widths(text):
    widths = {}
    for (section, channel), (bits, _) in channel_tables(text).items():
        widths.setdefault(section, {})[channel] = bits
    return widths


def datasheet_tables(text, block):
    """The same, from a datasheet: sections named as docs/interfaces.md names them."""
    return bit_tables(text, r"^\*\*(\w+)\*\* \((in|out)(?:, (\w+))?\), TDATA (?P<bits>\d+) bits",
                      lambda heading, m: block + (" " + m.group(3) if m.group(3) else ""))


def timing_rows(text):
    """{variant: [cells...]} of a datasheet's timing table (cells after the variant name)."""
    section = text.split("## Timing", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 3 and cells[0] not in ("variant", "---") and not cells[0].startswith("---"):
            rows[cells[0]] = cells[1:]
    return rows


if __name__ == "__main__":
    mrca_unittest.main(__name__)
