"""The runner of the Python suites that drive the `mrca` binary.

    SUITE.py MRCA_BINARY [TEST_NAME ...]     (or MRCA_BIN=... SUITE.py [TEST_NAME ...])

Sets the suite module's MRCA to the binary and runs the named test methods
(all when none is named). Names must match exactly, so that a renamed test
cannot pass by matching nothing. ctest runs one method per test
(mrca_add_python_tests in regress/CMakeLists.txt).
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest


def write_temp(text, suffix=".json"):
    """A temporary file holding text (the caller removes it, or the OS does)."""
    fd, path = tempfile.mkstemp(suffix=suffix)
    with os.fdopen(fd, "w") as f:
        f.write(text)
    return path


class SceneCase(unittest.TestCase):
    """A test case with its own temporary directory, cleaned up after it, and
    scenes generated there by `mrca scenario` (the suite module's MRCA)."""
    tmp_prefix = "mrca-test-"

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix=self.tmp_prefix)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def scene(self, kind, *options):
        path = os.path.join(self.tmp, "%s%s.json" % (kind, "".join(options).replace("-", "_")))
        binary = sys.modules[type(self).__module__].MRCA
        p = subprocess.run([binary, "scenario", kind] + list(options) + ["-o", path], capture_output=True, text=True,
                           timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        return path


def main(module_name):
    module = sys.modules[module_name]
    args = sys.argv[1:]
    if args and os.path.isfile(args[0]):
        module.MRCA = os.path.abspath(args.pop(0))
    if not getattr(module, "MRCA", ""):
        sys.exit("usage: %s MRCA_BINARY [TEST_NAME ...] (or set MRCA_BIN)" % os.path.basename(sys.argv[0]))
    tests = [t for s in unittest.defaultTestLoader.loadTestsFromModule(module) for t in s]
    if args:
        chosen = [t for t in tests if t._testMethodName in args]
        unknown = set(args) - {t._testMethodName for t in chosen}
        if unknown:
            sys.exit("unknown test(s): " + ", ".join(sorted(unknown)))
        tests = chosen
    result = unittest.TextTestRunner(verbosity=2).run(unittest.TestSuite(tests))
    sys.exit(0 if result.wasSuccessful() else 1)
