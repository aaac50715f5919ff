# Test suite: a line at -45 degrees at 0.4 m/s, starting 0.2 m beside it, a step YAW
# disturbance of 6 rad/s^2 on 5-10 s, and the plant's yaw inertia 40 % above the model.
name: test-line-southeast-yaw
description: "Line at -45 deg, 0.4 m/s; start 0.2 m off; yaw step 6 rad/s^2 on 5-10 s; inertia +40 %"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.28284271247461906, vy: -0.28284271247461906}
initial: {x: 0.14142135623730953, y: 0.14142135623730953, theta: -0.7853981633974483, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {inertia_scale: 1.4}
disturbances:
  - {axis: theta, start: 5.0, end: 10.0, type: constant, value: 6.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
