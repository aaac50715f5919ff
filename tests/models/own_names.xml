<!-- A differential-drive cart written the usual way, not with this project's names: body
     base_link, joints left_wheel_joint / right_wheel_joint, motors left_motor / right_motor
     (listed left first), cylinder wheels of radius 0.05 m on a 0.40 m track, a swivel caster (a
     fork on a vertical hinge, its wheel on a horizontal one, 0.02 m trail) and no reference
     site. 4.5 kg in all. The plant takes it through plant.names and robot.from_model
     (tests/robot_model_test.cc); the totals below are what the test computes by hand.

     base_link 3.9 kg, centre of mass (0.1, 0, 0.03) from the axle midpoint, diaginertia
       (0.02, 0.03, 0.04); each wheel 0.2 kg, diaginertia (0.00015, 0.00025, 0.00015) with the
       spin axis second; fork 0.15 kg at (0.3, 0, -0.01), diaginertia 1e-5 each; caster wheel
       0.05 kg at (0.28, 0, -0.03), diaginertia (5e-6, 1e-5, 5e-6). -->
<mujoco model="own names">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10"/>
  <default>
    <joint armature="0.0001" damping="0.0001"/>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" size="20 20 0.1"/>
    <body name="base_link" pos="0 0 0.05">
      <freejoint name="base_free"/>
      <inertial pos="0.1 0 0.03" mass="3.9" diaginertia="0.02 0.03 0.04"/>
      <geom name="deck" type="box" pos="0.1 0 0.05" size="0.22 0.17 0.02" contype="0" conaffinity="0" rgba="0.6 0.3 0.2 1"/>
      <body name="left_wheel" pos="0 0.2 0">
        <joint name="left_wheel_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.2" diaginertia="0.00015 0.00025 0.00015"/>
        <geom name="left_tyre" type="cylinder" size="0.05 0.015" euler="1.5707963267948966 0 0" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="right_wheel" pos="0 -0.2 0">
        <joint name="right_wheel_joint" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.2" diaginertia="0.00015 0.00025 0.00015"/>
        <geom name="right_tyre" type="cylinder" size="0.05 0.015" euler="1.5707963267948966 0 0" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="caster_fork" pos="0.3 0 -0.01">
        <joint name="caster_swivel" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="0.15" diaginertia="1e-5 1e-5 1e-5"/>
        <geom name="fork" type="box" size="0.012 0.012 0.006" contype="0" conaffinity="0" rgba="0.7 0.7 0.7 1"/>
        <body name="caster_wheel" pos="-0.02 0 -0.02">
          <joint name="caster_axle" type="hinge" axis="0 1 0"/>
          <inertial pos="0 0 0" mass="0.05" diaginertia="5e-6 1e-5 5e-6"/>
          <geom name="caster_tyre" type="cylinder" size="0.02 0.008" euler="1.5707963267948966 0 0" rgba="0.2 0.2 0.2 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="left_motor" joint="left_wheel_joint" gear="1"/>
    <motor name="right_motor" joint="right_wheel_joint" gear="1"/>
  </actuator>
</mujoco>
