# Test suite: a wide clockwise circle (radius 3 m, 0.6 m/s), starting 0.3 m outside it at rest
# and on its tangent, seeded random sums of sines on x and y (up to 1.2 m/s^2) from 5 s, and the
# plant 30 % heavier than the model.
name: test-circle-large-cw
description: "Circle r = 3 m clockwise, 0.6 m/s; start 0.3 m outside; random sines on x and y from 5 s; mass +30 %"
reference: {type: circle, cx: 0.0, cy: 3.0, radius: 3.0, omega: -0.2, phase: -1.5707963267948966}
initial: {x: 0.0, y: -0.3, theta: 3.141592653589793, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 1.3}
disturbances:
  - {axis: x, start: 5.0, type: random_sines, seed: 51, count: 3, amplitude: 1.2, omega_min: 0.5, omega_max: 3.0}
  - {axis: y, start: 5.0, type: random_sines, seed: 52, count: 3, amplitude: 1.2, omega_min: 0.5, omega_max: 3.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
