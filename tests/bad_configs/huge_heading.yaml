# expect: :3: initial.theta: must be >= -1e+06 and <= 1e+06, got 1e308
initial:
  theta: 1e308
