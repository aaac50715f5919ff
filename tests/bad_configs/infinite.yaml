# expect: :3: uncertainty.mass_scale: must be a finite number
uncertainty:
  mass_scale: .inf
