# expect: :3: sensors.encoder_ticks: expected a whole number, got '1024.5'
sensors:
  encoder_ticks: 1024.5
