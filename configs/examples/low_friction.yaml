# The paper's line (scenario 1) on contact physics with a slippery floor: wheel-floor friction
# 0.05 (wet tiles or ice) instead of MuJoCo's default 1. Each wheel carries about 31 N, so it
# can pass about 1.6 N of traction, while the start-up drives 3 N m / 0.0975 m = 31 N: the
# wheels spin (columns slip_r, slip_l) and the robot lags the reference until it can follow at
# traction-limited acceleration. Compare with plant.wheel_friction=1 (no slip beyond creep).
name: low-friction
description: "Paper line on MuJoCo, wheel-floor friction 0.05: the wheels slip"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.25, vy: 0.25}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
plant: {type: mujoco, wheel_friction: 0.05}
controller: hsmc
