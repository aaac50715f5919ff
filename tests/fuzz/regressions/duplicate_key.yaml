robot:
  mass: 9
  mass: 10
disturbances:
  - {axis: x, start: 1, start: 2, type: constant, value: 1}
