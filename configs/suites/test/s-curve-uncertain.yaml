# Test suite: an S curve (a lane change heading 2 rad at 0.3 m/s, 0.5 m to the right over
# 5-10 s), starting 0.15 m to the left of it, a sum of three sines ACROSS the line's heading
# (world x and y along its normal (-sin 2, cos 2); up to 1.8 m/s^2) from 5 s, and the plant's
# mass and yaw inertia both 30 % above the model.
name: test-s-curve-uncertain
description: "S curve heading 2 rad, 0.3 m/s, 0.5 m right on 5-10 s; sines across from 5 s; mass and inertia +30 %"
reference: {type: lane_change, x0: 0.0, y0: 0.0, heading: 2.0, speed: 0.3, offset: -0.5, start: 5.0, change_time: 5.0}
initial: {x: -0.13639461402385598, y: -0.0624220691866292, theta: 2.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 1.3, inertia_scale: 1.3}
disturbances:
  - axis: x
    start: 5.0
    type: sines
    terms:
      - {amplitude: -0.727438, omega: 1.3, function: sin, phase: 0.0}
      - {amplitude: -0.545578, omega: 2.1, function: cos, phase: 0.5}
      - {amplitude: -0.363718, omega: 3.7, function: sin, phase: 0.0}
  - axis: y
    start: 5.0
    type: sines
    terms:
      - {amplitude: -0.332918, omega: 1.3, function: sin, phase: 0.0}
      - {amplitude: -0.249688, omega: 2.1, function: cos, phase: 0.5}
      - {amplitude: -0.166458, omega: 3.7, function: sin, phase: 0.0}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 5.0
