<!--
  7-DOF arm of industrial proportions (KUKA LBR iiwa 14 R820 class), authored from published
  data-sheet figures, not from any existing model file:
    link offsets (base to axis 2, 2 to 4, 4 to 6, 6 to flange): d = 0.36, 0.42, 0.40, 0.126 m
    axes alternate z, y, z, -y, z, y, z (base frame z up)
    ranges +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg
    max torques 320, 320, 176, 176, 110, 40, 40 Nm; total mass about 29 kg.
  Link masses and inertias are rounded estimates of the same class (capsule-like links).
  Angles in this file are degrees (the MJCF default).
-->
<mujoco model="iiwa7">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <default class="iiwa">
      <joint type="hinge" armature="0.1" damping="0.5"/>
      <geom type="capsule" rgba="0.95 0.55 0.1 1" contype="1" conaffinity="1"/>
      <position inheritrange="1"/>
      <site size="0.01" rgba="1 0 0 1"/>
    </default>
  </default>

  <worldbody>
    <body name="iiwa_link0" childclass="iiwa">
      <inertial pos="-0.01 0 0.07" mass="6.0" diaginertia="0.03 0.04 0.04"/>
      <geom name="iiwa_link0_geom" type="cylinder" size="0.11 0.075" pos="0 0 0.075" rgba="0.3 0.3 0.3 1"/>
      <body name="iiwa_link1" pos="0 0 0.1575">
        <joint name="iiwa_j1" axis="0 0 1" range="-170 170"/>
        <inertial pos="0 -0.03 0.12" mass="4.9" diaginertia="0.033 0.033 0.012"/>
        <geom name="iiwa_link1_geom" fromto="0 0 0.02 0 0 0.17" size="0.075"/>
        <body name="iiwa_link2" pos="0 0 0.2025">
          <joint name="iiwa_j2" axis="0 1 0" range="-120 120"/>
          <inertial pos="0.0003 0.059 0.042" mass="5.0" diaginertia="0.031 0.031 0.011"/>
          <geom name="iiwa_link2_geom" fromto="0 0 0.04 0 0 0.19" size="0.07"/>
          <body name="iiwa_link3" pos="0 0 0.2045">
            <joint name="iiwa_j3" axis="0 0 1" range="-170 170"/>
            <inertial pos="0 0.03 0.13" mass="3.9" diaginertia="0.025 0.024 0.008"/>
            <geom name="iiwa_link3_geom" fromto="0 0 0.02 0 0 0.18" size="0.065"/>
            <body name="iiwa_link4" pos="0 0 0.2155">
              <joint name="iiwa_j4" axis="0 -1 0" range="-120 120"/>
              <inertial pos="0 0.067 0.034" mass="3.6" diaginertia="0.017 0.016 0.006"/>
              <geom name="iiwa_link4_geom" fromto="0 0 0.04 0 0 0.16" size="0.065"/>
              <body name="iiwa_link5" pos="0 0 0.1845">
                <joint name="iiwa_j5" axis="0 0 1" range="-170 170"/>
                <inertial pos="0.0001 0.021 0.076" mass="2.4" diaginertia="0.010 0.009 0.003"/>
                <geom name="iiwa_link5_geom" fromto="0 0 0.02 0 0 0.17" size="0.06"/>
                <body name="iiwa_link6" pos="0 0 0.2155">
                  <joint name="iiwa_j6" axis="0 1 0" range="-120 120"/>
                  <inertial pos="0 0.0006 0.0004" mass="2.1" diaginertia="0.005 0.0036 0.0047"/>
                  <geom name="iiwa_link6_geom" fromto="0 0 -0.03 0 0 0.05" size="0.06"/>
                  <body name="iiwa_link7" pos="0 0 0.081">
                    <joint name="iiwa_j7" axis="0 0 1" range="-175 175"/>
                    <inertial pos="0 0 0.02" mass="0.6" diaginertia="0.0010 0.0010 0.0010"/>
                    <geom name="iiwa_link7_geom" type="cylinder" size="0.045 0.0225" pos="0 0 0.0225" rgba="0.3 0.3 0.3 1"/>
                    <site name="iiwa_flange" pos="0 0 0.045"/>
                    <site name="iiwa_tcp" pos="0 0 0.145" euler="0 0 -45"/>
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
    <exclude body1="iiwa_link0" body2="iiwa_link1"/>
    <exclude body1="iiwa_link0" body2="iiwa_link2"/>
    <exclude body1="iiwa_link1" body2="iiwa_link3"/>
    <exclude body1="iiwa_link2" body2="iiwa_link4"/>
    <exclude body1="iiwa_link3" body2="iiwa_link5"/>
    <exclude body1="iiwa_link4" body2="iiwa_link6"/>
    <exclude body1="iiwa_link5" body2="iiwa_link7"/>
  </contact>

  <actuator>
    <position name="iiwa_a1" class="iiwa" joint="iiwa_j1" kp="3000" kv="80" forcerange="-320 320"/>
    <position name="iiwa_a2" class="iiwa" joint="iiwa_j2" kp="3000" kv="80" forcerange="-320 320"/>
    <position name="iiwa_a3" class="iiwa" joint="iiwa_j3" kp="1500" kv="40" forcerange="-176 176"/>
    <position name="iiwa_a4" class="iiwa" joint="iiwa_j4" kp="1500" kv="40" forcerange="-176 176"/>
    <position name="iiwa_a5" class="iiwa" joint="iiwa_j5" kp="600" kv="15" forcerange="-110 110"/>
    <position name="iiwa_a6" class="iiwa" joint="iiwa_j6" kp="400" kv="8" forcerange="-40 40"/>
    <position name="iiwa_a7" class="iiwa" joint="iiwa_j7" kp="150" kv="3" forcerange="-40 40"/>
  </actuator>

  <sensor>
    <framepos name="iiwa_tcp_pos" objtype="site" objname="iiwa_tcp"/>
    <framequat name="iiwa_tcp_quat" objtype="site" objname="iiwa_tcp"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0.5236 0 -1.5708 0 1.0472 0" ctrl="0 0.5236 0 -1.5708 0 1.0472 0"/>
  </keyframe>
</mujoco>
