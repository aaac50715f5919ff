# expect: :6: actuation.time_constant: must be 0 (no lag) or at least time.physics_step (0.002 s), got 0.001 s
time:
  physics_step: 0.002
  control_period: 0.002
actuation:
  time_constant: 0.001
