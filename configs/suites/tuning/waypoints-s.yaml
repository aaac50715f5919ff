# Tuning suite: an S through six waypoints at 0.3 m/s, starting 0.1 m off and 0.5 rad off the
# first tangent, with seeded random sums of sines on x and y (3 terms each, up to 1 m/s^2,
# 0.5-4 rad/s) from 5 s.
name: tune-waypoints-s
description: "S curve through waypoints, 0.3 m/s; random sines on x and y from 5 s"
reference:
  type: waypoints
  points: [[0, 0], [1.2, 0.6], [2.2, 0], [3.2, -0.8], [4.4, -0.2], [5.6, 0.4]]
  speed: 0.3
initial: {x: 0.0, y: -0.1, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
disturbances:
  - {axis: x, start: 5.0, type: random_sines, seed: 11, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 4.0}
  - {axis: y, start: 5.0, type: random_sines, seed: 12, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 4.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
