# A circle of radius 1.5 m at 0.3 rad/s (0.45 m/s). The heading turns through every angle, so
# the paper's constant second-layer weights would cross the singular direction
# tan(theta) = -eta1/eta2 (configs/README.md, Controllers): heading-aligned weights are switched on here.
name: circle
description: "Circle, r = 1.5 m, 0.45 m/s, heading-aligned second layer"
reference: {type: circle, cx: 0.0, cy: 0.0, radius: 1.5, omega: 0.3, phase: 0.0}
initial: {x: 1.3, y: -0.2, theta: 1.5707963267948966, v: 0.0, omega: 0.0}
time: {duration: 30.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
controller: hsmc
controllers:
  hsmc:
    second_layer: {heading_aligned: true}
