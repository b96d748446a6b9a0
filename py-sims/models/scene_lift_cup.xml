<!--
  "Lift the cup" scene of thesis Sec. 2.10.3 (Fig. 2.27) with the HRP-4-class humanoid; the
  dimensions are ours (the thesis shows the scene in photographs only), chosen so that the
  whole task lies within the standing robot's right-arm reach. World frame: the robot's (x
  forward, y left, z up, floor at z = 0); the robot stands at the origin (keyframe "start").

  Everything is simulated, nothing is placed:
  - table: a high table (counter), top 0.40 x 0.80 m at z in [0.95, 0.99], front edge 0.26 m
    in front of the pelvis, with a low shelf (top z = 0.81, front edge 0.30 m) under it;
    static, colliding;
  - books: three free bodies (0.6 kg each, 0.07 x 0.20 x 0.05-0.06 m) stacked on the front
    edge, on the demonstrated path; they collide with the robot, the table, the cup and each
    other, and fall or slide when pushed;
  - cup: a free body (0.2 kg, cylinder r = 0.022 m, 0.08 m tall, site cup_grasp at its grip,
    5 cm above its bottom) standing on the shelf under the table top; it collides with the
    table, the shelf, the books and the robot's arm, but not with the right hand's own geoms
    (palm, thumb, fingers: the hand closes around it, we model no finger contacts);
  - grasp: the weld `grasp` (r_hand to cup), declared inactive; the scenario's MujocoUnit
    (`grasps` parameter) closes it only when the r_hand site is within 5 mm of cup_grasp
    (measured in MuJoCo) and the plan asks for it, holding the relative pose of that instant,
    and opens it when the plan releases the cup;
  - keyframe "start": the "stand" posture of hrp4.xml (hand open: a closed fist's fingers
    caught the table's underside or the shelf), the props at rest.

  The model scene_cup.xml (the 7-DOF arm) is another, older scene used by other tests.
-->
<mujoco model="scene_lift_cup">
  <include file="hrp4.xml"/>

  <default>
    <default class="prop">
      <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001" solref="0.005 1"/>
    </default>
  </default>

  <worldbody>
    <body name="table" pos="0.46 0 0" childclass="prop">
      <geom name="table_top" type="box" pos="0 0 0.97" size="0.20 0.40 0.02" rgba="0.6 0.6 0.6 1"/>
      <geom name="shelf" type="box" pos="0.02 0 0.80" size="0.18 0.38 0.01" rgba="0.5 0.45 0.4 1"/>
      <geom name="table_leg1" type="box" pos="0.18 0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg2" type="box" pos="0.18 -0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg3" type="box" pos="-0.18 0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
      <geom name="table_leg4" type="box" pos="-0.18 -0.38 0.475" size="0.02 0.02 0.475" rgba="0.4 0.4 0.4 1"/>
    </body>
    <!-- the stack: book1 (bottom, 5 cm), book2 (6 cm), book3 (top, 5 cm) on the table top (z = 0.99) -->
    <body name="book1" pos="0.32 -0.13 1.015" childclass="prop">
      <freejoint name="book1_free"/>
      <geom name="book1" type="box" size="0.035 0.10 0.025" mass="0.6" rgba="0.8 0.2 0.2 1"/>
    </body>
    <body name="book2" pos="0.32 -0.13 1.070" childclass="prop">
      <freejoint name="book2_free"/>
      <geom name="book2" type="box" size="0.035 0.10 0.03" mass="0.6" rgba="0.2 0.6 0.2 1"/>
    </body>
    <body name="book3" pos="0.32 -0.13 1.125" childclass="prop">
      <freejoint name="book3_free"/>
      <geom name="book3" type="box" size="0.035 0.10 0.025" mass="0.6" rgba="0.2 0.3 0.8 1"/>
    </body>
    <!-- the cup: body origin at its centre, grip 1 cm above it, 5 cm above its bottom (on the shelf top, z = 0.81) -->
    <body name="cup" pos="0.31 -0.22 0.85" childclass="prop">
      <freejoint name="cup_free"/>
      <geom name="cup_geom" type="cylinder" pos="0 0 0" size="0.022 0.04" mass="0.2" rgba="0.9 0.9 0.95 1"/>
      <site name="cup_grasp" pos="0 0 0.01" size="0.006" rgba="0 0.8 0 1"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="r_hand" body2="cup"/>
    <exclude body1="r_fingers" body2="cup"/>
    <exclude body1="r_thumb" body2="cup"/>
    <exclude body1="r_thumb" body2="r_fingers"/>
  </contact>

  <equality>
    <weld name="grasp" body1="r_hand" body2="cup" active="false"/>
  </equality>

  <keyframe>
    <key name="start" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 -0.363557 0 0 0 0.1 0 -0.3 0 0 0 0 0 -0.214491 0.174533 -0.385467 -0.70153 -0.910207 0.3761 0.59759 0 -1.3 0.32 -0.13 1.015 1 0 0 0 0.32 -0.13 1.07 1 0 0 0 0.32 -0.13 1.125 1 0 0 0 0.31 -0.22 0.85 1 0 0 0"
         ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 -0.363557 0 0 0 0.1 0 -0.3 0 0 0 0 0 -0.214491 0.174533 -0.385467 -0.70153 -0.910207 0.3761 0.59759 0 -1.3"/>
  </keyframe>
</mujoco>
