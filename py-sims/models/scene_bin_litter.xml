<!--
  "Bin the litter" scene of thesis Sec. 2.10.2 with the HRP-4-class humanoid (dimensions and
  masses are ours; the thesis shows the props only in photographs). World frame: the robot's
  (x forward, y left, z up, floor at z = 0); the robot stands at the origin.

  Static: the table (top 0.34 x 0.60 m at z = 0.72, front edge 0.33 m in front of the pelvis)
  and the low stand the bin starts on (top at z = 0.52, left of the table). Mocap (static, with
  collision): bag_stand, the 0.40 m pedestal (a 3 cm post with a 9 x 9 cm top) that lifts the
  bag in the adaptation run (parked below the floor in the imitation run); a post, not a
  block, so the right forearm reaching past it to the bin does not rest on it.

  Dynamic (free joints, mass, collision):
  - bin: a light plastic bin, 0.41 kg, open box 0.18 x 0.18 x 0.16 m (5 mm walls), with a
    loop handle on its back (robot-side) rim whose bar is 0.28 m above the bin's bottom and
    0.085 m behind its centre (site bin_grip: the left hand's grip); origin at the bottom
    centre. A handle on the rim, not an arch over the opening, so the bag can drop in. The
    hand holds the hook (body bin_hook, 0.01 kg), joined to the bin by a damped universal
    joint (pitch, roll) at the grip: carried, the bin hangs below the grip (about 21 deg front-down, its centre of
    mass under the grip) whatever the hand's orientation, which the IK does not control.
  - garbage_bag: 0.25 kg, 0.08 x 0.10 x 0.08 m, with two grips (sites bag_grip_l/_r) 0.20 m
    apart, 0.04 m above its centre, at the ends of its handles; origin at its centre.
  - book: 0.50 kg, 0.14 x 0.14 x 0.03 m, lying on the table in both runs.

  Grasps are equality constraints, inactive at the start, that the MuJoCo unit (parameter
  `grasps` of mimic_adapters.mujoco_unit) activates only when the hand site is within a few
  millimetres of the grip site, and releases when the planner says so:
  - bin_grasp: weld l_hand - bin_hook; bag_grasp_l / bag_grasp_r: welds l_hand - garbage_bag and
    r_hand - garbage_bag, their rotational part weak (torquescale 0.1: two hands hold one bag,
    like a bag held by its handles). Each weld's relpose is set from the bodies' actual poses
    at activation (so closing it does not move anything), i.e. within the grasp tolerance of the
    hand site on the grip site.
  Simplifications: the hands' own geoms do not collide with the object they grasp (fingers
  are not modelled), the forearms not with the bag (a soft bag gives way where a rigid box
  would be shoved off its stand by the approaching arms), and the hands and forearms not with
  the bin (a coarse capsule arm retreating over the set-down bin otherwise hooks its handle
  loop and drags it off the table). The bin collides with everything else (table, stand,
  book, bag, the robot's body, legs and upper arms).

  Keyframes: "adaptation" (bag on bag_stand, raised by 0.40 m) and "imitation" (bag on the
  table, no stand); both: robot in hrp4.xml's "stand" posture, bin on its stand, book on the
  table. Sensors l_wrist_force / r_wrist_force: the force the hand body exerts on the wrist
  (hand weight + load), in the hand site's frame.
-->
<mujoco model="scene_bin_litter">
  <include file="hrp4.xml"/>

  <default>
    <default class="prop">
      <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001" density="0"/>
    </default>
    <default class="dyn">
      <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001" solref="0.005 1"/>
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
    <body name="stand" pos="0.30 0.40 0" childclass="prop">
      <geom name="stand_geom" type="box" pos="0 0 0.26" size="0.10 0.10 0.26" rgba="0.5 0.4 0.3 1"/>
    </body>
    <body name="bag_stand" mocap="true" pos="0.37 -0.19 0.92" childclass="prop">
      <geom name="bag_stand_geom" type="box" size="0.015 0.015 0.195" pos="0 0 -0.005" rgba="0.55 0.45 0.35 1"/>
      <geom name="bag_stand_top" type="box" size="0.045 0.045 0.005" pos="0 0 0.195" rgba="0.55 0.45 0.35 1"/>
      <geom name="bag_stand_foot" type="box" size="0.06 0.06 0.005" pos="0 0 -0.195" rgba="0.55 0.45 0.35 1"/>
    </body>

    <!-- bin: 0.08 + 4 x 0.07 + 0.04 + the hook 0.01 = 0.41 kg -->
    <body name="bin" pos="0.325 0.40 0.52" childclass="dyn">
      <freejoint name="bin_free"/>
      <geom name="bin_bottom" type="box" pos="0 0 0.005" size="0.09 0.09 0.005" mass="0.08" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_px" type="box" pos="0.085 0 0.085" size="0.005 0.09 0.075" mass="0.07" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_nx" type="box" pos="-0.085 0 0.085" size="0.005 0.09 0.075" mass="0.07" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_py" type="box" pos="0 0.085 0.085" size="0.08 0.005 0.075" mass="0.07" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_wall_ny" type="box" pos="0 -0.085 0.085" size="0.08 0.005 0.075" mass="0.07" rgba="0.2 0.4 0.8 1"/>
      <geom name="bin_handle_l" type="capsule" fromto="-0.085 0.03 0.16 -0.085 0.03 0.28" size="0.006" mass="0.015" rgba="0.1 0.2 0.5 1"/>
      <geom name="bin_handle_r" type="capsule" fromto="-0.085 -0.03 0.16 -0.085 -0.03 0.28" size="0.006" mass="0.015" rgba="0.1 0.2 0.5 1"/>
      <geom name="bin_handle_bar" type="capsule" fromto="-0.085 0.03 0.28 -0.085 -0.03 0.28" size="0.006" mass="0.01" rgba="0.1 0.2 0.5 1"/>
      <site name="bin_grip" pos="-0.085 0 0.28" size="0.01"/>
      <!-- the hook: what the hand holds; a damped universal joint (pitch, roll) at the grip, so
           the bin hangs from the hand whatever the hand's pitch and roll (like a bin hooked by
           its handle); the yaw follows the hand (a free yaw let the bin spin round) -->
      <body name="bin_hook" pos="-0.085 0 0.28">
        <joint name="bin_hook_pitch" type="hinge" axis="0 1 0" damping="0.1"/>
        <joint name="bin_hook_roll" type="hinge" axis="1 0 0" damping="0.1"/>
        <geom name="bin_hook_geom" type="capsule" fromto="0 0.025 0 0 -0.025 0" size="0.008" contype="0" conaffinity="0" mass="0.01" rgba="0.9 0.3 0.1 1"/>
      </body>
      <site name="bin_center" pos="0 0 0.08" size="0.005"/>
    </body>

    <!-- garbage bag: 0.25 kg; its handles are visual (no collision, no mass) -->
    <body name="garbage_bag" pos="0.37 -0.19 1.16" childclass="dyn">
      <freejoint name="garbage_bag_free"/>
      <geom name="garbage_bag_geom" type="box" size="0.04 0.05 0.04" mass="0.25" friction="1.0 0.01 0.001" rgba="0.1 0.1 0.1 1"/>
      <geom name="garbage_bag_handle_l" type="capsule" fromto="0 0.05 0.04 0 0.10 0.04" size="0.004" contype="0" conaffinity="0" mass="0" rgba="0.2 0.2 0.2 1"/>
      <geom name="garbage_bag_handle_r" type="capsule" fromto="0 -0.05 0.04 0 -0.10 0.04" size="0.004" contype="0" conaffinity="0" mass="0" rgba="0.2 0.2 0.2 1"/>
      <site name="bag_grip_l" pos="0 0.10 0.04" size="0.01"/>
      <site name="bag_grip_r" pos="0 -0.10 0.04" size="0.01"/>
    </body>

    <body name="book" pos="0.40 0.23 0.735" childclass="dyn">
      <freejoint name="book_free"/>
      <geom name="book_geom" type="box" size="0.07 0.07 0.015" mass="0.5" rgba="0.95 0.85 0.1 1"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="l_hand" body2="bin"/>
    <exclude body1="l_fingers" body2="bin"/>
    <exclude body1="l_thumb" body2="bin"/>
    <exclude body1="l_hand" body2="bin_hook"/>
    <exclude body1="l_forearm" body2="bin"/>
    <exclude body1="r_forearm" body2="bin"/>
    <exclude body1="r_hand" body2="bin"/>
    <exclude body1="r_fingers" body2="bin"/>
    <exclude body1="r_thumb" body2="bin"/>
    <exclude body1="l_hand" body2="garbage_bag"/>
    <exclude body1="l_fingers" body2="garbage_bag"/>
    <exclude body1="l_thumb" body2="garbage_bag"/>
    <exclude body1="r_hand" body2="garbage_bag"/>
    <exclude body1="r_fingers" body2="garbage_bag"/>
    <exclude body1="r_thumb" body2="garbage_bag"/>
    <exclude body1="l_forearm" body2="garbage_bag"/>
    <exclude body1="r_forearm" body2="garbage_bag"/>
  </contact>

  <equality>
    <weld name="bin_grasp" body1="l_hand" body2="bin_hook" active="false" solref="0.01 1"/>
    <weld name="bag_grasp_l" body1="l_hand" body2="garbage_bag" active="false" solref="0.05 1" torquescale="0.1"/>
    <weld name="bag_grasp_r" body1="r_hand" body2="garbage_bag" active="false" solref="0.05 1" torquescale="0.1"/>
  </equality>

  <sensor>
    <force name="l_wrist_force" site="l_hand"/>
    <force name="r_wrist_force" site="r_hand"/>
  </sensor>

  <!-- robot: hrp4.xml's "stand" posture; then bin, garbage_bag, book (pos, quat); mpos: bag_stand -->
  <keyframe>
    <key name="adaptation" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0  0.325 0.40 0.52 1 0 0 0 0 0  0.37 -0.19 1.16 1 0 0 0  0.40 0.23 0.735 1 0 0 0"
         mpos="0.37 -0.19 0.92" ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
    <key name="imitation" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0  0.325 0.40 0.52 1 0 0 0 0 0  0.37 -0.19 0.76 1 0 0 0  0.40 0.23 0.735 1 0 0 0"
         mpos="0 2 -1" ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
  </keyframe>
</mujoco>
