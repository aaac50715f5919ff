# noise-delay.yaml in the extended structure: the factorial cell with heading-aligned second-layer
# weights, lateral guidance and the FTDO on for every controller, with that cell's tuned gains
# (configs/factorial/sine-extended-ftdo.yaml, configs/TUNING.md).
# Per draw: one noise standard deviation for position [m], heading [rad], each velocity
# component [m/s] and yaw rate [rad/s] alike (0 to 0.02); a control-to-torque delay of 0 to 80
# physics steps (0 to 0.08 s: at 0.08 s most laws lose the path); the noise seed; the paper's
# sign switching or the default tanh boundary layer for every controller with a switching.type;
# and the disturbance (48) with every term's phase drawn anew, so no two draws are the same run.
# The two factors are crossed: the report's "noise and delay" section (tools/report_noise.py)
# reads each draw's levels back from its sets and gives each factor's main effect. Analytic
# plant only, to keep tools/run.sh short (300 draws x 5 controllers, about 35 s of CPU); the
# MuJoCo plant honours the same keys. No controllers: list: every controller takes part.
name: noise-delay-extended
base: ../factorial/sine-extended-ftdo.yaml
plants: [analytic]
draws: 300
seed: 2027
vary:
  - keys: [sensors.position_std, sensors.heading_std, sensors.velocity_std, sensors.yaw_rate_std]
    choice: [0, 0.002, 0.006, 0.02]
  - {key: actuation.delay, choice: [0, 0.02, 0.05, 0.08]}
  - {key: sensors.seed, choice: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]}
  - key: controllers.*.switching.type
    choice: [tanh, sign]
  - {key: disturbances.0.terms.0.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.0.terms.1.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.0.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.1.phase, uniform: [0, 6.283185307179586]}
  - {key: disturbances.1.terms.2.phase, uniform: [0, 6.283185307179586]}
