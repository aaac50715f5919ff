# Hostile inputs to the module: paths as bytes and non-UTF-8 names go where they name, a
# controller's odd return values and SystemExit are not taken for inputs or swallowed, names the
# runner logs cannot be taken, a full disk keeps the computed runs, a decimal-comma locale does not
# change the tables, and a controller blocked in a system call is interrupted by Ctrl-C.
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import wmr

TINY = {"time.duration": 0.1}


def test_bytes_and_pathlike_paths(line, source, tmp_path, monkeypatch):
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    s = wmr.load_scenario(os.fsencode(source / "configs/paper/line.yaml"), sets=TINY)
    r = wmr.run(os.fsencode(source / "configs/paper/line.yaml"))  # a path: loaded as load_scenario
    assert r.complete and r.scenario.name == "paper-line"
    wmr.run(s).save(os.fsencode(tmp_path / "saved"))
    wmr.compare([s], controllers=["hsmc"], plants=["analytic"], out=os.fsencode(tmp_path / "cmp"))
    wmr.run(s.with_sets({"video.width": 32, "video.height": 32}), plant="mujoco", video=os.fsencode(tmp_path / "v.mp4"))
    assert (tmp_path / "saved/timeseries.csv").is_file() and (tmp_path / "cmp/table.md").is_file()
    assert (tmp_path / "v.mp4").stat().st_size > 0
    assert list(cwd.iterdir()) == []  # nothing under the current folder (no ./b'...')
    with pytest.raises(TypeError, match="dir must be a path"):
        wmr.run(s).save(12)


def test_a_non_utf8_name_is_saved_where_it_names(line, tmp_path):
    r = wmr.run(line.with_sets(TINY))
    target = os.path.join(os.fsencode(tmp_path), b"caf\xe9")
    r.save(target)
    assert os.path.isfile(os.path.join(target, b"metrics.json"))
    with pytest.raises(wmr.OutputError) as e:
        r.save(os.fsdecode(target))  # the same name as str (surrogate escapes): it exists
    assert "caf\\xe9" in str(e.value)
    r.save(os.fsdecode(target), force=True)


class Returns(wmr.Controller):
    value = None

    def compute(self, ctx):
        return self.value


@pytest.mark.parametrize("value", [{0.5: 1.0, 0.25: 2.0}, {0.5, 0.25}, b"\x01\x02", "12", np.ones((2, 1)),
                                   np.ones(3), iter((0.5, 0.25))])
def test_only_two_numbers_are_inputs(line, value):
    c = Returns()
    c.value = value
    r = wmr.run(line.with_sets(TINY), controller=c)
    assert not r.complete and r.failure_time == 0.0
    assert "TypeError: Returns.compute() must return two numbers" in r.failure, r.failure


def test_a_numpy_pair_is_an_input(line):
    c = Returns()
    c.value = np.array([0.5, 0.25])
    r = wmr.run(line.with_sets(TINY), controller=c)
    assert r.complete and r.columns["u1"][0] == 0.5 and r.columns["u2"][0] == 0.25


class Exits(wmr.Controller):
    def compute(self, ctx):
        if ctx.t >= 0.05:
            sys.exit(3)
        return 0.0, 0.0


def test_system_exit_propagates(line):
    long = line.with_sets({"time.duration": 100000, "time.log_period": 1})
    with pytest.raises(SystemExit) as e:
        wmr.run(long, controller=Exits())
    assert e.value.code == 3
    with pytest.raises(SystemExit):  # and the C++ cell beside it stops
        wmr.compare([long], controllers=["hsmc", Exits], plants=["analytic"], jobs=2)
    with pytest.raises(SystemExit):
        wmr.run_many([(long, None, Exits)])
    assert wmr.run(line.with_sets({"time.duration": 1})).complete  # the stop request is cleared


@pytest.mark.parametrize("name", ["x_meas", "omega_meas", "tau_r_act", "tau_l_act"])
def test_the_runners_column_names_are_taken(line, name):
    class Logs(wmr.Controller):
        def compute(self, ctx):
            return 0.0, 0.0

        def log_columns(self):
            return (name,)

        def log_values(self):
            return (0.0,)

    with pytest.raises(ValueError, match=name + "' is a column the runner logs"):
        wmr.run(line, controller=Logs())
    with pytest.raises(ValueError, match=name):
        wmr.compare([line], controllers=[Logs], plants=["analytic"])


@pytest.fixture
def full_disk(tmp_path):
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", str(mnt)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here (needs root): the full-disk case is not tested")
    yield mnt
    subprocess.run(["umount", str(mnt)], check=True)


def test_compare_on_a_full_disk_keeps_the_runs(line, full_disk, tmp_path):
    s = line.with_sets({"time.log_period": 0.001})
    with pytest.raises(wmr.OutputError, match="nothing is written to .*No space left on device") as e:
        wmr.compare([s], controllers=["hsmc", "ahftsmc"], plants=["analytic"], out=full_disk / "cmp")
    assert list(full_disk.iterdir()) == []
    kept = e.value.comparison
    assert [r.complete for r in kept.runs] == [True, True] and "hsmc" in kept.table()
    kept.save(tmp_path / "elsewhere")
    assert (tmp_path / "elsewhere/paper-line/analytic/hsmc/timeseries.csv").is_file()


LOCALE_CHILD = r"""
import locale, sys
import wmr
s = wmr.load_scenario(sys.argv[1], sets={"time.duration": 2})
before = (wmr.compare([s], controllers=["hsmc"], plants=["analytic"]).table(), wmr.describe())
locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")
assert locale.format_string("%.1f", 0.5) == "0,5"  # the locale took effect
after = (wmr.compare([s], controllers=["hsmc"], plants=["analytic"]).table(), wmr.describe())
assert "0." in before[0] and before == after, (before[0], after[0])
r = wmr.run(s.with_sets({"limits.max_speed": 0.01}))
assert "0.01" in r.failure, r.failure
print("same")
"""


def test_a_decimal_comma_locale_changes_no_number(source, tmp_path):
    made = subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", str(tmp_path / "de_DE.UTF-8")],
                          capture_output=True, text=True)
    if made.returncode not in (0, 1) or not (tmp_path / "de_DE.UTF-8").exists():  # 1: warnings only
        pytest.skip("localedef cannot make de_DE.UTF-8 here (Debian's locales package): " + made.stderr)
    env = dict(os.environ, LOCPATH=str(tmp_path), PYTHONPATH=os.path.dirname(wmr.__file__))
    p = subprocess.run([sys.executable, "-c", LOCALE_CHILD, str(source / "configs/paper/line.yaml")],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0 and p.stdout.strip() == "same", p.stderr


# A compute() blocked in a system call: Ctrl-C interrupts it (the Python laws run on the calling
# thread, and a signal another thread takes is passed on to it), it raises KeyboardInterrupt, and
# every run stops. SLEPT records how long the sleep of 600 s lasted: all of it only if the signal
# did not reach it.
ASLEEP = threading.Event()
SLEPT = []


class Sleeper(wmr.Controller):
    def compute(self, ctx):
        if ctx.t >= 0.05:
            ASLEEP.set()
            t0 = time.monotonic()
            try:
                time.sleep(600)
            finally:
                SLEPT.append(time.monotonic() - t0)
        return 0.0, 0.0


def in_the_sleep(tid):
    # the thread is blocked in the sleep's system call (a signal sent before would be handled before
    # the sleep starts, and the sleep would not see it: Python's own race, not the module's)
    try:
        with open("/proc/self/task/%d/wchan" % tid) as f:
            wchan = f.read()
    except OSError:
        wchan = ""
    if wchan and wchan != "0":
        return "nanosleep" in wchan
    with open("/proc/self/task/%d/syscall" % tid) as f:
        return f.read().split()[0] == "230"  # clock_nanosleep on x86-64


def interrupt_when_asleep():
    main = threading.main_thread().native_id

    def send():  # from another thread, which the signal goes to: it is passed on
        ASLEEP.wait()
        while not in_the_sleep(main):
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)

    ASLEEP.clear()
    t = threading.Thread(target=send)
    t.start()
    return t


@pytest.mark.parametrize("how", ["run", "compare", "run_many"])
def test_ctrl_c_interrupts_a_blocked_controller(line, how):
    long = line.with_sets({"time.duration": 100000, "time.log_period": 1})
    sender = interrupt_when_asleep()
    with pytest.raises(KeyboardInterrupt):
        if how == "run":
            wmr.run(long, controller=Sleeper())
        elif how == "compare":
            wmr.compare([long], controllers=["hsmc", Sleeper], plants=["analytic"], jobs=2)
        else:
            wmr.run_many([(long, None, "hsmc"), (long, None, Sleeper)], workers=2)
    sender.join()
    assert len(SLEPT) == 1 and SLEPT.pop() < 600  # cut short
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert wmr.run(line.with_sets({"time.duration": 1})).complete
