# expect: :4: time.control_period: must be a whole multiple of time.physics_step
time:
  physics_step: 0.002
  control_period: 0.003
