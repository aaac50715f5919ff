# expect: :3: robot: expected a mapping of keys
robot:
  9
