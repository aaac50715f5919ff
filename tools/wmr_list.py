"""The one source of the controllers and the performance indices the tools know: `wmr list --json`
(controller names in display order, colours, tuned keys, every key with its default; the index
registry of src/core/indices.h: names, labels, units, order, where metrics.json holds each), run
once per process and cached.

    import wmr_list
    wmr_list.add_argument(ap)                 # --wmr, default build/wmr under the repository root
    lst = wmr_list.load(a.wmr)                # the parsed JSON
    wmr_list.names(lst), wmr_list.colours(lst), wmr_list.default(entry, "c1"), ...
    wmr_list.indices(lst), wmr_list.index_entry(lst, "position_rmse"), wmr_list.value(entry, metrics)

Test hook: if the environment variable WMR_LIST_JSON names a file, load() reads that file instead of
running wmr. Only tests/report_test.py and offline checks set it; the tools never do.
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_WMR = os.path.join(ROOT, "build", "wmr")
ENV = "WMR_LIST_JSON"

_cache = {}
_last = []  # the key of the list loaded last: loaded() gives it to code that is not handed one


def add_argument(ap):
    ap.add_argument("--wmr", default=DEFAULT_WMR,
                    help="the wmr binary: runs, and `wmr list --json` for the controllers (default build/wmr)")


def _read(wmr):
    path = os.environ.get(ENV)
    if path:
        with open(path) as f:
            return f.read()
    try:
        return subprocess.run([wmr, "list", "--json"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        err = getattr(e, "stderr", None) or str(e)
        sys.exit(f"{os.path.basename(sys.argv[0])}: `{wmr} list --json` failed (build wmr or pass --wmr):\n{err}")


def load(wmr=DEFAULT_WMR):
    """The parsed `wmr list --json`, cached per process (per binary, or per WMR_LIST_JSON file)."""
    key = ("file", os.environ[ENV]) if os.environ.get(ENV) else ("wmr", os.path.abspath(wmr))
    if key not in _cache:
        _cache[key] = json.loads(_read(wmr))
    _last[:] = [key]
    return _cache[key]


def loaded():
    """The list this process loaded last (a script's --wmr), else load() of the default binary."""
    return _cache[_last[0]] if _last and _last[0] in _cache else load()


def controllers(lst):
    """The controller entries, in display order."""
    return lst["controllers"]


def names(lst):
    return [c["name"] for c in lst["controllers"]]


def colours(lst):
    return {c["name"]: c["color"] for c in lst["controllers"]}


def entry(lst, name):
    for c in lst["controllers"]:
        if c["name"] == name:
            return c
    raise KeyError(f"wmr list: no controller {name!r} (have {', '.join(names(lst))})")


def key_info(c, key):
    """The key's description ({"key", "type", "default", ...}), or None if the controller lacks it;
    key is relative to the controller's section."""
    return next((k for k in c["keys"] if k["key"] == key), None)


def has_key(c, key):
    return key_info(c, key) is not None


def default(c, key):
    """The key's default; a "number" is a float even if the JSON wrote it as 2."""
    k = key_info(c, key)
    if k is None:
        raise KeyError(f"wmr list: controller {c['name']!r} has no key {key!r}")
    return float(k["default"]) if k["type"] == "number" else k["default"]


def having(lst, key):
    """The controllers that have `key` in their section, in display order."""
    return [c["name"] for c in lst["controllers"] if has_key(c, key)]


def indices(lst):
    """The index entries of `wmr list --json`, in the registry's order (compare's table columns
    first, the primary index at their head): name, label, phrase, unit, lower_is_better, span,
    from, path, table_column, report, report_table, ..."""
    if "indices" not in lst:
        raise KeyError("wmr list --json has no \"indices\" (a wmr older than the index registry? rebuild it)")
    return lst["indices"]


def index_entry(lst, name):
    for e in indices(lst):
        if e["name"] == name:
            return e
    raise KeyError(f"wmr list: no index {name!r} (have {', '.join(e['name'] for e in indices(lst))})")


def primary(lst):
    """The benchmark's primary index: the one metrics.json writes with its definition (described)."""
    return next(e for e in indices(lst) if e["described"])


MISSING = object()  # value(): the file has no such entry (an older wmr, or a results.jsonl line)


def value(e, m, window=False):
    """Index entry e's value in metrics.json or a results.jsonl line `m` (its window block with
    window=True); None when unset; MISSING when the file does not hold it."""
    node = m.get("window") if window else m
    for part in e["path"]:
        if not isinstance(node, dict) or part not in node:
            return MISSING
        node = node[part]
    return node.get("value") if e["described"] and isinstance(node, dict) else node


if __name__ == "__main__":
    # For shell scripts: `python3 tools/wmr_list.py --wmr build/wmr --set-for switching.type=sign`
    # prints "--set controllers.NAME.switching.type=sign" for every controller that has the key.
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_argument(ap)
    ap.add_argument("--set-for", required=True, metavar="KEY=VALUE")
    a = ap.parse_args()
    k, _, v = a.set_for.partition("=")
    print(" ".join(f"--set controllers.{n}.{k}={v}" for n in having(load(a.wmr), k)))
