<!--
  "Bin the litter" scene of thesis Sec. 2.10.2 with the HRP-4-class humanoid (dimensions are
  ours; the thesis shows them only in photographs). World frame: the robot's (x forward,
  y left, z up, floor at z = 0); the robot stands at the origin (keyframe "stand").

  - table: top 0.34 x 0.60 m at z = 0.72, front edge 0.33 m in front of the pelvis;
  - stand: the low place the bin starts on (top at z = 0.52), left of the table;
  - bin: 0.18 x 0.18 x 0.16 m open box with a handle bar 0.28 m above its bottom (the left
    hand's grip), origin at its bottom centre;
  - garbage_bag: 0.10 x 0.14 x 0.16 m, held at its sides (grips 0.20 m apart);
  - book (adaptation run) and bag_stand (lifts the bag by 0.40 m in the adaptation run).

  The bin, bag, book and bag_stand are mocap bodies without collision: the scenario's
  bin_litter_planner unit positions them (objects follow the measured hands while grasped).
  The table and stand collide with the robot; so does the floor. Every prop is massless
  (density 0), so the model's centre of mass (the unit's `com` output) is the robot's.
-->
<mujoco model="scene_bin_litter">
  <include file="hrp4.xml"/>

  <default>
    <default class="prop">
      <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001" density="0"/>
    </default>
    <default class="ghost">
      <geom contype="0" conaffinity="0" density="0"/>
    </default>
  </default>

  <worldbody>
    <body name="table" pos="0.50 0 0" childclass="prop">
      <geom name="table_top" type="box" pos="0 0 0.70" size="0.17 0.30 0.02" rgba="0.6 0.6 0.6 1"/>
      <geom name="table_leg1" type="box" pos="0.15 0.28 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg2" type="box" pos="0.15 -0.28 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg3" type="box" pos="-0.15 0.28 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg4" type="box" pos="-0.15 -0.28 0.34" size="0.02 0.02 0.34" rgba="0.4 0.4 0.4 1"/>
      <site name="table_center" pos="0 0 0.72" size="0.01"/>
    </body>
    <body name="stand" pos="0.24 0.40 0" childclass="prop">
      <geom name="stand_geom" type="box" pos="0 0 0.26" size="0.10 0.10 0.26" rgba="0.5 0.4 0.3 1"/>
    </body>
    <body name="bin" mocap="true" pos="0.24 0.40 0.52" childclass="ghost">
      <geom name="bin_bottom" type="box" pos="0 0 0.005" size="0.09 0.09 0.005" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_px" type="box" pos="0.085 0 0.08" size="0.005 0.09 0.08" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_nx" type="box" pos="-0.085 0 0.08" size="0.005 0.09 0.08" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_py" type="box" pos="0 0.085 0.08" size="0.09 0.005 0.08" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_ny" type="box" pos="0 -0.085 0.08" size="0.09 0.005 0.08" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_handle_l" type="capsule" fromto="0 0.085 0.16 0 0.02 0.28" size="0.006" rgba="0.1 0.2 0.5 1"/>
      <geom name="bin_handle_r" type="capsule" fromto="0 -0.085 0.16 0 -0.02 0.28" size="0.006" rgba="0.1 0.2 0.5 1"/>
      <geom name="bin_handle_bar" type="capsule" fromto="0 0.02 0.28 0 -0.02 0.28" size="0.006" rgba="0.1 0.2 0.5 1"/>
      <site name="bin_grip" pos="0 0 0.28" size="0.01"/>
    </body>
    <body name="garbage_bag" mocap="true" pos="0.37 -0.19 0.80" childclass="ghost">
      <geom name="garbage_bag_geom" type="box" size="0.05 0.07 0.08" rgba="0.1 0.1 0.1 1"/>
      <site name="bag_grip_l" pos="0 0.10 0" size="0.01"/>
      <site name="bag_grip_r" pos="0 -0.10 0" size="0.01"/>
    </body>
    <body name="bag_stand" mocap="true" pos="0 2 -1" childclass="ghost">
      <geom name="bag_stand_geom" type="box" size="0.05 0.07 0.20" rgba="0.55 0.45 0.35 1"/>
    </body>
    <body name="book" mocap="true" pos="0 2 -1" childclass="ghost">
      <geom name="book_geom" type="box" size="0.07 0.07 0.015" rgba="0.95 0.85 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
