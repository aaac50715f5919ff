# Tuning suite: a counter-clockwise circle of radius 1.5 m at 0.375 m/s, starting 0.2 m inside
# it with heading 0 (the tangent is pi/2), a step yaw disturbance of 4 rad/s^2 on 7-11 s, and
# the plant 15 % lighter than the controllers' model.
name: tune-circle-yaw
description: "Circle r = 1.5 m, 0.375 m/s; yaw step 4 rad/s^2 on 7-11 s; mass -15 %"
reference: {type: circle, cx: 0.0, cy: 0.0, radius: 1.5, omega: 0.25, phase: 0.0}
initial: {x: 1.3, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 0.85}
disturbances:
  - {axis: theta, start: 7.0, end: 11.0, type: constant, value: 4.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 7.0
