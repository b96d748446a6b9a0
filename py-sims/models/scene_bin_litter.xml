<!--
  "Bin the litter" scene of thesis Sec. 2.10.2 with the HRP-4-class humanoid: a table, a bin
  standing low beside it (to be lifted onto the table), a garbage bag to be held with two hands
  (sites bag_grip_l / bag_grip_r, 0.26 m apart), and the yellow book obstacle of the
  modification run. Dimensions are ours; the thesis shows them only in photographs.
  World frame: the robot's (x forward, y left, z up, floor at z = 0).
-->
<mujoco model="scene_bin_litter">
  <include file="hrp4.xml"/>

  <default>
    <default class="prop">
      <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001"/>
    </default>
  </default>

  <worldbody>
    <!-- table: 0.40 x 0.80 m top at 0.72 m, front edge 0.35 m in front of the pelvis -->
    <body name="table" pos="0.55 0 0" childclass="prop">
      <geom name="table_top" type="box" pos="0 0 0.70" size="0.20 0.40 0.02" rgba="0.6 0.6 0.6 1"/>
      <geom name="table_leg1" type="box" pos="0.17 0.37 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg2" type="box" pos="0.17 -0.37 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg3" type="box" pos="-0.17 0.37 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg4" type="box" pos="-0.17 -0.37 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <site name="table_center" pos="0 0 0.72" size="0.01"/>
    </body>
    <!-- low stand the bin starts on (the "lower position") -->
    <body name="stand" pos="0.35 -0.55 0" childclass="prop">
      <geom name="stand_geom" type="box" pos="0 0 0.15" size="0.15 0.15 0.15" rgba="0.5 0.4 0.3 1"/>
    </body>
    <!-- bin: open box 0.24 x 0.24 x 0.22 m, 0.6 kg -->
    <body name="bin" pos="0.35 -0.55 0.30" childclass="prop">
      <freejoint name="bin_free"/>
      <inertial pos="0 0 0.08" mass="0.6" diaginertia="0.006 0.006 0.006"/>
      <geom name="bin_bottom" type="box" pos="0 0 0.005" size="0.12 0.12 0.005" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_px" type="box" pos="0.115 0 0.11" size="0.005 0.12 0.11" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_nx" type="box" pos="-0.115 0 0.11" size="0.005 0.12 0.11" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_py" type="box" pos="0 0.115 0.11" size="0.12 0.005 0.11" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_ny" type="box" pos="0 -0.115 0.11" size="0.12 0.005 0.11" rgba="0.2 0.4 0.8 1"/>
      <site name="bin_grip_l" pos="0 0.125 0.18" size="0.01"/>
      <site name="bin_grip_r" pos="0 -0.125 0.18" size="0.01"/>
    </body>
    <!-- garbage bag on the table, held with two hands at its sides -->
    <body name="garbage_bag" pos="0.45 0.15 0.78" childclass="prop">
      <freejoint name="garbage_bag_free"/>
      <inertial pos="0 0 0" mass="0.3" diaginertia="0.0008 0.0006 0.0008"/>
      <geom name="garbage_bag_geom" type="box" size="0.06 0.12 0.06" rgba="0.1 0.1 0.1 1"/>
      <site name="bag_grip_l" pos="0 0.13 0" size="0.01"/>
      <site name="bag_grip_r" pos="0 -0.13 0" size="0.01"/>
    </body>
    <!-- the yellow book obstacle (modification run), lying on the table -->
    <body name="book" pos="0.45 -0.15 0.735" childclass="prop">
      <geom name="book_geom" type="box" size="0.10 0.07 0.015" rgba="0.95 0.85 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
