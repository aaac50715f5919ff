# expect: :3: time.duration: gives 1e+33 physics steps
time:
  duration: 1.0e+30
  log_period: 1.0e+30
