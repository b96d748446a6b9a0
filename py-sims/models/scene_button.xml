<!--
  Obstacle avoidance scene of thesis Sec. 3.9.2 with the HRP-4-class humanoid: a button on a
  table behind a narrow tunnel formed by two boxes and a roof. The hand reaches through the
  0.12 m gap between the boxes to press the button. A mocap body (hand_target) marks a goal
  for the hand. Dimensions are ours. World frame: the robot's (x forward, y left, z up, floor
  at z = 0).

  For the PL-field scenario (scenarios/tunnel_button.toml) the HRP-4's LEFT hand does the
  task: the tunnel, the table top and the button collide with the robot's links (collision
  bits 1 and 2), so an arm that touched a wall would be stopped by it. The button cap is a
  slide joint (button_press, range 1 cm) on a spring (stiffness 200 N/m, damping 2 N s/m):
  a press is its travel (sensor button_depth). The tunnel and the button housing are mocap
  bodies so a system file can move them (events on `<body>.mocap_pos`). Keyframes
  `start_a`, `start_b`, `start_demo`: the humanoid standing (the "stand" legs) 13 cm to the
  right of the origin (its left shoulder behind the moved tunnel's axis), its left hand open,
  placed by the arm and chest joints at
  one of the scenario's start positions (left-hand site at (0.17, 0.00, 0.97),
  (0.23, 0.33, 0.88), (0.20, 0.05, 0.95); written by scenarios/data/tunnel_keyframes.py).
-->
<mujoco model="scene_button">
  <include file="hrp4.xml"/>

  <worldbody>
    <body name="table" pos="0.55 0 0">
      <geom name="table_top" type="box" pos="0 0 0.70" size="0.20 0.40 0.02" rgba="0.6 0.6 0.6 1" contype="3" conaffinity="3"/>
      <geom name="table_base" type="box" pos="0 0 0.34" size="0.15 0.30 0.34" rgba="0.4 0.4 0.4 1"/>
    </body>
    <!-- the tunnel: two grey boxes, inner faces at y = 0.20 +- 0.06, 0.24 m tall, and a roof at
         z = 0.96 (for the HRP-4's forearm, which rises from the hand to the elbow: with the roof
         at 0.88 it touched it) -->
    <body name="tunnel" pos="0.47 0.20 0.72" mocap="true">
      <geom name="tunnel_box_l" type="box" pos="0 0.10 0.12" size="0.08 0.04 0.12" rgba="0.5 0.5 0.5 1" contype="3" conaffinity="3"/>
      <geom name="tunnel_box_r" type="box" pos="0 -0.10 0.12" size="0.08 0.04 0.12" rgba="0.5 0.5 0.5 1" contype="3" conaffinity="3"/>
      <geom name="tunnel_roof" type="box" pos="0 0 0.26" size="0.08 0.14 0.02" rgba="0.5 0.5 0.5 0.6" contype="3" conaffinity="3"/>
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
  </worldbody>

  <sensor>
    <touch name="button_touch" site="button_top"/>
    <jointpos name="button_depth" joint="button_press"/>
  </sensor>

  <keyframe>
    <key name="start_a" qpos="0 -0.13 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 0.61609 0 0 0.169868 -0.104391 -0.431696 -1.57667 -0.197705 0.0665715 -0.184431 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0"
         ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 0.61609 0 0 0.169868 -0.104391 -0.431696 -1.57667 -0.197705 0.0665715 -0.184431 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
    <key name="start_b" qpos="0 -0.13 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.0503246 0.0236236 0 0 -0.241356 0.546814 0.357668 -0.373399 0.47388 -0.644235 -0.858221 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0"
         ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.0503246 0.0236236 0 0 -0.241356 0.546814 0.357668 -0.373399 0.47388 -0.644235 -0.858221 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
    <key name="start_demo" qpos="0 -0.13 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 0.539103 0 0 0.0395257 -0.0569118 -0.292407 -1.40046 -0.107669 -0.0216031 -0.231417 0 0 0 -0.1 0 -0.3 0 0 0 0 0 0"
         ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 -0.174533 0.539103 0 0 0.0395257 -0.0569118 -0.292407 -1.40046 -0.107669 -0.0216031 -0.231417 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
  </keyframe>
</mujoco>
