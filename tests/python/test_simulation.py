# wmr.Simulation: a run stepped from Python is the closed run (runner.h SteppedRun): a law driven
# through step() gives exactly the columns it gives as a wmr.Controller through wmr.run, on both
# plants, with every idealisation on; the observation, the state and MuJoCo's data are readable.
import subprocess

import numpy as np
import pytest

import wmr
from hsmc_law import PyHsmc


def drive(sim, law):
    """A wmr.Controller's hooks, called as the runner calls them."""
    ctx = sim.context
    while not sim.done:
        u = law.compute(ctx)
        ctx = sim.step(u, log=law.log_values() if law.log_columns() else None)
        law.applied(*sim.applied_inputs)
    return sim.result()


def stepped(scenario, plant, law):
    law.reset(scenario.with_sets({"plant.type": plant}))
    sim = wmr.Simulation(scenario, plant=plant, name=law.name, uses_observer=law.uses_observer,
                         log_columns=law.log_columns())
    return drive(sim, law)


def without_run_facts(metrics):
    m = dict(metrics)
    for k in ("timing", "controller", "python_controller", "second_layer_denominator_min"):
        m.pop(k, None)
    return m


IDEALISED = {"sensors.position_std": 0.002, "sensors.heading_std": 0.002, "sensors.encoder_ticks": 2048,
             "actuation.delay": 0.002, "actuation.time_constant": 0.01, "time.control_period": 0.005,
             "controllers.hsmc.use_observer": True, "disturbances.0.start": 1.0, "guidance.lateral_gain": 2.0}


@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
@pytest.mark.parametrize("sets", [{"time.duration": 4}, dict(IDEALISED, **{"time.duration": 4})],
                         ids=["paper", "idealisations-on"])
def test_stepped_equals_closed_bit_for_bit(sine, plant, sets):
    s = sine.with_sets(sets)
    closed = wmr.run(s, plant=plant, controller=PyHsmc())
    mine = stepped(s, plant, PyHsmc())
    assert closed.complete and mine.complete
    assert mine.column_names == closed.column_names and "s1" in mine.column_names
    assert np.array_equal(mine.table, closed.table)  # every column, every bit
    assert without_run_facts(mine.metrics) == without_run_facts(closed.metrics)


def test_a_failure_is_the_closed_runs_failure(line):
    s = line.with_sets({"limits.max_speed": 0.3})

    class Push(wmr.Controller):
        def compute(self, ctx):
            return 3.0, 0.0

    closed = wmr.run(s, controller=Push())
    sim = wmr.Simulation(s)
    while not sim.done:
        sim.step((3.0, 0.0))
    mine = sim.result()
    assert not closed.complete and not mine.complete and sim.failure == mine.failure == closed.failure
    assert mine.failure_time == closed.failure_time and np.array_equal(mine.table, closed.table)
    with pytest.raises(ValueError, match="the run stopped at t = .*reset"):
        sim.step((0.0, 0.0))


def test_observation_state_and_result(line):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.05, "time.control_period": 0.005}))
    ctx = sim.reset()
    assert isinstance(ctx, wmr.Context) and ctx.t == 0.0 and ctx.dt == 0.005 and sim.time == 0.0
    with pytest.raises(ValueError, match="not over"):
        sim.result()
    steps = 0
    while ctx is not None:
        ctx = sim.step((0.5, 0.25))
        steps += 1
    assert steps == 10 and sim.done and sim.complete and sim.context is None
    assert sim.applied == (0.375, 0.125) and sim.applied_inputs == (0.5, 0.25) and not sim.saturated
    r = sim.result()
    assert r is sim.result() and r.complete and r.controller == "stepped" and r.columns["u1"][-1] == 0.5
    assert sim.state.x == r.columns["x"][-1] and sim.errors[0] == r.columns["ex"][-1]


def test_wheel_torques_and_saturation(line):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.01}))
    sim.step((0.25, 0.5), wheels=True)
    assert sim.applied == (0.25, 0.5) and sim.applied_inputs == (0.75, -0.25)
    sim.step((10.0, 0.0))
    assert sim.applied == (3.0, 3.0) and sim.saturated


@pytest.mark.parametrize("u", [{1.0: 2.0, 3.0: 4.0}, {1.0, 2.0}, "ab", b"\x01\x02", np.zeros((2, 1)), (1.0,), None])
def test_inputs_must_be_two_numbers(line, u):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.01}))
    with pytest.raises(TypeError, match="step\\(u\\) takes two numbers"):
        sim.step(u)
    sim.step(np.array([0.5, 0.25]))  # an array of shape (2,) is fine, and the run goes on
    assert sim.applied_inputs == (0.5, 0.25)


def test_log_columns(line):
    with pytest.raises(ValueError, match="x_meas.*sensors"):
        wmr.Simulation(line, log_columns=("x_meas",))
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.002}), log_columns=("k",))
    with pytest.raises(TypeError, match="needs log="):
        sim.step((0.0, 0.0))
    with pytest.raises(ValueError, match="gave 2 values for 1"):
        sim.step((0.0, 0.0), log=(1.0, 2.0))
    sim.step((0.0, 0.0), log=(7.0,))
    sim.step((0.0, 0.0), log=(8.0,))
    assert list(sim.result().columns["k"]) == [7.0]  # one row: log_period 10 ms


def test_seeded_resets_repeat(line):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.2, "sensors.position_std": 0.01}))

    def episode(seed):
        ctx = sim.reset(seed=seed)
        xs = [ctx.state.x]
        while not sim.done:
            ctx = sim.step((0.1, 0.0))
            xs.append(ctx.state.x if ctx else sim.measurement.x)
        return np.array(xs), sim.result().table

    a, ta = episode(5)
    b, tb = episode(5)
    c, _ = episode(6)
    assert np.array_equal(a, b) and np.array_equal(ta, tb) and not np.array_equal(a, c)
    assert sim.scenario["sensors.seed"] == 6
    sim.reset(sets={"time.duration": 0.1, "controller": "hsmc"})
    assert sim.scenario["time.duration"] == 0.1 and sim.scenario["sensors.seed"] == 1
    assert sim.scenario.controller == "python:wmr:Simulation"  # the inputs come from Python all the same
    with pytest.raises(ValueError, match="plant.type"):
        sim.reset(sets={"plant.type": "mujoco"})


def test_mujoco_data(line):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.5}), plant="mujoco")
    for _ in range(300):
        sim.step((0.2, 0.0))
    qpos, qvel = sim.qpos, sim.qvel
    assert qpos.shape == (9,) and qvel.shape == (8,) and not qpos.flags.writeable
    assert qpos[0] == sim.state.x and qpos[1] == sim.state.y  # the chassis sits on the axle midpoint
    f = sim.wheel_contact_forces
    mass = sim.scenario["robot.mass"]
    assert f.shape == (2, 3) and (f[:, 2] > 0).all()  # the floor pushes each wheel up
    assert f[:, 2].sum() < mass * 9.81  # the caster carries the rest of the weight
    sim.reset()
    assert qpos[0] > 0 and sim.qpos[0] == 0  # an old view keeps the previous run's data alive
    with pytest.raises(AttributeError, match="analytic plant has no MuJoCo data"):
        wmr.Simulation(line).qpos


@pytest.mark.parametrize("robot", ["kobuki", "turtlebot3_burger"])
def test_wheel_contact_forces_find_a_zoo_robots_wheels(source, robot):
    # the wheels as plant.names finds them (their geoms are not named wheel_r, wheel_l: once 0 N)
    s = wmr.load_scenario(source / "configs" / "examples" / "robots" / f"{robot}-line.yaml")
    sim = wmr.Simulation(s.with_sets({"time.duration": 1.0}), plant="mujoco")
    for _ in range(500):
        sim.step((0.0, 0.0))
    f = sim.wheel_contact_forces
    weight = sim.scenario["robot.mass"] * 9.81
    # at rest the casters carry the rest of the weight: each driven wheel a real share of it
    # (kobuki 27 %, turtlebot3 31 %), the two alike (a symmetric robot), no traction
    assert (f[:, 2] > 0.2 * weight).all() and f[:, 2].sum() < weight, f
    assert abs(f[0, 2] - f[1, 2]) < 1e-6 * weight and (abs(f[:, :2]) < 1e-6 * weight).all(), f


def test_wheel_contact_forces_of_the_built_in_robot(line):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.5}), plant="mujoco")
    for _ in range(300):
        sim.step((0.0, 0.0))
    assert sim.wheel_contact_forces[:, 2] == pytest.approx([30.963, 30.963], abs=1e-3)


def test_a_stepped_run_saved_is_refused_by_the_cli(line, tmp_path, cli):
    sim = wmr.Simulation(line.with_sets({"time.duration": 0.01}), name="mine")
    while not sim.done:
        sim.step((0.0, 0.0))
    sim.result().save(tmp_path / "run")
    text = (tmp_path / "run/scenario.yaml").read_text()
    assert 'controller: "python:wmr:Simulation"' in text and "run with the Python controller Simulation" in text
    p = subprocess.run([cli, "run", tmp_path / "run/scenario.yaml", "--out", tmp_path / "again"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "the Python controller Simulation (module wmr)" in p.stderr, p.stderr
    assert not (tmp_path / "again").exists()
    p = subprocess.run([cli, "view", tmp_path / "run"], capture_output=True, text=True)
    assert p.returncode == 2 and "is a run of the Python controller Simulation (module wmr)" in p.stderr, p.stderr
    p = subprocess.run([cli, "run", tmp_path / "run/scenario.yaml", "--controller", "hsmc", "--out", tmp_path / "h",
                        "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr  # a listed controller on the same scenario


def test_log_columns_as_one_string_is_refused(line):
    with pytest.raises(TypeError, match="a list of names, not one string"):
        wmr.Simulation(line, log_columns="abc")  # once three columns a, b, c
