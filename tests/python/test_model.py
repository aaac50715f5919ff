# wmr.model: f is the analytic plant's derivative (an RK4 step of it in Python is the plant's
# step), the Jacobians match central differences of f to 1e-6 relative, and the reference
# functions give what the runner logs.
import numpy as np
import pytest

import wmr

RNG = np.random.default_rng(26)


def points(n):
    for _ in range(n):
        x = RNG.uniform(-2, 2, 6)
        x[2] = RNG.uniform(-4, 4)
        yield x, RNG.uniform(-3, 3, 2), RNG.uniform(-1, 1, 3)


def central(fun, x, h):
    cols = []
    for j in range(len(x)):
        e = np.zeros(len(x))
        e[j] = h * max(1.0, abs(x[j]))
        cols.append((fun(x + e) - fun(x - e)) / (2 * e[j]))
    return np.array(cols).T


@pytest.mark.parametrize("constraint", ["exact", "as_printed"])
@pytest.mark.parametrize("nominal", [True, False])
def test_jacobians_match_finite_differences(sine, constraint, nominal):
    model = wmr.model.Model(sine, constraint=constraint, nominal=nominal)
    assert model.constraint == constraint
    for x, u, d in points(25):
        A, B = model.jacobians(x, u, d)
        A_fd = central(lambda z: model.f(z, u, d), x, 1e-5)
        B_fd = central(lambda v: model.f(x, v, d), u, 1e-5)
        scale_a, scale_b = max(1.0, np.abs(A).max()), max(1.0, np.abs(B).max())
        assert np.abs(A - A_fd).max() <= 1e-6 * scale_a, (x, u, d, A - A_fd)
        assert np.abs(B - B_fd).max() <= 1e-6 * scale_b


def test_the_constraints_differ_where_the_paper_notes_say(line):
    # exact: the wheels absorb the lateral disturbance (docs/model.md); as printed it acts
    x, u, d = np.array([0, 0, 0.3, 0.2, 0.0, 0.1]), np.array([1.0, 0.1]), np.array([0.5, -0.2, 0.0])
    exact = wmr.model.Model(line, constraint="exact").f(x, u, d)
    printed = wmr.model.Model(line, constraint="as_printed").f(x, u, d)
    c, s = np.cos(0.3), np.sin(0.3)
    lateral = lambda f: f[3] * s - f[4] * c  # w' = xddot sin - yddot cos, the lateral acceleration
    d_lat = d[0] * s - d[1] * c
    assert lateral(printed) - lateral(exact) == pytest.approx(d_lat)
    with pytest.raises(ValueError, match="exact' or 'as_printed"):
        wmr.model.Model(line, constraint="other")


def rk4(f, x, dt):
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def test_f_is_the_plants_derivative(sine):
    # from t = 8 s the sine's disturbance acts; the plant has +30 % mass and inertia
    s = sine.with_sets({"time.duration": 8.02})
    model = wmr.model.Model(s, nominal=False)
    sim = wmr.Simulation(s)
    u = (0.4, -0.2)
    for _ in range(8000):
        sim.step(u)
    for _ in range(10):
        st = sim.state
        x = np.array([st.x, st.y, st.theta, st.xdot, st.ydot, st.thetadot])
        d = np.array(sim.disturbance)
        assert np.abs(d).max() > 0
        sim.step(u)
        mine = rk4(lambda z: model.f(z, u, d), x, 0.001)
        after = sim.state
        got = np.array([after.x, after.y, after.theta, after.xdot, after.ydot, after.thetadot])
        assert np.allclose(mine, got, rtol=1e-13, atol=1e-15), mine - got
    assert not np.allclose(wmr.model.Model(s, nominal=True).f(x, u, d), model.f(x, u, d))  # the scales count
    assert model.mass == pytest.approx(1.3 * s["robot.mass"]) and model.inertia == pytest.approx(1.3 * s["robot.inertia"])


def test_reference_functions_are_the_runners(sine):
    r = wmr.run(sine.with_sets({"time.duration": 20}))
    ref = wmr.model.Reference(sine)
    t = r.columns["t"]
    pos, heading = ref.position(t), ref.heading(t)
    assert np.array_equal(pos[:, 0], r.columns["xd"]) and np.array_equal(pos[:, 1], r.columns["yd"])
    # unwrapped along t, as the runner unwraps along its steps (1 ms here, 10 ms logged: the rounding of
    # the unwrapping differs in the last bits)
    assert np.allclose(heading[:, 0], r.columns["thetad"], rtol=0, atol=1e-12)
    circle = sine.with_sets({"reference": {"type": "circle", "radius": 0.5, "omega": 0.5}})
    turns = wmr.model.Reference(circle).heading(np.arange(0.0, 30.0, 0.01))[:, 0]
    assert turns[-1] > 2 * np.pi and np.abs(np.diff(turns)).max() < 0.01  # continuous, past +-pi
    one = ref.sample(3.0)
    assert ref.velocity(3.0)[0] == one.dx and ref.acceleration(3.0)[1] == one.ddy and heading.shape == (len(t), 3)
    assert ref.heading(3.0)[1] == one.dtheta and ref.jerk([1.0, 2.0]).shape == (2, 2)
    assert ref.end_time == float("inf") and ref.duration == 20.0
    with pytest.raises(TypeError, match="1-D array"):
        ref.position(np.zeros((2, 2)))


def test_inputs_that_are_not_real_numbers_are_refused(sine):
    # numpy's float cast would take None as NaN, a complex number's real part, "1.0" as 1
    m, ref = wmr.model.Model(sine), wmr.model.Reference(sine)
    for x in ([None, 0, 0, 0, 0, 0], [1j, 0, 0, 0, 0, 0], ["1.0", 0, 0, 0, 0, 0]):
        with pytest.raises(TypeError, match="must be real numbers"):
            m.f(x, [1, 1])
    with pytest.raises(TypeError, match="t must be real numbers"):
        ref.heading("1.0")
    # a NaN time would make every later heading NaN (the unwrapping is cumulative)
    with pytest.raises(ValueError, match="finite times .* at index 1"):
        ref.heading([0, np.nan, 1, 2, 3])
    assert np.all(np.isfinite(ref.heading([0, 1, 2, 3])))
