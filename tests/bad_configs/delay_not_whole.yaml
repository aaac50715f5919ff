# expect: :5: actuation.delay: must be a whole number of physics steps (time.physics_step 0.001 s), got 0.0025 s
time:
  physics_step: 0.001
actuation:
  delay: 0.0025
