#!/usr/bin/env python3
"""A file's folder says what it may touch (docs/design.md "Repository
layout"); the includes must agree, or the layering has quietly rotted.

Usage: layout_test.py [MRCA_BINARY] [TEST_NAME ...]
The binary is not used (ctest passes it to every Python suite). Python
standard library only. Checked over the C++ sources under tlm/, rtl/bridge/
and env/:
- tlm/fixed, tlm/golden and tlm/config include no SystemC, TLM or Verilator
  header and nothing of the timed layers (tlm/protocol, tlm/blocks,
  tlm/system), the RTL or the world: they are the untimed model every layer
  shares;
- nothing under tlm/ includes a Verilator header or anything of rtl/ or env/;
- the per-block pin adapters (rtl/bridge/*_pins.cpp) and their interfaces
  include no SystemC (a Verilated --cc header and <systemc> must not meet);
- env/world and env/control include nothing of tlm/ or rtl/ (the robots know
  no accelerator).
"""

import os
import re
import sys
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

MRCA = os.environ.get("MRCA_BIN", "not used")
ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
SYSTEMC = re.compile(r"^(systemc|systemc\.h|tlm|tlm\.h|tlm_utils/.*|sysc/.*)$")
VERILATOR = re.compile(r"^(verilated.*|V[a-z_0-9]+\.h|mrca_rtl_variants_.*)$")


def sources(folder):
    out = []
    for d, _, files in os.walk(os.path.join(ROOT, folder)):
        out += [os.path.join(d, f) for f in files if f.endswith((".hpp", ".cpp", ".h"))]
    return sorted(out)


def includes(path):
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield n, m.group(1)


def violations(folders, bad):
    hits = []
    for folder in folders:
        for path in sources(folder):
            for n, inc in includes(path):
                if bad(inc):
                    hits.append(f"{os.path.relpath(path, ROOT)}:{n}: #include {inc}")
    return hits


class Layout(unittest.TestCase):
    def assertNone(self, hits, rule):
        self.assertEqual(hits, [], rule + ":\n  " + "\n  ".join(hits))

    def test_untimed_model_has_no_systemc_and_no_timed_layer(self):
        self.assertNone(violations(
            ["tlm/fixed", "tlm/golden", "tlm/config"],
            lambda i: bool(SYSTEMC.match(i) or VERILATOR.match(i))
            or i.startswith(("tlm/protocol/", "tlm/blocks/", "tlm/system/", "rtl/", "env/"))),
            "tlm/fixed, tlm/golden and tlm/config are the untimed model: no SystemC, no timed layer")

    def test_tlm_includes_no_verilator_rtl_or_world(self):
        self.assertNone(violations(
            ["tlm"], lambda i: bool(VERILATOR.match(i)) or i.startswith(("rtl/", "env/"))),
            "tlm/ knows neither the RTL nor the world")

    def test_pin_adapters_include_no_systemc(self):
        files = [p for p in sources("rtl/bridge")
                 if p.endswith("_pins.cpp") or os.path.basename(p) in ("axis_pins.hpp", "control_pins.hpp",
                                                                        "verilated_pins.hpp")]
        hits = [f"{os.path.relpath(p, ROOT)}:{n}: #include {i}"
                for p in files for n, i in includes(p) if SYSTEMC.match(i)]
        self.assertNone(hits, "the pin adapters hold Verilated headers: no SystemC beside them")

    def test_robots_know_no_accelerator(self):
        self.assertNone(violations(
            ["env/world", "env/control"], lambda i: i.startswith(("tlm/", "rtl/"))),
            "env/world and env/control know no accelerator")


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("test_"):
        del sys.argv[1]  # the mrca binary ctest passes; this suite needs none
    mrca_unittest.main(__name__)
