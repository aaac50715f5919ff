# expect: gravity is (0 0 9.81) m/s^2: the plant needs it straight down
plant:
  type: mujoco
  model: models/reversed_gravity.xml
