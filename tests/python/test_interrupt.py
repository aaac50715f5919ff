# Ctrl-C inside a run raises KeyboardInterrupt, writes nothing, and the next run is unaffected.
import os
import signal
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
