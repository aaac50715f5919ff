# Test suite: a line heading east at 0.25 m/s, starting on it but facing 2 rad away (the robot
# must turn nearly round), seeded random sums of sines in YAW (up to 3 rad/s^2) from 5 s, and
# the plant 40 % heavier than the model.
name: test-line-east-turnaround
description: "Line east, 0.25 m/s; start heading 2 rad off; random yaw sines from 5 s; mass +40 %"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.25, vy: 0.0}
initial: {x: 0.0, y: 0.0, theta: 2.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 1.4}
disturbances:
  - {axis: theta, start: 5.0, type: random_sines, seed: 31, count: 3, amplitude: 3.0, omega_min: 0.5, omega_max: 4.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
