<!--
  HRP-4-class humanoid, authored from published figures (Kaneko et al., "Humanoid robot HRP-4",
  IROS 2011, and the thesis Sec. 2.10.2: 1.51 m, about 39 kg, 34 articulated joints), not from
  any existing model file. Proportions: hip spacing 0.175 m, thigh 0.358, shank 0.341, ankle to
  sole 0.093, sole 0.224 x 0.130; pelvis to chest joint 0.197; shoulders 0.34 apart and 0.285
  above the chest joint; upper arm 0.283, forearm 0.234. Masses: pelvis 6.9, each leg 7.4,
  torso 7.9, head 0.64, each arm 3.7 kg (sum 37.64 kg).

  Frame: x forward, y left, z up; at qpos0 the soles lie on z = 0. Joint order (34): left leg,
  right leg (hip yaw/roll/pitch, knee, ankle pitch/roll), chest pitch/yaw, neck yaw/pitch,
  left arm, right arm (shoulder pitch/roll/yaw, elbow, wrist yaw/pitch/roll, thumb, fingers).
  Positive pitch about +y bends a leg backward, so hip flexion is negative, knee flexion
  positive and elbow flexion negative. Angles in degrees (MJCF default).
  Link inertias are box estimates; actuators are position servos with torque limits.
-->
<mujoco model="hrp4">
  <compiler angle="degree" autolimits="true" eulerseq="xyz"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <default class="hrp4">
      <joint type="hinge" damping="0.2" armature="0.05"/>
      <geom contype="1" conaffinity="1" friction="1 0.01 0.001" rgba="0.75 0.75 0.8 1"/>
      <site size="0.012" rgba="1 0.2 0.2 1"/>
      <position inheritrange="1"/>
      <default class="leg">
        <joint armature="0.1" damping="0.5"/>
      </default>
      <default class="trunk">
        <joint armature="0.1" damping="0.5"/>
      </default>
      <default class="arm">
        <joint armature="0.03" damping="0.2"/>
      </default>
      <default class="wrist">
        <joint armature="0.01" damping="0.05"/>
      </default>
      <default class="hand">
        <joint armature="0.005" damping="0.02"/>
        <geom rgba="0.3 0.3 0.3 1"/>
      </default>
      <default class="sole">
        <geom rgba="0.2 0.2 0.2 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.8 0.85 0.8 1"/>
    <body name="pelvis" pos="0 0 0.792" childclass="hrp4">
      <freejoint name="root"/>
      <inertial pos="0 0 0.06" mass="6.9" diaginertia="0.04255 0.02599 0.03910"/>
      <geom name="pelvis_geom" type="box" pos="0 0 0.07" size="0.07 0.11 0.07"/>
      <site name="pelvis" pos="0 0 0"/>
      <body name="l_hip_yaw_link" pos="0 0.0875 0">
        <joint name="l_hip_yaw" class="leg" axis="0 0 1" range="-45 45"/>
        <inertial pos="0 0 0.02" mass="0.6" diaginertia="0.00036 0.00050 0.00050"/>
        <body name="l_hip_roll_link">
          <joint name="l_hip_roll" class="leg" axis="1 0 0" range="-30 45"/>
          <inertial pos="0 0 0" mass="0.9" diaginertia="0.00096 0.00123 0.00123"/>
          <body name="l_thigh">
            <joint name="l_hip_pitch" class="leg" axis="0 1 0" range="-110 30"/>
            <inertial pos="0 0 -0.15" mass="2.6" diaginertia="0.02167 0.02167 0.00433"/>
            <geom name="l_thigh_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.31" size="0.05"/>
            <body name="l_shank" pos="0 0 -0.358">
              <joint name="l_knee" class="leg" axis="0 1 0" range="0.7 124.7"/>
              <inertial pos="0 0 -0.14" mass="2.0" diaginertia="0.01635 0.01635 0.00270"/>
              <geom name="l_shank_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.30" size="0.045"/>
              <body name="l_ankle_link" pos="0 0 -0.341">
                <joint name="l_ankle_pitch" class="leg" axis="0 1 0" range="-70 50"/>
                <inertial pos="0 0 0" mass="0.4" diaginertia="0.00024 0.00024 0.00024"/>
                <body name="l_foot">
                  <joint name="l_ankle_roll" class="leg" axis="1 0 0" range="-30 25"/>
                  <inertial pos="0.02 0 -0.065" mass="0.9" diaginertia="0.00145 0.00395 0.00503"/>
                  <geom name="l_sole_geom" class="sole" type="box" pos="0.02 0 -0.073" size="0.112 0.065 0.02"/>
                  <site name="l_sole" pos="0.02 0 -0.093"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="r_hip_yaw_link" pos="0 -0.0875 0">
        <joint name="r_hip_yaw" class="leg" axis="0 0 1" range="-45 45"/>
        <inertial pos="0 0 0.02" mass="0.6" diaginertia="0.00036 0.00050 0.00050"/>
        <body name="r_hip_roll_link">
          <joint name="r_hip_roll" class="leg" axis="1 0 0" range="-45 30"/>
          <inertial pos="0 0 0" mass="0.9" diaginertia="0.00096 0.00123 0.00123"/>
          <body name="r_thigh">
            <joint name="r_hip_pitch" class="leg" axis="0 1 0" range="-110 30"/>
            <inertial pos="0 0 -0.15" mass="2.6" diaginertia="0.02167 0.02167 0.00433"/>
            <geom name="r_thigh_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.31" size="0.05"/>
            <body name="r_shank" pos="0 0 -0.358">
              <joint name="r_knee" class="leg" axis="0 1 0" range="0.7 124.7"/>
              <inertial pos="0 0 -0.14" mass="2.0" diaginertia="0.01635 0.01635 0.00270"/>
              <geom name="r_shank_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.30" size="0.045"/>
              <body name="r_ankle_link" pos="0 0 -0.341">
                <joint name="r_ankle_pitch" class="leg" axis="0 1 0" range="-70 50"/>
                <inertial pos="0 0 0" mass="0.4" diaginertia="0.00024 0.00024 0.00024"/>
                <body name="r_foot">
                  <joint name="r_ankle_roll" class="leg" axis="1 0 0" range="-25 30"/>
                  <inertial pos="0.02 0 -0.065" mass="0.9" diaginertia="0.00145 0.00395 0.00503"/>
                  <geom name="r_sole_geom" class="sole" type="box" pos="0.02 0 -0.073" size="0.112 0.065 0.02"/>
                  <site name="r_sole" pos="0.02 0 -0.093"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="waist" pos="0 0 0.197">
        <joint name="chest_pitch" class="trunk" axis="0 1 0" range="-10 60"/>
        <inertial pos="0 0 -0.02" mass="1.5" diaginertia="0.00485 0.00260 0.00585"/>
        <geom name="waist_geom" type="box" pos="0 0 -0.03" size="0.06 0.09 0.04"/>
        <body name="torso">
          <joint name="chest_yaw" class="trunk" axis="0 0 1" range="-45 45"/>
          <inertial pos="-0.01 0 0.16" mass="6.4" diaginertia="0.06677 0.05333 0.04800"/>
          <geom name="torso_geom" type="box" pos="0 0 0.17" size="0.09 0.12 0.13"/>
          <body name="neck_link" pos="0 0 0.33">
            <joint name="neck_yaw" class="wrist" axis="0 0 1" range="-60 60"/>
            <inertial pos="0 0 0.02" mass="0.14" diaginertia="0.00005 0.00005 0.00004"/>
            <body name="head" pos="0 0 0.05">
              <joint name="neck_pitch" class="wrist" axis="0 1 0" range="-30 40"/>
              <inertial pos="0.01 0 0.07" mass="0.5" diaginertia="0.00141 0.00141 0.00141"/>
              <geom name="head_geom" type="sphere" pos="0.01 0 0.07" size="0.071"/>
              <site name="head" pos="0.01 0 0.07" euler="0 0 0"/>
            </body>
          </body>
          <body name="l_shoulder_pitch_link" pos="0 0.170 0.285">
            <joint name="l_shoulder_pitch" class="arm" axis="0 1 0" range="-147 60"/>
            <inertial pos="0 0 0" mass="0.4" diaginertia="0.00024 0.00024 0.00024"/>
            <body name="l_shoulder_roll_link">
              <joint name="l_shoulder_roll" class="arm" axis="1 0 0" range="-10 95"/>
              <inertial pos="0 0 -0.02" mass="0.5" diaginertia="0.00041 0.00041 0.00041"/>
              <body name="l_upper_arm">
                <joint name="l_shoulder_yaw" class="arm" axis="0 0 1" range="-90 90"/>
                <inertial pos="0 0 -0.12" mass="0.9" diaginertia="0.00517 0.00517 0.00096"/>
                <geom name="l_upper_arm_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.25" size="0.04"/>
                <body name="l_forearm" pos="0 0 -0.283">
                  <joint name="l_elbow" class="arm" axis="0 1 0" range="-123 2"/>
                  <inertial pos="0 0 -0.10" mass="0.7" diaginertia="0.00286 0.00286 0.00057"/>
                  <geom name="l_forearm_geom" type="capsule" fromto="0 0 -0.03 0 0 -0.20" size="0.035"/>
                  <body name="l_wrist_yaw_link" pos="0 0 -0.234">
                    <joint name="l_wrist_yaw" class="wrist" axis="0 0 1" range="-90 90"/>
                    <inertial pos="0 0 0" mass="0.4" diaginertia="0.00017 0.00017 0.00017"/>
                    <body name="l_wrist_pitch_link">
                      <joint name="l_wrist_pitch" class="wrist" axis="0 1 0" range="-60 60"/>
                      <inertial pos="0 0 0" mass="0.3" diaginertia="0.00008 0.00008 0.00008"/>
                      <body name="l_hand">
                        <joint name="l_wrist_roll" class="wrist" axis="1 0 0" range="-60 60"/>
                        <inertial pos="0 0 -0.05" mass="0.3" diaginertia="0.00018 0.00028 0.00015"/>
                        <geom name="l_hand_geom" type="box" pos="0 0 -0.05" size="0.035 0.015 0.04"/>
                        <site name="l_hand" pos="0 0 -0.06"/>
                        <body name="l_thumb" pos="0.03 0 -0.03">
                          <joint name="l_thumb" class="hand" axis="0 -1 0" range="0 60"/>
                          <inertial pos="0.008 0 -0.02" mass="0.1" diaginertia="0.00002 0.00002 0.00001"/>
                          <geom name="l_thumb_geom" type="capsule" fromto="0.005 0 0 0.015 0 -0.04" size="0.01"/>
                        </body>
                        <body name="l_fingers" pos="0 0 -0.09">
                          <joint name="l_fingers" class="hand" axis="0 1 0" range="-90 0"/>
                          <inertial pos="0 0 -0.025" mass="0.1" diaginertia="0.00003 0.00005 0.00003"/>
                          <geom name="l_fingers_geom" type="box" pos="0 0 -0.03" size="0.03 0.012 0.025"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="r_shoulder_pitch_link" pos="0 -0.170 0.285">
            <joint name="r_shoulder_pitch" class="arm" axis="0 1 0" range="-147 60"/>
            <inertial pos="0 0 0" mass="0.4" diaginertia="0.00024 0.00024 0.00024"/>
            <body name="r_shoulder_roll_link">
              <joint name="r_shoulder_roll" class="arm" axis="1 0 0" range="-95 10"/>
              <inertial pos="0 0 -0.02" mass="0.5" diaginertia="0.00041 0.00041 0.00041"/>
              <body name="r_upper_arm">
                <joint name="r_shoulder_yaw" class="arm" axis="0 0 1" range="-90 90"/>
                <inertial pos="0 0 -0.12" mass="0.9" diaginertia="0.00517 0.00517 0.00096"/>
                <geom name="r_upper_arm_geom" type="capsule" fromto="0 0 -0.04 0 0 -0.25" size="0.04"/>
                <body name="r_forearm" pos="0 0 -0.283">
                  <joint name="r_elbow" class="arm" axis="0 1 0" range="-123 2"/>
                  <inertial pos="0 0 -0.10" mass="0.7" diaginertia="0.00286 0.00286 0.00057"/>
                  <geom name="r_forearm_geom" type="capsule" fromto="0 0 -0.03 0 0 -0.20" size="0.035"/>
                  <body name="r_wrist_yaw_link" pos="0 0 -0.234">
                    <joint name="r_wrist_yaw" class="wrist" axis="0 0 1" range="-90 90"/>
                    <inertial pos="0 0 0" mass="0.4" diaginertia="0.00017 0.00017 0.00017"/>
                    <body name="r_wrist_pitch_link">
                      <joint name="r_wrist_pitch" class="wrist" axis="0 1 0" range="-60 60"/>
                      <inertial pos="0 0 0" mass="0.3" diaginertia="0.00008 0.00008 0.00008"/>
                      <body name="r_hand">
                        <joint name="r_wrist_roll" class="wrist" axis="1 0 0" range="-60 60"/>
                        <inertial pos="0 0 -0.05" mass="0.3" diaginertia="0.00018 0.00028 0.00015"/>
                        <geom name="r_hand_geom" type="box" pos="0 0 -0.05" size="0.035 0.015 0.04"/>
                        <site name="r_hand" pos="0 0 -0.06"/>
                        <body name="r_thumb" pos="0.03 0 -0.03">
                          <joint name="r_thumb" class="hand" axis="0 1 0" range="0 60"/>
                          <inertial pos="0.008 0 -0.02" mass="0.1" diaginertia="0.00002 0.00002 0.00001"/>
                          <geom name="r_thumb_geom" type="capsule" fromto="0.005 0 0 0.015 0 -0.04" size="0.01"/>
                        </body>
                        <body name="r_fingers" pos="0 0 -0.09">
                          <joint name="r_fingers" class="hand" axis="0 1 0" range="-90 0"/>
                          <inertial pos="0 0 -0.025" mass="0.1" diaginertia="0.00003 0.00005 0.00003"/>
                          <geom name="r_fingers_geom" type="box" pos="0 0 -0.03" size="0.03 0.012 0.025"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="pelvis" body2="l_thigh"/>
    <exclude body1="pelvis" body2="r_thigh"/>
    <exclude body1="l_shank" body2="l_foot"/>
    <exclude body1="r_shank" body2="r_foot"/>
    <exclude body1="torso" body2="l_upper_arm"/>
    <exclude body1="torso" body2="r_upper_arm"/>
    <exclude body1="l_forearm" body2="l_hand"/>
    <exclude body1="r_forearm" body2="r_hand"/>
    <exclude body1="torso" body2="head"/>
  </contact>

  <actuator>
    <position class="hrp4" name="l_hip_yaw_act" joint="l_hip_yaw" kp="600" kv="12" forcerange="-60 60"/>
    <position class="hrp4" name="l_hip_roll_act" joint="l_hip_roll" kp="1500" kv="30" forcerange="-120 120"/>
    <position class="hrp4" name="l_hip_pitch_act" joint="l_hip_pitch" kp="1500" kv="30" forcerange="-150 150"/>
    <position class="hrp4" name="l_knee_act" joint="l_knee" kp="1500" kv="30" forcerange="-150 150"/>
    <position class="hrp4" name="l_ankle_pitch_act" joint="l_ankle_pitch" kp="1200" kv="25" forcerange="-120 120"/>
    <position class="hrp4" name="l_ankle_roll_act" joint="l_ankle_roll" kp="1000" kv="20" forcerange="-80 80"/>
    <position class="hrp4" name="r_hip_yaw_act" joint="r_hip_yaw" kp="600" kv="12" forcerange="-60 60"/>
    <position class="hrp4" name="r_hip_roll_act" joint="r_hip_roll" kp="1500" kv="30" forcerange="-120 120"/>
    <position class="hrp4" name="r_hip_pitch_act" joint="r_hip_pitch" kp="1500" kv="30" forcerange="-150 150"/>
    <position class="hrp4" name="r_knee_act" joint="r_knee" kp="1500" kv="30" forcerange="-150 150"/>
    <position class="hrp4" name="r_ankle_pitch_act" joint="r_ankle_pitch" kp="1200" kv="25" forcerange="-120 120"/>
    <position class="hrp4" name="r_ankle_roll_act" joint="r_ankle_roll" kp="1000" kv="20" forcerange="-80 80"/>
    <position class="hrp4" name="chest_pitch_act" joint="chest_pitch" kp="1000" kv="25" forcerange="-100 100"/>
    <position class="hrp4" name="chest_yaw_act" joint="chest_yaw" kp="500" kv="12" forcerange="-60 60"/>
    <position class="hrp4" name="neck_yaw_act" joint="neck_yaw" kp="50" kv="1" forcerange="-8 8"/>
    <position class="hrp4" name="neck_pitch_act" joint="neck_pitch" kp="50" kv="1" forcerange="-8 8"/>
    <position class="hrp4" name="l_shoulder_pitch_act" joint="l_shoulder_pitch" kp="300" kv="6" forcerange="-50 50"/>
    <position class="hrp4" name="l_shoulder_roll_act" joint="l_shoulder_roll" kp="300" kv="6" forcerange="-50 50"/>
    <position class="hrp4" name="l_shoulder_yaw_act" joint="l_shoulder_yaw" kp="150" kv="3" forcerange="-30 30"/>
    <position class="hrp4" name="l_elbow_act" joint="l_elbow" kp="200" kv="4" forcerange="-30 30"/>
    <position class="hrp4" name="l_wrist_yaw_act" joint="l_wrist_yaw" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="l_wrist_pitch_act" joint="l_wrist_pitch" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="l_wrist_roll_act" joint="l_wrist_roll" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="l_thumb_act" joint="l_thumb" kp="5" kv="0.1" forcerange="-3 3"/>
    <position class="hrp4" name="l_fingers_act" joint="l_fingers" kp="5" kv="0.1" forcerange="-3 3"/>
    <position class="hrp4" name="r_shoulder_pitch_act" joint="r_shoulder_pitch" kp="300" kv="6" forcerange="-50 50"/>
    <position class="hrp4" name="r_shoulder_roll_act" joint="r_shoulder_roll" kp="300" kv="6" forcerange="-50 50"/>
    <position class="hrp4" name="r_shoulder_yaw_act" joint="r_shoulder_yaw" kp="150" kv="3" forcerange="-30 30"/>
    <position class="hrp4" name="r_elbow_act" joint="r_elbow" kp="200" kv="4" forcerange="-30 30"/>
    <position class="hrp4" name="r_wrist_yaw_act" joint="r_wrist_yaw" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="r_wrist_pitch_act" joint="r_wrist_pitch" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="r_wrist_roll_act" joint="r_wrist_roll" kp="30" kv="0.5" forcerange="-10 10"/>
    <position class="hrp4" name="r_thumb_act" joint="r_thumb" kp="5" kv="0.1" forcerange="-3 3"/>
    <position class="hrp4" name="r_fingers_act" joint="r_fingers" kp="5" kv="0.1" forcerange="-3 3"/>
  </actuator>

  <sensor>
    <framepos name="l_hand_pos" objtype="site" objname="l_hand"/>
    <framepos name="r_hand_pos" objtype="site" objname="r_hand"/>
    <subtreecom name="com" body="pelvis"/>
    <force name="l_sole_force" site="l_sole"/>
    <force name="r_sole_force" site="r_sole"/>
  </sensor>

  <keyframe>
    <key name="stand" qpos="0 0 0.7708 1 0 0 0 0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0"
         ctrl="0 0 -0.25 0.5 -0.25 0 0 0 -0.25 0.5 -0.25 0 0 0 0 0 0 0.1 0 -0.3 0 0 0 0 0 0 -0.1 0 -0.3 0 0 0 0 0"/>
  </keyframe>
</mujoco>
