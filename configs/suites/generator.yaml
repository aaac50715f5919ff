# The held-out test suite's generator settings (tools/generate_suite.py writes
# configs/suites/generated/ from this file; docs/benchmark.md, "The generated suite").
# Pre-registered: frozen before the controllers were retuned (configs/TUNING.md names the commit);
# a change here is a new suite, and the verdict on the old one stays what it was.
seed: 20261225
duration: 20.0            # s, every scenario (the primary index is the RMS error from 5 s)
# scenarios per reference family; lemniscate (figure eight) and lane_change are families the
# tuning suite (configs/suites/tuning/) does not have
families: {line: 10, sine: 8, circle: 8, lemniscate: 6, lane_change: 8, waypoints: 8}
# m/s: path speed uniform in this range (the tuning suite's run from 0.3 to 0.55). The top is
# two thirds of the built-in robot's motor limit (no-load 12.31 rad/s x r 0.0975 m = 1.2 m/s):
# there its speed-torque line still gives 2 N m a wheel, 3.3 m/s^2 at +40 % mass, more than the
# largest step below; nearer the limit no controller could correct an error or reject a step.
speed: [0.15, 0.8]
# the path's initial direction, uniform on the circle (lines, lane changes, waypoints, circles and
# figure eights by their phase); sines run along +x as the reference defines them
heading: [-3.141592653589793, 3.141592653589793]
curvature:
  circle_radius: [0.6, 3.5]          # m, and at least speed^2 / max_lateral
  max_lateral: 1.5                   # m/s^2: centripetal acceleration of a circle at most
  sine_amplitude: [0.2, 0.8]         # m
  sine_omega: [0.2, 0.8]             # rad/s, and amplitude x omega^2 <= max_lateral
  lemniscate_radius: [1.0, 3.0]      # m (half-width a)
  lane_offset: [0.3, 1.2]            # m, either side
  lane_change_time: [2.0, 5.0]       # s
  lane_start: [5.0, 10.0]            # s
  waypoint_turn: [0.3, 1.4]          # rad: the turn at each waypoint, either side
  waypoint_leg: [1.0, 2.5]           # m between waypoints
# a drawn reference beyond any of these (sampled every 10 ms over the run) is drawn again, up to
# `tries` times: what the reference itself asks of the robot, before any error or disturbance
feasibility:
  max_speed: 0.8                     # m/s
  max_acceleration: 1.5              # m/s^2, tangential and centripetal together
  max_yaw_rate: 2.0                  # rad/s
  tries: 50
start:
  offset: [0.0, 0.3]                 # m from the path's start, in a uniform direction
  heading_error: [-0.5, 0.5]         # rad, most scenarios
  turnaround: 0.15                   # the share that starts turned 1.5 to 2.5 rad away instead,
  turnaround_speed: 0.5              # m/s, at most: turning round takes about 2 s, and catching up needs speed in hand
  turnaround_error: [1.5, 2.5]       # rad, either side
uncertainty:
  mass_scale: [0.75, 1.4]            # plant / model
  inertia_scale: [0.75, 1.4]
# one or two disturbance windows a scenario, each of a kind drawn uniformly; onsets from 5 s
# (the settling allowance) on, so the primary index sees each; every magnitude below leaves
# the wheels' torque (3 N m each: 6.8 m/s^2 at the nominal mass, 4.8 at +40 %) room for the path
disturbances:
  windows: [1, 2]
  onset: [5.0, 12.0]                 # s
  length: [2.0, 6.0]                 # s; sines run to the end
  # along: a step along the path's direction at the onset (forward or braking); across: the same
  # at right angles; yaw: a yaw step; world_sines and yaw_sines: random sums of three sines
  kinds: [along, across, yaw, world_sines, yaw_sines]
  step: [1.0, 2.5]                   # m/s^2, along and across
  yaw_step: [2.0, 6.0]               # rad/s^2
  sines_amplitude: [0.5, 1.5]        # m/s^2 a term, at most
  yaw_sines_amplitude: [1.0, 3.0]    # rad/s^2 a term, at most
  sines_omega: [0.5, 4.0]            # rad/s
