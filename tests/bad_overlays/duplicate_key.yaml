# expect: :4: time.duration: duplicate key
time:
  duration: 5
  duration: 6
