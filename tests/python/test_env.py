# wmr.Env follows Gymnasium's API. Gymnasium is not a Debian package: these tests make the checks
# its env_checker (gymnasium.utils.env_checker.check_env and the passive checker) makes, and run
# check_env itself where gymnasium is importable.
import copy
import inspect
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import wmr
from hsmc_law import PyHsmc

NOISY = {"time.duration": 0.5, "sensors.position_std": 0.01, "sensors.velocity_std": 0.01}


@pytest.fixture
def env(line):
    return wmr.Env(line.with_sets(NOISY))


def assert_box(space, shape, dtype):
    assert space.shape == shape and space.dtype == np.dtype(dtype)
    assert space.low.shape == shape and space.high.shape == shape
    assert np.all(space.low < space.high)


def test_spaces(env, line):
    assert_box(env.action_space, (2,), np.float32)
    lim = line["robot.torque_limit"]
    assert np.all(env.action_space.low == -lim) and np.all(env.action_space.high == lim)
    assert_box(env.observation_space, (len(wmr.Env.observation_names),), np.float64)
    assert wmr.Env(line, action="inputs").action_space.high[0] == 2 * lim


def test_reset_returns_observation_and_info(env):
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
    assert obs in env.observation_space and isinstance(info, dict)
    env.reset(options={})
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"speed": 2})


def test_reset_signature():
    sig = inspect.signature(wmr.Env.reset)
    assert sig.parameters["seed"].default is None and "options" in sig.parameters
    assert not callable(getattr(wmr.Env, "seed", None))  # no deprecated seed()


def test_seeded_reset_determinism(env):
    # check_reset_seed_determinism: reset(seed=123) twice gives the same observation and generator
    # state, reset() after each the same again, another seed another generator
    obs_1, _ = env.reset(seed=123)
    rng_1 = copy.deepcopy(env.np_random)
    obs_2, _ = env.reset()
    obs_3, _ = env.reset(seed=123)
    rng_3 = copy.deepcopy(env.np_random)
    obs_4, _ = env.reset()
    assert all(o in env.observation_space for o in (obs_1, obs_2, obs_3, obs_4))
    assert np.array_equal(obs_1, obs_3) and np.array_equal(obs_2, obs_4)
    assert rng_1.bit_generator.state == rng_3.bit_generator.state
    assert not np.array_equal(obs_1, obs_2)  # the noise is the generator's: a new draw
    env.reset(seed=456)
    assert env.np_random.bit_generator.state != rng_1.bit_generator.state


def test_step_returns_and_determinism(env):
    # env_step_passive_checker and check_step_determinism
    env.action_space.seed(123)
    action = env.action_space.sample()
    assert action in env.action_space
    env.reset(seed=123)
    first = env.step(action)
    rng = copy.deepcopy(env.np_random)
    env.reset(seed=123)
    second = env.step(action)
    assert env.np_random.bit_generator.state == rng.bit_generator.state
    for result in (first, second):
        assert isinstance(result, tuple) and len(result) == 5
        obs, reward, terminated, truncated, info = result
        assert isinstance(obs, np.ndarray) and obs.dtype == np.float64 and obs in env.observation_space
        assert isinstance(reward, float) and math.isfinite(reward)
        assert isinstance(terminated, bool) and isinstance(truncated, bool) and not truncated
        assert isinstance(info, dict)
    assert np.array_equal(first[0], second[0]) and first[1:] == second[1:]


def test_an_episode_truncates_at_the_end_and_the_return_is_minus_the_mean_square(line):
    env = wmr.Env(line.with_sets({"time.duration": 0.2, "initial.y": 0.05}))
    env.reset(seed=0)
    total, steps, done = 0.0, 0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        total += reward
        steps += 1
        done = terminated or truncated
    assert truncated and not terminated and steps == 200 and "failure" not in info
    r = env.simulation.result()
    mse = r.metrics["axes"]["x"]["rmse"] ** 2 + r.metrics["axes"]["y"]["rmse"] ** 2  # over t_0 .. t_(N-1)
    e2 = r.columns["ex"] ** 2 + r.columns["ey"] ** 2  # the rewards sample t_1 .. t_N: one step later
    assert total == pytest.approx(-mse - (e2[-1] - e2[0]) * 0.001 / 0.2, rel=1e-9)


def test_the_return_is_minus_the_primary_index_squared(line):
    start = wmr.primary_index()["from"]
    env = wmr.Env(line.with_sets({"time.duration": start + 0.2}))
    assert env.reward_start == start
    env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, _ = env.step(np.array([0.3, 0.1], dtype=np.float32))
        total += reward
        done = terminated or truncated
    r = env.simulation.result()
    e2 = r.columns["ex"] ** 2 + r.columns["ey"] ** 2
    k = int(round(start / 0.01))  # the row at t0
    assert r.metrics["primary"]["from"] == start and r.columns["t"][k] == pytest.approx(start)
    assert total == pytest.approx(-r.metrics["primary"]["value"] ** 2 - (e2[-1] - e2[k]) * 0.001 / 0.2, rel=1e-9)


def test_divergence_terminates_with_the_reason(line):
    env = wmr.Env(line.with_sets({"limits.max_speed": 0.2}))
    env.reset(seed=0)
    for _ in range(10000):
        _, reward, terminated, truncated, info = env.step(np.array([3.0, 3.0], dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated and "exceeds limits.max_speed" in info["failure"]
    assert reward < 0 and math.isfinite(reward)


def tracking(env):
    # hsmc's law on the pending observation (the Simulation's context), for env(action="inputs")
    law = PyHsmc()
    law.reset(env.simulation.scenario)
    return lambda: law.compute(env.simulation.context)


def episode(env, policy, options=None, stop_at=None, stop_with=math.nan):
    # (return, terminated, rewards) of one seeded episode; from step stop_at on the action is stop_with
    env.reset(seed=0, options=options)
    act = policy(env)
    rewards, done = [], False
    while not done:
        stop = stop_at is not None and len(rewards) >= stop_at
        _, reward, terminated, truncated, _ = env.step([stop_with, 0.0] if stop else act())
        rewards.append(reward)
        done = terminated or truncated
    return math.fsum(rewards), terminated, rewards


@pytest.mark.parametrize("stop_at, stop_with", [(0, math.inf), (0, math.nan), (2, math.nan)])
def test_stopping_early_never_pays(line, stop_at, stop_with):
    # a stop before t0 is charged the whole run at limits.max_position_error: worse than any run that
    # tracks, whatever the error when it stopped (zero at the start)
    s = line.with_sets({"time.duration": 8})
    env = wmr.Env(s, action="inputs")
    tracked, terminated, _ = episode(env, tracking)
    assert not terminated and -1e-2 < tracked < 0
    stopped, terminated, rewards = episode(env, tracking, stop_at=stop_at, stop_with=stop_with)
    assert terminated and len(rewards) == stop_at + 1
    assert stopped == -s["limits.max_position_error"] ** 2 and stopped < tracked
    tight = wmr.Env(s.with_sets({"limits.max_position_error": 0.5}), action="inputs")
    assert episode(tight, tracking, stop_at=stop_at, stop_with=stop_with)[0] == -0.25


def test_a_stop_after_t0_is_charged_the_rest_of_the_run_at_the_bound(line):
    env = wmr.Env(line.with_sets({"time.duration": 8}), action="inputs")
    _, _, tracked = episode(env, tracking)
    k = 6000  # the step that starts at t = 6 s
    stopped, terminated, rewards = episode(env, tracking, stop_at=k)
    assert terminated and len(rewards) == k + 1 and rewards[:k] == tracked[:k]
    # the period in which it stopped and the 2 s after it, at 20 m, over the 3 s from t0
    assert rewards[k] == pytest.approx(-20.0 ** 2 * 2.0 / 3.0, rel=1e-12)
    assert stopped < math.fsum(tracked)


def expected_return(r, start, tau):
    # minus the primary index squared (or, for a run that ends before its start, the mean square
    # from 0), the rewards sampling the errors one control period later
    e2 = r.columns["ex"] ** 2 + r.columns["ey"] ** 2
    t = r.columns["t"]
    k = int(np.argmin(abs(t - start)))
    primary = r.metrics["primary"]["value"]
    mse = primary ** 2 if primary is not None else r.metrics["axes"]["x"]["rmse"] ** 2 + r.metrics["axes"]["y"]["rmse"] ** 2
    return -mse - (e2[-1] - e2[k]) * tau / (t[-1] - t[k])


@pytest.mark.parametrize("sets", [{"time.duration": 16}, {"time.duration": 6}, {"time.control_period": 0.01},
                                  {"time.duration": 3}], ids=["16s", "6s", "10ms", "3s"])
def test_reset_sets_set_the_reward_of_that_episode(line, sets):
    env = wmr.Env(line.with_sets({"time.duration": 8}), action="inputs")
    total, terminated, _ = episode(env, tracking, options={"sets": sets})
    r = env.simulation.result()
    assert not terminated and r.complete and r.scenario["time"]["duration"] == sets.get("time.duration", 8)
    start = wmr.primary_index()["from"] if sets.get("time.duration", 8) > 5 else 0.0
    assert env.reward_start == start
    assert total == pytest.approx(expected_return(r, start, sets.get("time.control_period", 0.001)), rel=1e-9)
    env.reset(seed=0)  # the next episode without sets: the constructor's scenario and reward again
    assert env.reward_start == wmr.primary_index()["from"] and env.simulation.scenario["time.duration"] == 8


def test_normalized_actions(line):
    lim = line["robot.torque_limit"]
    for action, scale in (("wheels", lim), ("inputs", 2 * lim)):
        env = wmr.Env(line.with_sets(NOISY), action=action, normalize_actions=True)
        assert_box(env.action_space, (2,), np.float32)
        assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
        raw = wmr.Env(line.with_sets(NOISY), action=action)
        a = np.array([0.5, -0.25], dtype=np.float32)
        env.reset(seed=3)
        raw.reset(seed=3)
        for _ in range(5):
            mine, theirs = env.step(a), raw.step(a * np.float32(scale))
            assert np.array_equal(mine[0], theirs[0]) and mine[1:] == theirs[1:]
    env = wmr.Env(line, normalize_actions=True)
    env.reset(seed=0, options={"sets": {"robot.torque_limit": 1.5}})  # the episode's limit
    env.step([1.0, -0.5])
    assert env.simulation.applied == (1.5, -0.75)
    with pytest.raises(TypeError, match="normalize_actions must be True or False"):
        wmr.Env(line, normalize_actions="yes")


def test_render_modes_are_the_plants(line):
    assert wmr.Env(line).metadata["render_modes"] == []
    assert wmr.Env(line, plant="mujoco").metadata["render_modes"] == ["rgb_array"]


def test_render_rgb_array(line):
    env = wmr.Env(line.with_sets({"time.duration": 0.1, "video.width": 64, "video.height": 48}), plant="mujoco",
                  render_mode="rgb_array")
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.shape == (48, 64, 3)
    assert frame.std() > 0  # a picture, not a blank
    env.close()
    env.close()  # closing twice is allowed
    with pytest.raises(ValueError, match="plant='mujoco'"):
        wmr.Env(line, render_mode="rgb_array")
    assert wmr.Env(line).render() is None


def test_without_gymnasium_nothing_imports_it(source):
    # a Python where gymnasium cannot be imported: wmr imports, its Env has wmr.Box spaces, no registration
    code = ("import sys; sys.modules['gymnasium'] = None; import wmr; "
            "assert wmr._gym is None and wmr.Env.__mro__[1] is object; "
            "print(type(wmr.Env(%r).action_space).__name__)" % str(source / "configs/paper/line.yaml"))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=os.path.dirname(wmr.__file__)))
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "Box"


@pytest.mark.parametrize("plant", ["analytic", "mujoco"])
def test_gymnasium_check_env(line, plant):
    gymnasium = pytest.importorskip("gymnasium", reason="gymnasium is not installed (not a Debian package): the "
                                    "checks above are the ones its env_checker makes")
    from gymnasium.utils.env_checker import check_env
    for normalize in (False, True):
        env = wmr.Env(line.with_sets(NOISY), plant=plant, normalize_actions=normalize)
        assert isinstance(env, gymnasium.Env) and isinstance(env.action_space, gymnasium.spaces.Box)
        check_env(env)
    made = gymnasium.make("wmr/Tracking-v0", scenario=line.with_sets(NOISY), plant=plant)
    assert isinstance(made.unwrapped, wmr.Env) and made.spec.id == "wmr/Tracking-v0"
    check_env(made.unwrapped)  # with a spec: also the render modes and close through spec.make
