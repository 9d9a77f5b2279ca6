#!/usr/bin/env python3
"""The repository explains itself: no citation of documents or trackers that
are not in it, and no reference to a document or file that does not exist.

Usage: repo_docs_test.py [MRCA_BINARY] [TEST_NAME ...]
The binary is not used (ctest passes it to every Python suite,
regress/CMakeLists.txt mrca_add_python_tests). Python standard library only.

Checked, over every file git knows (tracked, or new and not ignored) but
regress/bench/results/ (recorded outputs):
- no file cites the old external design contract (its file name in capitals)
  or an issue number; cite a docs/design.md section or a docs/*.md page;
- every docs/NAME.md that any file names exists;
- in README.md and docs/*.md, every relative Markdown link resolves, and
  every `path` in backticks that starts with a top-level folder of the
  repository names something that exists (globs and {a,b} allowed; a path
  without extension may name a file stem, e.g. `tlm/golden/update_unit`).
"""

import glob
import os
import re
import subprocess
import sys
import unittest
sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "common"))
import mrca_unittest  # noqa: E402

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
MRCA = os.environ.get("MRCA_BIN", "not used")
SKIP_PREFIXES = ("regress/bench/results/",)
TOP_FOLDERS = ("docs/", "tlm/", "rtl/", "env/", "app/", "arch/", "regress/", "explore/", "cmake/")

# Built so that this file does not match itself.
EXTERNAL_CONTRACT = re.compile(r"\b" + "DES" + r"IGN\.md\b")
ISSUE_NUMBER = re.compile(r"\b[Ii]ssues?\s*#?\s*[0-9]+")
DOC_REFERENCE = re.compile(r"\bdocs/[A-Za-z0-9_*.-]+\.md\b")
MARKDOWN_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
BACKTICKED = re.compile(r"`([^`\s]+)`")


def repository_files():
    """Paths relative to ROOT: git's tracked and new files, else a walk."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, check=True).stdout.decode()
        paths = [p for p in out.split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        paths = []
        for d, dirs, files in os.walk(ROOT):
            dirs[:] = [x for x in dirs if not x.startswith((".", "build", "out"))]
            paths += [os.path.relpath(os.path.join(d, f), ROOT) for f in files]
    return sorted(p for p in paths
                  if not p.startswith(SKIP_PREFIXES) and os.path.isfile(os.path.join(ROOT, p)))


def text_lines(path):
    try:
        with open(os.path.join(ROOT, path), encoding="utf-8") as f:
            return f.read().split("\n")
    except (UnicodeDecodeError, OSError):
        return []  # binary or unreadable: nothing to cite


def markdown_files():
    return ["README.md"] + sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))


def expand_braces(pattern):
    m = re.search(r"\{([^{}]*)\}", pattern)
    if not m:
        return [pattern]
    out = []
    for alt in m.group(1).split(","):
        out += expand_braces(pattern[:m.start()] + alt + pattern[m.end():])
    return out


def path_exists(path):
    path = path.rstrip(".,:;")
    for p in expand_braces(path):
        full = os.path.join(ROOT, p)
        if any(c in p for c in "*?["):
            if not glob.glob(full):
                return False
        elif not (os.path.exists(full) or glob.glob(glob.escape(full) + ".*") or glob.glob(glob.escape(full) + "_*")):
            return False
    return True


def grep(files, pattern):
    hits = []
    for path in files:
        for n, line in enumerate(text_lines(path), 1):
            for m in pattern.finditer(line):
                hits.append((path, n, m.group(0)))
    return hits


def check(test, hits, what):
    if hits:
        test.fail("%d %s:\n  " % (len(hits), what) + "\n  ".join("%s:%d: %s" % h for h in hits))


class RepositoryDocs(unittest.TestCase):
    def setUp(self):
        self.files = [p for p in repository_files() if p != "regress/unit/repo_docs_test.py"]

    def test_no_external_design_contract_citations(self):
        hits = grep(self.files, EXTERNAL_CONTRACT)
        check(self, hits, "citations of the external design contract "
              "(cite docs/design.md by section heading)")

    def test_no_issue_number_citations(self):
        hits = grep(self.files, ISSUE_NUMBER)
        check(self, hits, "issue-number citations (cite docs/design.md or a docs/*.md page)")

    def test_named_docs_exist(self):
        hits = [h for h in grep(self.files, DOC_REFERENCE) if not path_exists(h[2])]
        check(self, hits, "references to docs/*.md pages that do not exist")

    def test_markdown_links_resolve(self):
        bad = []
        for path in markdown_files():
            for n, line in enumerate(text_lines(path), 1):
                for m in MARKDOWN_LINK.finditer(line):
                    target = m.group(1).split("#", 1)[0]
                    if not target or re.match(r"^[a-z][a-z0-9+.-]*:", target):
                        continue  # an anchor on the same page, or a URL
                    full = os.path.normpath(os.path.join(ROOT, os.path.dirname(path), target))
                    if not os.path.exists(full):
                        bad.append((path, n, m.group(0)))
        check(self, bad, "relative links to missing files")

    def test_backticked_paths_in_docs_exist(self):
        bad = []
        for path in markdown_files():
            for n, line in enumerate(text_lines(path), 1):
                for m in BACKTICKED.finditer(line):
                    p = m.group(1)
                    if p.startswith(TOP_FOLDERS) and "<" not in p and not path_exists(p):
                        bad.append((path, n, p))
        check(self, bad, "paths in README.md / docs/*.md that do not exist")


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("test_"):
        del sys.argv[1]  # the mrca binary ctest passes; this suite needs none, built or not
    mrca_unittest.main(__name__)
