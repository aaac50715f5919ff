# Scenario 2 of the paper (section 3.2): sine path (47)
#   q_d = [1 + 0.2 t, 1 + 0.25 sin(0.2 pi t), atan(0.25 pi cos(0.2 pi t))]
# with the external disturbance (48) from t = 8 s
#   d_x = 0.5 sin 3t + 0.8 cos 2t,  d_y = -1.2 cos 3t + 0.2 sin 5t - 0.5 cos 2t   [m/s^2]
# (t is absolute time, not time since onset) and +30 % mass and yaw inertia in the plant.
#
# Choices the paper leaves open (its Tables 1-2 did not survive), made here:
# - robot: Pioneer 3-DX class defaults (configs/README.md).
# - initial pose: (0.8, 0.8, 0) at rest, 0.28 m from the path's start (1, 1) and 0.67 rad off
#   its initial heading atan(0.25 pi).
# - d_theta = 0; duration 20 s (two periods of the sine).
# - second-layer weights eta1 = eta2 = 1 (the paper's are lost): equal weight on sigma_x and
#   sigma_y; the denominator of (24) vanishes at theta = -pi/4, which the sine's lowest heading
#   (-0.67 rad) approaches; metrics.json reports second_layer_denominator_min (configs/README.md).
name: paper-sine
description: "Paper scenario 2: sine path, disturbance (48) from t = 8 s, +30 % mass and inertia"
reference:
  type: sine
  x0: 1.0
  y0: 1.0
  vx: 0.2
  amplitude: 0.25
  omega: 0.6283185307179586   # 0.2 pi
initial: {x: 0.8, y: 0.8, theta: 0.0, v: 0.0, omega: 0.0}
time:
  duration: 20.0
  physics_step: 0.001
  control_period: 0.001
  log_period: 0.01
plant:
  type: analytic
  constraint: exact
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
controller: hsmc
metrics:
  settling_band: {x: 0.05, y: 0.05, theta: 0.05}
  window_start: 8.0   # indices also from the disturbance onset

# --- tuned gains: tools/tune.py writes this block (configs/TUNING.md); do not edit by hand ---
controllers:
  ahftsmc: {c1: 2.468, c4: 1.218, kx: 0.7189, ky: 0.1471, second_layer: {k1_s1: 1.144, k2_s1: 1.83, heading_aligned: false}, c7: 11.33, c9: 0.7015, k1_s2: 10.81, k_theta: 0.2955, adaptation: {rate: 1.69}, use_observer: true}
  hfsmac: {lp_x: 2.078, li_x: 3.506, lp_y: 2.481, li_y: 0.8929, second_layer: {k1_s1: 1.055, k2_s1: 0.5712, heading_aligned: false}, lp_t: 14.21, li_t: 1.016, k1_s2: 8.782, k2_s2: 1.216, gamma: 5.835, leak: 0.01948, use_observer: false}
  abhsmc: {c1: 3.628, c4: 3.185, second_layer: {k1_s1: 1.007, k2_s1: 0.1494, heading_aligned: false}, cb1: 10.84, cb2: 7.052, ks: 0.5732, gamma: 5.608, gamma_b: 1.324, use_observer: false}
  hsmc: {c1: 7.907, c4: 2.295, second_layer: {k1_s1: 2.201, k2_s1: 0.3269, heading_aligned: false}, c7: 13.78, k1_s2: 14.71, k_theta: 0.1664, use_observer: false}
  kanayama: {kx: 2.862, ky: 36.22, kth: 33.6, k4: 21.88, k5: 26.12, kc: 2.099, use_observer: false}
# --- end of tuned gains ---
