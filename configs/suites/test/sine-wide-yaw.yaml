# Test suite: a wide, slow sine (0.2 m/s forward, amplitude 0.5 m, 0.4 rad/s), starting 0.2 m
# below it and 0.5 rad off, a step YAW disturbance of -5 rad/s^2 on 9-13 s, and the plant's
# mass and yaw inertia 25 % below the model.
name: test-sine-wide-yaw
description: "Sine, 0.2 m/s, amplitude 0.5 m; yaw step -5 rad/s^2 on 9-13 s; mass and inertia -25 %"
reference: {type: sine, x0: 0.0, y0: 0.0, vx: 0.2, amplitude: 0.5, omega: 0.4}
initial: {x: 0.0, y: -0.2, theta: 0.2, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 0.75, inertia_scale: 0.75}
disturbances:
  - {axis: theta, start: 9.0, end: 13.0, type: constant, value: -5.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 9.0
