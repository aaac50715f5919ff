#!/usr/bin/python3
"""The generated test suite (configs/suites/generated/) is what its pre-registered settings give,
byte for byte; it is held out (no scenario shared with the tuning suite); every scenario loads
under the benchmark's overlays on both plants; the generator refuses bad settings and existing
outputs as the CLI does.
    /usr/bin/python3 tests/generate_suite_test.py BUILD_DIR
"""
import glob
import os
import re
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BUILD = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build")
sys.path.insert(0, os.path.join(BUILD, "python"))
import wmr  # noqa: E402

GEN = os.path.join(ROOT, "tools", "generate_suite.py")
SETTINGS = os.path.join(ROOT, "configs", "suites", "generator.yaml")
COMMITTED = os.path.join(ROOT, "configs", "suites", "generated")
TUNING = sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "tuning", "*.yaml")))


def generate(*args):
    return subprocess.run(["/usr/bin/python3", GEN, "--wmr", os.path.join(BUILD, "wmr"), *args],
                          capture_output=True, text=True, env={**os.environ, "WMR_PYTHON": os.path.join(BUILD, "python")})


def read(path):
    with open(path) as f:
        return f.read()


class GeneratedSuite(unittest.TestCase):
    def test_the_committed_suite_is_what_the_settings_give(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "suite")
            r = generate("--settings", SETTINGS, "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            made = sorted(f for f in os.listdir(out) if not f.startswith("."))
            self.assertEqual(made, sorted(f for f in os.listdir(COMMITTED) if not f.startswith(".")))
            for f in made:
                self.assertEqual(read(os.path.join(out, f)), read(os.path.join(COMMITTED, f)), f)

    def test_held_out_large_and_loadable(self):
        files = sorted(glob.glob(os.path.join(COMMITTED, "*.yaml")))
        self.assertGreaterEqual(len(files), 48)
        tuning = [wmr.load_scenario(f) for f in TUNING]
        names, refs = {s["name"] for s in tuning}, [s["reference"] for s in tuning]
        seen = set()
        overlays = [os.path.join(ROOT, "configs", "tuning", "benchmark.yaml"),
                    os.path.join(ROOT, "configs", "conditions", "realistic.yaml")]
        for f in files:
            for plant in ("analytic", "mujoco"):
                s = wmr.load_scenario(f, overlays=overlays, sets={"plant.type": plant})
            self.assertNotIn(s["name"], names | seen, f)
            self.assertNotIn(s["reference"], refs, f)
            seen.add(s["name"])
            # every onset after the settling allowance, so the primary index sees each
            self.assertTrue(all(w["start"] >= 5.0 for w in s["disturbances"]), f)
        families = {s.split("-")[2] for s in seen}
        self.assertTrue({"lemniscate", "lane"} <= families, families)  # families the tuning suite has not

    def test_unchanged_since_the_commit_that_froze_it(self):
        # pre-registration: the settings and the suite are as frozen before the retune (tools/tune.py
        # names the commit, configs/TUNING.md prints it)
        frozen = re.search(r'^SUITE_FROZEN_AT = "([0-9a-f]+)"', read(os.path.join(ROOT, "tools", "tune.py")), re.M).group(1)
        have = subprocess.run(["git", "-C", ROOT, "cat-file", "-e", frozen + "^{commit}"], capture_output=True)
        if have.returncode != 0:
            self.skipTest(f"no git history with {frozen} here (an export, or a shallow clone)")
        r = subprocess.run(["git", "-C", ROOT, "diff", "--stat", frozen, "--", "configs/suites/generator.yaml",
                            "configs/suites/generated"], capture_output=True, text=True)
        self.assertEqual((r.returncode, r.stdout), (0, ""), "the frozen suite changed since " + frozen)

    def test_bad_settings_and_existing_outputs_are_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.yaml")
            with open(bad, "w") as f:
                f.write(read(SETTINGS).replace("families: {line: 10,", "families: {spiral: 2, line: 10,"))
            r = generate("--settings", bad, "--out", os.path.join(tmp, "s"))
            self.assertEqual(r.returncode, 2)
            self.assertIn("bad.yaml: key families: unknown spiral", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "s")))
            mine = os.path.join(tmp, "mine")
            os.mkdir(mine)
            with open(os.path.join(mine, "notes.txt"), "w") as f:
                f.write("mine\n")
            for extra in ([], ["--force"]):  # a folder that is not a generated suite is never written into
                r = generate("--out", mine, *extra)
                self.assertEqual(r.returncode, 2, r.stdout)
                self.assertEqual(os.listdir(mine), ["notes.txt"])


if __name__ == "__main__":
    unittest.main()
