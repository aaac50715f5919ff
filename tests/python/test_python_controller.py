# Controllers written in Python run through the same runner as the C++ laws: hsmc's law written
# in Python gives hsmc's time series exactly; an exception stops the run cleanly.
import numpy as np
import pytest

import wmr
from hsmc_law import PyHsmc


def assert_same_series(a, b):
    assert a.column_names == b.column_names
    for n in a.column_names:
        assert np.array_equal(a.columns[n], b.columns[n]), n


@pytest.mark.parametrize("plant,sets", [("analytic", {}), ("mujoco", {"time.duration": 4})])
def test_python_hsmc_gives_hsmc_time_series(sine, plant, sets):
    s = sine.with_sets(sets)
    ref = wmr.run(s, plant=plant, controller="hsmc")
    mine = wmr.run(s, plant=plant, controller=PyHsmc())
    assert mine.complete and mine.controller == "pyhsmc"
    assert_same_series(mine, ref)
    m, r = dict(mine.metrics), dict(ref.metrics)
    assert m.pop("python_controller") == {"module": "hsmc_law", "class": "PyHsmc"}  # what ran, recorded
    assert mine.scenario.controller == "python:hsmc_law:PyHsmc"
    for d in (m, r):
        del d["timing"], d["controller"], d["second_layer_denominator_min"]
    assert m == r


def test_python_hsmc_with_the_observer(line):
    s = line.with_sets({"controllers.hsmc.use_observer": True, "time.duration": 8})
    ref = wmr.run(s, controller="hsmc")
    mine = wmr.run(s, controller=PyHsmc)  # a class is instantiated without arguments
    assert np.abs(mine.columns["dhat_x"]).max() > 0
    assert_same_series(mine, ref)


class Recorder(wmr.Controller):
    uses_observer = True

    def __init__(self):
        self.calls, self.applied_inputs, self.scenarios = [], [], []

    def reset(self, scenario):
        self.scenarios.append(scenario)

    def compute(self, ctx):
        self.calls.append((ctx.t, ctx.dt, ctx.state.x, ctx.ref.x, ctx.dhat, ctx.e1))
        return 100.0, 0.0  # saturated: applied() sees the clamp

    def applied(self, u1, u2):
        self.applied_inputs.append((u1, u2))


def test_context_hooks_and_saturation(line):
    c = Recorder()
    r = wmr.run(line.with_sets({"time.duration": 0.01}), controller=c)
    assert [s.name for s in c.scenarios] == ["paper-line"]
    t, dt, x, xd, dhat, e1 = c.calls[0]
    assert (t, dt, x, xd, dhat) == (0.0, 0.001, 0.0, 0.0, (0.0, 0.0, 0.0)) and len(e1) == 3
    assert len(c.calls) == 10 and len(c.applied_inputs) == 10
    assert c.applied_inputs[0] == (6.0, 0.0)  # two wheels at the 3 N m limit
    assert r.columns["u1"][0] == 100.0 and r.columns["saturated"][0] == 1.0


class Failing(wmr.Controller):
    name = "failing"

    def compute(self, ctx):
        if ctx.t >= 0.5:
            helper_that_fails(ctx.t)
        return 0.1, 0.0


def helper_that_fails(t):
    raise RuntimeError("law broke at t = %g" % t)


@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
def test_exception_in_compute_is_the_failure(line, plant, tmp_path):
    r = wmr.run(line, plant=plant, controller=Failing())
    assert not r.complete and r.failure_time == 0.5
    assert r.failure.startswith("Traceback (most recent call last):")
    assert "helper_that_fails" in r.failure and r.failure.endswith("RuntimeError: law broke at t = 0.5")
    assert r.columns["t"][-1] == pytest.approx(0.49) and r.metrics["failure"] == r.failure
    r.save(tmp_path / "out")
    assert '"complete": false' in (tmp_path / "out/metrics.json").read_text()


@pytest.mark.parametrize("out,message", [((1.0,), "must return two numbers"), ("ab", "must return two numbers"),
                                         (None, "must return two numbers"), ((1.0, "x"), "must return two numbers")])
def test_bad_return_values(line, out, message):
    class Bad(wmr.Controller):
        def compute(self, ctx):
            return out

    r = wmr.run(line, controller=Bad())
    assert not r.complete and r.failure_time == 0.0 and message in r.failure and "TypeError" in r.failure


class Unconvertible:
    def __float__(self):
        raise ZeroDivisionError("no float here")


@pytest.mark.parametrize("out,message", [((10 ** 400, 0.0), "OverflowError"),
                                         ((Unconvertible(), 0.0), "ZeroDivisionError: no float here"),
                                         ((0.0, Unconvertible()), "ZeroDivisionError: no float here"),
                                         ([object(), Unconvertible()], "TypeError: Bad.compute() must return two")])
def test_a_conversion_error_is_kept(line, out, message):
    class Bad(wmr.Controller):
        def compute(self, ctx):
            return out

    r = wmr.run(line, controller=Bad())
    assert not r.complete and r.failure_time == 0.0 and r.failure.splitlines()[-1].startswith(message), r.failure


def test_nan_output_stops_like_a_cpp_law(line):
    class Nan(wmr.Controller):
        def compute(self, ctx):
            return float("nan"), 0.0

    r = wmr.run(line, controller=Nan())
    assert r.failure == "controller output u1 is not finite"


def test_log_columns(line):
    class Logs(wmr.Controller):
        def __init__(self):
            self.k = 0

        def compute(self, ctx):
            self.k += 1
            return 0.0, 0.0

        def log_columns(self):
            return ["calls", "twice"]

        def log_values(self):
            return [self.k, 2 * self.k]

    r = wmr.run(line.with_sets({"time.duration": 0.05}), controller=Logs())
    assert r.column_names[len(wmr.base_columns()):][:2] == ["calls", "twice"]
    assert list(r.columns["calls"]) == [1, 11, 21, 31, 41, 50] and list(r.columns["twice"]) == [2, 22, 42, 62, 82, 100]


def test_log_values_errors_stop_the_run(line):
    class Short(wmr.Controller):
        def compute(self, ctx):
            return 0.0, 0.0

        def log_columns(self):
            return ["a", "b"]

        def log_values(self):
            return [1.0]

    r = wmr.run(line, controller=Short())
    assert not r.complete and "log_values() must return 2 numbers" in r.failure


@pytest.mark.parametrize("cols,message", [(["x"], "base column"), (["a", "a"], "named twice"), (["v_lat"], "plant"),
                                          (["a,b"], "letters")])
def test_log_column_names_are_checked(line, cols, message):
    class Cols(wmr.Controller):
        def compute(self, ctx):
            return 0.0, 0.0

        def log_columns(self):
            return cols

    with pytest.raises(ValueError, match=message):
        wmr.run(line, controller=Cols())


@pytest.mark.parametrize("plants,column", [(["analytic"], "v_lat"), (None, "slip_r")])
def test_a_plant_column_clash_raises_in_compare_as_in_run(line, plants, column, tmp_path):
    class Cols(wmr.Controller):
        def compute(self, ctx):
            return 0.0, 0.0

        def log_columns(self):
            return [column]

        def log_values(self):
            return [0.0]

    with pytest.raises(ValueError, match=f"log column '{column}' is a column of the"):
        wmr.compare([line.with_sets({"time.duration": 1})], controllers=["hsmc", Cols], plants=plants,
                    out=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_a_listed_controller_name_is_refused(line):
    class hsmc(wmr.Controller):  # noqa: N801
        def compute(self, ctx):
            return 0.0, 0.0

    class Named(hsmc):
        name = "ahftsmc"

    for c in (hsmc, Named(), Named):
        with pytest.raises(ValueError, match="is the name of a listed controller"):
            wmr.run(line, controller=c)
        with pytest.raises(ValueError, match="is the name of a listed controller"):
            wmr.compare([line], controllers=[c])


def test_a_failing_ghost_warns_and_the_run_goes_on(line, tmp_path):
    s = line.with_sets({"time.duration": 1, "video.width": 64, "video.height": 48})
    with pytest.warns(UserWarning, match="ghost stopped early: RuntimeError: law broke at t = 0.5"):
        r = wmr.run(s, plant="mujoco", controller=Failing(), video=tmp_path / "v.mp4")
    assert not r.complete and r.failure_time == 0.5 and (tmp_path / "v.mp4").stat().st_size > 0


def test_not_a_controller(line):
    with pytest.raises(TypeError):
        wmr.run(line, controller=42)
    r = wmr.run(line, controller=wmr.Controller)
    assert not r.complete and "NotImplementedError: Controller.compute(ctx) must return (u1, u2)" in r.failure
