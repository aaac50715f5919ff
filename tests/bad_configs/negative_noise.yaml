# expect: :4: sensors.velocity_std: must be >= 0.0 and <= 10.0, got -0.02
sensors:
  position_std: 0.01
  velocity_std: -0.02
