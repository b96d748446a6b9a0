<!--
  "Lift the cup" scene of thesis Sec. 2.10.3 (Fig. 2.27) with the HRP-4-class humanoid; the
  dimensions are ours (the thesis shows the scene in photographs only), chosen so that the
  whole task lies within the standing robot's right-arm reach. World frame: the robot's (x
  forward, y left, z up, floor at z = 0); the robot stands at the origin (keyframe "stand").

  - table: a high table (counter), top 0.40 x 0.80 m at z in [0.95, 0.99], front edge 0.26 m
    in front of the pelvis;
  - books: a stack 0.07 x 0.20 x 0.16 m standing on the front edge, on the demonstrated path;
  - table and books do NOT collide with the robot: the planner keeps the hand point (the cup's
    grip) 2 cm off them, but plans no clearance for the hand's and forearm's bodies; with
    colliding props the fingers caught the table edge and the forearm the books (measured,
    docs/scenarios/lift_the_cup.md), so they are obstacles of the plan and of the metrics;
  - cup: a massless mocap body without collision (origin at its grip); the scenario places it
    at the planned hand point, which the measured hand reaches during the initial hold, so the
    cup is held from the start and released on the table top.

  The models scene_cup.xml (the 7-DOF arm) is another, older scene used by other tests.
-->
<mujoco model="scene_lift_cup">
  <include file="hrp4.xml"/>

  <default>
    <default class="ghost">
      <geom contype="0" conaffinity="0" density="0"/>
    </default>
  </default>

  <worldbody>
    <body name="table" pos="0.46 0 0" childclass="ghost">
      <geom name="table_top" type="box" pos="0 0 0.97" size="0.20 0.40 0.02" rgba="0.6 0.6 0.6 1"/>
      <geom name="table_leg1" type="box" pos="0.18 0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg2" type="box" pos="0.18 -0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg3" type="box" pos="-0.18 0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg4" type="box" pos="-0.18 -0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
    </body>
    <body name="books" pos="0.32 -0.13 1.07" childclass="ghost">
      <geom name="book1" type="box" pos="0 0 -0.055" size="0.035 0.10 0.025" rgba="0.8 0.2 0.2 1"/>
      <geom name="book2" type="box" pos="0 0 0.0" size="0.035 0.10 0.03" rgba="0.2 0.6 0.2 1"/>
      <geom name="book3" type="box" pos="0 0 0.055" size="0.035 0.10 0.025" rgba="0.2 0.3 0.8 1"/>
    </body>
    <body name="cup" mocap="true" pos="0.31 -0.22 0.86" childclass="ghost">
      <geom name="cup_geom" type="cylinder" pos="0 0 -0.01" size="0.015 0.04" rgba="0.9 0.9 0.95 1"/>
    </body>
  </worldbody>
</mujoco>
