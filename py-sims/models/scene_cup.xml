<!--
  The 7-DOF arm with a low table (top at 0.20 m) and a cup to reach for, and a mocap body (tcp_target) marking a
  goal pose for the tool centre point. Dimensions are ours. World frame: the arm base frame.
-->
<mujoco model="scene_cup">
  <include file="iiwa7.xml"/>

  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.8 0.8 0.8 1"/>
    <body name="table" pos="0.65 0 0">
      <geom name="table_top" type="box" pos="0 0 0.18" size="0.30 0.50 0.02" rgba="0.6 0.6 0.6 1"/>
      <geom name="table_base" type="box" pos="0 0 0.08" size="0.25 0.45 0.08" rgba="0.4 0.4 0.4 1"/>
    </body>
    <body name="cup" pos="0.60 0.25 0.25">
      <freejoint name="cup_free"/>
      <inertial pos="0 0 -0.01" mass="0.25" diaginertia="3e-4 3e-4 2e-4"/>
      <geom name="cup_geom" type="cylinder" size="0.04 0.05" rgba="0.9 0.9 0.95 1"/>
      <site name="cup_rim" pos="0 0 0.05" size="0.005"/>
    </body>
    <body name="tcp_target" mocap="true" pos="0.60 0.25 0.40" quat="0 1 0 0">
      <geom name="tcp_target_geom" type="sphere" size="0.02" contype="0" conaffinity="0" rgba="0 1 0 0.4"/>
    </body>
  </worldbody>
</mujoco>
