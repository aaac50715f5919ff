# expect: :3: robot.colour: unknown key
robot:
  colour: red
