# expect: :4: plant.wheel_friction: must be > 0.0, got 0
plant:
  type: mujoco
  wheel_friction: 0
