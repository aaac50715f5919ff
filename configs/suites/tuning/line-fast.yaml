# Tuning suite: a line at -30 degrees at 0.55 m/s, starting 0.15 m beside it with heading 0
# (0.52 rad off), seeded random sums of sines on x and y (up to 1 m/s^2) from 5 s, and the
# plant's yaw inertia 30 % above the controllers' model.
name: tune-line-fast
description: "Line at -30 deg, 0.55 m/s; random sines on x and y from 5 s; inertia +30 %"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.47631397208144133, vy: -0.275}
initial: {x: 0.075, y: 0.13, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {inertia_scale: 1.3}
disturbances:
  - {axis: x, start: 5.0, type: random_sines, seed: 21, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 3.0}
  - {axis: y, start: 5.0, type: random_sines, seed: 22, count: 3, amplitude: 1.0, omega_min: 0.5, omega_max: 3.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
