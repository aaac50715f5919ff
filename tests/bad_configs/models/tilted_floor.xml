<!-- The built-in robot on a floor tilted 20 degrees (0.349 rad) about y: refused at validation (the plant is planar). -->
<mujoco model="tilted floor">
  <include file="../../../models/wmr3.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1" euler="0 0.3490659 0"/>
  </worldbody>
</mujoco>
