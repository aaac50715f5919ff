# expect: :5: plant.model: the model file
# (relative: resolved against this folder, which is a directory, not a model)
plant:
  type: mujoco
  model: .
