# Test suite: a lane change heading east at 0.5 m/s, 0.8 m to the left over 6-9 s, with a step
# disturbance ALONG the path braking at 2.5 m/s^2 during the change (6-9 s).
name: test-lane-change
description: "Lane change, 0.5 m/s, 0.8 m left on 6-9 s; braking step 2.5 m/s^2 along the path on 6-9 s"
reference: {type: lane_change, x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.5, offset: 0.8, start: 6.0, change_time: 3.0}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
disturbances:
  - {axis: x, start: 6.0, end: 9.0, type: constant, value: -2.5}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 6.0
