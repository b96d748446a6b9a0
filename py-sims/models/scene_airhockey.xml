<!--
  Tilted air-hockey "volleyball" table of thesis Sec. 2.10.1 with the planar 3-DOF arm.

  Table 1.60 x 0.80 m with a net at the middle; the robot plays the right half (x > -0.4 here).
  The world frame of this scene is the table frame: x along the long side, y up the slope,
  z normal to the surface (surface at z = 0). The table tilt (15 deg, our choice: the thesis
  gives none) enters through gravity, g = 9.81 * (0, -sin 15, -cos 15) m/s^2, so the puck moves
  on parabolas in the table plane (thesis eq. A.1) and the arm model stays unchanged.
  The arm base sits at the origin, at the middle of the lower edge of the robot's half.
  Angles are radians (set by the included planar3.xml: the compiler setting is global).

  Contacts (volleyball scenario): an air-hockey table is nearly frictionless, so surface and
  puck have friction 0.001 (the puck decelerates by ~0.01 m/s^2 instead of 0.02 * 9.48 =
  0.19 m/s^2 and flies on the parabola of thesis eq. A.1); the rails keep 0.1. The plate-puck
  contact is an explicit <pair> (the dynamic one is excluded, so it is not generated twice):
  App. A assumes the hit removes the relative tangential velocity (friction 1.0) and a partially
  elastic normal impact; the stiff, underdamped solref makes the hit last a few ms instead of
  the default ~20 ms (measured restitution: docs/scenarios/volleyball.md).
-->
<mujoco model="scene_airhockey">
  <include file="planar3.xml"/>
  <option gravity="0 -2.539 -9.476" timestep="0.001"/>

  <default>
    <default class="rail">
      <geom type="box" contype="1" conaffinity="1" rgba="0.6 0.6 0.6 1" friction="0.1 0.005 0.0001"/>
    </default>
  </default>

  <worldbody>
    <light name="top" pos="0 0.4 2" dir="0 0 -1" directional="true"/>
    <body name="airhockey_table" pos="-0.4 0.35 0">
      <!-- playing surface: 1.60 x 0.80 m, top face at z = 0 -->
      <geom name="table_surface" type="box" pos="0 0 -0.01" size="0.80 0.40 0.01"
            contype="1" conaffinity="1" friction="0.001 0.0001 0.00001" rgba="0.9 0.95 1 1"/>
      <geom name="rail_bottom" class="rail" pos="0 -0.41 0.02" size="0.82 0.01 0.02"/>
      <geom name="rail_top" class="rail" pos="0 0.41 0.02" size="0.82 0.01 0.02"/>
      <geom name="rail_left" class="rail" pos="-0.81 0 0.02" size="0.01 0.40 0.02"/>
      <geom name="rail_right" class="rail" pos="0.81 0 0.02" size="0.01 0.40 0.02"/>
      <!-- the net: 0.25 m high in the table plane, standing on the lower edge at the middle -->
      <geom name="net" class="rail" pos="0 -0.275 0.02" size="0.005 0.125 0.02" rgba="0.1 0.1 0.1 1"/>
      <site name="net_top" pos="0 -0.15 0.02" size="0.01"/>
    </body>
    <body name="puck" pos="-0.6 0.5 0.006">
      <freejoint name="puck_free"/>
      <!-- air-hockey puck: 64 mm diameter, 12 mm high, 20 g -->
      <inertial pos="0 0 0" mass="0.02" diaginertia="5.36e-6 5.36e-6 1.024e-5"/>
      <geom name="puck_geom" type="cylinder" size="0.032 0.006" contype="1" conaffinity="3"
            friction="0.001 0.0001 0.00001" rgba="0.9 0.1 0.1 1"/>
      <site name="puck_center" pos="0 0 0" size="0.005"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="p3_link3" body2="puck"/>
    <pair name="plate_puck" geom1="p3_plate" geom2="puck_geom" condim="3"
          friction="1.0 1.0 0.005 0.0001 0.0001" solref="0.002 1"/>
  </contact>
</mujoco>
