#!/usr/bin/python3
"""MuJoCo stays in its room (docs/layout.md): no C++ file under src/ outside src/mujoco/, nor under
python/, includes a MuJoCo header (<mujoco/...>, mujoco.h, mjmodel.h, mjdata.h, ...), reaches one
through the headers it includes (a header of src/mujoco/ included from outside declares MuJoCo's
types forward), calls mj_*, mjv_*, mjr_*, mju_* or names a MuJoCo type or constant (mjModel,
mjData, mjtNum, mjOBJ_BODY, ...). Comments and string literals are not code. tests/ and bench/
test the room and may include MuJoCo.

    /usr/bin/python3 tests/mujoco_room_test.py [ROOT]    (default: this file's repository)
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOM = os.path.join("src", "mujoco")
OUTSIDE = ("src", "python")
INCLUDE_DIRS = ("src/core", "src/core/controllers", "src/mujoco", "src/app", "python")
SOURCE = (".cc", ".h", ".cpp", ".hpp")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
# MuJoCo's headers: mujoco/..., mujoco.h and its mj*.h (mjmodel.h; not wmr's mj_memory.h)
MUJOCO_HEADER = re.compile(r"^(mujoco/.*|mujoco\.h|mj[a-z]*\.h)$")
USE = re.compile(r"\b(mj[a-z]*_[A-Za-z]\w*\s*\(|mjcb_\w+|mj[a-z]{0,2}[A-Z]\w*)")
COMMENT_OR_STRING = re.compile(r'(//[^\n]*|/\*.*?\*/)|R"([^(\s]*)\(.*?\)\2"|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'', re.S)


def code_of(text, strings=True):
    """The text without comments and (strings) string or character literals, line breaks kept."""
    def blank(m):
        return "\n" * m.group(0).count("\n") if m.group(1) or strings else m.group(0)
    return COMMENT_OR_STRING.sub(blank, text)


def resolve(name, including):
    """The file a quoted #include names, as the build's include path finds it (None: a system one)."""
    for d in (os.path.dirname(including),) + tuple(os.path.join(ROOT, d) for d in INCLUDE_DIRS):
        p = os.path.normpath(os.path.join(d, name))
        if os.path.isfile(p):
            return p
    return None


def problems_of(path, text, seen=None):
    """What is wrong with one file outside the room: its own includes and uses, and every MuJoCo
    header reached through the project's headers it includes."""
    rel = os.path.relpath(path, ROOT)
    out = []
    code, includes = code_of(text), code_of(text, strings=False)
    for m in INCLUDE.finditer(includes):
        if MUJOCO_HEADER.match(m.group(2)):
            out.append(f"{rel}: includes <{m.group(2)}>")
    for m in USE.finditer(code):
        line = code.count("\n", 0, m.start()) + 1
        out.append(f"{rel}:{line}: uses MuJoCo: {m.group(1).rstrip('( ')}")
    out += [f"{rel}: includes {chain}" for chain in reached(path, includes, seen if seen is not None else set())]
    return out


def reached(path, code, seen):
    """'a.h -> b.h -> <mujoco/mujoco.h>' for each MuJoCo header the quoted includes of `code` reach."""
    chains = []
    for m in INCLUDE.finditer(code):
        target = resolve(m.group(2), path) if m.group(1) == '"' else None
        if not target or target in seen:
            continue
        seen.add(target)
        sub = code_of(open(target, encoding="utf-8").read(), strings=False)
        name = os.path.relpath(target, ROOT)
        for inner in INCLUDE.finditer(sub):
            if MUJOCO_HEADER.match(inner.group(2)):
                chains.append(f"{name} -> <{inner.group(2)}>")
        chains += [f"{name} -> {c}" for c in reached(target, sub, seen)]
    return chains


def outside_files():
    for top in OUTSIDE:
        for d, _, files in os.walk(os.path.join(ROOT, top)):
            if os.path.relpath(d, ROOT).startswith(ROOM):
                continue
            for f in sorted(files):
                if f.endswith(SOURCE):
                    yield os.path.join(d, f)


def self_check():
    """The checker finds what it must and nothing in comments or strings."""
    bad = '#include <mujoco/mujoco.h>\n#include "mjmodel.h"\nvoid f(mjModel* m, mjData* d) { mj_step(m, d); }\n'
    found = problems_of(os.path.join(ROOT, "src", "app", "planted.cc"), bad)
    assert len([p for p in found if "includes" in p]) == 2, found
    assert {p.rsplit(": ", 1)[1] for p in found if "uses" in p} == {"mjModel", "mjData", "mj_step"}, found
    fine = '// calls mj_step(m, d) on an mjModel\nconst char* k = "bare mj_step(";\n#include "mj_memory.h"\n'
    assert problems_of(os.path.join(ROOT, "src", "app", "planted.cc"), fine) == [], "false positive"


def main():
    self_check()
    problems = []
    files = list(outside_files())
    for path in files:
        problems += problems_of(path, open(path, encoding="utf-8").read())
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} uses of MuJoCo outside src/mujoco/ (docs/layout.md): move them behind the "
              "room's interfaces (mujoco_plant.h, scene.h, bare_step.h, ...)", file=sys.stderr)
        return 1
    print(f"{len(files)} files under src/ (outside src/mujoco/) and python/: no MuJoCo")
    return 0


if __name__ == "__main__":
    sys.exit(main())
