# The paper's line (scenario 1) on contact physics with a slippery floor: wheel-floor friction
# 0.05 (wet tiles or ice) instead of MuJoCo's default 1. Each wheel carries about 31 N, so it
# can pass about 1.6 N of traction, while the start-up drives 3 N m / 0.0975 m = 31 N: the
# wheels slide (columns slip_r, slip_l) and the robot lags the reference. The wheels' motors are on
# (robot.motor, docs/scenarios.md): no torque drives a sliding wheel beyond the motor's no-load
# speed, as on a real robot (with ideal torque sources, robot.motor.enabled=false, the wheels spin
# up to slip of hundreds of m/s, which no motor gives). A robot more than 0.5 m off its path after
# the 5 s allowance has lost the track (limits.lost_track_error): the run stops, exit 1. Compare
# with plant.wheel_friction=1 (no slip beyond creep).
name: low-friction
description: "Paper line on MuJoCo, wheel-floor friction 0.05: the wheels slip"
reference: {type: line, x0: 0.0, y0: 0.0, vx: 0.25, vy: 0.25}
initial: {x: 0.0, y: 0.0, theta: 0.0, v: 0.0, omega: 0.0}
time: {duration: 20.0, physics_step: 0.001, control_period: 0.001, log_period: 0.01}
plant: {type: mujoco, wheel_friction: 0.05}
robot: {motor: {enabled: true}}
limits: {lost_track_error: 0.5}
controller: hsmc
