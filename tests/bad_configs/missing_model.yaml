# expect: :4: plant.model: cannot read the model file
plant:
  type: mujoco
  model: /nonexistent/robot.xml
