# Test suite: a Gerono figure eight (half-width 1.5 m, 0.25 rad/s; speed 0.25-0.53 m/s),
# starting at its centre at rest facing east (pi/4 off its first tangent), a step YAW
# disturbance of 5 rad/s^2 on 8-14 s, and the plant's yaw inertia 20 % below the model.
name: test-figure-eight
description: "Figure eight, a = 1.5 m, up to 0.53 m/s; yaw step 5 rad/s^2 on 8-14 s; inertia -20 %"
reference: {type: lemniscate, cx: 0.0, cy: 0.0, radius: 1.5, omega: 0.25, phase: 0.0}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {inertia_scale: 0.8}
disturbances:
  - {axis: theta, start: 8.0, end: 14.0, type: constant, value: 5.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 8.0
