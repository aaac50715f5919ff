# expect: wmr3.xml: the robot has no floor
plant:
  type: mujoco
  model: ../../models/wmr3.xml
