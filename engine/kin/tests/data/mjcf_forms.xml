<!--
  Test fixture for mimic-kin: exercises the MJCF forms the loader claims to read, so the
  golden comparison with MuJoCo covers them: ball and slide joints, hinge `ref`, joint `pos`
  off the body origin, two joints in one body, every orientation form (quat, axisangle, euler
  with an extrinsic eulerseq, xyaxes, zaxis), nested default classes with childclass,
  geom-inferred masses (no <inertial>), fromto geoms, a mocap body and a free body.
  Angles are radians.
-->
<mujoco model="mjcf_forms">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true"/>
  <default>
    <geom type="capsule" size="0.03" density="800"/>
    <default class="link">
      <joint type="hinge" axis="0 1 0" range="-2 2"/>
      <site size="0.01"/>
      <default class="slim">
        <geom size="0.015" density="1200"/>
        <joint axis="1 0 0"/>
      </default>
    </default>
  </default>
  <worldbody>
    <site name="world_marker" pos="0.1 0.2 0.3" euler="0.1 0.2 0.3"/>
    <body name="base" pos="0 0 0.5" quat="0.9 0.1 -0.2 0.3" childclass="link">
      <geom type="box" size="0.1 0.08 0.05"/>
      <body name="a" pos="0.1 0 0.05" axisangle="1 1 0 0.7">
        <joint name="a_hinge" ref="0.3" pos="0.02 -0.01 0"/>
        <geom fromto="0 0 0 0 0 0.3"/>
        <site name="a_tip" pos="0 0 0.3" xyaxes="0 1 0 -1 0.2 0"/>
        <body name="b" pos="0 0 0.3" euler="0.3 -0.5 1.1">
          <joint name="b_ball" type="ball" pos="0 0 0.01" range="0 1.5"/>
          <inertial pos="0.01 0.02 0.1" mass="0.7" diaginertia="0.002 0.002 0.001"/>
          <geom fromto="0 0 0 0.2 0.1 0.1"/>
          <body name="c" pos="0.2 0.1 0.1" zaxis="0.3 -0.4 0.8">
            <joint name="c_slide" type="slide" axis="0 0.6 0.8" range="-0.1 0.2"/>
            <joint name="c_hinge" class="slim" pos="0 0 0.05"/>
            <geom class="slim" fromto="0 0 0 0 0 0.15"/>
            <geom type="sphere" size="0.04" pos="0 0 0.15" mass="0.2"/>
            <site name="c_tip" pos="0.01 0.02 0.17" quat="0.5 0.5 0.5 0.5"/>
          </body>
        </body>
      </body>
      <body name="d" pos="-0.1 0.05 0" zaxis="0 0 -1">
        <joint name="d_hinge" axis="0 0 1"/>
        <geom type="cylinder" size="0.02 0.1" pos="0 0 0.1"/>
        <site name="d_tip" pos="0 0 0.2"/>
      </body>
    </body>
    <body name="ghost" mocap="true" pos="0.5 0 0.2" euler="0 0 0.4">
      <geom name="ghost_geom" type="sphere" size="0.05" contype="0" conaffinity="0"/>
      <site name="ghost_site" pos="0 0.1 0"/>
    </body>
    <body name="floater" pos="0.3 -0.4 0.6" quat="0 0 0 1">
      <freejoint name="float"/>
      <geom type="box" size="0.05 0.04 0.03" mass="0.5" pos="0.01 0 0"/>
      <body name="flap" pos="0.05 0 0">
        <joint name="flap_hinge" axis="0 0 1" range="-1 1"/>
        <geom name="flap_geom" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>
        <site name="flap_tip" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
