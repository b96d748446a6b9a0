<!--
  Obstacle avoidance scene of thesis Sec. 3.9.2 with the HRP-4-class humanoid: a button on a
  table behind a narrow tunnel formed by two boxes and a roof. The hand reaches through the
  0.12 m gap between the boxes to press the button. A mocap body (hand_target) marks a goal
  for the hand. Dimensions are ours. World frame: the robot's (x forward, y left, z up, floor
  at z = 0).

  For the PL-field scenario (scenarios/tunnel_button.toml) the scene also has a free
  end-effector, `hand` (a 2 cm sphere on three slide joints with velocity servos, gravity
  compensated; qpos = its world position), that the field drives; it collides with the
  tunnel, the table and the button (collision bit 2) but not with the humanoid (bit 1). The
  tunnel and the button housing are mocap bodies so a system file can move them (events on
  `<body>.mocap_pos`). Keyframes `start_a`, `start_b`, `start_demo`: the humanoid as in
  `stand`, the hand at one of the scenario's start positions.
-->
<mujoco model="scene_button">
  <include file="hrp4.xml"/>

  <worldbody>
    <body name="table" pos="0.55 0 0">
      <geom name="table_top" type="box" pos="0 0 0.70" size="0.20 0.40 0.02" rgba="0.6 0.6 0.6 1" contype="3" conaffinity="3"/>
      <geom name="table_base" type="box" pos="0 0 0.34" size="0.15 0.30 0.34" rgba="0.4 0.4 0.4 1"/>
    </body>
    <!-- the tunnel: two grey boxes, inner faces at y = 0.20 +- 0.06, and a roof at z = 0.88 -->
    <body name="tunnel" pos="0.47 0.20 0.72" mocap="true">
      <geom name="tunnel_box_l" type="box" pos="0 0.10 0.08" size="0.08 0.04 0.08" rgba="0.5 0.5 0.5 1" contype="3" conaffinity="3"/>
      <geom name="tunnel_box_r" type="box" pos="0 -0.10 0.08" size="0.08 0.04 0.08" rgba="0.5 0.5 0.5 1" contype="3" conaffinity="3"/>
      <geom name="tunnel_roof" type="box" pos="0 0 0.18" size="0.08 0.14 0.02" rgba="0.5 0.5 0.5 0.6" contype="3" conaffinity="3"/>
    </body>
    <!-- the button: a housing and a spring-loaded cap with 1 cm travel -->
    <body name="button_housing" pos="0.62 0.20 0.72" mocap="true">
      <geom name="button_housing_geom" type="cylinder" size="0.03 0.015" pos="0 0 0.015" rgba="0.2 0.2 0.2 1" contype="3" conaffinity="3"/>
      <body name="button_cap" pos="0 0 0.035">
        <joint name="button_press" type="slide" axis="0 0 1" range="-0.01 0" stiffness="200" damping="2"/>
        <inertial pos="0 0 0" mass="0.02" diaginertia="4e-6 4e-6 4e-6"/>
        <geom name="button_cap_geom" type="cylinder" size="0.02 0.005" rgba="0.1 0.8 0.1 1" contype="3" conaffinity="3"/>
        <site name="button_top" pos="0 0 0.005" size="0.021 0.002" type="cylinder"/>
      </body>
    </body>
    <body name="hand_target" mocap="true" pos="0.62 0.20 0.80">
      <geom name="hand_target_geom" type="sphere" size="0.015" contype="0" conaffinity="0" rgba="1 0 0 0.4"/>
    </body>
    <!-- the free end-effector driven by the PL field -->
    <body name="hand" pos="0 0 0" gravcomp="1">
      <joint name="hand_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="hand_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="hand_z" type="slide" axis="0 0 1" damping="0.5"/>
      <geom name="hand_geom" type="sphere" size="0.02" mass="0.5" contype="2" conaffinity="2" rgba="0.9 0.6 0.2 1"/>
      <site name="hand_center" size="0.005"/>
    </body>
  </worldbody>

  <actuator>
    <velocity name="hand_vx" joint="hand_x" kv="50" forcerange="-30 30"/>
    <velocity name="hand_vy" joint="hand_y" kv="50" forcerange="-30 30"/>
    <velocity name="hand_vz" joint="hand_z" kv="50" forcerange="-30 30"/>
  </actuator>

  <sensor>
    <touch name="button_touch" site="button_top"/>
    <jointpos name="button_depth" joint="button_press"/>
  </sensor>

  <keyframe>
    <key name="start_a" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0 0.17 0 0.97"/>
    <key name="start_b" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0 0.23 0.33 0.88"/>
    <key name="start_demo" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0 0.2 0.05 0.95"/>
  </keyframe>
</mujoco>
