# expect: :3: disturbances[0].axis: expected one of x, y, theta
disturbances:
  - {axis: z, start: 1, type: constant, value: 1}
