<!-- Kobuki (TurtleBot2) class: a round 2.4 kg base with its driven axle through its centre and
     two frictionless casters fore and aft, in ROS names: body base_link,
     joints wheel_right_joint / wheel_left_joint, motors wheel_right_motor / wheel_left_motor, no
     reference site (the reference point is the midpoint of the wheel joints, 0.025 m above
     base_link's origin). Its centre of mass sits on the axle: the paper's model (com_offset 0)
     is this robot's. Scenarios map the names through plant.names and read the robot with
     robot.from_model.

     Sources:
     - Maximum speeds 0.7 m/s and 180 deg/s; a motor's current limit 3 A: Kobuki
       documentation, Specifications, Yujin Robot,
       https://iclebo-kobuki.readthedocs.io/en/latest/specifications.html
     - Wheel radius 35 mm, width 21 mm, 230 mm between the wheel centres: kobuki_driver,
       Appendix: Kobuki Parameters, Yujin Robot,
       http://docs.ros.org/hydro/api/kobuki_driver/html/enAppendixKobukiParameters.html
     - Masses (base 2.4 kg with the small battery, wheels and casters 0.01 kg each), the base's
       collision cylinder (radius 0.176 m, length 0.10938 m, centred 0.05949 m above
       base_link), wheel joints 0.025 m above base_link, casters at x = +0.115 and -0.135 m with
       radius 0.017 m, base_link 0.0102 m above the floor:
       kobuki_description/urdf/kobuki.urdf.xacro, Yujin Robot, https://github.com/yujinrobot/kobuki
     Estimates:
     - The tyres touch the floor with a sphere of the driver's radius (one contact point, as in
       models/wmr3.xml); the URDF's cylinders are drawn (as collision shapes they would scrub in
       turns: models/README.md, "Wheel shapes in turns").
     - base_link 0.010 m above the floor (not 0.0102), so that the driver's 35 mm wheels touch
       it (the URDF's left tyre is 35.2 mm, its right 35.0 mm); both casters touch the floor too
       (the URDF leaves the rear one 2 mm up).
     - The URDF's inertias (0.0001 and 0.001 kg m^2) and the base's inertial origin (the
       mould's bottom) are placeholders: the base is a uniform cylinder of its collision shape,
       centre of mass at its centre, Izz = m r^2 / 2 = 0.0371712, Ixx = Iyy = m (3 r^2 + h^2)/12
       = 0.0209784 kg m^2; the wheels are uniform discs, spin inertia m r^2 / 2 = 6.125e-6,
       across m (3 r^2 + w^2)/12 = 3.4302e-6 kg m^2; the casters are frictionless spheres
       (condim 1, as in models/wmr3.xml) fixed to the base, 0.01 kg, 2/5 m r^2.
     - armature and damping 1e-5 on the wheel joints: for the numerics only.
     - The scenarios' torque limit, 0.22 N m per wheel: the traction of a wheel's static load
       in this model (6.4 N; the casters carry the rest) at friction 1 (x 0.035 m). The
       motors' torque is not published.
     Totals (what robot.from_model reads): 2.44 kg, centre of mass on the axle. -->
<mujoco model="kobuki">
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
      <inertial pos="0 0 0.05949" mass="2.4" diaginertia="0.0209784 0.0209784 0.0371712"/>
      <geom name="shell" class="visual" type="cylinder" pos="0 0 0.05949" size="0.176 0.05469" rgba="0.25 0.25 0.27 1"/>
      <body name="wheel_right_link" pos="0 -0.115 0.025">
        <joint name="wheel_right_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.01" diaginertia="3.4302e-06 6.125e-06 3.4302e-06"/>
        <geom name="contact_right" type="sphere" size="0.035" rgba="0 0 0 0" group="3"/>
        <geom name="tyre_right" class="visual" type="cylinder" size="0.035 0.0105" euler="1.5707963267948966 0 0" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="wheel_left_link" pos="0 0.115 0.025">
        <joint name="wheel_left_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.01" diaginertia="3.4302e-06 6.125e-06 3.4302e-06"/>
        <geom name="contact_left" type="sphere" size="0.035" rgba="0 0 0 0" group="3"/>
        <geom name="tyre_left" class="visual" type="cylinder" size="0.035 0.0105" euler="1.5707963267948966 0 0" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="caster_front_link" pos="0.115 0 0.007">
        <inertial pos="0 0 0" mass="0.01" diaginertia="1.156e-06 1.156e-06 1.156e-06"/>
        <geom name="caster_front" type="sphere" size="0.017" condim="1" priority="1" friction="0 0 0" rgba="0.5 0.5 0.5 1"/>
      </body>
      <body name="caster_back_link" pos="-0.135 0 0.007">
        <inertial pos="0 0 0" mass="0.01" diaginertia="1.156e-06 1.156e-06 1.156e-06"/>
        <geom name="caster_back" type="sphere" size="0.017" condim="1" priority="1" friction="0 0 0" rgba="0.5 0.5 0.5 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="wheel_right_motor" joint="wheel_right_joint" gear="1"/>
    <motor name="wheel_left_motor" joint="wheel_left_joint" gear="1"/>
  </actuator>
</mujoco>
