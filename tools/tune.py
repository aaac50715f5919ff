#!/usr/bin/python3
"""Tunes every controller by the same procedure and budget (configs/TUNING.md) on the tuning suite
(configs/suites/tuning/, analytic plant), in every cell of the factorial comparison: controller x
FTDO (on, off) x structure (paper: as published; extended: heading-aligned second-layer weights and
lateral guidance). The objective is the benchmark's primary index (metrics.json "primary", the RMS
position error from 5 s, docs/benchmark.md) averaged over the suite; a failed run scores FAILED m.
The optimiser (tools/tune_search.py): TPE in a log box, Nelder-Mead and a polish, the box widened
where an optimum touches it. Every cell with seed 1; the benchmark entries (extended structure,
each controller's published observer use) with every seed of --seeds, the best committed.

Writes configs/tuning/ (cells/, benchmark.yaml, seeds/, record.json), the factorial scenario files
(configs/factorial/), the tuned-gains blocks of configs/paper/*.yaml (the as-published cells) and
configs/TUNING.md. Deterministic: the same seeds give the same gains. Runs in process through the
Python module (build/python), one worker process per job. Within a search, the runs of one
evaluation go on TUNE_THREADS threads or on TUNE_PROCESSES worker processes (the same values; mpc
needs processes, its Ipopt solves take one lock a process).

    /usr/bin/python3 tools/tune.py [--jobs 2] [--seeds 1,2,3]       # the whole tuning
    /usr/bin/python3 tools/tune.py --check [ideal|realistic]        # single-gain steps, 100 local samples a set
    /usr/bin/python3 tools/tune.py --controllers my --out my.yaml   # your controller, the same procedure
    /usr/bin/python3 tools/tune.py --show                           # the plan from `wmr list`, nothing run
"""
import argparse
import atexit
import concurrent.futures
import glob
import hashlib
import json
import math
import multiprocessing
import os
import re
import shutil
import stat
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib  # noqa: E402
import tool_output as O  # noqa: E402
import tune_search as S  # noqa: E402
import wmr_list  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITE = sorted(glob.glob(os.path.join(ROOT, "configs", "suites", "tuning", "*.yaml")))
PAPER = {"line": os.path.join(ROOT, "configs", "paper", "line.yaml"),
         "sine": os.path.join(ROOT, "configs", "paper", "sine.yaml")}
WRITE_TO = list(PAPER.values())
FACTORIAL_DIR = os.path.join(ROOT, "configs", "factorial")
TUNING_DIR = os.path.join(ROOT, "configs", "tuning")
RECORD = os.path.join(TUNING_DIR, "record.json")
BENCHMARK = os.path.join(TUNING_DIR, "benchmark.yaml")
# the second protocol's tuning (docs/benchmark.md): the benchmark entries under realistic conditions
REALISTIC_DIR = os.path.join(TUNING_DIR, "realistic")
REALISTIC_BENCHMARK = os.path.join(REALISTIC_DIR, "benchmark.yaml")
REALISTIC_RECORD = os.path.join(REALISTIC_DIR, "record.json")
BEGIN = "# --- tuned gains: tools/tune.py writes this block (configs/TUNING.md); do not edit by hand ---"
END = "# --- end of tuned gains ---"
FAILED = 20.0  # [m] a failed run's score: limits.max_position_error, above any complete run's index
CHECK_TARGET = 0.02  # --check: no controller should improve by more than 2 %

# The structures of the factorial. Fixed, not searched: the extension's guidance gain is the one
# results/ahftsmc.md measures.
LATERAL_GAIN = 2.0
STRUCTURES = {"paper": {"heading_aligned": False, "lateral_gain": 0.0},
              "extended": {"heading_aligned": True, "lateral_gain": LATERAL_GAIN}}
OBSERVER = {"ftdo": True, "noftdo": False}
CELLS = [(st, ob) for st in STRUCTURES for ob in OBSERVER]


def cell_name(structure, observer):
    return f"{structure}-{observer}"


def space(lst):
    """{controller: {searched key: the code default the box is centred on}}, in `wmr list` order.
    What is not searched (ahftsmc's Table 2 values, structure, switching, observer use) is not in
    "tuned"."""
    return {c["name"]: {k: wmr_list.default(c, k) for k in c["tuned"]} for c in wmr_list.controllers(lst)}


def uses_observer(c):
    return wmr_list.has_key(c, "use_observer") and wmr_list.default(c, "use_observer") is True


def published(lst):
    """The cell each controller is published in: paper structure, with the FTDO if its code default
    uses it (the paper's AHFTSMC has its FTDO, the baselines none)."""
    return {c["name"]: ("paper", "ftdo" if uses_observer(c) else "noftdo") for c in wmr_list.controllers(lst)}


def benchmark(lst):
    """The benchmark entries: the extended structure with each controller's published observer use."""
    return {c["name"]: ("extended", "ftdo" if uses_observer(c) else "noftdo") for c in wmr_list.controllers(lst)}


def yaml_value(v):
    return ("true" if v else "false") if isinstance(v, bool) else repr(v)


def cell_keys(entry, structure, observer):
    """The controller's own keys a cell sets (relative to its section), only those it has: a
    controller without a second layer gets no heading_aligned."""
    out = {}
    if wmr_list.has_key(entry, "use_observer"):
        out["use_observer"] = OBSERVER[observer]
    if wmr_list.has_key(entry, "second_layer.heading_aligned"):
        out["second_layer.heading_aligned"] = STRUCTURES[structure]["heading_aligned"]
    return out


def cell_sets(entry, structure, observer):
    """The --set overrides that put a run in a factorial cell (everything but the gains)."""
    sets = {f"controllers.{entry['name']}.{k}": v for k, v in cell_keys(entry, structure, observer).items()}
    sets["guidance.lateral_gain"] = STRUCTURES[structure]["lateral_gain"]
    return sets


def plan(lst):
    """What a tuning derives from `wmr list`: the search space, the published and benchmark cells,
    every cell's --set overrides and the budget per controller (--show prints it)."""
    return {"space": space(lst), "published": published(lst), "benchmark": benchmark(lst),
            "cell_sets": {f"{st}/{ob}": {c["name"]: cell_sets(c, st, ob) for c in wmr_list.controllers(lst)}
                          for st, ob in CELLS},
            "budget": {c: S.budget(len(sp), 1) for c, sp in space(lst).items()}}


# ---------------------------------------------------------------------------------------------
# the objective, in a worker process

_WMR = None


def wmr_module():
    global _WMR
    if _WMR is None:
        sys.path.insert(0, os.environ.get("WMR_PYTHON") or os.path.join(ROOT, "build", "python"))
        import wmr
        _WMR = wmr
    return _WMR


class SuiteObjective:
    """Mean over the suite of the primary index of `controller` (analytic plant) with the
    overlays, the fixed --set overrides and the gains; a failed run scores FAILED. With
    noise_seeds, every scenario runs once per seed (sensors.seed): the same noise for every
    evaluation (common random numbers), so the objective stays deterministic. With a log
    (EvaluationLog), an evaluation done before is read back, so an interrupted search resumes."""

    def __init__(self, controller, fixed=None, overlays=(), suite=None, noise_seeds=None, log=None):
        wmr = wmr_module()
        sets = {k: yaml_value(v) for k, v in (fixed or {}).items()}
        self.controller, self.failed, self.log = controller, 0, log  # failed: evaluations with a failed run
        base = [wmr.load_scenario(f, sets=sets, overlays=list(overlays)) for f in (suite or SUITE)]
        self.base = [s.with_sets({"sensors.seed": str(n)}) for s in base for n in noise_seeds] if noise_seeds else base
        # what a worker process loads the same runs from: (file, sets, overlays, noise seed or None)
        self.specs = [(f, sets, list(overlays), n) for f in (suite or SUITE) for n in (noise_seeds or [None])]
        # runs of one evaluation on threads (the module releases the GIL) or on worker processes
        # (mpc's Ipopt solves take one lock a process: threads would wait): the same mean, sooner
        self.threads = max(1, int(os.environ.get("TUNE_THREADS", "1") or 1))
        self.processes = max(1, int(os.environ.get("TUNE_PROCESSES", "1") or 1))

    def score(self, s, gains=None):
        return _score(s, self.controller, gains)

    def __call__(self, gains):
        done = self.log.get(gains) if self.log else None
        if done is not None:
            self.failed += done[1]
            return done[0]
        # a listed controller's gains are scenario keys; a Python controller's, its attributes
        py = is_python(self.controller)
        sets = {} if py else {f"controllers.{self.controller}.{k}": yaml_value(v) for k, v in gains.items()}
        runs = [s.with_sets(sets) if sets else s for s in self.base]
        if self.processes > 1 and len(runs) > 1:
            pool = _run_pool(self.processes)
            n = len(runs)
            scores = list(pool.map(_score_spec, self.specs, [self.controller] * n, [sets] * n, [gains if py else None] * n))
        elif self.threads > 1 and len(runs) > 1 and not py:  # a Python law holds the GIL: threads would wait
            with concurrent.futures.ThreadPoolExecutor(self.threads) as ex:
                scores = list(ex.map(self.score, runs))
        else:
            scores = [self.score(s, gains if py else None) for s in runs]
        failed = any(x == FAILED for x in scores)
        self.failed += failed
        v = sum(scores) / len(scores)
        if self.log:
            self.log.put(gains, v, failed)
        return v


_POOL = None
_LOADED = {}


def _run_pool(n):
    """One pool of n worker processes for the whole search (a worker loads the module once)."""
    global _POOL
    if _POOL is None:
        _POOL = concurrent.futures.ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"))
        atexit.register(_close_pool)
    return _POOL


def _close_pool():
    """Ends the runs' worker processes. A search's own worker (pool_map) calls it when the search
    is done: a process of a pool does not run atexit, and waits for its children at its end."""
    global _POOL
    if _POOL is not None:
        _POOL.shutdown()
        _POOL = None


def _score_spec(spec, controller, gain_sets, py_gains=None):
    """A worker process's run: the scenario loaded as SuiteObjective loads it, then scored alike."""
    f, sets, overlays, seed = spec
    key = json.dumps([f, sets, overlays, seed], sort_keys=True)
    if key not in _LOADED:
        s = wmr_module().load_scenario(f, sets=sets, overlays=overlays)
        _LOADED[key] = s.with_sets({"sensors.seed": str(seed)}) if seed is not None else s
    return _score(_LOADED[key].with_sets(gain_sets) if gain_sets else _LOADED[key], controller, py_gains)


def _score(s, controller, py_gains=None):
    law = python_instance(controller, py_gains or {}) if is_python(controller) else controller
    r = wmr_module().run(s, plant="analytic", controller=law)
    v = r.metrics["primary"]["value"]
    return v if r.complete and v is not None else FAILED


# ---------------------------------------------------------------------------------------------
# a controller written in Python: "python:MODULE:CLASS", MODULE a dotted name or a .py file

PY_PREFIX = "python:"


def is_python(controller):
    return isinstance(controller, str) and controller.startswith(PY_PREFIX)


_PY_CLASSES = {}


def python_class(controller):
    """The wmr.Controller subclass a "python:MODULE:CLASS" names; ValueError saying what is wrong.
    Its searched gains are its class attribute `tuned` ({name: code default}, each a positive
    number the search box is centred on, as a listed controller's kTuned keys)."""
    if controller in _PY_CLASSES:
        return _PY_CLASSES[controller]
    import importlib
    import importlib.util
    spec = controller[len(PY_PREFIX):]
    mod_name, sep, cls_name = spec.rpartition(":")
    if not sep or not mod_name or not cls_name:
        raise ValueError(f"{spec!r}: a Python controller is MODULE:CLASS (a module or a .py file, then the class)")
    try:
        wmr = wmr_module()
    except ImportError as e:
        raise ValueError(f"cannot import the wmr module ({e}): build it (tools/setup.sh) or set WMR_PYTHON")
    try:
        if mod_name.endswith(".py"):
            path = os.path.abspath(mod_name)
            if not os.path.isfile(path):
                raise ValueError(f"{mod_name}: no such file")
            name = "wmr_entrant_" + hashlib.sha256(path.encode()).hexdigest()[:8]
            u = importlib.util.spec_from_file_location(name, path)
            mod = importlib.util.module_from_spec(u)
            sys.modules[name] = mod  # a worker process imports it again by the same name
            u.loader.exec_module(mod)
        else:
            mod = importlib.import_module(mod_name)
    except ValueError:
        raise
    except Exception as e:  # anything the user's module raises while it loads: its message, not a traceback
        raise ValueError(f"{mod_name}: cannot import it ({type(e).__name__}: {e})")
    cls = getattr(mod, cls_name, None)
    if not (isinstance(cls, type) and issubclass(cls, wmr.Controller)):
        raise ValueError(f"{spec}: {cls_name!r} is not a wmr.Controller subclass in {mod_name}")
    tuned = getattr(cls, "tuned", None)
    if not isinstance(tuned, dict) or not tuned or not all(
            isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
            for k, v in tuned.items()):
        raise ValueError(f"{spec}: the class declares no `tuned` dict of its searched gains ({{name: code default > 0}}), "
                         "which the search box is centred on")
    _PY_CLASSES[controller] = cls
    return cls


def python_instance(controller, gains):
    """The Python controller with `gains` as its attributes (the rest its class's defaults)."""
    law = python_class(controller)()
    for k, v in gains.items():
        setattr(law, k, v)
    return law


class EvaluationLog:
    """One search's evaluations, appended to a shared file (TUNE_EVALUATIONS, beside the journal)
    as they are made: a search stopped part-way (a session's end) runs again from its start, and
    every evaluation it made before is read back instead of run, so it continues where it stopped
    (the search is deterministic given its values). Lines of finished searches are dropped."""

    def __init__(self, path, search_key):
        self.path, self.search = path, hashlib.sha256(search_key.encode()).hexdigest()[:16]
        self.done = {}
        for j in read_evaluations(path):
            if j["search"] == self.search:
                self.done[json.dumps(j["gains"], sort_keys=True)] = (j["value"], j["failed"])

    hits = 0

    def get(self, gains):
        v = self.done.get(json.dumps(gains, sort_keys=True))
        self.hits += v is not None
        return v

    def put(self, gains, value, failed):
        line = json.dumps({"search": self.search, "gains": gains, "value": value, "failed": bool(failed)})
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NONBLOCK | os.O_NOCTTY, 0o644)
        try:
            os.write(fd, (line + "\n").encode())  # one write: whole lines from concurrent workers
        finally:
            os.close(fd)


def read_evaluations(path, trim=False):
    """The whole lines of an evaluations file (a torn last line left out, and with trim cut off:
    only the parent, before its workers append); a malformed line ends the tuning naming its file
    and line (exit 2)."""
    if not path or not os.path.lexists(path):
        return []
    data = _journal_bytes(path)
    cut = data.rfind(b"\n") + 1
    if trim and cut < len(data):
        os.truncate(path, cut)  # a line torn by a stop: that evaluation runs again
    out = []
    for n, line in enumerate(data[:cut].decode("utf-8", errors="replace").splitlines(), 1):
        try:
            j = json.loads(line)
            ok = isinstance(j, dict) and isinstance(j.get("search"), str) and isinstance(j.get("gains"), dict) \
                and isinstance(j.get("value"), (int, float)) and isinstance(j.get("failed"), bool)
        except ValueError:
            ok = False
        if not ok:
            O.fail("tune", f"{path}:{n}: not an evaluation line (search, gains, value, failed): remove it, or the file")
        out.append(j)
    return out


def drop_evaluations(path, finished_keys):
    """Rewrites the evaluations file without the lines of finished searches (their studies hold
    the result)."""
    if not path or not os.path.lexists(path):
        return
    gone = {hashlib.sha256(k.encode()).hexdigest()[:16] for k in finished_keys}
    rows = read_evaluations(path, trim=True)
    keep = [j for j in rows if j["search"] not in gone]
    if len(keep) < len(rows):
        O.write_text(path, "".join(json.dumps(j) + "\n" for j in keep))


def task_objective(task, log=None):
    """The suite objective of a search task: its cell's overrides, its conditions overlay and noise
    seeds (the second protocol's realistic tuning), or neither."""
    cond = [os.path.join(ROOT, task["conditions"])] if task.get("conditions") else []
    return SuiteObjective(task["controller"], task["fixed"], overlays=cond, noise_seeds=task.get("noise_seeds"),
                          log=log)


def run_study(task):
    """One (cell, controller, seed): tune_search.tune on the suite objective."""
    try:
        return _study(task)
    finally:
        _close_pool()


def _study(task):
    evals = os.environ.get("TUNE_EVALUATIONS")
    obj = task_objective(task, EvaluationLog(evals, task_key(run_study, task)) if evals else None)
    t0 = time.process_time()
    # the first protocol's searches as they were (procedure 1); the second protocol's with the
    # coordinate polish
    procedure = S.PROCEDURE if task.get("conditions") else 1
    out = S.tune(obj, task["g0"], task["seed"], procedure)
    if obj.log and obj.log.hits:  # values of an earlier session: its best must score so on this build
        if task_objective(task)(out["gains"]) != out["best"]:
            print(f"tune: {task['controller']}: the logged evaluations are not this build's: searching afresh",
                  flush=True)
            obj = task_objective(task)
            out = S.tune(obj, task["g0"], task["seed"], procedure)
        else:
            out["resumed_evaluations"] = obj.log.hits  # cpu_s counts this session's alone
    out.update(cell=task["cell"], controller=task["controller"], seed=task["seed"], keys=len(task["g0"]),
               budget=S.budget(len(task["g0"]), procedure), cpu_s=time.process_time() - t0, failed_evaluations=obj.failed)
    return out


def run_check(task):
    """--check of one committed gain set, read back from its overlay file through wmr."""
    try:
        return _check(task)
    finally:
        _close_pool()


def _check(task):
    gains = read_gains(task["overlay"], task["controller"], task["keys"])
    cond = [os.path.join(ROOT, task["conditions"])] if task.get("conditions") else []
    obj = SuiteObjective(task["controller"], overlays=[task["overlay"]] + cond, noise_seeds=task.get("noise_seeds"))
    t0 = time.process_time()
    out = S.check(obj, gains, f"{task['cell']}:{task['controller']}")
    out.update(cell=task["cell"], controller=task["controller"], cpu_s=time.process_time() - t0)
    return out


def run_objective(task):
    """The suite objective of the gains an overlay commits (the previous tuning's, for the record)."""
    return SuiteObjective(task["controller"], overlays=[task["overlay"]])({})


def read_gains(overlay, controller, keys):
    s = wmr_module().load_scenario(SUITE[0], overlays=[overlay])
    return {k: float(s[f"controllers.{controller}.{k}"]) for k in keys}


def task_key(fn, task):
    """What a result depends on: the function, the task, the suite's text, the optimiser's budget
    and versions (a journal line with another key is not reused)."""
    suite = [(os.path.basename(f), read_text(f)) for f in SUITE]
    overlay = read_text(task["overlay"]) if "overlay" in task else None  # the gains it scores
    key = [fn.__name__, task, overlay, suite, S.budget(1, 1), S.optuna.__version__, S.scipy.__version__]
    if task.get("conditions"):  # the second protocol's: what the conditions set, the search's version
        key += [conditions_key(task["conditions"]), S.PROCEDURE, S.budget(1)]
    if fn is run_check:  # a check of other steps or samples is another check
        key += [list(S.CHECK_STEPS), S.CHECK_SAMPLES, S.CHECK_FACTOR]
    return json.dumps(key, sort_keys=True)


REPORT_ONLY = {"metrics.tie_floor"}  # condition keys no run reads (the report's): not in a task's key


def conditions_key(rel):
    """The values a condition set gives, flattened and sorted, less the report-only keys: its
    comments and the report's tie floor can change without invalidating a journal."""
    import yaml

    with open(os.path.join(ROOT, rel)) as f:
        values = yaml.safe_load(f) or {}
    return sorted([k, repr(v)] for k, v in report_lib.flat_items(values) if k not in REPORT_ONLY)


def _journal_bytes(path):
    """The journal's bytes: a regular file (a FIFO would block), read once; exit 2 otherwise."""
    try:
        with O.open_regular(path, binary=True) as f:
            return f.read()
    except OSError as e:
        O.fail("tune", f"--journal {path}: cannot read it: {e.strerror or e}")
    except ValueError:
        O.fail("tune", f"--journal {path}: not a regular file")


def set_aside_torn(path, data):
    """A last line without its newline (a run stopped while appending it) is moved to PATH.torn
    and the journal cut back to its last whole line, so the next append starts a line of its own;
    that search runs again. Returns the whole lines."""
    cut = data.rfind(b"\n") + 1
    if cut == len(data):
        return data
    if not data[cut:].startswith(b'{"key": '):  # how append_journal begins every line: not a file of yours
        O.fail("tune", f"--journal {path}: its last line is neither whole nor the start of a journal entry: "
                       "not a journal (nothing was changed)")
    n = 1
    while os.path.lexists(f"{path}.torn{n if n > 1 else ''}"):  # never over an earlier one, or a file of yours
        n += 1
    torn = f"{path}.torn{n if n > 1 else ''}"
    with open(torn, "xb") as f:
        f.write(data[cut:])
    os.truncate(path, cut)
    print(f"tune: {path}: its last line was torn ({len(data) - cut} bytes, a run stopped while writing it): set "
          f"aside in {torn}; that search runs again", flush=True)
    return data[:cut]


def read_journal(path, owner=True):
    """{key: (result, line number)} of the journal's lines; a malformed line ends the tuning with
    its file and line (exit 2): it is not taken, and not silently dropped."""
    done = {}
    if not path or not os.path.lexists(path):
        return done
    data = _journal_bytes(path)
    whole = data[:data.rfind(b"\n") + 1]  # every whole line is checked before anything is set aside
    for n, line in enumerate(whole.decode("utf-8", errors="replace").splitlines(), 1):
        try:
            j = json.loads(line)
        except ValueError as e:
            O.fail("tune", f"{path}:{n}: not a JSON line ({e}): remove it, or the journal")
        r = j.get("result") if isinstance(j, dict) else None
        number = isinstance(r, (int, float)) and not isinstance(r, bool)
        if not isinstance(j.get("key") if isinstance(j, dict) else None, str) or not (isinstance(r, dict) or number):
            O.fail("tune", f"{path}:{n}: not a journal entry (an object with a \"key\" string and a \"result\" "
                           "object or number): remove it, or the journal")
        done[j["key"]] = (j["result"], n)
    if owner:  # another array task's journal: its torn last line is its own to set aside
        set_aside_torn(path, data)
    return done


def append_journal(path, key, result):
    """One line, one write to the end of the file (O_APPEND), flushed to disk before the next."""
    line = (json.dumps({"key": key, "result": result}) + "\n").encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NONBLOCK | os.O_NOCTTY, 0o644)
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            O.fail("tune", f"--journal {path}: not a regular file")
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)


def check_study_entry(task, result, where):
    """A study taken from a journal is what its search found: its cell, controller, seed and gain
    names are the task's, and its gains score its best on this build (the objective is
    deterministic), so a tampered or foreign line is refused, naming it."""
    gains = result.get("gains")
    same = all(result.get(k) == task[k] for k in ("cell", "controller", "seed"))
    if not same or not isinstance(gains, dict) or sorted(gains) != sorted(task["g0"]):
        O.fail("tune", f"{where}: the entry is not the search it is filed under ({task['cell']} {task['controller']} "
                       f"seed {task['seed']}): remove the line")
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in gains.values()):
        O.fail("tune", f"{where}: a gain that is not a finite number: remove the line")
    scored = task_objective(task)(gains)
    if scored != result.get("best"):
        O.fail("tune", f"{where}: its best {result.get('best')!r} m is not what its gains score on this build "
                       f"({scored!r} m): a tampered entry, or one of another build: remove the line")


FROM_JOURNAL = [0]  # tasks a rerun took from its journal (the record's cost says so)


SHARD = [None]  # --task K/N: (K, N), this process runs the searches i with i % N == K


def task_journals(journal):
    """The journal and the array tasks' own (JOURNAL.task-K, tools/slurm/tune.sbatch): every
    finished search of any of them counts as done."""
    d, base = os.path.split(os.path.abspath(journal))
    tasks = sorted((f for f in (os.listdir(d) if os.path.isdir(d) else [])
                    if re.fullmatch(re.escape(base) + r"\.task-\d+", f)), key=lambda f: int(f.rsplit("-", 1)[1]))
    return [journal] + [os.path.join(d, f) for f in tasks]


def read_journals(journal):
    """{key: (result, where)} over the journal and the array tasks' journals (the first entry of
    a key kept: a search is deterministic, a second is the same result)."""
    done = {}
    own = f"{journal}.task-{SHARD[0][0]}" if journal and SHARD[0] else journal
    for path in (task_journals(journal) if journal else []):
        for k, (r, n) in read_journal(path, owner=(path == own or not SHARD[0])).items():
            done.setdefault(k, (r, f"{path}:{n}"))
    return done


def pool_map(fn, tasks, jobs, label, journal=None):
    """fn over tasks in worker processes; results in task order, progress on stdout. With a
    journal file, each result is appended as it arrives and a rerun takes it from there; with
    --task K/N (an array task) only its share runs, appended to JOURNAL.task-K, the others None."""
    keys = [task_key(fn, t) for t in tasks]
    done = read_journals(journal)
    out = [done[k][0] if k in done else None for k in keys]
    for i, k in enumerate(keys):
        if k in done and fn is run_study:
            if not isinstance(done[k][0], dict):
                O.fail("tune", f"{done[k][1]}: a search's entry that is not an object: remove the line")
            check_study_entry(tasks[i], done[k][0], done[k][1])
    shard = SHARD[0] if fn is run_study else None
    todo = [i for i in range(len(tasks)) if out[i] is None and (shard is None or i % shard[1] == shard[0])]
    if journal and shard:
        journal = f"{journal}.task-{shard[0]}"
    # the benchmark entries first, then the longest first
    order = sorted(todo, key=lambda i: (tasks[i].get("priority", 1), -len(tasks[i].get("g0", ()))))
    FROM_JOURNAL[0] += sum(1 for x in out if x is not None)
    if journal and fn is run_study:  # the searches' evaluations beside the journal (EvaluationLog)
        os.environ["TUNE_EVALUATIONS"] = journal + ".evaluations"
        drop_evaluations(journal + ".evaluations", [k for k in keys if k in done])
    if any(x is not None for x in out):
        print(f"tune: {label}: {sum(1 for x in out if x is not None)} of {len(tasks)} from the journal", flush=True)
    if shard:
        print(f"tune: task {shard[0]}/{shard[1]}: {len(todo)} of {len(tasks)} searches here, into {journal}", flush=True)
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=ctx) as pool:
        futures = {pool.submit(fn, tasks[i]): i for i in order}
        for n, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            i = futures[fut]
            out[i] = fut.result()
            if journal:
                append_journal(journal, keys[i], out[i])
                if fn is run_study:  # its evaluations are done with; a line another worker appends
                    # meanwhile may be lost to the rewrite, and is then only evaluated again
                    drop_evaluations(journal + ".evaluations", [keys[i]])
            t = tasks[i]
            print(f"tune: {label} {n}/{len(todo)}: {t.get('cell', '')} {t['controller']}"
                  + (f" seed {t['seed']}" if "seed" in t else "")
                  + (f": {out[i]['best']:.6g} m after {out[i]['evaluations']} evaluations"
                     if isinstance(out[i], dict) and "best" in out[i] else ""),
                  flush=True)
    if journal and fn is run_study:  # the workers are gone: no append races the rewrite
        drop_evaluations(journal + ".evaluations", keys)
    return out


# ---------------------------------------------------------------------------------------------
# what runs

def study_tasks(lst, seeds, only=None, conditions=None, noise_seeds=None):
    """Every cell with seed 1, the benchmark entries with every seed; `only`: those controllers'
    benchmark entries alone, under `conditions` (an overlay, relative to the repository) with the
    noise seeds if given."""
    sp, bench, tasks = space(lst), benchmark(lst), []
    extra = {"conditions": conditions, "noise_seeds": noise_seeds} if conditions else {}
    for st, ob in ([] if only else CELLS):
        for c in sp:
            tasks.append({"cell": cell_name(st, ob), "controller": c, "seed": seeds[0], "g0": sp[c],
                          "fixed": cell_sets(wmr_list.entry(lst, c), st, ob), "priority": int(bench[c] != (st, ob))})
    for c, (st, ob) in bench.items():
        if only and c not in only:
            continue
        for seed in (seeds if only else seeds[1:]):
            tasks.append({"cell": cell_name(st, ob), "controller": c, "seed": seed, "g0": sp[c],
                          "fixed": cell_sets(wmr_list.entry(lst, c), st, ob), "priority": 0, **extra})
    return tasks


def committed(studies, lst, seeds):
    """The gains to commit: every cell's seed-1 study; per benchmark entry the best over the seeds
    (by the tuning objective; a tie goes to the lower seed); each seed's own benchmark gains."""
    by = {(r["cell"], r["controller"], r["seed"]): r for r in studies}
    # a controller listed after the tuning has no study: it runs with its code defaults (controllers_block)
    tuned = [c for c in space(lst) if any(r["controller"] == c for r in studies)]
    cells = {(st, ob): {c: by[(cell_name(st, ob), c, seeds[0])] for c in tuned} for st, ob in CELLS
             if all((cell_name(st, ob), c, seeds[0]) in by for c in tuned)}
    bench, per_seed = {}, {s: {} for s in seeds}
    for c, (st, ob) in benchmark(lst).items():
        runs = [by[(cell_name(st, ob), c, s)] for s in seeds if (cell_name(st, ob), c, s) in by]
        if runs:
            bench[c] = min(runs, key=lambda r: (r["best"], r["seed"]))
            for r in runs:
                per_seed[r["seed"]][c] = r
    return cells, bench, per_seed


# ---------------------------------------------------------------------------------------------
# the files

def strip_tuned(text):
    return re.sub(re.escape(BEGIN) + r".*?" + re.escape(END) + r"\n?", "", text, flags=re.S).rstrip("\n") + "\n"


def nested(gains):
    tree = {}
    for k, v in gains.items():
        node = tree
        parts = k.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = v
    return tree


def flow(tree):
    return "{" + ", ".join(f"{k}: {flow(v) if isinstance(v, dict) else yaml_value(v)}" for k, v in tree.items()) + "}"


UNTUNED = "  # no tuning recorded: the code's default gains"


def controllers_block(cell_results, structure_of, lst):
    """The controllers: mapping with each controller's gains and its cell's structure keys; a
    controller without gains in cell_results (listed after the tuning) gets its cell's keys alone,
    so its runs are still in the cell the file names."""
    lines = ["controllers:"]
    for controller, (structure, observer) in structure_of.items():
        r = cell_results.get((structure, observer), {}).get(controller)
        tree = nested({**(r["gains"] if r else {}), **cell_keys(wmr_list.entry(lst, controller), structure, observer)})
        lines.append(f"  {controller}: {flow(tree)}" + ("" if r else UNTUNED))
    return lines


def overlay_text(what, entries, lst):
    """An overlay file: entries {controller: study} in the cells `what` names ({controller: cell})."""
    structures = {st for st, _ in what.values()}
    assert len(structures) == 1, "one overlay, one structure (one guidance gain)"
    st = structures.pop()
    results = {cell: {} for cell in set(what.values())}
    for c, cell in what.items():
        if c in entries:
            results[cell][c] = entries[c]
    return [f"guidance: {{lateral_gain: {yaml_value(STRUCTURES[st]['lateral_gain'])}}}"] + \
        controllers_block(results, what, lst)


def overlay_file(head, what, entries, lst):
    return "\n".join(["# Generated by tools/tune.py (configs/TUNING.md); do not edit by hand."] + head +
                     ["# An overlay: build/wmr compare configs/suites/test/*.yaml --overlay THIS_FILE", ""] +
                     overlay_text(what, entries, lst)) + "\n"


def factorial_file(base_text, scenario_name, structure, observer, cell, lst):
    name = f"{scenario_name}-{structure}-{observer}"
    body = re.sub(r"^name: .*$", f"name: {name}", strip_tuned(base_text), count=1, flags=re.M)
    head = [f"# Generated by tools/tune.py: factorial cell structure = {structure}, FTDO "
            f"{'on' if OBSERVER[observer] else 'off'}, gains tuned for this cell (configs/TUNING.md).",
            "# Do not edit: edit configs/paper/ and rerun tools/tune.py. The paper scenario follows.", ""]
    block = [BEGIN, f"guidance: {{lateral_gain: {yaml_value(STRUCTURES[structure]['lateral_gain'])}}}"]
    block += controllers_block({(structure, observer): cell}, {c: (structure, observer) for c in space(lst)}, lst)
    block.append(END)
    return "\n".join(head) + "\n" + body + "\n" + "\n".join(block) + "\n", name


def read_text(path):
    with open(path) as f:
        return f.read()


def read_originals():
    """The paper scenario files, checked before any tuning."""
    originals = {p: read_text(p) for p in WRITE_TO}
    for p, text in originals.items():
        if re.search(r"^guidance:", strip_tuned(text), flags=re.M):
            sys.exit(f"tune: {os.path.relpath(p, ROOT)} has its own guidance: section; the factorial sets it")
        if not re.search(r"^name: ", text, flags=re.M):
            sys.exit(f"tune: {os.path.relpath(p, ROOT)} has no name: line")
    return originals


def cell_path(st, ob):
    return os.path.join(TUNING_DIR, "cells", cell_name(st, ob) + ".yaml")


def seed_path(seed):
    return os.path.join(TUNING_DIR, "seeds", f"benchmark-seed{seed}.yaml")


def output_texts(originals, cells, bench, per_seed, lst):
    """{path: text}: the overlays, the paper scenarios with their published cells' gains, every
    factorial file."""
    out = {}
    for (st, ob), cell in cells.items():
        out[cell_path(st, ob)] = overlay_file(
            [f"# Factorial cell: structure {st}, FTDO {'on' if OBSERVER[ob] else 'off'}; every controller tuned "
             "for this cell on the tuning suite."], {c: (st, ob) for c in space(lst)}, cell, lst)
    bench_cells = benchmark(lst)
    head = ["# Benchmark entries: the extended structure, each controller with its published observer use",
            "# (ahftsmc with its FTDO, the others without); per controller the best tuning seed."]
    out[BENCHMARK] = overlay_file(head, bench_cells, bench, lst)
    for seed, entries in per_seed.items():
        if entries:
            out[seed_path(seed)] = overlay_file(
                [f"# Benchmark entries as tuning seed {seed} alone found them (configs/tuning/benchmark.yaml has the best)."],
                {c: bench_cells[c] for c in entries}, entries, lst)
    block = [BEGIN] + controllers_block(cells, published(lst), lst) + [END]
    for p in WRITE_TO:
        out[p] = strip_tuned(originals[p]) + "\n" + "\n".join(block) + "\n"
    for key, path in PAPER.items():
        scenario_name = re.search(r"^name: (.*)$", originals[path], flags=re.M).group(1).strip()
        for st, ob in CELLS:
            text, _ = factorial_file(originals[path], scenario_name, st, ob, cells[(st, ob)], lst)
            out[os.path.join(FACTORIAL_DIR, f"{key}-{st}-{ob}.yaml")] = text
    return out


def write_files(texts):
    for p, text in texts.items():
        os.makedirs(os.path.dirname(p), exist_ok=True)
        tmp = p + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, p)


# ---------------------------------------------------------------------------------------------
# the check and the record

def committed_sets(lst):
    """[(name, overlay path, {controller: searched keys})]: every committed gain set."""
    sp = space(lst)
    out = [(cell_name(st, ob), cell_path(st, ob), sp) for st, ob in CELLS]
    return out + [("benchmark", BENCHMARK, sp)]


def tuned_in(path):
    """The controllers a record's searches tuned (none without the record)."""
    return {r["controller"] for r in json.loads(read_text(path))["studies"]} if os.path.exists(path) else set()


def check_tasks(lst, ideal=None, realistic=True):
    """Every committed gain set of a tuned controller (`ideal`, default: those record.json tuned;
    one with code defaults has nothing to check); with `realistic`, the realistic tuning's
    benchmark entries under its conditions and noise seeds."""
    ideal = tuned_in(RECORD) if ideal is None else set(ideal)
    tasks = [{"cell": name, "overlay": path, "controller": c, "keys": list(keys)}
             for name, path, sp in committed_sets(lst) if os.path.exists(path) for c, keys in sp.items() if c in ideal]
    if realistic and os.path.exists(REALISTIC_RECORD) and os.path.exists(REALISTIC_BENCHMARK):
        proc = json.loads(read_text(REALISTIC_RECORD))["procedure"]
        sp = space(lst)
        for c in sp:
            if c in tuned_in(REALISTIC_RECORD):
                tasks.append({"cell": "realistic", "overlay": REALISTIC_BENCHMARK, "controller": c, "keys": list(sp[c]),
                              "conditions": proc["conditions"], "noise_seeds": proc["noise_seeds"]})
    return tasks


CHECK_FLOOR = report_lib.TIE_ABS["m"]  # the index's tie floor: below it two errors are both zero in practice


def resolved_improvement(objective, best, floor=None):
    """The relative improvement with both values floored at CHECK_FLOOR, as the report's ratios: a
    gain below the index's resolution is no improvement the benchmark can see."""
    floor = CHECK_FLOOR if floor is None else floor
    a, b = max(objective, floor), max(best, floor)
    return (a - b) / a


def check_summary(results, floor=None):
    """The check's rows and, per controller, the largest improvement over the committed sets (the
    target applies to it, unfloored: a check that floors cannot see an objective below its floor);
    with both values floored at the tie floor beside it."""
    rows = [{k: r.get(k, "-") for k in ("cell", "controller", "objective", "best_sample", "improvement", "found_by")}
            for r in results]
    floor = CHECK_FLOOR if floor is None else floor
    for r in rows:
        r["resolved_improvement"] = resolved_improvement(r["objective"], r["best_sample"], floor)
    def largest_by(key):
        out = {}
        for r in rows:
            if r["controller"] not in out or r[key] > out[r["controller"]]["improvement"]:
                out[r["controller"]] = {"improvement": r[key], "cell": r["cell"]}
        return out
    largest, floored = largest_by("improvement"), largest_by("resolved_improvement")
    return {"samples": S.CHECK_SAMPLES, "factor": S.CHECK_FACTOR, "steps": list(S.CHECK_STEPS),
            "target": CHECK_TARGET, "floor": floor, "rows": rows, "largest": largest,
            "largest_floored": floored, "converged": all(v["improvement"] <= CHECK_TARGET for v in largest.values())}


def previous_objectives(lst, jobs, journal=None):
    """The objective of the gains committed before this tuning, where overlays exist (kept in the
    record from the first tuning on, so a rerun reproduces it)."""
    tasks = [{"cell": name, "overlay": path, "controller": c}
             for name, path, sp in committed_sets(lst) if os.path.exists(path) for c in sp]
    values = pool_map(run_objective, tasks, jobs, "previous gains", journal) if tasks else []
    out = {}
    for t, v in zip(tasks, values):
        out.setdefault(t["cell"], {})[t["controller"]] = v
    return out


STUDY_KEYS = ("cell", "controller", "seed", "keys", "budget", "evaluations", "default", "best", "gains",
              "improvement_last_20pct", "curve", "boxes", "widenings", "edge_final", "failed_evaluations")


def optuna_version():
    return S.optuna.__version__


def scipy_version():
    return S.scipy.__version__


def make_record(a, lst, seeds, studies, cells, bench, previous, check, cost):
    return {
        "procedure": {
            "suite": [os.path.relpath(f, ROOT) for f in SUITE], "plant": "analytic",
            "objective": "mean over the suite of metrics.json primary.value (RMS position error from 5 s) [m]",
            "failed_run_score_m": FAILED, "box0": S.BOX0, "edge_margin": S.EDGE_MARGIN, "widen": S.WIDEN,
            "max_widenings": S.MAX_WIDENINGS, "significant_digits": S.SIG, "seeds": seeds, "budget_scale": a.scale,
            "optuna": optuna_version(), "scipy": scipy_version(),
            "budget_per_key": {"tpe": S.TPE_PER_KEY, "nelder_mead": S.NM_PER_KEY, "polish_per_round": S.POLISH_PER_KEY,
                               "polish_rounds": S.POLISH_ROUNDS, "polish_stop": S.POLISH_STOP},
            "cells": [cell_name(st, ob) for st, ob in CELLS],
            "benchmark": {c: cell_name(*cell) for c, cell in benchmark(lst).items()}},
        "studies": [{k: r[k] for k in STUDY_KEYS} for r in studies],
        "committed": {"cells": {cell_name(*cell): {c: {"seed": r["seed"], "objective": r["best"]} for c, r in rs.items()}
                                for cell, rs in cells.items()},
                      "benchmark": {c: {"seed": r["seed"], "objective": r["best"]} for c, r in bench.items()}},
        "previous": previous, "check": check, "cost": cost}


def consistency(record):
    """Each committed overlay, run through wmr, must score what its study found: [messages]."""
    want = dict(((cell, c), v["objective"]) for cell, rs in record["committed"]["cells"].items() for c, v in rs.items())
    want.update((("benchmark", c), v["objective"]) for c, v in record["committed"]["benchmark"].items())
    return [f"{r['cell']} {r['controller']}: the overlay scores {r['objective']!r}, the study found "
            f"{want[(r['cell'], r['controller'])]!r}" for r in record["check"]["rows"]
            if (r["cell"], r["controller"]) in want and r["objective"] != want[(r["cell"], r["controller"])]]


def print_check(check):
    steps = ", ".join(f"x/{f:g}" for f in check["steps"])
    print(f"tune --check: per committed gain set, every gain alone stepped by {steps}, then {check['samples']} "
          f"samples, each gain x{check['factor']:g}^u, u uniform in [-1, 1]; largest improvement of the objective per "
          f"controller (target: at most {100 * check['target']:g} %):")
    print(f"  (in brackets: both values floored at the index's tie floor, {check['floor']:g} m)")
    for c, v in check["largest"].items():
        r = check["largest_floored"][c]
        print(f"  {c:10s} {100 * v['improvement']:6.2f} %  ({v['cell']})   [{100 * r['improvement']:.2f} %, {r['cell']}]")
    print("tune --check: " + ("converged" if check["converged"] else "NOT converged: raise the budget and retune"))


# ---------------------------------------------------------------------------------------------
# configs/TUNING.md, generated from the record

def pct(x):
    return f"{100 * x:.2f} %"


def procedure_lines(rec, lst):
    p, b = rec["procedure"], rec["procedure"]["budget_per_key"]
    cost = rec["cost"]
    L = ["## Procedure, the same for every controller and every cell", "",
         f"- Suite: the {len(p['suite'])} scenarios of `configs/suites/tuning/` ([suites/README.md](suites/README.md)):",
         "  " + ", ".join(f"`{os.path.basename(f)}`" for f in p["suite"]) + "; analytic plant, 20 s each.",
         "  Held out: the test suite (`configs/suites/test/`), on which the benchmark's verdict is",
         "  computed, and the MuJoCo plant.",
         "- Objective: the mean over the suite of the benchmark's primary index, the RMS Euclidean",
         "  position error from 5 s (m, [docs/benchmark.md](../docs/benchmark.md)). A failed run",
         f"  (divergence) scores {p['failed_run_score_m']:g} m, the divergence bound `limits.max_position_error`,",
         "  more than any complete run can score.",
         "- Cells: the factorial is controller x FTDO (on: `use_observer: true`, the estimate compensated",
         "  in the law; off) x structure (`paper`: the published constant second-layer weights, no",
         "  guidance; `extended`: `second_layer.heading_aligned: true` and",
         f"  `guidance.lateral_gain: {LATERAL_GAIN:g}`). Every cell is tuned on its own. The benchmark entries",
         "  are the extended structure with each controller's published observer use: " +
         ", ".join(f"{c} in {cell}" for c, cell in p["benchmark"].items()) + ".",
         "- Search, per controller, cell and seed (`tools/tune_search.py`), n = the number of searched gains:",
         f"  1. a log box [g0 / {p['box0']:g}, {p['box0']:g} g0] around each gain's code default g0; optuna's "
         f"({p['optuna']}) TPE",
         f"     sampler (multivariate, seeded) for {b['tpe']} n evaluations, the defaults first;",
         f"  2. Nelder-Mead (scipy {p['scipy']}) in the logarithms of the gains from the best, {b['nelder_mead']} n evaluations at most;",
         f"  3. a polish: rounds of {b['polish_per_round']} n random steps around the incumbent, up to x/2 and x/1.25",
         f"     alternately, until a x/2 round improves by less than {100 * b['polish_stop']:g} % (at most {b['polish_rounds']} rounds);",
         f"  4. a result within {100 * p['edge_margin']:g} % of the box's log-width from a bound widens that bound",
         f"     {p['widen']:g}x, and steps 1-3 run again from it (at most {p['max_widenings']} times).",
         f"  Every gain is rounded to {p['significant_digits']} significant digits before it is evaluated.",
         "- Seeds: every cell with seed " + str(p["seeds"][0]) + "; the benchmark entries with seeds " +
         ", ".join(map(str, p["seeds"])) + ", the best by the objective committed (`configs/tuning/benchmark.yaml`;",
         "  each seed's own in `configs/tuning/seeds/`). The factorial cells keep seed " + str(p["seeds"][0]) +
         " for every controller,",
         "  so within the factorial every controller had the same effort.",
         "- Searched: the gains below. Not searched, for anyone: structure (second-layer weights eta,",
         "  switching function and boundary layer, observer use, guidance gain) and ahftsmc's values fixed",
         "  by the paper's Table 2 (c2 = c3 = c5 = c6 = 2.5, c8 = 1.2, alpha_x = 2.1).",
         "- Frozen: the same gains for every scenario and both plants.",
         f"- Cost of this tuning: {cost['evaluations']} evaluations, the check's included ({cost['runs']} runs of "
         f"20 s simulated), {cost['cpu_s']:.0f} s of CPU time in the searches and checks, {cost['wall_s']:.0f} s wall "
         f"with {cost['jobs']} worker processes on a shared 2-core machine"
         + (f" (the last invocation; {cost['tasks_from_journal']} searches came from the journal of an earlier one)."
            if cost.get("tasks_from_journal") else "."), "",
         "| controller | searched gains n | evaluations per box, at most |", "|---|---|---|"]
    tuned = {r["controller"] for r in rec["studies"]}
    for c, sp in space(lst).items():
        if c in tuned:
            L.append(f"| {c} | {len(sp)} | {S.budget(len(sp), 1)['at_most']} |")
    untuned = [c for c in space(lst) if c not in tuned]
    if untuned:
        L += ["", "Not in this tuning (listed after it): " + ", ".join(untuned) + "; they run with their code "
              "defaults, their cells' keys set, until `tools/tune.py` is run again."]
    return L + [""]


def cell_lines(rec):
    prev = rec.get("previous") or {}
    L = ["## Result per cell (seed " + str(rec["procedure"]["seeds"][0]) + ")", "",
         "Objective in m. Previous gains: those committed before this tuning (random search on the paper's",
         "two scenarios by the whole-run RMSE x + y + theta), scored by today's objective.", "",
         "| cell | controller | objective, defaults | objective, previous gains | objective, tuned | evaluations "
         "| box widened | on an edge at the end | improvement over the last 20 % |", "|---|---|---|---|---|---|---|---|---|"]
    seed = rec["procedure"]["seeds"][0]
    for r in rec["studies"]:
        if r["seed"] != seed or r["cell"] not in rec["committed"]["cells"]:
            continue
        before = prev.get(r["cell"], {}).get(r["controller"])
        widened = "; ".join(f"{k} {side}" for b in r["boxes"][:-1] for k, side in b["edges"]) or "no"
        edge = ", ".join(f"{k} {side}" for k, side in r["edge_final"]) or "no"
        L.append(f"| {r['cell']} | {r['controller']} | {r['default']:.5g} | "
                 f"{'' if before is None else f'{before:.5g}'} | {r['best']:.5g} | {r['evaluations']} | {widened} | "
                 f"{edge} | {pct(r['improvement_last_20pct'])} |")
    return L + [""]


def seed_lines(rec):
    seeds = rec["procedure"]["seeds"]
    by = {(r["cell"], r["controller"], r["seed"]): r for r in rec["studies"]}
    L = ["## Benchmark entries over the tuning seeds", "",
         "| controller | cell | " + " | ".join(f"seed {s}" for s in seeds) + " | committed | spread (max - min) / min |",
         "|---|---|" + "---|" * len(seeds) + "---|---|"]
    best_by_seed = {s: {} for s in seeds}
    for c, cell in rec["procedure"]["benchmark"].items():
        vals = [by[(cell, c, s)]["best"] if (cell, c, s) in by else None for s in seeds]
        got = [v for v in vals if v is not None]
        for s, v in zip(seeds, vals):
            if v is not None:
                best_by_seed[s][c] = v
        com = rec["committed"]["benchmark"].get(c)
        spread = (max(got) - min(got)) / min(got) if got and min(got) > 0 else 0.0
        L.append(f"| {c} | {cell} | " + " | ".join("" if v is None else f"{v:.5g}" for v in vals) +
                 f" | {com['objective']:.5g} (seed {com['seed']}) | {pct(spread)} |")
    L.append("")
    firsts = {s: min(v, key=v.get) for s, v in best_by_seed.items() if v}
    L.append("Best benchmark entry by the tuning objective, per seed: " +
             ", ".join(f"seed {s}: {c}" for s, c in firsts.items()) +
             (" (the same for every seed)." if len(set(firsts.values())) == 1 else " (it differs between seeds)."))
    return L + [""]


def verdict_lines(rec):
    """Which benchmark entry is best on the tuning objective, with the previous gains and now."""
    L = ["## The benchmark entries on the tuning objective", ""]
    now = {c: v["objective"] for c, v in rec["committed"]["benchmark"].items()}
    before = (rec.get("previous") or {}).get("benchmark") or {}
    for label, vals in (("previous gains", before), ("tuned", now)):
        if vals:
            order = sorted(vals, key=lambda c: (vals[c], c))
            L.append(f"- {label}: " + ", ".join(f"{c} {vals[c]:.5g}" for c in order) + f" m (best: {order[0]}).")
    return L + [""]


def check_lines(rec):
    ch = rec["check"]
    steps = ch.get("steps")
    how = (f"every gain alone stepped up and down by {', '.join(f'x{f:g}' for f in steps)}, then "
           if steps else "")
    L = ["## Convergence check (`tools/tune.py --check`)", "",
         f"Per committed gain set (every cell and the benchmark entries): {how}{ch['samples']} samples, each gain",
         f"multiplied by {ch['factor']:g}^u with u uniform in [-1, 1] independently, the same objective. The largest",
         f"relative improvement found, per controller (target: at most {pct(ch['target'])}), unfloored; beside it",
         f"with both values floored at {ch['floor']:g} m (where the report floors both values of a ratio):", "",
         "| controller | largest improvement | in | found by | floored at the tie floor | in |",
         "|---|---|---|---|---|---|"]
    where = lambda v: v["cell"] if v["improvement"] > 0 else "-"  # a zero is reached in every cell
    found = {(r["cell"], r["controller"]): r.get("found_by", "-") for r in ch["rows"]}
    floored = ch.get("largest_floored") or ch.get("largest_raw")
    for c, v in ch["largest"].items():
        r = floored[c]
        by = found.get((v["cell"], c), "-") if v["improvement"] > 0 else "-"
        L.append(f"| {c} | {pct(v['improvement'])} | {where(v)} | {by} | {pct(r['improvement'])} | {where(r)} |")
    L += ["", "Converged by this target: " + ("yes" if ch["converged"] else "**no**") + ".",
          "The check probes steps and random points of up to x/2 around the committed gains: a converged "
          "neighbourhood, not a global optimum (the improvement over a search's last 20 %, above, says how far the "
          "search still moved).", ""]
    return L


def gains_lines(rec, lst):
    L = ["## Tuned gains (also in the configs)", ""]
    by = {(r["cell"], r["controller"], r["seed"]): r for r in rec["studies"]}
    for cell, rs in rec["committed"]["cells"].items():
        for c, v in rs.items():
            g = by[(cell, c, v["seed"])]["gains"]
            L.append(f"- {cell}, `{c}`: " + ", ".join(f"{k} = {x:g}" for k, x in g.items()))
    for c, v in rec["committed"]["benchmark"].items():
        g = by[(rec["procedure"]["benchmark"][c], c, v["seed"])]["gains"]
        L.append(f"- benchmark (seed {v['seed']}), `{c}`: " + ", ".join(f"{k} = {x:g}" for k, x in g.items()))
    return L + [""]


# the commit that froze the generated test suite (configs/suites/generator.yaml and generated/)
# before the realistic tuning began; tests/generate_suite_test.py checks they have not changed since
SUITE_FROZEN_AT = "95406a1"
REALISTIC_COMMAND = ("/usr/bin/python3 tools/tune.py --controllers all --conditions configs/conditions/realistic.yaml "
                     "--noise-seeds 1,2 --seeds 1 --out configs/tuning/realistic/benchmark.yaml "
                     "--record configs/tuning/realistic/record.json --journal configs/tuning/realistic/journal.jsonl")


def realistic_lines(rec, lst):
    """configs/TUNING.md's section on the second protocol's tuning, from its record."""
    p, cost = rec["procedure"], rec["cost"]
    n_runs = len(p["suite"]) * len(p["noise_seeds"])
    L = ["## The second protocol: the benchmark entries tuned under realistic conditions", "",
         "The verdict of the second protocol ([docs/benchmark.md](../docs/benchmark.md)) is judged under",
         f"`{p['conditions']}`; every controller's benchmark entry was tuned again under it, by the search",
         "above, once:", "", "    " + REALISTIC_COMMAND, "",
         "- Pre-registered: the generated test suite (`configs/suites/generated/`, from",
         f"  `configs/suites/generator.yaml`) was frozen in commit {SUITE_FROZEN_AT}, before this tuning began; its",
         "  results were not looked at until the tuning was final.",
         f"- Objective: the mean primary index over the {len(p['suite'])} tuning scenarios, each run once per noise seed "
         f"({', '.join(map(str, p['noise_seeds']))}):",
         f"  {n_runs} runs an evaluation, the same sensor noise for every evaluation (common random numbers), so",
         "  the objective is deterministic. A failed run scores 20 m; the conditions set lost_track at",
         "  0.5 m after the 5 s allowance.",
         f"- Seeds: {', '.join(map(str, p['seeds']))} for every controller. The first protocol tuned its benchmark entries with",
         "  seeds 1, 2, 3; this one with one seed, for all eight alike: mpc's evaluation costs about a hundred",
         "  times another's, and three seeds would not fit these machines.",
         f"- Budget: the search's (scale {p['budget_scale']:g}); cost: {cost['evaluations']} evaluations "
         f"({cost['runs']} runs of 20 s), {cost['cpu_s']:.0f} s of CPU in the searches, {cost['wall_s']:.0f} s wall"
         + (f" in the last invocation ({cost['tasks_from_journal']} searches from the journal)" if
            cost.get("tasks_from_journal") else "") + ".", "",
         "| controller | searched gains n | objective, defaults | objective, tuned | evaluations | box widened "
         "| on an edge at the end | improvement over the last 20 % | CPU s |", "|---|---|---|---|---|---|---|---|---|"]
    by = {r["controller"]: r for r in rec["studies"]}
    for c in space(lst):
        r = by.get(c)
        if r is None:
            continue
        widened = "; ".join(f"{k} {side}" for b in r["boxes"][:-1] for k, side in b["edges"]) or "no"
        edge = ", ".join(f"{k} {side}" for k, side in r["edge_final"]) or "no"
        L.append(f"| {c} | {r['keys']} | {r['default']:.5g} | {r['best']:.5g} | {r['evaluations']} | {widened} | "
                 f"{edge} | {pct(r['improvement_last_20pct'])} | {r['cpu_s']:.0f} |")
    missing = [c for c in space(lst) if c not in by]
    if missing:
        L += ["", "Not tuned yet: " + ", ".join(missing) + " (its search resumes from the journal's evaluations; until it "
              "ends the entry runs with its code defaults)."]
    ch = rec.get("check")
    if ch:
        L += ["", "Convergence check, the same as above under these conditions:", "",
              "| controller | largest improvement | found by | floored at the tie floor |", "|---|---|---|---|"]
        found = {r["controller"]: r.get("found_by", "-") for r in ch["rows"]}
        for c, v in ch["largest"].items():
            L.append(f"| {c} | {pct(v['improvement'])} | {found.get(c, '-') if v['improvement'] > 0 else '-'} | "
                     f"{pct(ch['largest_floored'][c]['improvement'])} |")
        L += ["", "Converged by the 2 % target: " + ("yes" if ch["converged"] else "**no**") + "."]
    L += ["", "Tuned gains: `configs/tuning/realistic/benchmark.yaml`.", ""]
    return L


def tuning_md(rec, lst):
    L = ["# How the controllers' gains were tuned", "",
         "Generated by `/usr/bin/python3 tools/tune.py` from `configs/tuning/record.json` (not part of",
         "`tools/run.sh`: the gains are committed in `configs/tuning/`, `configs/factorial/*.yaml` and",
         "`configs/paper/*.yaml`, and the same command with the same seeds reproduces them).",
         "`tools/tune.py --check` repeats the convergence check below.", ""]
    L += procedure_lines(rec, lst) + cell_lines(rec) + seed_lines(rec) + verdict_lines(rec) + check_lines(rec)
    L += gains_lines(rec, lst)
    if os.path.exists(REALISTIC_RECORD):
        L += realistic_lines(json.loads(read_text(REALISTIC_RECORD)), lst)
    elif os.path.exists(REALISTIC_JOURNAL):
        L += realistic_progress_lines(lst)
    return "\n".join(L)


def realistic_progress_lines(lst):
    """TUNING.md's section on the realistic retune while it runs: its command and the searches its
    journal holds (the record, and the full section, come when the last one ends)."""
    tasks = study_tasks(lst, [1], list(space(lst)), "configs/conditions/realistic.yaml", [1, 2])
    done = read_journals(REALISTIC_JOURNAL)
    L = ["## The second protocol: the benchmark entries tuned under realistic conditions (in progress)", "",
         "Every controller's benchmark entry is being tuned again under `configs/conditions/realistic.yaml`, by the",
         "search above with a coordinate polish at its end (procedure 2), the noise drawn from the same two seeds",
         "for every evaluation, one tuning seed for all eight:", "", "    " + REALISTIC_COMMAND, "",
         f"The generated test suite was frozen in commit {SUITE_FROZEN_AT}, before this tuning began; its results are",
         "not looked at until the tuning is final. The journal (`configs/tuning/realistic/`) resumes it, a search",
         "stopped part-way too. Finished so far:", "",
         "| controller | objective, defaults [m] | objective, tuned [m] | evaluations |", "|---|---|---|---|"]
    for t in tasks:
        r = done.get(task_key(run_study, t), (None,))[0]
        L.append(f"| {t['controller']} | " + (f"{r['default']:.5g} | {r['best']:.5g} | {r['evaluations']} |" if r else
                                             "not yet | | |"))
    return L + [""]


# ---------------------------------------------------------------------------------------------
# the modes

def tune_all(a, lst, seeds):
    originals = read_originals()
    wall0 = time.monotonic()
    old = json.loads(read_text(RECORD)) if os.path.exists(RECORD) else {}
    previous = old.get("previous") or previous_objectives(lst, a.jobs, a.journal)
    studies = pool_map(run_study, study_tasks(lst, seeds), a.jobs, "study", a.journal)
    cells, bench, per_seed = committed(studies, lst, seeds)
    texts = output_texts(originals, cells, bench, per_seed, lst)  # every text first, then the files
    for folder in (FACTORIAL_DIR, os.path.join(TUNING_DIR, "seeds")):
        for old_file in glob.glob(os.path.join(folder, "*.yaml")):
            if old_file not in texts:
                os.remove(old_file)
    write_files(texts)
    checks = pool_map(run_check, check_tasks(lst, {r["controller"] for r in studies}, realistic=False), a.jobs,
                      "check", a.journal)
    check = check_summary(checks)
    evaluations = sum(r["evaluations"] for r in studies) + sum(r.get("evaluations", S.CHECK_SAMPLES + 1) for r in checks)
    # CPU: the workers' own, per search and check (a resumed tuning counts what its journal kept)
    cost = {"wall_s": time.monotonic() - wall0, "cpu_s": sum(r["cpu_s"] for r in studies + checks),
            "jobs": a.jobs, "evaluations": evaluations, "runs": evaluations * len(SUITE),
            "tasks_from_journal": FROM_JOURNAL[0]}
    rec = make_record(a, lst, seeds, studies, cells, bench, previous, check, cost)
    for msg in consistency(rec):
        print("tune: WARNING: " + msg, flush=True)
    write_files({RECORD: json.dumps(rec, indent=1) + "\n",
                 os.path.join(ROOT, "configs", "TUNING.md"): tuning_md(rec, lst)})
    print_check(check)
    print("tune: wrote configs/tuning/, configs/TUNING.md, configs/factorial/*.yaml and the tuned blocks of "
          + ", ".join(os.path.relpath(p, ROOT) for p in WRITE_TO))


def from_record(a, lst):
    """The committed files again from configs/tuning/record.json's gains, nothing run (after the
    paper scenarios or the page's wording changed)."""
    rec = json.loads(read_text(RECORD))
    seeds = rec["procedure"]["seeds"]
    studies = [dict(r) for r in rec["studies"]]
    cells, bench, per_seed = committed(studies, lst, seeds)
    write_files(output_texts(read_originals(), cells, bench, per_seed, lst))
    write_files({os.path.join(ROOT, "configs", "TUNING.md"): tuning_md(rec, lst)})
    print("tune: wrote the configs from configs/tuning/record.json")
    return 0


def check_only(a, lst):
    """--check: the ideal tuning's committed sets and the realistic tuning's, each summarised on its
    own; with --force the summaries go into their records and configs/TUNING.md."""
    tasks = check_tasks(lst, ideal=() if a.check == "realistic" else None, realistic=a.check != "ideal")
    results = pool_map(run_check, tasks, a.jobs, "check")
    ideal = check_summary([r for r in results if r["cell"] != "realistic"]) if a.check != "realistic" else None
    if a.check == "realistic" and not any(r["cell"] == "realistic" for r in results):
        O.fail("tune", "--check realistic: the realistic tuning's gains and record are not written yet")
    real = [r for r in results if r["cell"] == "realistic"]
    if ideal:
        print_check(ideal)
    real_check = None
    if real:  # floored at the tie floor its conditions declare
        import yaml
        proc = json.loads(read_text(REALISTIC_RECORD))["procedure"]
        with open(os.path.join(ROOT, proc["conditions"])) as f:
            tie = (yaml.safe_load(f) or {}).get("metrics", {}).get("tie_floor", CHECK_FLOOR)
        real_check = check_summary(real, tie)
    if real_check:
        print("tune --check: the realistic tuning (configs/tuning/realistic/):")
        print_check(real_check)
    for path, check in ((RECORD, ideal), (REALISTIC_RECORD, real_check)):
        if check is None or not os.path.exists(path):
            continue
        rec = json.loads(read_text(path))
        same = rec.get("check") == json.loads(json.dumps(check))
        rel = os.path.relpath(path, ROOT)
        if a.force and not same:
            rec["check"] = check
            write_files({path: json.dumps(rec, indent=1) + "\n"})
            print(f"tune --check: wrote it into {rel}")
        else:
            print("tune --check: " + (f"the same as {rel}" if same else
                                       f"DIFFERS from {rel} (gains edited, or another build? --force records it)"))
    if a.force:
        write_files({os.path.join(ROOT, "configs", "TUNING.md"): tuning_md(json.loads(read_text(RECORD)), lst)})
    return 0 if (ideal is None or ideal["converged"]) and (real_check is None or real_check["converged"]) else 1


def tune_only(a, lst, seeds):
    """--controllers: their benchmark entries alone, the same procedure, under --conditions with
    --noise-seeds if given; the best over the seeds into --out (an overlay to add after
    configs/tuning/benchmark.yaml), the searches and their cost into --record. Nothing committed
    is touched unless those name it."""
    only = [c["name"] for c in wmr_list.controllers(lst)] if a.controllers == "all" else \
        [c for c in a.controllers.split(",") if c]
    for c in only:
        wmr_list.entry(lst, c)  # a clear error for an unknown name
    cond = os.path.relpath(os.path.abspath(a.conditions), ROOT) if a.conditions else None
    noise = [int(n) for n in a.noise_seeds.split(",")] if a.conditions else None
    wall0 = time.monotonic()
    tasks = study_tasks(lst, seeds, only, cond, noise)
    studies = pool_map(run_study, tasks, a.jobs, "study", a.journal)
    if SHARD[0]:  # an array task: its searches are in its journal; the finishing run writes the files
        return 0
    missing = [t["controller"] for t, r in zip(tasks, studies) if r is None]
    if missing:
        O.fail("tune", f"no result for {', '.join(missing)}")
    _, bench, _ = committed(studies, lst, seeds)
    cells = benchmark(lst)
    under = f" under {cond}, noise seeds {','.join(map(str, noise))}" if cond else ""
    head = [f"# Benchmark entries tuned by tools/tune.py --controllers {a.controllers} (seeds "
            f"{','.join(map(str, seeds))}){under}:",
            "#   " + ", ".join(f"{c} {r['best']:.5g} m (seed {r['seed']})" for c, r in bench.items())]
    text = overlay_file(head, {c: cells[c] for c in bench}, bench, lst)
    O.write_text(O.output_file("tune", a.out, a.force, a.wmr), text)  # checked again: it may have appeared
    if a.record:
        evaluations = sum(r["evaluations"] for r in studies)
        runs_per = len(SUITE) * (len(noise) if noise else 1)
        rec = {"procedure": {"controllers": only, "seeds": seeds, "conditions": cond, "noise_seeds": noise,
                             "suite": [os.path.basename(f) for f in SUITE], "budget_scale": a.scale,
                             "budget": {c: S.budget(len(space(lst)[c]), S.PROCEDURE if cond else 1) for c in only},
                             "procedure": S.PROCEDURE if cond else 1,
                             "optuna": optuna_version(), "scipy": scipy_version()},
               "studies": studies,
               "cost": {"evaluations": evaluations, "runs": evaluations * runs_per,
                        "cpu_s": sum(r["cpu_s"] for r in studies), "wall_s": time.monotonic() - wall0,
                        "jobs": a.jobs, "tasks_from_journal": FROM_JOURNAL[0]}}
        O.write_text(O.output_file("tune", a.record, a.force, a.wmr, "--record"), json.dumps(rec, indent=1) + "\n")
    print(f"tune: wrote {a.out}" + (f" and {a.record}" if a.record else ""))
    return 0


def preflight():
    """The tuning suite loads here first: a bad scenario is its file:line message (exit 2), not a
    worker's traceback; the module is the one the workers will import."""
    wmr = wmr_module()
    for f in SUITE:
        try:
            wmr.load_scenario(f)
        except wmr.ConfigError as e:
            O.fail("tune", str(e))


REALISTIC_JOURNAL = os.path.join(REALISTIC_DIR, "journal.jsonl")


def journal_done(lst):
    """The controllers whose realistic search (REALISTIC_COMMAND's) its journal holds."""
    tasks = study_tasks(lst, [1], list(space(lst)), "configs/conditions/realistic.yaml", [1, 2])
    done = read_journals(REALISTIC_JOURNAL) if os.path.exists(REALISTIC_JOURNAL) else {}
    return {t["controller"] for t in tasks if task_key(run_study, t) in done}


def check_protocol_args(ap, a):
    """The second protocol's and the array tasks' options, before anything runs."""
    if (a.conditions or a.record) and not a.controllers:
        ap.error("--conditions and --record go with --controllers")
    for var, what in (("TUNE_THREADS", "threads"), ("TUNE_PROCESSES", "worker processes")):
        if not re.fullmatch(r"\d*", os.environ.get(var, "")):
            ap.error(f"{var}={os.environ[var]!r}: a whole number of {what} an evaluation runs on")
    if a.task:
        m = re.fullmatch(r"(\d+)/(\d+)", a.task)
        if not m or not int(m.group(2)) > int(m.group(1)):
            ap.error("--task takes K/N with 0 <= K < N, e.g. 3/8")
        if not (a.controllers and a.journal):
            ap.error("--task needs --controllers and --journal (the journal is where the tasks meet)")
        SHARD[0] = (int(m.group(1)), int(m.group(2)))
    if a.conditions:
        if not re.fullmatch(r"\d+(,\d+)*", a.noise_seeds or "") or len({int(n) for n in a.noise_seeds.split(",")}) != \
                len(a.noise_seeds.split(",")):
            ap.error("--noise-seeds takes distinct integers, e.g. 1,2")
        try:
            wmr_module().load_scenario(SUITE[0], overlays=[a.conditions])
        except wmr_module().ConfigError as e:
            O.fail("tune", str(e))
        if os.path.relpath(os.path.abspath(a.conditions), ROOT).startswith(".."):
            O.fail("tune", f"--conditions {a.conditions}: a condition set of this repository (configs/conditions/), "
                           "so the journal names it the same on every machine")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    wmr_list.add_argument(ap)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    ap.add_argument("--seeds", default="1,2,3", help="tuning seeds: every cell the first, the benchmark entries all")
    ap.add_argument("--check", nargs="?", const="all", choices=("all", "ideal", "realistic"),
                    help="single-gain steps and 100 local samples around every committed gain set (ideal: the first "
                         "protocol's sets only; realistic: the realistic retune's only; the other's record is kept)")
    ap.add_argument("--controllers", help="tune only these controllers' benchmark entries (or all) into --out")
    ap.add_argument("--conditions", help="with --controllers: a condition set (overlay) every evaluation runs under")
    ap.add_argument("--noise-seeds", default="1,2",
                    help="with --conditions: sensors.seed values, each scenario run once per seed (common random numbers)")
    ap.add_argument("--record", help="with --controllers: write the searches and their cost as JSON to this file")
    ap.add_argument("--realistic-pending", action="store_true",
                    help="print the controllers the realistic tuning (configs/tuning/realistic/) has not tuned yet, "
                         "exit 3 if any (tools/run.sh asks before the second protocol's verdict)")
    ap.add_argument("--out", help="with --controllers: the overlay file to write (an existing file needs --force)")
    O.add_force(ap)
    ap.add_argument("--show", action="store_true", help="print the plan derived from `wmr list`, run nothing")
    ap.add_argument("--journal", help="append each finished search to this file; a rerun resumes from it")
    ap.add_argument("--task", help="K/N: an array task (tools/slurm/tune.sbatch): with --controllers and --journal, run "
                                   "the searches i with i %% N == K into JOURNAL.task-K and write nothing else")
    ap.add_argument("--from-record", action="store_true", help="write the configs from record.json, run nothing")
    ap.add_argument("--scale", type=float, default=1.0, help="multiply the budget per gain (the record says so)")
    a = ap.parse_args()
    # the workers import the module of the build the binary belongs to
    if not os.environ.get("WMR_PYTHON"):
        # the real binary's folder (a bare name is looked up on PATH, as the shell would)
        binary = shutil.which(a.wmr) if os.sep not in a.wmr else a.wmr
        os.environ["WMR_PYTHON"] = os.path.join(os.path.dirname(os.path.realpath(binary or a.wmr)), "python")
    if not a.scale > 0:
        ap.error("--scale must be > 0")
    S.scale_budget(a.scale)
    lst = wmr_list.load(a.wmr)
    seeds = [int(s) for s in a.seeds.split(",") if s]
    if not seeds or len(set(seeds)) != len(seeds):
        ap.error("--seeds takes distinct integers, e.g. 1,2,3")
    if a.show:
        print(json.dumps(plan(lst), indent=1))
        return 0
    if a.realistic_pending:  # the record once written, else the searches its journal has finished
        done = tuned_in(REALISTIC_RECORD) if os.path.exists(REALISTIC_BENCHMARK) else journal_done(lst)
        pending = [c for c in space(lst) if c not in done]
        print(",".join(pending))
        return 3 if pending else 0
    preflight()
    if a.check:
        return check_only(a, lst)
    if a.from_record:
        return from_record(a, lst)
    check_protocol_args(ap, a)
    if a.controllers:
        if not a.out:
            ap.error("--controllers needs --out FILE")
        if a.task:  # an array task writes only its journal: the finishing run checks and writes --out
            return tune_only(a, lst, seeds)
        O.output_file("tune", a.out, a.force, a.wmr)  # refused before any search, as the CLI does
        if a.record:
            O.output_file("tune", a.record, a.force, a.wmr, "--record")
        return tune_only(a, lst, seeds)
    tune_all(a, lst, seeds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
