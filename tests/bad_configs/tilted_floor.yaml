# expect: the floor under the driven wheels is tilted 20 degrees: the plant is planar
plant:
  type: mujoco
  model: models/tilted_floor.xml
