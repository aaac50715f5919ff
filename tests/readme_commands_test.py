#!/usr/bin/python3
"""Every command block of README.md and of the pages under docs/ runs as written, in order, from
a fresh copy of the repository.

    /usr/bin/python3 tests/readme_commands_test.py BUILD_DIR     exit 1 on any failure

The copy holds the files git tracks (what a clone holds, with the working tree's edits); its
`build` is a link to BUILD_DIR. Pages run in the order of README.md's table of pages (README.md
first), blocks in the order of their page; each block runs in bash (`-euo pipefail`) in the
copy, a ```python block in /usr/bin/python3 with PYTHONPATH=build/python, under xvfb-run when it
opens the viewer. Three changes keep the runs short and private:

- `wmr run` and `wmr compare` get `--set time.duration=2` right after the verb (a later
  `--set time.duration` of the command wins);
- `wmr sweep` without `--draws` gets `--draws 2`;
- `/tmp/` is the test's scratch folder.

A block in which some runs fail on purpose or as the benchmark's result (a divergence, a robot
that loses the floor) says so on the line before it:
`<!-- exit 1 is a result here (tests/readme_commands_test.py): REASON -->`. In such a block, and
only there, each `wmr run`, `compare` and `sweep` (called directly or through `time`, `$(...)`)
may exit 1, docs/cli.md's code for failed runs written all the same, when its error output names
a failed run (`stopped at t =`, `runs failed`); every other non-zero exit fails the block.

A block that cannot run here says so in its page, on the line before it:
`<!-- not run by tests/readme_commands_test.py: REASON -->`. When REASON names the test that
runs it instead (`tests/slurm_test.sh` reads the Slurm recipe from docs/sweeps.md), that test
must exist.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MARK = re.compile(r"<!-- not run by tests/readme_commands_test\.py: (.*?) -->")
RESULT_MARK = re.compile(r"<!-- exit 1 is a result here \(tests/readme_commands_test\.py\): (.*?) -->")
DURATION, DRAWS = "time.duration=2", "2"
# bash, in a block marked RESULT_MARK: a wmr run/compare/sweep whose only fault is a failed run
# (exit 1, named in its errors) passes
RESULT_OK = r"""result_ok() {
  local err rc=0; err="$(mktemp)"
  "$@" 2> "$err" || rc=$?
  cat "$err" >&2
  if [ "$rc" -eq 1 ] && grep -Eq 'stopped at t =|runs? failed' "$err"; then rc=0; fi
  rm -f "$err"; return "$rc"
}
"""
TIMEOUT = 1800  # a hung command fails the test instead of stopping the suite


def blocks(path):
    """[(line, 'sh' or 'python', text, reason to skip or None, failed runs are results)] of a
    Markdown page: 4-space indented blocks after a blank line (shell) and fenced blocks (their
    language)."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        prev = next((lines[k] for k in range(i - 1, -1, -1) if lines[k].strip()), "")
        mark, result = MARK.search(prev), bool(RESULT_MARK.search(prev))
        if line.startswith("```"):
            lang, j = line[3:].strip() or "sh", i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            if lang in ("sh", "bash", "shell", "python"):
                out.append((i + 1, "python" if lang == "python" else "sh", "\n".join(lines[i + 1:j]),
                            mark.group(1) if mark else None, result))
            i = j + 1
            continue
        after = i == 0 or not lines[i - 1].strip() or MARK.search(lines[i - 1]) or RESULT_MARK.search(lines[i - 1])
        if line.startswith("    ") and after and not re.match(r"\s*([-*]|\d+\.) ", prev):
            j = i
            while j < len(lines) and lines[j].startswith("    "):
                j += 1
            out.append((i + 1, "sh", "\n".join(l[4:] for l in lines[i:j]), mark.group(1) if mark else None, result))
            i = j
            continue
        i += 1
    return out


def pages():
    """README.md, then the pages its table links in that order, then any other page under docs/."""
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    linked = [p for p in re.findall(r"^\| \[([^\]]+\.md)\]", readme, re.M)]
    rest = sorted(os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    order = ["README.md"]
    for p in linked + rest:
        if p not in order and os.path.exists(os.path.join(ROOT, p)):
            order.append(p)
    return order


def shortened(text, scratch, result=False):
    """The block with the test's three changes (the module docstring); with `result`, each
    run, compare and sweep goes through result_ok."""
    ok = "result_ok " if result else ""

    def verb(m):
        v = m.group(2)
        if v in ("run", "compare"):
            return f"{ok}{m.group(1)} {v} --set {DURATION}"
        if v == "sweep" and "--draws" not in m.string[m.end():].split("\n", 1)[0]:
            return f"{ok}{m.group(1)} {v} --draws {DRAWS}"
        return f"{ok}{m.group(0)}"
    text = re.sub(r"(?<![\w/.])((?:\./)?build/wmr) (run|compare|sweep)\b", verb, text)
    return text.replace("/tmp/", scratch + "/")


def fresh_copy(dest, build):
    """The files git tracks, as a clone holds them (the working tree's version), and build/."""
    files = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True, capture_output=True).stdout
    for f in files.decode().split("\0"):
        src = os.path.join(ROOT, f)
        if f and os.path.lexists(src) and not os.path.isdir(src):
            os.makedirs(os.path.dirname(os.path.join(dest, f)), exist_ok=True)
            shutil.copy2(src, os.path.join(dest, f), follow_symlinks=False)
    os.symlink(os.path.abspath(build), os.path.join(dest, "build"))


def run_block(lang, text, repo, scratch):
    env = dict(os.environ, PYTHONPATH=os.path.join(repo, "build", "python"), TMPDIR=scratch)
    if lang == "python":
        path = os.path.join(scratch, "block.py")
        with open(path, "w") as f:
            f.write(text + "\n")
        cmd = ["/usr/bin/python3", path]
    else:
        cmd = ["bash", "-euo", "pipefail", "-c", RESULT_OK + text]
    if "wmr view" in text:
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x800x24"] + cmd
    return subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True, timeout=TIMEOUT)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build")
    fail = ran = skipped = 0
    with tempfile.TemporaryDirectory() as tmp:
        repo, scratch = os.path.join(tmp, "repo"), os.path.join(tmp, "scratch")
        os.makedirs(scratch)
        fresh_copy(repo, build)
        for page in pages():
            for line, lang, text, skip, result in blocks(os.path.join(ROOT, page)):
                where = f"{page}:{line}"
                if skip is not None:
                    named = re.findall(r"tests/[\w./-]+", skip)
                    if not skip.strip() or any(not os.path.exists(os.path.join(ROOT, t)) for t in named):
                        print(f"FAIL {where}: a skipped block needs its reason, and the test it names must exist")
                        fail += 1
                    else:
                        print(f"skip {where}: {skip}")
                        skipped += 1
                    continue
                ran += 1
                r = run_block(lang, shortened(text, scratch, result), repo, scratch)
                if r.returncode != 0:
                    fail += 1
                    print(f"FAIL {where} (exit {r.returncode}):\n{text}\n--- stdout\n{r.stdout[-3000:]}\n--- stderr\n"
                          f"{r.stderr[-3000:]}")
                else:
                    print(f"ok   {where}")
    print(f"readme_commands: {ran - fail} of {ran} blocks ran as written, {skipped} skipped with their reason, "
          f"{fail} failed")
    sys.exit(1 if fail or ran == 0 else 0)


if __name__ == "__main__":
    main()
