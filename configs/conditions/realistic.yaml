# Sensing and actuation as a robot of the zoo's class (TurtleBot3 burger, Kobuki, Pioneer 3-DX)
# has them: pose from a lidar localiser at its scan rate between which wheel odometry and a MEMS
# gyro carry it, speeds from encoder ticks through a low-pass, and the command reaching the
# wheels after a firmware's update period. Each value below names its source; where no data
# sheet gives a figure the comment says so and what was chosen instead. Nothing here is tuned.
# An overlay (configs/README.md#condition-sets):
#   build/wmr run configs/paper/sine.yaml --overlay configs/conditions/realistic.yaml
sensors:
  # Pose: odometry between localisation fixes, reset to each fix (sensors.h, docs/scenarios.md).
  pose: fused
  # Hokuyo UTM-30LX-EW specification (UTM-30LX-EW_spec_en.pdf): 25 ms a scan (40 Hz, 2400 rpm);
  # one fix a scan. On the optimistic side for the zoo: none of its robots carries this lidar, and
  # the TurtleBot3's own LDS-01 turns at 5 Hz.
  localisation_rate: 40
  # Costa, Sobreira, Sousa, Veiga, "Robust and Accurate Localization System for Mobile
  # Manipulators in Cluttered Environments", IEEE ICIT 2015, abstract: a lidar localiser with
  # "less than a centimeter in translation error and less than a degree in rotation error".
  # Taken as the std of each fix: 1 cm and 1 degree (ROS AMCL is usually coarser than that).
  position_std: 0.01
  heading_std: 0.017453292519943295   # 1 deg
  # Kobuki: kobuki_driver diff_drive.cpp, tick_to_rad = 0.002436916871363930 rad a tick, i.e.
  # 2578.33 ticks a wheel revolution (an integer here). The TurtleBot3 burger has 4096
  # (turtlebot3_core_config.h, TICK2RAD 0.001533981 = 0.087890625 deg); the coarser is taken.
  encoder_ticks: 2578
  # Not a data-sheet figure: a design choice. Tick-differenced at 1 kHz, 2578 ticks a rev
  # resolve a wheel rate of 2.4 rad/s (0.24 m/s at r = 0.0975 m); a 10 Hz first-order low-pass
  # (16 ms time constant) is what a driver would put on that.
  encoder_cutoff: 10
  # InvenSense MPU-9250 Product Specification PS-MPU-9250A-01 rev. 1.0, Table 1 (a consumer MEMS
  # IMU of the kind these robots' controller boards carry): rate noise spectral density
  # 0.01 deg/s/sqrt(Hz) = 1.745e-4 rad/s/sqrt(Hz).
  gyro_noise_density: 1.7453292519943296e-4
  # Derived from the same Table 1, with an assumption: robots calibrate the zero-rate output
  # (initial tolerance +-5 deg/s) at start-up; what is left is its drift with temperature,
  # "ZRO variation over temperature +-30 deg/s" over -40 to +85 C, about 0.5 deg/s per C from
  # 25 C. For 0.2 C of warming after the calibration (our assumption): 0.1 deg/s = 1.745e-3 rad/s.
  gyro_bias: 1.7453292519943296e-3
  # The MPU-9250 data sheet gives no bias instability or rate random walk figure: none here.
  gyro_bias_walk: 0
  velocity_std: 0    # the speeds' errors are the encoders' (quantisation, filter lag)
  yaw_rate_std: 0    # the yaw rate's errors are the gyro's
actuation:
  # TurtleBot3 firmware (ROBOTIS OpenCR, turtlebot3_core_config.h): wheel speed commands are
  # updated at 30 Hz (CONTROL_MOTOR_SPEED_PERIOD 30). A 33 ms sample and hold delays on average
  # by half its period, 16.7 ms; 16 ms here (a whole number of 1, 2 or 4 ms physics steps).
  delay: 0.016
robot:
  # The wheels' DC motors (docs/scenarios.md, "The wheel motors") turned on with the robot's own
  # line: the scenario's robot.motor values (the zoo's scenarios carry theirs, models/README.md
  # "Motors"), else the built-in robot's estimates (wmr validate warns for a robot read from a
  # model without its own).
  motor: {enabled: true}
limits:
  # The benchmark's outcome rule, the same in every condition set (ideal.yaml says why).
  lost_track_error: 0.5
metrics:
  # The report's tie floor under these conditions: 1 mm. Measured: one noise draw to the next
  # (sensors.seed 1 to 10) moves a controller's primary index on a tuning scenario by a standard
  # deviation of 0.16 to 3.0 mm (kanayama, ahftsmc, lqr, pid with the first protocol's benchmark
  # gains, the five tuning scenarios, analytic plant); a difference below 1 mm is one the sensing
  # cannot tell from another noise draw.
  tie_floor: 0.001
