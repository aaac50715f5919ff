# expect: :3: robot.mass: must be > 0
robot:
  mass: -9
