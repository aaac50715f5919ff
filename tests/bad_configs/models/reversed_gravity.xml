<!-- The built-in robot on a floor, with gravity pointing up: refused at validation. -->
<mujoco model="reversed gravity">
  <include file="../../../models/wmr3.xml"/>
  <option gravity="0 0 9.81"/>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1"/>
  </worldbody>
</mujoco>
