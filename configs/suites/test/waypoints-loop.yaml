# Test suite: a loop through seven waypoints at 0.35 m/s, starting 0.1 m off with heading
# 0.6 rad off, seeded random sums of sines on x, y and yaw (up to 1 m/s^2 and 2.5 rad/s^2) from
# 5 s, and the plant 20 % lighter than the model.
name: test-waypoints-loop
description: "Loop through waypoints, 0.35 m/s; random sines on x, y, yaw from 5 s; mass -20 %"
reference:
  type: waypoints
  points: [[0, 0], [1.5, 0.3], [2.8, 1.2], [2.6, 2.6], [1.2, 3.0], [0.0, 2.2], [-0.4, 0.8], [0.6, 0.0]]
  speed: 0.35
initial: {x: 0.0, y: 0.1, theta: -0.4, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 0.8}
disturbances:
  - {axis: x, start: 5.0, type: random_sines, seed: 71, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 4.0}
  - {axis: y, start: 5.0, type: random_sines, seed: 72, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 4.0}
  - {axis: theta, start: 5.0, type: random_sines, seed: 73, count: 3, amplitude: 2.5, omega_min: 0.5, omega_max: 4.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
