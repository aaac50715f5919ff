# Tuning suite: a line at 45 degrees at 0.3 m/s, starting at rest with heading 0 (pi/4 off),
# and a step disturbance ALONG the path (2 m/s^2 forward, 6-10 s): the rejection the paper's
# line does not test (its disturbance is across the path, which the wheels absorb).
name: tune-line-diagonal
description: "Line at 45 deg, 0.3 m/s; step 2 m/s^2 along the path on 6-10 s"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.21213203435596426, vy: 0.21213203435596426}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
disturbances:
  - {axis: x, start: 6.0, end: 10.0, type: constant, value: 1.4142135623730951}
  - {axis: y, start: 6.0, end: 10.0, type: constant, value: 1.4142135623730951}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 6.0
