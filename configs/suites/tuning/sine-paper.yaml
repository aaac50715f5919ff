# Tuning suite: the paper's sine scenario (section 3.2, eq. (47)-(48)) as configs/paper/sine.yaml
# has it: 0.2 m/s forward, the two-axis sum of sines (48) from 8 s, +30 % mass and yaw inertia
# in the plant, start 0.28 m and 0.67 rad off.
name: tune-sine-paper
description: "The paper's sine: eq. (48) from t = 8 s, +30 % mass and inertia"
reference: {type: sine, x0: 1.0, y0: 1.0, vx: 0.2, amplitude: 0.25, omega: 0.6283185307179586}
initial: {x: 0.8, y: 0.8, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
uncertainty: {mass_scale: 1.3, inertia_scale: 1.3}
disturbances:
  - axis: x
    start: 8.0
    type: sines
    terms:
      - {amplitude: 0.5, omega: 3.0, function: sin}
      - {amplitude: 0.8, omega: 2.0, function: cos}
  - axis: y
    start: 8.0
    type: sines
    terms:
      - {amplitude: -1.2, omega: 3.0, function: cos}
      - {amplitude: 0.2, omega: 5.0, function: sin}
      - {amplitude: -0.5, omega: 2.0, function: cos}
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 8.0
