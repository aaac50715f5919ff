# Test suite: a tight counter-clockwise circle (radius 0.6 m, 0.21 m/s), starting at its first
# point at rest facing east (pi/2 off the tangent), a step disturbance of 2.5 m/s^2 along world
# x on 6-12 s (along the path at the circle's top and bottom, ACROSS it at its sides), and the
# plant's yaw inertia 30 % above the model.
name: test-circle-small
description: "Circle r = 0.6 m, 0.21 m/s; step 2.5 m/s^2 on world x on 6-12 s; inertia +30 %"
reference: {type: circle, cx: 0.0, cy: 0.0, radius: 0.6, omega: 0.35, phase: 0.0}
initial: {x: 0.6, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {inertia_scale: 1.3}
disturbances:
  - {axis: x, start: 6.0, end: 12.0, type: constant, value: 2.5}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 6.0
