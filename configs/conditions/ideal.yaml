# The paper's conditions, said explicitly: the controller and the FTDO see the exact state at
# every control step, and the torque it commands reaches the wheels at once. Every sensing,
# actuation, plant and motor key below is at its default, so a scenario run with this overlay is
# bit-identical to one without it unless the scenario itself turned something on (then this turns
# it off), or the run loses track (limits, at the end: the benchmark's outcome rule); metrics is
# the report's tie floor, which no run reads.
# An overlay (configs/README.md#condition-sets):
#   build/wmr run configs/paper/sine.yaml --overlay configs/conditions/ideal.yaml
sensors:
  position_std: 0          # m: the exact pose
  heading_std: 0           # rad
  velocity_std: 0          # m/s: the exact speeds
  yaw_rate_std: 0          # rad/s
  encoder_ticks: 0         # no encoders: speeds are the truth
  encoder_cutoff: 0        # Hz: no speed filter
  gyro_noise_density: 0    # rad/s/sqrt(Hz): no gyro
  gyro_bias: 0             # rad/s
  gyro_bias_walk: 0        # rad/s/sqrt(s)
  pose: truth              # the pose read at every control step (1 kHz), not localised
  localisation_rate: 0     # Hz: no localisation fixes
actuation:
  delay: 0                 # s: the command acts at once
  time_constant: 0         # s: no motor lag
  rate_limit: .inf         # N m/s: no torque rate limit
plant:
  caster_rolling: 0        # MuJoCo: no rolling resistance at the caster
  wheel_friction: 0        # MuJoCo: the model's own wheel-floor friction (1 in the built-in model)
robot:
  motor: {enabled: false}  # ideal torque sources: no speed-torque line
limits:
  # The benchmark's outcome rule, not a condition: beyond 0.5 m from the path after the settling
  # allowance (5 s) a run has lost track and fails as lost_track (docs/benchmark.md), in every
  # condition set alike. About 2.5 body widths: no tracking law that still follows its path is
  # this far off, and a run that is would otherwise only cost one rank.
  lost_track_error: 0.5
metrics:
  # The report's tie floor here (the benchmark's, not a condition): 0.1 mm, below a wheel
  # odometer's resolution and a tenth of the analytic model's RMS gap to contact physics on the
  # paper's scenarios; two errors below it are both zero in practice.
  tie_floor: 0.0001
