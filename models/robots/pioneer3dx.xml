<!-- Pioneer 3-DX class: the project's built-in robot (models/wmr3.xml, the paper's robot) on the
     zoo's floor. Names are the built-in ones (plant.names defaults); robot.from_model reads
     9.0 kg, 0.30 kg m^2, r = 0.0975 m, L = 0.165 m and the centre of mass 0.0747 m ahead of
     the axle from it.

     Sources:
     - Mass 9 kg: Pioneer 3 Operations Manual, version 5, MobileRobots Inc., July 2007, p. 1
       ("Weighing only 9 kg"), http://vigir.missouri.edu/~gdesouza/Research/MobileRobotics/Software/P3OpMan5.pdf
     - Drive wheel diameter 195 mm (r = 0.0975 m), overall width 381 mm, maximum forward speed
       1.2 m/s: Pioneer 3-DX data sheet, Adept MobileRobots, P3DX-RevA,
       https://www.generationrobots.com/media/Pioneer3DX-P3DX-RevA.pdf
     Estimates (models/wmr3.xml, configs/README.md):
     - Track 0.33 m (L = 0.165 m): the data sheet gives the overall width, 381 mm; less one
       47 mm tyre, the wheel centres are about 0.33 m apart.
     - Yaw inertia 0.30 kg m^2: the chassis as a uniform 0.44 m x 0.38 m box with its centre of
       mass 0.08 m ahead of the axle, plus the wheels.
     - The caster sits ahead of the driven axle here, under the chassis' centre of mass; on the
       Pioneer 3-DX itself it trails behind the axle.
     - Torque limit 3 N m per wheel (the scenarios'): the traction the 31 N wheel load carries
       at friction 1 (3 / 0.0975 = 31 N); the Pioneer's motor data are not published. -->
<mujoco model="pioneer3dx">
  <include file="../wmr3.xml"/>
  <include file="floor.xml"/>
</mujoco>
