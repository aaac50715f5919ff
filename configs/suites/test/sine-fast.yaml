# Test suite: a sine at 0.4 m/s forward (amplitude 0.4 m, 0.5 rad/s), starting on it at rest
# with heading 0, seeded random sums of sines on x and y (up to 1.5 m/s^2) from 5 s, and the
# plant 20 % lighter than the model.
name: test-sine-fast
description: "Sine, 0.4 m/s, amplitude 0.4 m, 0.5 rad/s; random sines on x and y from 5 s; mass -20 %"
reference: {type: sine, x0: 0.0, y0: 0.0, vx: 0.4, amplitude: 0.4, omega: 0.5}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 0.8}
disturbances:
  - {axis: x, start: 5.0, type: random_sines, seed: 41, count: 3, amplitude: 1.5, omega_min: 0.5, omega_max: 4.0}
  - {axis: y, start: 5.0, type: random_sines, seed: 42, count: 3, amplitude: 1.5, omega_min: 0.5, omega_max: 4.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
