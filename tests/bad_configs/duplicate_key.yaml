# expect: :4: robot.mass: duplicate key (first at line 3)
robot:
  mass: 9
  mass: 10
