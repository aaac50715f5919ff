# expect: :5: robot.wheel_radius: robot.wheel_radius = 0.2 m does not match the wheel radius
plant:
  type: mujoco
robot:
  wheel_radius: 0.2
