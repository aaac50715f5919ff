# run_many runs jobs in parallel with the results wmr.run gives; Scenario and Result pickle whole,
# so runs can go to other processes (multiprocessing) and back.
import multiprocessing
import pickle

import numpy as np
import pytest

import wmr
from hsmc_law import PyHsmc


def short(s):
    return s.with_sets({"time.duration": 2})


def test_run_many_equals_run(line, sine):
    jobs = [(short(line), "analytic", "hsmc"), {"scenario": short(sine), "plant": "mujoco", "controller": "kanayama"},
            (short(sine), None, PyHsmc), short(line)]
    seen = []
    results = wmr.run_many(jobs, workers=2, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 4), (2, 4), (3, 4), (4, 4)]
    expected = [wmr.run(short(line), plant="analytic", controller="hsmc"),
                wmr.run(short(sine), plant="mujoco", controller="kanayama"),
                wmr.run(short(sine), controller=PyHsmc()), wmr.run(short(line))]
    for got, want in zip(results, expected):
        assert got.complete and got.controller == want.controller and got.plant == want.plant
        assert np.array_equal(got.table, want.table)
    assert results[2].scenario.controller == "python:hsmc_law:PyHsmc"


def test_run_many_checks_every_job_first(line):
    with pytest.raises(ValueError, match="job 1: unknown plant 'moon'"):
        wmr.run_many([(line, "analytic", "hsmc"), (line, "moon")])
    with pytest.raises(TypeError, match="progress must be callable"):  # before any run, not after the first
        wmr.run_many([line], progress=3)
    with pytest.raises(ValueError, match="job 1: unknown key 'plan'"):
        wmr.run_many([line, {"scenario": line, "plan": "mujoco"}])
    with pytest.raises(wmr.ConfigError):
        wmr.run_many([line.with_sets({"time.duration": -1})])


def test_a_progress_error_stops_the_runs(line):
    long = line.with_sets({"time.duration": 100000, "time.log_period": 1})

    def boom(done, total):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        wmr.run_many([line.with_sets({"time.duration": 0.01}), long], workers=1, progress=boom)
    assert wmr.run(line.with_sets({"time.duration": 1})).complete  # the stop request is cleared


def test_scenario_and_result_pickle(sine, tmp_path):
    s = sine.with_sets({"time.duration": 1, "plant.constraint": "as_printed"})
    back = pickle.loads(pickle.dumps(s))
    assert back.to_yaml() == s.to_yaml() and back.sets == s.sets and back.file == s.file
    r = wmr.run(s, controller=PyHsmc())
    again = pickle.loads(pickle.dumps(r))
    assert again.column_names == r.column_names and np.array_equal(again.table, r.table)
    assert again.metrics == r.metrics and again.complete == r.complete and repr(again) == repr(r)
    again.save(tmp_path / "a")
    r.save(tmp_path / "b")
    for f in ("timeseries.csv", "scenario.yaml", "metrics.json"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes()
    failed = wmr.run(s.with_sets({"limits.max_speed": 0.01}))
    assert pickle.loads(pickle.dumps(failed)).failure == failed.failure


def test_result_pickles_its_metrics_by_index_name_and_old_pickles_load(sine):
    r = wmr.run(sine.with_sets({"time.duration": 6}), controller="hsmc")
    state = list(r.__getstate__())
    names = [i["name"] for i in wmr.describe()["indices"]]
    assert list(state[7]) == names  # every index of the registry, in its order

    def old(m):  # the positional tuple a Result pickled as before the index registry
        ax = lambda b: tuple(m[f"{b}_{k}"] for k in ("rmse", "ise", "iae", "max_abs", "settling_time"))
        return ([ax("x"), ax("y"), ax("theta")], ax("position"), ax("heading"), m["position_rmse_settled"],
                m["control_effort"], m["chattering"], m["saturation_fraction"], int(m["steps"]), m["simulated_time"])

    state[7], state[8] = old(state[7]), old(state[8])
    back = wmr.Result.__new__(wmr.Result)
    back.__setstate__(tuple(state))
    assert back.metrics == r.metrics


def in_another_process(scenario):
    import wmr as w  # noqa: F401 (the child imports the module anew)
    return w.run(scenario, controller="hsmc")


def test_runs_in_other_processes(line):
    s = line.with_sets({"time.duration": 1})
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        results = pool.map(in_another_process, [s, s])
    here = wmr.run(s, controller="hsmc")
    for r in results:
        assert np.array_equal(r.table, here.table)
