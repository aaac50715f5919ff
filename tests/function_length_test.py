#!/usr/bin/python3
"""No function in src/, tools/ or the module's Python (python/*.py) longer than LIMIT lines (issue:
readable at the function level).

C++: a definition is a line at namespace or class-member indent (0 or 2 spaces) that ends in '{'
and is not a namespace, class, struct, enum or initialiser list; its length runs to the closing
brace at the same indent. Python: every def, by its AST line span.

    /usr/bin/python3 tests/function_length_test.py [--limit 80] [--list N]
"""
import argparse
import ast
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONTROL = re.compile(r"^(//|/\*|\*|(for|if|while|switch|do|else|return|case)\b)")
NOT_FUNCTION = re.compile(r"^\s*(namespace|class|struct|enum|union|extern)\b|=\s*\{$|^\s*(template\s*<[^>]*>\s*)?(struct|class)\b")


def cpp_functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    for i, line in enumerate(lines):
        indent = len(line) - len(line.lstrip(" "))
        code = line.strip()
        if indent not in (0, 2) or "(" not in code or CONTROL.match(code) or NOT_FUNCTION.search(line):
            continue
        if i > 0 and lines[i - 1].rstrip().endswith((",", "(", "&&", "||", "+", "=")):
            continue  # a continued expression, not a signature
        # the signature may span lines: find its opening brace before any ';'
        for j in range(i, min(i + 6, len(lines))):
            if lines[j].rstrip().endswith(";") or (j > i and lines[j].strip().startswith("}")):
                j = None
                break
            if lines[j].rstrip().endswith("{"):
                break
        else:
            j = None
        if j is None or not lines[j].rstrip().endswith("{"):
            continue
        close = " " * indent + "}"
        for k in range(j + 1, len(lines)):
            if lines[k].startswith(close) and len(lines[k]) - len(lines[k].lstrip(" ")) == indent:
                out.append((k - i + 1, f"{os.path.relpath(path, ROOT)}:{i + 1}", code[:70]))
                break
    return out


def py_functions(path):
    tree = ast.parse(open(path, encoding="utf-8").read())
    return [(n.end_lineno - n.lineno + 1, f"{os.path.relpath(path, ROOT)}:{n.lineno}", n.name)
            for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]


# the folders measured, and the kinds of file in each: python/'s C++ bindings are not (yet) measured,
# its Python parts (wmr_side.py, wmr_env.py, run into the module at import) are
MEASURED = {"src": (".cc", ".h", ".py"), "tools": (".cc", ".h", ".py"), "python": (".py",)}


def all_functions():
    found = []
    for top, kinds in MEASURED.items():
        for d, _, files in os.walk(os.path.join(ROOT, top)):
            for f in files:
                p = os.path.join(d, f)
                if not f.endswith(kinds):
                    continue
                if f.endswith((".cc", ".h")):
                    found += cpp_functions(p)
                elif f.endswith(".py"):
                    found += py_functions(p)
    return sorted(found, reverse=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("--list", type=int, default=0, help="print the N longest and exit 0")
    a = ap.parse_args()
    found = all_functions()
    if a.list:
        for n, where, name in found[:a.list]:
            print(f"{n:4d}  {where}  {name}")
        return 0
    long = [f for f in found if f[0] > a.limit]
    for n, where, name in long:
        print(f"{where}: {name}: {n} lines (limit {a.limit})")
    print(f"function_length: {len(found)} functions, {len(long)} over {a.limit} lines")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
