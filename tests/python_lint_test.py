#!/usr/bin/python3
"""The Python files (the module's parts in python/*.py, run into `wmr` at import; the tools and the
tests in tools/*.py and tests/*.py) compile and, where
pyflakes is installed (python3-pyflakes; not a dependency), pass it: no unused imports, no undefined
names. Without pyflakes only the compilation is checked, and the test says so.

    /usr/bin/python3 tests/python_lint_test.py
"""
import glob
import importlib.util
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    files = sorted(f for d in ("python", "tools", "tests") for f in glob.glob(os.path.join(ROOT, d, "*.py")))
    if not files:
        print("python_lint: no python/*.py files", file=sys.stderr)
        return 1
    for f in files:
        compile(open(f, encoding="utf-8").read(), f, "exec")  # a SyntaxError fails the test
    if importlib.util.find_spec("pyflakes") is None:
        print("python_lint: %d files compile; pyflakes is not installed, not run" % len(files))
        return 0
    p = subprocess.run([sys.executable, "-m", "pyflakes"] + files, capture_output=True, text=True)
    sys.stdout.write(p.stdout + p.stderr)
    print("python_lint: %d files, pyflakes %s" % (len(files), "clean" if p.returncode == 0 else "found problems"))
    return p.returncode


if __name__ == "__main__":
    sys.exit(main())
