reference:
  type: waypoints
  points: [[0, 0], [1e308, 1e308]]
  speed: 1e-300
