# expect: reference.points: points 1 and 2 coincide
reference:
  type: waypoints
  points: [[0, 0], [1, 1], [1, 1], [2, 0]]
  speed: 0.1
time: {duration: 5}
