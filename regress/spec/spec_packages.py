"""Packages of `mrca spec` shared by the spec tests (regress/spec/CMakeLists.txt).

Generating a package takes about ten seconds, and most tests only read one:
package() writes each set of options once per build of mrca into a shared
directory (MRCA_SPEC_PACKAGES), under a lock so that parallel tests wait for
each other, and copies it into the test's own directory, where the test may
change it (mutated RTL, corrupted vectors).
"""
import fcntl
import hashlib
import os
import shutil
import subprocess
import tempfile

SHARED = os.environ.get("MRCA_SPEC_PACKAGES") or os.path.join(tempfile.gettempdir(), "mrca-spec-test-packages")


def package(mrca, args, dest, timeout=600):
    """Copies the package of `mrca spec --out DIR args` to dest (absent); returns (returncode, stderr).
    A cold synthesis cache makes the first package synthesise every variant: minutes."""
    st = os.stat(mrca)
    key = hashlib.sha1(repr((os.path.realpath(mrca), st.st_mtime_ns, st.st_size, list(args))).encode()).hexdigest()
    os.makedirs(SHARED, exist_ok=True)
    src = os.path.join(SHARED, key)
    with open(src + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.isfile(os.path.join(src, "manifest.json")):
            shutil.rmtree(src, ignore_errors=True)
            p = subprocess.run([mrca, "spec", "--out", src] + list(args), capture_output=True, text=True,
                               timeout=timeout)
            if p.returncode != 0:
                shutil.rmtree(src, ignore_errors=True)
                return p.returncode, p.stderr
    shutil.copytree(src, dest, symlinks=True)
    return 0, ""
