# Ctrl-C inside a run raises KeyboardInterrupt, writes nothing, and the next run is unaffected.
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import wmr


def long(scenario):
    return scenario.with_sets({"time.duration": 100000, "time.log_period": 1})


def test_ctrl_c_in_a_cpp_run(line):
    s = long(line)  # about a minute of work: the signal comes well inside the run
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        wmr.run(s)
    timer.join()
    assert time.monotonic() - t0 < 30
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert wmr.run(line.with_sets({"time.duration": 1})).complete  # the stop request is cleared


class KillsItself(wmr.Controller):
    sent = False

    def compute(self, ctx):
        if ctx.t >= 0.2 and not self.sent:
            self.sent = True
            os.kill(os.getpid(), signal.SIGINT)
        return 0.0, 0.0


@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
def test_ctrl_c_in_a_python_controller(line, plant):
    with pytest.raises(KeyboardInterrupt):
        wmr.run(long(line), plant=plant, controller=KillsItself())
    assert wmr.run(line.with_sets({"time.duration": 1}), plant=plant).complete


def test_ctrl_c_during_a_video_writes_nothing(line, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        wmr.run(long(line).with_sets({"video.width": 64, "video.height": 48}), plant="mujoco", controller=KillsItself(),
                video=tmp_path / "v.mp4")
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_in_compare(line, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        wmr.compare([long(line)], controllers=["hsmc", KillsItself], plants=["analytic"], out=tmp_path / "cmp")
    assert list(tmp_path.iterdir()) == []


def test_a_user_handler_decides(line):
    seen = []
    old = signal.signal(signal.SIGINT, lambda sig, frame: seen.append(sig))
    try:
        r = wmr.run(long(line), controller=KillsItself())
    finally:
        signal.signal(signal.SIGINT, old)
    assert seen == [signal.SIGINT] and not r.complete and r.failure.startswith("interrupted by signal 2")


class Zero(wmr.Controller):
    def compute(self, ctx):
        return 0.0, 0.0


class RaisesKeyboardInterrupt(wmr.Controller):
    def compute(self, ctx):
        if ctx.t >= 0.2:
            raise KeyboardInterrupt  # no signal: the code itself
        return 0.0, 0.0


def test_a_keyboard_interrupt_from_the_code_is_reraised_by_run_and_compare(line):
    with pytest.raises(KeyboardInterrupt):
        wmr.run(long(line), controller=RaisesKeyboardInterrupt())
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):  # and the other cells stop, as on Ctrl-C
        wmr.compare([long(line)], controllers=["hsmc", RaisesKeyboardInterrupt], plants=["analytic"], jobs=2)
    assert time.monotonic() - t0 < 30
    assert wmr.run(line.with_sets({"time.duration": 1})).complete  # the stop request is cleared


def test_compare_writes_nothing_when_a_user_handler_does_not_raise(line, tmp_path):
    seen = []
    old = signal.signal(signal.SIGINT, lambda sig, frame: seen.append(sig))
    try:
        with pytest.warns(UserWarning, match="is not written"):
            # the Python cells run one after another: Zero's comes after the signal, so it never starts
            c = wmr.compare([long(line)], controllers=[KillsItself, Zero, "hsmc"], plants=["analytic"], jobs=1,
                            out=tmp_path / "cmp")
    finally:
        signal.signal(signal.SIGINT, old)
    assert seen == [signal.SIGINT] and list(tmp_path.iterdir()) == []
    mine, zero, hsmc = c.runs
    assert mine.failure.startswith("interrupted by signal 2")
    assert zero.failure == "not run: interrupted by signal 2 before it started"
    assert not hsmc.complete  # it ran beside them (C++ laws run on their own threads) and stopped too
    with pytest.raises(ValueError, match="never started"):  # a cell that did not run has no directory
        zero.save(tmp_path / "zero")
    assert list(tmp_path.iterdir()) == []


# A SIGINT the process ignores stays ignored during a run (a multiprocessing worker, a background
# job), and a default one still terminates: in a subprocess, which sends itself SIGINT mid-run.
CHILD = """
import os, signal, sys
import wmr
signal.signal(signal.SIGINT, getattr(signal, sys.argv[1]))

class KillsItself(wmr.Controller):
    sent = False
    def compute(self, ctx):
        if ctx.t >= 0.2 and not self.sent:
            self.sent = True
            os.kill(os.getpid(), signal.SIGINT)
        return 0.0, 0.0

s = wmr.load_scenario(sys.argv[2], sets={"time.duration": 2})
r = wmr.run(s, controller=KillsItself())
c = wmr.compare([s], controllers=[KillsItself, "hsmc"], plants=["analytic"], jobs=2)
print(r.complete, [x.complete for x in c.runs], signal.getsignal(signal.SIGINT) == getattr(signal, sys.argv[1]))
"""


def child(source, disposition):
    env = dict(os.environ, PYTHONPATH=os.path.dirname(wmr.__file__))
    return subprocess.run([sys.executable, "-c", CHILD, disposition, str(source / "configs/paper/line.yaml")],
                          capture_output=True, text=True, timeout=120, env=env)


def test_an_ignored_sigint_stays_ignored(source):
    p = child(source, "SIG_IGN")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split("\n")[0] == "True [True, True] True"


def test_a_default_sigint_still_terminates(source):
    p = child(source, "SIG_DFL")
    assert p.returncode == -signal.SIGINT and p.stdout == "", (p.returncode, p.stdout, p.stderr)


def test_ctrl_c_in_sweep_while_validating_and_while_running(source, tmp_path):
    # validating 100000 MuJoCo draws (each model checked) takes minutes: the signal comes inside it, and
    # nothing is written (the stop inside the validation itself was seen by hand: 3 s after the signal)
    spec = tmp_path / "many.yaml"
    spec.write_text(f"name: many\nbase: {source / 'configs/paper/line.yaml'}\nplants: [mujoco]\ndraws: 100000\nseed: 1\n"
                    "vary:\n  - {key: uncertainty.mass_scale, uniform: [0.9, 1.1]}\n")
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wmr.sweep(spec, "hsmc", out=tmp_path / "sw")
    timer.join()
    with pytest.raises(KeyboardInterrupt):  # and inside a draw's runs
        wmr.sweep(source / "configs/sweeps/paper-robustness.yaml", [KillsItself()], plants="analytic", draws=1,
                  out=tmp_path / "sw2")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["many.yaml"]  # nothing written
