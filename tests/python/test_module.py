# What users expect of a module: one version with the CLI, signatures and docstrings for help()
# and inspect, readable reprs, run(check=True), pandas on demand, and a clear message when it is
# imported by a Python it was not built for.
import inspect
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import wmr


def test_version_is_the_clis(cli):
    out = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["wmr", wmr.__version__] and wmr.__version__.count(".") == 2


PUBLIC = [wmr.load_scenario, wmr.parse_scenario, wmr.run, wmr.compare, wmr.run_many, wmr.controllers, wmr.plants,
          wmr.base_columns, wmr.describe, wmr.Simulation, wmr.Simulation.reset, wmr.Simulation.step,
          wmr.Simulation.result, wmr.Simulation.render, wmr.Result.save, wmr.Result.to_pandas, wmr.Scenario.with_sets,
          wmr.Scenario.to_yaml, wmr.Scenario.get, wmr.Comparison.table, wmr.Comparison.save, wmr.Env, wmr.Env.reset,
          wmr.Env.step, wmr.model.Model, wmr.model.Model.f, wmr.model.Model.jacobians, wmr.model.Reference,
          wmr.model.Reference.heading, wmr.Controller.compute]


@pytest.mark.parametrize("fn", PUBLIC, ids=lambda f: f.__qualname__)
def test_signatures_and_docstrings(fn):
    sig = inspect.signature(fn)
    assert inspect.getdoc(fn), fn
    if fn is wmr.run:  # the signature tools (tools/tune.py) rely on, extended at the end only
        assert list(sig.parameters)[:5] == ["scenario", "plant", "controller", "video", "force"]
        assert sig.parameters["check"].default is False


def test_help_shows_the_signature(capsys):
    help(wmr.run)
    assert "run(scenario, plant=None, controller=None, video=None, force=False, check=False)" in capsys.readouterr().out


def test_run_takes_a_path_and_check_raises(source, line):
    path = source / "configs/paper/line.yaml"
    for p in (str(path), path):
        assert wmr.run(p, controller="hsmc").scenario.name == "paper-line"
    with pytest.raises(wmr.RunFailed, match="paper-line: hsmc on analytic stopped at t = .*max_speed") as e:
        wmr.run(line.with_sets({"limits.max_speed": 0.01}), check=True)
    assert e.value.result.complete is False and e.value.failure == e.value.result.failure
    assert wmr.run(line.with_sets({"time.duration": 1}), check=True).complete
    with pytest.raises(TypeError, match="scenario must be a path"):
        wmr.run(3)


def test_a_python_scenario_needs_its_controller(line, tmp_path):
    class Mine(wmr.Controller):
        def compute(self, ctx):
            return 0.0, 0.0

    r = wmr.run(line.with_sets({"time.duration": 0.1}), controller=Mine())
    r.save(tmp_path / "run")
    s = wmr.load_scenario(tmp_path / "run/scenario.yaml")
    assert s.controller.startswith("python:") and s.controller.endswith(":test_a_python_scenario_needs_its_controller"
                                                                        ".<locals>.Mine")
    with pytest.raises(ValueError, match="the Python controller .*Mine .*only Python can run"):
        wmr.run(s)
    assert wmr.run(s, controller=Mine()).complete and wmr.run(s, controller="hsmc").complete


def test_reprs(line):
    r = wmr.run(line.with_sets({"limits.max_speed": 0.01}))
    text = repr(r)
    assert text.startswith("<wmr.Result paper-line: hsmc on analytic, ") and "incomplete at t = " in text
    assert text.endswith(">") and len(text) < 200
    assert repr(line).startswith("<wmr.Scenario 'paper-line' from ")
    assert repr(wmr.Simulation(line)).startswith("<wmr.Simulation 'paper-line' on analytic, t = 0 s of 20 s")


def test_to_pandas(line):
    pandas = pytest.importorskip("pandas")
    r = wmr.run(line.with_sets({"time.duration": 1}))
    df = r.to_pandas()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == r.column_names and len(df) == 101
    assert np.array_equal(df["ex"].to_numpy(), r.columns["ex"])
    df.loc[0, "ex"] = 99.0  # a copy: the result does not change
    assert r.columns["ex"][0] != 99.0


def child(code, env=None):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, **(env or {})))


def test_another_python_hears_which_one_to_use():
    # A Python of the same version elsewhere (pyenv, conda) without numpy: simulated by an
    # interpreter whose prefix is not the one built for and a numpy that cannot be imported
    here = os.path.dirname(wmr.__file__)
    code = ("import sys, wmr; sys.modules['numpy'] = None; "
            "wmr._check_interpreter('/usr/bin/python3', '3.11.2', '/nowhere', %r)" % here)
    p = child(code)
    assert p.returncode != 0
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: wmr is built for /usr/bin/python3 (Python 3.11.2, prefix /nowhere)")
    assert "cannot import numpy" in last and "PYTHONPATH=" + here + " /usr/bin/python3" in last
    # a Python of another version finds only the file that says so
    p = child("import runpy; runpy.run_path(%r)" % os.path.join(here, "wmr.py"))
    assert "ImportError: wmr is built for " in p.stderr and "which cannot load it" in p.stderr


def test_other_pythons_on_this_machine():
    # every other python3 on the PATH (pyenv, conda) imports wmr or says which Python to use
    here = os.path.dirname(wmr.__file__)
    seen = set()
    for d in os.environ.get("PATH", "").split(os.pathsep):
        exe = os.path.join(d, "python3")
        if not os.access(exe, os.X_OK) or os.path.realpath(exe) in seen:
            continue
        seen.add(os.path.realpath(exe))
        p = subprocess.run([exe, "-c", "import wmr; wmr.run"], capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=here))
        assert p.returncode == 0 or "ImportError: wmr is built for " in p.stderr, (exe, p.stderr)
