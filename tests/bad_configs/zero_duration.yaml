# expect: :3: time.duration: must be > 0
time:
  duration: 0
