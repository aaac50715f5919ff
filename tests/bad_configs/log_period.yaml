# expect: :3: time.log_period: must be a whole multiple
time:
  log_period: 0.0015
