# expect: :3: time.duration: expected a number
time:
  duration: long
