#!/usr/bin/env python3
"""scripts/update_readme on temporary copies: it rewrites exactly the marked blocks, a second run
gives the same bytes, and missing inputs are one-line errors. Usage: test_update_readme.py SCRIPT
[unittest names]."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SCRIPT = None
STAMP = 1767323040  # 2026-01-02 03:04 UTC, so the origin line's time is known exactly

README = """# Title

Text before, with a look-alike <!-- update_readme:results:begin --> inside a line.

<!-- update_readme:results:begin -->
old results table
<!-- update_readme:results:end -->

Middle text.

<!-- update_readme:claims:begin -->
old claims
<!-- update_readme:claims:end -->

Text after, no final newline."""

RESULTS = """## Main results (quick)

| Sequence | Metric | Stereo RGB |
|---|---|---:|
| **DAY-OUT** | ATE trans | 0.020 |

```
# not a heading
```
"""


class UpdateReadmeTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="update_readme_")
        self.tables = os.path.join(self.dir, "tables")
        os.makedirs(self.tables)
        self.readme = os.path.join(self.dir, "README.md")
        with open(self.readme, "w", newline="") as f:
            f.write(README)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write_table(self, name, text):
        path = os.path.join(self.tables, name)
        with open(path, "w") as f:
            f.write(text)
        os.utime(path, (STAMP, STAMP))

    def run_script(self, *extra):
        return subprocess.run([sys.executable, SCRIPT, "--tables", self.tables, "--readme", self.readme]
                              + list(extra), capture_output=True, text=True)

    def readme_text(self):
        with open(self.readme, newline="") as f:
            return f.read()

    def test_replaces_exactly_the_marked_blocks(self):
        self.write_table("results.md", RESULTS)
        done = self.run_script("--commit", "abc1234")
        self.assertEqual(done.returncode, 0, done.stderr)
        text = self.readme_text()
        head, rest = text.split("<!-- update_readme:results:begin -->\n", 1)
        self.assertEqual(head, README.split("<!-- update_readme:results:begin -->\n", 1)[0])
        results_block, rest = rest.split("\n<!-- update_readme:results:end -->", 1)
        middle, rest = rest.split("<!-- update_readme:claims:begin -->\n", 1)
        claims_block, tail = rest.split("\n<!-- update_readme:claims:end -->", 1)
        self.assertEqual(middle, "\n\nMiddle text.\n\n")
        self.assertEqual(tail, "\n\nText after, no final newline.")
        self.assertNotIn("old results", results_block)
        self.assertIn("written 2026-01-02 03:04 UTC at commit `abc1234`", results_block)
        self.assertIn("### Main results (quick)", results_block)
        self.assertIn("| **DAY-OUT** | ATE trans | 0.020 |", results_block)
        self.assertIn("\n# not a heading\n", results_block)  # code blocks keep their lines
        self.assertIn("Not yet produced", claims_block)
        self.assertNotIn("old claims", claims_block)

    def test_second_run_gives_the_same_bytes(self):
        self.write_table("results.md", RESULTS)
        self.write_table("claims_summary.md", "## Claims\n\n| claim | verdict |\n|---|---|\n| C1 | supported |\n")
        first = self.run_script("--commit", "abc1234")
        self.assertEqual(first.returncode, 0, first.stderr)
        once = self.readme_text()
        second = self.run_script("--commit", "abc1234")
        self.assertEqual(second.returncode, 0, second.stderr)
        self.assertEqual(self.readme_text(), once)
        self.assertIn("already up to date", second.stdout)
        self.assertIn("| C1 | supported |", once)
        self.assertIn("### Claims", once)
        self.assertNotIn("Not yet produced", once)

    def test_commit_file_names_the_commit(self):
        self.write_table("results.md", RESULTS)
        self.write_table("commit.txt", "0123456789abcdef\n")
        done = self.run_script()
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("at commit `0123456789`.", self.readme_text())

    def test_missing_results_is_a_one_line_error(self):
        done = self.run_script("--commit", "abc1234")
        self.assertEqual(done.returncode, 1)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
        self.assertIn("results.md: not found", done.stderr)
        self.assertEqual(self.readme_text(), README)

    def test_missing_marker_is_a_one_line_error(self):
        self.write_table("results.md", RESULTS)
        with open(self.readme, "w") as f:
            f.write(README.replace("<!-- update_readme:claims:end -->\n", ""))
        before = self.readme_text()
        done = self.run_script("--commit", "abc1234")
        self.assertEqual(done.returncode, 1)
        self.assertEqual(len(done.stderr.strip().splitlines()), 1, done.stderr)
        self.assertIn("README.md: needs exactly one '<!-- update_readme:claims:begin -->'", done.stderr)
        self.assertEqual(self.readme_text(), before)


if __name__ == "__main__":
    SCRIPT = sys.argv.pop(1)
    unittest.main()
