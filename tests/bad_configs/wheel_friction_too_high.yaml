# expect: :4: plant.wheel_friction: must be >= 0.0 and <= 10.0, got 50
plant:
  type: mujoco
  wheel_friction: 50
