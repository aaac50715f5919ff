<!-- TurtleBot3 Burger class: a 1 kg differential-drive robot with a ball caster on a ball joint
     (a caster body with a joint of its own), in ROS names: body
     base_link, joints wheel_right_joint / wheel_left_joint, motors wheel_right_motor /
     wheel_left_motor, no reference site (the reference point is the midpoint of the wheel
     joints, 0.023 m above base_link's origin). Scenarios map the names through plant.names and
     read the robot with robot.from_model.

     Sources:
     - Weight 1 kg (with SBC, battery, sensors), maximum speeds 0.22 m/s and 2.84 rad/s,
       size 138 x 178 x 192 mm: TurtleBot3 e-Manual, Specifications, ROBOTIS,
       https://emanual.robotis.com/docs/en/platform/turtlebot3/specifications/
     - Link masses, positions and the base's and wheels' inertia tensors; tyres as cylinders of
       radius 0.033 m, length 0.018 m; wheel joints at (0, +-0.08, 0.023) from base_link, which
       sits 0.010 m above the floor; the caster at (-0.081, 0, -0.004); the laser (0.114 kg) at
       (-0.032, 0, 0.172): turtlebot3_description/urdf/turtlebot3_burger.urdf.xacro, ROBOTIS,
       https://github.com/ROBOTIS-GIT/turtlebot3
     - The base's centre of mass at (-0.032, 0, 0.070) from base_link (the URDF leaves it at the
       origin; the Gazebo model puts it under the base's collision box):
       turtlebot3_gazebo/models/turtlebot3_burger/model.sdf, ROBOTIS,
       https://github.com/ROBOTIS-GIT/turtlebot3_simulations
     - Motors: DYNAMIXEL XL430-W250 (TurtleBot3 e-Manual, Appendix DYNAMIXEL,
       https://emanual.robotis.com/docs/en/platform/turtlebot3/appendix_dynamixel/), stall
       torque 1.4 N m at 11.1 V (DYNAMIXEL e-Manual, ROBOTIS,
       https://emanual.robotis.com/docs/en/dxl/x/xl430-w250/).
     - armature and damping 1e-5 on the wheel joints: for the numerics only (the servo's geared
       rotor is not modelled).
     Estimates:
     - The tyres touch the floor with a sphere of their radius (one contact point, as in
       models/wmr3.xml); the URDF's cylinders are drawn. As collision shapes they would touch at
       two points 18 mm apart, and their scrub (about friction x load x width, 0.055 N m for
       both wheels) exceeds the yaw torques of the paper-scaled scenarios: the robot would not
       turn until the controller wound the torque up (models/README.md, "Wheel shapes in turns").
     - The wheel joints' axes are written along y; the URDF's rpy -1.57 turns them 0.8 mrad off.
       The wheels' products of inertia (below 1e-8 kg m^2) are dropped.
     - The laser as a uniform cylinder of radius 0.055 m and height 0.0315 m (its collision
       shape): diaginertia (9.56e-5, 9.56e-5, 1.72e-4); the URDF's 0.001 kg m^2 is a placeholder
       larger than the whole base's.
     - The ball caster as a sphere of radius 0.006 m, so it touches the floor (the URDF's
       collision box is a placeholder), 5 g as in the URDF, inertia 2/5 m r^2.
     - The scenarios' torque limit, 0.1 N m per wheel, is the traction of a wheel's static load
       in this model (3.06 N; the caster carries 3.7 N) at friction 1 (x 0.033 m); the motor's
       1.4 N m would spin the wheels.
     Totals (what robot.from_model reads): 1.0017 kg, centre of mass 0.0304 m behind the axle. -->
<mujoco model="turtlebot3_burger">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10"/>
  <default>
    <joint armature="0.00001" damping="0.00001"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>

  <include file="floor.xml"/>

  <worldbody>
    <body name="base_link" pos="0 0 0.010">
      <freejoint name="base_footprint"/>
      <inertial pos="-0.032 0 0.070" mass="0.82573504"
                fullinertia="2.2124416e-03 2.1193702e-03 2.0064271e-03 -1.2294101e-05 3.4938785e-05 -5.0120904e-06"/>
      <geom name="plates" class="visual" type="box" pos="-0.032 0 0.070" size="0.069 0.069 0.0715" rgba="0.2 0.2 0.22 1"/>
      <body name="base_scan" pos="-0.032 0 0.172">
        <inertial pos="0 0 0" mass="0.114" diaginertia="9.56e-05 9.56e-05 1.72e-04"/>
        <geom name="lds" class="visual" type="cylinder" size="0.055 0.01575" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="wheel_right_link" pos="0 -0.08 0.023">
        <joint name="wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2.8498940e-02" diaginertia="1.1175580e-05 2.0712558e-05 1.1192413e-05"/>
        <geom name="contact_right" type="sphere" size="0.033" rgba="0 0 0 0" group="3"/>
        <geom name="tyre_right" class="visual" type="cylinder" size="0.033 0.009" euler="1.5707963267948966 0 0" rgba="0.15 0.15 0.15 1"/>
      </body>
      <body name="wheel_left_link" pos="0 0.08 0.023">
        <joint name="wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="2.8498940e-02" diaginertia="1.1175580e-05 2.0712558e-05 1.1192413e-05"/>
        <geom name="contact_left" type="sphere" size="0.033" rgba="0 0 0 0" group="3"/>
        <geom name="tyre_left" class="visual" type="cylinder" size="0.033 0.009" euler="1.5707963267948966 0 0" rgba="0.15 0.15 0.15 1"/>
      </body>
      <body name="caster_back_link" pos="-0.081 0 -0.004">
        <joint name="caster_ball" type="ball" armature="0" damping="0"/>
        <inertial pos="0 0 0" mass="0.005" diaginertia="7.2e-08 7.2e-08 7.2e-08"/>
        <geom name="caster_ball" type="sphere" size="0.006" rgba="0.6 0.6 0.6 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="wheel_right_motor" joint="wheel_right_joint" gear="1"/>
    <motor name="wheel_left_motor" joint="wheel_left_joint" gear="1"/>
  </actuator>
</mujoco>
