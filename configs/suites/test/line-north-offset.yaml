# Test suite: a line heading north (pi/2) at the slowest speed, 0.2 m/s, starting 0.3 m to the
# right of it with heading 0 (pi/2 off), and a step disturbance ALONG the path (3 m/s^2
# forward, 8-12 s).
name: test-line-north-offset
description: "Line north, 0.2 m/s; start 0.3 m and pi/2 off; step 3 m/s^2 along the path on 8-12 s"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.0, vy: 0.2}
initial: {x: 0.3, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
disturbances:
  - {axis: y, start: 8.0, end: 12.0, type: constant, value: 3.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 8.0
