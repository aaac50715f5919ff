#!/usr/bin/python3
"""tools/evaluate.py's rules (docs/benchmark.md, "Your controller on the test suite"): a trial
writes its report, page and runs into --out and nothing else (git status and the runs folder
unchanged); an existing --out is refused without --force or --resume, a folder not wmr's even
with them; bad controllers, fields and gains files are clear errors, exit 2, before any work.
The tuned end-to-end trials (C++ and Python) are docs/benchmark.md's commands, which
tests/readme_commands_test.py runs.

    /usr/bin/python3 tests/evaluate_test.py      (WMR_CLI: the wmr binary, default build/wmr)
"""
import glob
import os
import shutil
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CLI = os.environ.get("WMR_CLI", os.path.join(ROOT, "build", "wmr"))
PY_LAW = os.path.join(ROOT, "examples", "python", "my_controller.py")


def evaluate(*args):
    return subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "evaluate.py"), *args, "--wmr", CLI],
                          capture_output=True, text=True, cwd=ROOT)


def snapshot():
    """git status and every file under results/ with its size and time: what a run may not change."""
    st = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], capture_output=True, text=True,
                        cwd=ROOT)
    files = {}
    for d, _, fs in os.walk(os.path.join(ROOT, "results")):
        for f in fs:
            p = os.path.join(d, f)
            s = os.lstat(p)
            files[p] = (s.st_size, s.st_mtime_ns)
    return st.stdout if st.returncode == 0 else None, files


class Evaluate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wmr-eval-")
        cls.gains = os.path.join(cls.tmp, "py-gains.yaml")
        with open(cls.gains, "w") as f:
            f.write("kp: 4.0\nkd: 4.0\nkp_theta: 30.0\nkd_theta: 10.0\nk_lateral: 3.0\n")
        cls.pid_gains = os.path.join(cls.tmp, "pid-gains.yaml")
        with open(cls.pid_gains, "w") as f:
            f.write("controllers:\n  pid: {lookahead: 0.3, kp: 1.2}\n")
        cls.bad_overlay = os.path.join(cls.tmp, "bad.yaml")
        with open(cls.bad_overlay, "w") as f:
            f.write("controllers:\n  pid: {no_such_gain: 1.0}\n")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_a_trial_writes_its_folder_and_nothing_else(self):
        before = snapshot()
        out = os.path.join(self.tmp, "listed")
        r = evaluate("pid", "--out", out, "--gains", self.pid_gains,
                     "--scenarios", "7", "--field", "kanayama", "--draws", "1", "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(snapshot(), before)
        with open(os.path.join(out, "README.md")) as f:
            text = f.read()
        self.assertIn("given (pid-gains.yaml), not tuned", text)
        self.assertIn("A trial, not the benchmark's verdict", text)
        self.assertIn("| analytic | 1 |", text)  # the sweep's table: one draw on each plant
        # 7 scenarios, 2 pairs: the exact Wilcoxon p of 7 wins of 7 is 1/64, below 0.05 / 2; of 6, 1/32 is not
        self.assertIn("a pair resolves only when one side wins at least 7 of 7", text)
        with open(os.path.join(out, "index.html")) as f:
            page = f.read()
        self.assertIn(">pid</td>", page)
        self.assertIn(">kanayama</td>", page)
        # an existing evaluation: refused, replaced with --force, continued with --resume
        again = evaluate("pid", "--out", out, "--gains", self.pid_gains,
                         "--scenarios", "2", "--field", "kanayama", "--draws", "1")
        self.assertEqual(again.returncode, 2, again.stderr)
        self.assertIn("exists", again.stderr)
        for flag in ("--force", "--resume"):
            r = evaluate("pid", "--out", out, "--gains", self.pid_gains,
                         "--scenarios", "2", "--field", "kanayama", "--draws", "1", flag)
            self.assertEqual(r.returncode, 0, f"{flag}: {r.stderr}")
            # --force set the old one aside and removed it once the new one was done: nothing left beside it
            self.assertEqual([f for f in os.listdir(self.tmp) if f.startswith(".")], [], flag)
            with open(os.path.join(out, "README.md")) as f:
                self.assertIn("the first 2 scenarios of the suite only", f.read())

    def test_a_python_class_with_given_gains(self):
        out = os.path.join(self.tmp, "python")
        r = evaluate(f"{PY_LAW}:PdFeedforward", "--out", out, "--gains", self.gains, "--scenarios", "2",
                     "--field", "kanayama", "--jobs", "2", "--draws", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "README.md")) as f:
            text = f.read()
        self.assertIn("# pd_ff: its verdict", text)
        self.assertIn("| mujoco | 1 |", text)  # its sweep (wmr.sweep): one draw on each plant
        # the suite's first scenarios, whichever protocol is in force
        self.assertEqual(len(glob.glob(os.path.join(out, "runs", "held-out-entrant", "*", "mujoco", "pd_ff"))), 2)

    def test_publish_copies_an_evaluation_and_lists_it(self):
        """--publish's copy and list, on a trial's folder marked full (a full evaluation takes an hour)."""
        import json
        import sys
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        import evaluate as E
        import leaderboard as LB
        out = os.path.join(self.tmp, "to-publish")
        r = evaluate("pid", "--out", out, "--gains", self.pid_gains, "--scenarios", "2", "--field", "kanayama",
                     "--draws", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        entrants = os.path.join(self.tmp, "results", "entrants")
        with self.assertRaises(SystemExit):  # a trial is never published
            E.publish(out, "pid", False, entrants)
        self.assertFalse(os.path.exists(os.path.join(entrants, "pid")))
        with open(os.path.join(out, E.ENTRY)) as f:
            entry = json.load(f)
        self.assertEqual(sorted(entry["standing"]), ["analytic", "mujoco"])
        self.assertEqual(entry["standing"]["mujoco"]["of"], 2)
        entry["trial"] = []
        with open(os.path.join(out, E.ENTRY), "w") as f:
            json.dump(entry, f)
        os.makedirs(os.path.join(entrants, "other"))  # someone's folder: neither listed nor touched
        target = E.publish(out, "pid", False, entrants)
        self.assertEqual(os.stat(target).st_mode & 0o777, os.stat(entrants).st_mode & 0o777)  # not a 0700 staging mode
        for item in ("README.md", "index.html", "gains.yaml", E.ENTRY, "figures/scorecard.png"):
            self.assertTrue(os.path.isfile(os.path.join(target, item)), item)
        self.assertFalse(os.path.exists(os.path.join(target, "runs")))  # the runs stay in the evaluation
        with open(os.path.join(entrants, "README.md")) as f:
            listed = f.read()
        self.assertIn("[pid](pid/README.md)", listed)
        self.assertIn("analytic: rank ", listed)
        # the page's section links each entrant's page, from the page's folder
        html = "\n".join(LB.entrants_html(entrants, os.path.dirname(entrants)))
        self.assertIn('href="entrants/pid/index.html"', html)
        # published already: refused before any work without --force, replaced with it
        args = type("A", (), {"scale": 1.0, "gains": self.pid_gains, "field": None, "scenarios": None,
                              "draws": None, "robot": None, "force": False, "out": out})()
        with self.assertRaises(SystemExit):
            E.check_publish(args, "pid", entrants)
        with self.assertRaises(SystemExit):  # at publish time too: the evaluation took its time
            E.publish(out, "pid", False, entrants)
        args.force = True
        E.check_publish(args, "pid", entrants)
        E.publish(out, "pid", True, entrants)
        self.assertEqual(sorted(f for f in os.listdir(entrants)), ["README.md", "other", "pid"])  # no staging left
        self.assertNotIn("other", LB.entrants_markdown(entrants))
        # a folder of that name that is not an entrant is never replaced, even with --force
        with self.assertRaises(SystemExit):
            E.check_publish(args, "other", entrants)
        # a list there that this tool did not write, or a file in place of the folder: never touched
        foreign = os.path.join(self.tmp, "foreign")
        os.makedirs(foreign)
        with open(os.path.join(foreign, "README.md"), "w") as f:
            f.write("my notes\n")
        with self.assertRaises(SystemExit):
            E.check_publish(args, "pid", foreign)
        with open(os.path.join(self.tmp, "a-file"), "w") as f:
            f.write("x\n")
        with self.assertRaises(SystemExit):
            E.check_publish(args, "pid", os.path.join(self.tmp, "a-file"))
        with open(os.path.join(foreign, "README.md")) as f:
            self.assertEqual(f.read(), "my notes\n")
        # the evaluation itself inside the entrants' folder: refused (publishing would remove its runs)
        args.out = os.path.join(entrants, "pid")
        with self.assertRaises(SystemExit):
            E.check_publish(args, "pid", entrants)
        self.assertTrue(os.path.isdir(os.path.join(out, "runs")))

    def test_an_input_inside_the_folder_it_replaces_is_refused(self):
        out = os.path.join(self.tmp, "holds-input")
        r = evaluate("pid", "--out", out, "--gains", self.pid_gains, "--scenarios", "2", "--field", "kanayama",
                     "--draws", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        inside = os.path.join(out, "my-gains.yaml")
        shutil.copy(self.pid_gains, inside)
        for flag in ("--force", "--resume"):
            r = evaluate("pid", "--out", out, "--gains", inside, "--scenarios", "2", "--field", "kanayama", flag)
            self.assertEqual(r.returncode, 2, f"{flag}: {r.stderr}")
            self.assertIn("lies inside --out", r.stderr)
            self.assertTrue(os.path.exists(inside))

    def test_a_folder_not_wmrs_is_never_written(self):
        mine = os.path.join(self.tmp, "mine")
        os.makedirs(mine)
        with open(os.path.join(mine, "notes.txt"), "w") as f:
            f.write("keep me\n")
        for flag in ((), ("--force",), ("--resume",)):
            r = evaluate("pid", "--out", mine, "--gains", self.pid_gains,
                         "--scenarios", "2", "--field", "kanayama", *flag)
            self.assertEqual(r.returncode, 2, f"{flag}: {r.stderr}")
            self.assertEqual(os.listdir(mine), ["notes.txt"])

    def test_bad_input_is_a_clear_error_before_any_work(self):
        out = os.path.join(self.tmp, "never")
        cases = [(("nosuch",), "not a listed controller"),
                 ((f"{PY_LAW}:Missing",), "is not a wmr.Controller subclass"),
                 (("/nonexistent/law.py:X",), "no such file"),
                 (("pid", "--field", "kanayama,bogus"), "--field: 'bogus'"),
                 (("pid", "--gains", os.path.join(self.tmp, "absent.yaml")), "absent.yaml"),
                 (("pid", "--resume"), "nothing to resume"),
                 (("pid", "--gains", self.bad_overlay), "no_such_gain"),
                 (("pid", "--robot", self.bad_overlay), "no_such_gain"),
                 ((f"{PY_LAW}:PdFeedforward", "--gains", self.bad_overlay), "a map of the class's tuned gains"),
                 (("pid", "--gains", os.path.join(ROOT, "configs", "tuning", "benchmark.yaml")), "other keys (guidance)"),
                 (("pid", "--scale", "0"), "--scale"),
                 (("pid", "--scenarios", "2", "--publish"), "--publish: --scenarios make a trial"),
                 (("pid", "--robot", self.pid_gains, "--publish"), "--publish: --robot make a trial")]
        for args, words in cases:
            r = evaluate(*args, "--out", out)
            self.assertEqual(r.returncode, 2, f"{args}: {r.stderr}")
            self.assertIn(words, r.stderr, args)
            self.assertNotIn("Traceback", r.stderr, args)
            self.assertFalse(os.path.exists(out), args)


if __name__ == "__main__":
    unittest.main()
