# expect: :3: disturbances[0].end: must be after start
disturbances:
  - {axis: x, start: 5, end: 4, type: constant, value: 1}
