<!--
  Planar 3-DOF arm with a flat end-effector plate: the volleyball robot of thesis Sec. 2.10.1.

  The thesis gives no link lengths; these are ours (reach 0.75 m covers the robot's half of the
  1.60 x 0.80 m air-hockey table when the base sits at the middle of the lower edge of that half).
  Joint speed limit 7 rad/s (thesis) is a controller matter and not modelled here.

  Frame: the arm moves in the x-y plane of this file; all hinge axes are +z. The air-hockey scene
  (scene_airhockey.xml) includes this file unchanged and tilts gravity instead of the table.
  Angles in this file are radians (compiler angle="radian").
-->
<mujoco model="planar3">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="planar3">
      <joint type="hinge" axis="0 0 1" armature="0.01" damping="0.05"/>
      <geom contype="0" conaffinity="0" rgba="0.3 0.4 0.8 1"/>
      <position inheritrange="1"/>
      <site size="0.01" rgba="1 0.2 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <body name="p3_base" pos="0 0 0" childclass="planar3">
      <inertial pos="0 0 0.03" mass="4.0" diaginertia="0.012 0.012 0.018"/>
      <geom name="p3_base_geom" type="cylinder" size="0.09 0.03" pos="0 0 0.03" rgba="0.2 0.2 0.2 1"/>
      <body name="p3_link1" pos="0 0 0.08">
        <joint name="p3_j1" range="-2.6179939 2.6179939"/>
        <inertial pos="0.175 0 0" mass="1.5" diaginertia="0.0009 0.0160 0.0160"/>
        <geom name="p3_link1_geom" type="capsule" fromto="0 0 0 0.35 0 0" size="0.03"/>
        <body name="p3_link2" pos="0.35 0 0">
          <joint name="p3_j2" range="-2.6179939 2.6179939"/>
          <inertial pos="0.15 0 0" mass="1.0" diaginertia="0.0005 0.0078 0.0078"/>
          <geom name="p3_link2_geom" type="capsule" fromto="0 0 0 0.30 0 0" size="0.025"/>
          <body name="p3_link3" pos="0.30 0 0">
            <joint name="p3_j3" range="-2.0943951 2.0943951"/>
            <inertial pos="0.08 0 -0.03" mass="0.5" diaginertia="0.0012 0.0010 0.0012"/>
            <geom name="p3_link3_geom" type="capsule" fromto="0 0 0 0.09 0 0" size="0.02"/>
            <!-- the flat plate: 0.16 m wide (local y), 0.02 m thick (local x), reaching down
                 to 2 mm above the table surface (world z = 0) to bat the puck -->
            <geom name="p3_plate" type="box" pos="0.10 0 -0.058" size="0.01 0.08 0.02"
                  contype="2" conaffinity="0" friction="0.3 0.005 0.0001" rgba="0.9 0.9 0.9 1"/>
            <site name="p3_ee" pos="0.11 0 -0.058"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="p3_a1" class="planar3" joint="p3_j1" kp="400" kv="20" forcerange="-30 30"/>
    <position name="p3_a2" class="planar3" joint="p3_j2" kp="250" kv="10" forcerange="-20 20"/>
    <position name="p3_a3" class="planar3" joint="p3_j3" kp="60" kv="2" forcerange="-8 8"/>
  </actuator>

  <sensor>
    <framepos name="p3_ee_pos" objtype="site" objname="p3_ee"/>
    <framelinvel name="p3_ee_linvel" objtype="site" objname="p3_ee"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="1.2 -1.4 0.2" ctrl="1.2 -1.4 0.2"/>
  </keyframe>
</mujoco>
