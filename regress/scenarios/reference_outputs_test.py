#!/usr/bin/env python3
"""Scene outputs are byte-identical to recorded references.

Usage: reference_outputs_test.py MRCA_BINARY [TEST_NAME ...]
       reference_outputs_test.py --record MRCA_BINARY   (rewrites reference_outputs.json)

A handful of representative scenes (the default scene, a thesis scene under
the thesis policy, generated circle and random scenes, the all-shared and
pipelined-shared architectures, an RTL swap) run through `mrca run`, and the
SHA-256 of each output file must equal reference_outputs.json: a refactoring
that changes any number, any line or any byte of summary.json,
trajectories.csv, config.json or trace.json fails, naming the scene and the
file. The generated scene files are compared too (the generators are part of
the behaviour). summary.json is digested without its wall-clock lines
(WALL_FIELDS: the only ones that differ between two identical runs). Run
arguments name files in the repository relative to its root; outputs do not
depend on where the files or the output directory are. Python standard
library only.
"""

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "")
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
REFERENCE = os.path.join(HERE, "reference_outputs.json")
WALL_FIELDS = ("wall_s", "real_time_factor")
FILES = ("summary.json", "trajectories.csv", "config.json", "trace.json")
COMMON = ["--no-plot", "--log-level", "warning"]  # the trace: the default first 100 steps

# name -> (`mrca scenario` arguments, or None for the built-in default scene; extra `mrca run` arguments)
SCENES = {
    "default": (None, []),
    "thesis1_policy_thesis": (["thesis1"], ["--policy", "thesis"]),
    "circle_6": (["circle", "--robots", "6"], []),
    "random_8_seed_3": (["random", "--robots", "8", "--seed", "3"], []),
    "crossing_all_shared": (["crossing"], ["--arch", "arch/all_shared.json"]),
    "circle_4_pipelined_shared": (["circle", "--robots", "4"], ["--arch", "arch/pipelined_shared.json"]),
    "circle_4_rtl_um_cd": (["circle", "--robots", "4"], ["--rtl", "um,cd"]),
}


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def without_wall_clock(summary_bytes):
    """summary.json's bytes minus the lines of the wall-clock fields."""
    pattern = re.compile(rb'^\s*"(%s)":' % b"|".join(f.encode() for f in WALL_FIELDS))
    return b"".join(line for line in summary_bytes.splitlines(keepends=True) if not pattern.match(line))


def in_repo(args):
    """Run arguments that name repository files (arch/...) as absolute paths."""
    return [os.path.join(ROOT, a) if a.startswith("arch/") else a for a in args]


def digests(mrca_bin, name, work):
    """Runs one scene in `work`; returns {file: sha256} and the run's stderr."""
    scenario, extra = SCENES[name]
    out = {}
    argv = ["run"]
    if scenario is not None:
        scene = os.path.join(work, "scene.json")
        p = subprocess.run([mrca_bin, "scenario"] + scenario + ["-o", scene], capture_output=True, text=True,
                           timeout=60)
        if p.returncode != 0:
            raise RuntimeError("mrca scenario %s: %s" % (" ".join(scenario), p.stderr))
        with open(scene, "rb") as f:
            out["scenario.json"] = sha256(f.read())
        argv.append(scene)
    run_dir = os.path.join(work, "out")
    argv += ["--out", run_dir] + COMMON + in_repo(extra)
    p = subprocess.run([mrca_bin] + argv, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise RuntimeError("mrca %s: exit %d: %s" % (" ".join(argv), p.returncode, p.stderr))
    for f in FILES:
        path = os.path.join(run_dir, f)
        if not os.path.exists(path):
            out[f] = None
            continue
        with open(path, "rb") as fh:
            data = fh.read()
        out[f] = sha256(without_wall_clock(data) if f == "summary.json" else data)
    return out


def record(mrca_bin):
    doc = {"about": "SHA-256 of `mrca run` outputs per scene (reference_outputs_test.py); summary.json without "
                    "the lines of " + ", ".join(WALL_FIELDS) + ". Re-record only for an intended change of "
                    "behaviour: reference_outputs_test.py --record MRCA_BINARY",
           "common_run_args": COMMON, "scenes": {}}
    for name in SCENES:
        work = tempfile.mkdtemp(prefix="mrca-ref-")
        try:
            scenario, extra = SCENES[name]
            doc["scenes"][name] = {"scenario": scenario, "run": extra, "sha256": digests(mrca_bin, name, work)}
        finally:
            shutil.rmtree(work, ignore_errors=True)
    with open(REFERENCE, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")


class ReferenceOutputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(REFERENCE) as f:
            cls.ref = json.load(f)

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mrca-reference-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check(self, name):
        want = self.ref["scenes"][name]
        # The recorded scene is the one run here (arguments not edited apart).
        self.assertEqual((want["scenario"], want["run"]), SCENES[name], name + ": scene arguments changed")
        self.assertEqual(self.ref["common_run_args"], COMMON)
        got = digests(MRCA, name, self.tmp)
        differ = ["scene %s: %s differs (reference %s, now %s)" % (name, f, want["sha256"].get(f), got.get(f))
                  for f in sorted(set(want["sha256"]) | set(got)) if want["sha256"].get(f) != got.get(f)]
        for line in differ:
            print(line)
        self.assertEqual(differ, [], "\n".join(differ))

    def test_reference_file_records_every_scene_and_every_output(self):
        self.assertEqual(sorted(self.ref["scenes"]), sorted(SCENES))
        for name, scene in self.ref["scenes"].items():
            files = set(FILES) | ({"scenario.json"} if scene["scenario"] is not None else set())
            self.assertEqual(set(scene["sha256"]), files, name)
            self.assertTrue(all(scene["sha256"].values()), name + ": an output was missing when recorded")

    def test_reference_default_scene_outputs_byte_identical(self):
        self.check("default")

    def test_reference_thesis1_under_thesis_policy_outputs_byte_identical(self):
        self.check("thesis1_policy_thesis")

    def test_reference_generated_circle_6_outputs_byte_identical(self):
        self.check("circle_6")

    def test_reference_generated_random_8_seed_3_outputs_byte_identical(self):
        self.check("random_8_seed_3")

    def test_reference_crossing_all_shared_arch_outputs_byte_identical(self):
        self.check("crossing_all_shared")

    def test_reference_circle_4_pipelined_shared_arch_outputs_byte_identical(self):
        self.check("circle_4_pipelined_shared")

    def test_reference_circle_4_rtl_um_cd_outputs_byte_identical(self):
        self.check("circle_4_rtl_um_cd")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--record":
        record(os.path.abspath(sys.argv[2]))
        sys.exit(0)
    mrca_unittest.main(__name__)
