<!-- The floor every robot of the zoo stands on, with lights, an overview camera and the
     offscreen buffer for headless video: models/scene.xml's, included by each robot file. -->
<mujoco model="floor">
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="2048" offsamples="4"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.77" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="40 40" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.95 0.97 1" width="256" height="256"/>
  </asset>

  <worldbody>
    <light name="sun" pos="2 -2 6" dir="-0.3 0.3 -1" directional="true" castshadow="true" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="20 20 0.1" material="grid"/>
    <camera name="overview" pos="2.5 -4.5 5.0" xyaxes="1 0 0 0 0.74 0.67"/>
  </worldbody>
</mujoco>
