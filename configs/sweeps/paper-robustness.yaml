# Robustness of every controller on both plants around the paper's sine scenario: the
# disturbance (48) scaled 0.5x-1.5x as a whole with every term's phase drawn anew, mass and
# yaw inertia of the plant each within +-30 % of nominal (the base has +30 %; here it varies),
# and the start pose offset by up to 0.1 m and 0.2 rad. The controllers keep their nominal
# model and their frozen gains (configs/TUNING.md). No controllers: list: every controller
# `wmr list` shows takes part.
name: paper-robustness
base: ../paper/sine.yaml
plants: [analytic, mujoco]
draws: 200
seed: 2026
vary:
  - keys: [disturbances.0.terms.0.amplitude, disturbances.0.terms.1.amplitude,
           disturbances.1.terms.0.amplitude, disturbances.1.terms.1.amplitude, disturbances.1.terms.2.amplitude]
    uniform: [0.5, 1.5]
    mode: relative
  - {key: disturbances.0.terms.0.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.0.terms.1.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.0.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.1.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.2.phase, uniform: [0, 6.283185307179586]}
  - {key: uncertainty.mass_scale, uniform: [0.7, 1.3]}
  - {key: uncertainty.inertia_scale, uniform: [0.7, 1.3]}
  - {key: initial.x, uniform: [-0.1, 0.1], mode: offset}
  - {key: initial.y, uniform: [-0.1, 0.1], mode: offset}
  - {key: initial.theta, uniform: [-0.2, 0.2], mode: offset}
