# expect: :6: reference.points[1]: expected a point [x, y] of two numbers within +-1e+06
reference:
  type: waypoints
  points:
    - [0, 0]
    - [1.0e+300, 1]
