# Test suite: a line heading west (pi) at the fastest speed, 0.6 m/s, starting on it with
# heading 2.8 rad (0.34 rad off), a step disturbance ALONG the path pushing forward (2 m/s^2,
# 6-9 s) and then back (2 m/s^2, 12-15 s), and the plant 25 % heavier than the model.
name: test-line-west-fast
description: "Line west, 0.6 m/s; steps of 2 m/s^2 along the path, forward 6-9 s, back 12-15 s; mass +25 %"
reference: {type: line, x0: 0.0, y0: 0.0, vx: -0.6, vy: 0.0}
initial: {x: 0.0, y: 0.0, theta: 2.8, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 1.25}
disturbances:
  - {axis: x, start: 6.0, end: 9.0, type: constant, value: -2.0}
  - {axis: x, start: 12.0, end: 15.0, type: constant, value: 2.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 6.0
