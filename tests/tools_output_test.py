#!/usr/bin/python3
"""The Python tools keep the CLI's output contract (tools/tool_output.py): an existing output is
refused without --force (exit 2, untouched), --force writes only into a regular file or a folder
of figures a tool marked, and the report counts only the runs that happened.
    /usr/bin/python3 tests/tools_output_test.py BUILD_DIR    last line "N passed, M failed"
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BUILD = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build")
WMR = os.path.join(BUILD, "wmr")
PY = "/usr/bin/python3"
TOOLS = os.path.join(ROOT, "tools")
MINE = "a user's own file\n"


def tool(name, *args):
    # a FIFO must never hold a tool: the bound is a hang guard, not a speed bound
    return subprocess.run([PY, os.path.join(TOOLS, name), *args, "--wmr", WMR], capture_output=True, text=True,
                          timeout=600, cwd=tempfile.gettempdir(), env={**os.environ, "WMR_PYTHON": ""})


def mine(path):
    with open(path, "w") as f:
        f.write(MINE)
    return path


def read(path):
    with open(path) as f:
        return f.read()


class Tools(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wmr-tools-")
        cls.cmp = os.path.join(cls.tmp, "cmp")
        # short analytic runs past the primary index's start (5 s)
        res = subprocess.run([WMR, "compare", os.path.join(ROOT, "configs/paper/line.yaml"),
                              os.path.join(ROOT, "configs/paper/sine.yaml"), "--plants", "analytic",
                              "--controllers", "kanayama,ahftsmc", "--set", "time.duration=6", "--quiet",
                              "--out", cls.cmp], capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
        cls.suite = os.path.join(cls.tmp, "suite")
        suite = sorted(os.path.join(ROOT, "configs/suites/test", f) for f in os.listdir(os.path.join(ROOT, "configs/suites/test"))
                       if f.endswith(".yaml"))
        res = subprocess.run([WMR, "compare", *suite, "--plants", "analytic", "--controllers", "kanayama,ahftsmc",
                              "--set", "time.duration=6", "--quiet", "--out", cls.suite], capture_output=True, text=True)
        assert res.returncode in (0, 1), res.stderr  # a failed run is a result

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def refused(self, res, *words):
        self.assertEqual(res.returncode, 2, res.stdout + res.stderr)
        self.assertNotIn("Traceback", res.stderr)
        for w in words:
            self.assertIn(w, res.stderr)

    def test_tune_keeps_a_users_file(self):
        thesis = mine(os.path.join(self.tmp, "thesis.txt"))
        self.refused(tool("tune.py", "--controllers", "kanayama", "--out", thesis), "exists (use --force")
        self.assertEqual(read(thesis), MINE)

    def test_report_keeps_a_users_file_and_readme(self):
        out = mine(os.path.join(self.tmp, "report.md"))
        self.refused(tool("report.py", self.cmp, "--out", out), "exists (use --force")
        self.assertEqual(read(out), MINE)
        readme = mine(os.path.join(self.tmp, "README.md"))
        new = os.path.join(self.tmp, "r1", "report.md")
        self.refused(tool("report.py", self.cmp, "--out", new, "--readme", readme, "--force"), "verdict")
        self.assertEqual(read(readme), MINE)
        self.assertFalse(os.path.exists(os.path.dirname(new)), "nothing written before the refusal")

    def test_plots_keep_a_users_folder(self):
        d = os.path.join(self.tmp, "userfigs")
        os.makedirs(d)
        f = mine(os.path.join(d, "paper-line-trajectory.png"))
        for force in ([], ["--force"]):
            self.refused(tool("plots.py", self.cmp, "--out", d, *force))
            self.assertEqual(read(f), MINE)
        self.refused(tool("plots.py", self.cmp, "--out", self.cmp, "--force"), "wmr compare output")

    def test_plots_force_writes_only_its_own_files(self):
        d = os.path.join(self.tmp, "figs")
        res = tool("plots.py", self.cmp, "--out", d)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertTrue(os.path.exists(os.path.join(d, "paper-line-trajectory.png")))
        self.refused(tool("plots.py", self.cmp, "--out", d), "exists (use --force")
        extra = mine(os.path.join(d, "notes.png"))
        res = tool("plots.py", self.cmp, "--out", d, "--force")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(read(extra), MINE)
        self.assertEqual([n for n in os.listdir(d) if ".tmp" in n or n.startswith(".paper")], [])

    def test_sweep_plots_keeps_a_users_file(self):
        out = mine(os.path.join(self.tmp, "box.png"))
        self.refused(tool("sweep_plots.py", self.tmp, "--out", out), "exists (use --force")
        self.assertEqual(read(out), MINE)

    def test_report_counts_only_what_happened(self):
        copy = os.path.join(self.tmp, "copy")
        shutil.copytree(self.suite, copy)
        gone = sorted(n for n in os.listdir(self.suite) if n.startswith("test-"))[:2]
        for sc in gone:
            shutil.rmtree(os.path.join(copy, sc, "analytic", "kanayama"))
        out = os.path.join(self.tmp, "r2", "README.md")
        self.refused(tool("report.py", self.cmp, "--suite", copy, "--out", out),
                     "2 listed run(s) missing", f"{gone[0]}/analytic/kanayama")
        self.assertFalse(os.path.exists(out))
        res = tool("report.py", self.cmp, "--suite", copy, "--out", out, "--partial")
        self.assertEqual(res.returncode, 0, res.stderr)
        text = read(out)
        self.assertIn("**A partial report**: 2 run(s)", text)
        self.assertIn(f"analytic {gone[0]} (no kanayama)", text)

    def test_malformed_inputs_are_messages_not_tracebacks(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        self.refused(tool("report.py", empty, "--out", os.path.join(self.tmp, "r5.md")), "not a `wmr compare` directory")
        run = os.path.join(self.cmp, "paper-line", "analytic", "kanayama")  # a run directory, not a compare
        self.refused(tool("report.py", run, "--out", os.path.join(self.tmp, "r6.md")), "not a `wmr compare` directory")
        cut = os.path.join(self.tmp, "cut")
        shutil.copytree(self.cmp, cut)
        ts = os.path.join(cut, "paper-line", "analytic", "kanayama", "timeseries.csv")
        with open(ts) as f:
            text = f.read()
        with open(ts, "w") as f:
            f.write(text[:len(text) // 2])  # a truncated copy: a row cut in two
        self.refused(tool("plots.py", cut, "--out", os.path.join(self.tmp, "cutfigs")), "timeseries.csv:")
        with open(os.path.join(cut, "paper-line", "analytic", "kanayama", "metrics.json"), "w") as f:
            f.write('{"complete": tr')
        self.refused(tool("report.py", cut, "--out", os.path.join(self.tmp, "r7.md")), "metrics.json unreadable")
        torn = os.path.join(self.tmp, "torn-sweep")
        os.makedirs(torn)
        with open(os.path.join(torn, "results.jsonl"), "w") as f:
            f.write('{"controller": "kanayama"}\n{"contr')
        self.refused(tool("sweep_plots.py", torn), "results.jsonl:2")

    def test_fifos_never_hold_a_tool(self):
        fifo = os.path.join(self.tmp, "fifo")
        os.mkfifo(fifo)
        self.refused(tool("report.py", self.cmp, "--out", os.path.join(self.tmp, "r3.md"), "--readme", fifo,
                          "--force"), "not a regular file")
        d = os.path.join(self.tmp, "fifo-cmp")
        shutil.copytree(self.cmp, d)
        os.remove(os.path.join(d, "table.csv"))
        os.mkfifo(os.path.join(d, "table.csv"))
        self.refused(tool("report.py", d, "--out", os.path.join(self.tmp, "r4.md")), "not a regular file")
        s = os.path.join(self.tmp, "fifo-sweep")
        os.makedirs(s)
        os.mkfifo(os.path.join(s, "results.jsonl"))
        self.refused(tool("sweep_plots.py", s), "not a regular file")


if __name__ == "__main__":
    r = unittest.main(exit=False, verbosity=1).result
    failed = len(r.failures) + len(r.errors)
    print(f"{r.testsRun - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
