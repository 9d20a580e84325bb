<?xml version="1.0"?>
<!--
  KUKA KR 30 HA, written for binpick from the published kinematic dimensions:
  OPW parameters a1 = 0.350, a2 = -0.145, b = 0, c1 = 0.815, c2 = 0.850, c3 = 0.820,
  c4 = 0.170 m (the same arm geometry as the KR 60 HA).
  Joint ranges and speeds as given in KUKA's specification for the KR 30 HA:
  A1 +-185, A2 -135..+35, A3 -120..+158, A4 +-350, A5 +-119, A6 +-350 deg;
  140, 126, 140, 260, 245, 322 deg/s.
  (Figures of KUKA's product specification, not re-checked against a current datasheet.)
  Efforts are placeholders (kinematics does not use them).
-->
<!--
  Kinematics follow KUKA's axis conventions: A1 turns about -z, A2 and A3 about +y, A4 and
  A6 about -x, A5 about +y, so URDF joint values equal the controller's axis angles. At all
  zeros the upper arm and the forearm point horizontally forward (+x), as at KUKA's
  mechanical zero; the usual home is A2 = -90 deg, A3 = +90 deg.
  Frames: base_link on the mounting surface, on the A1 axis. link_i is the part moved by
  A(i), its frame on the A(i) axis. flange is the mounting flange (tool0).
  Collision geometry: boxes and cylinders enclosing the arm's outline, from the published
  dimension drawings; no meshes.
-->
<robot name="kr30_ha">
  <link name="base_link">
    <collision name="base_plate">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.75 0.75 0.2"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision name="column">
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.4"/></geometry>
    </collision>
    <collision name="shoulder">
      <origin xyz="0.22 0 0.74" rpy="0 0 0"/>
      <geometry><box size="0.65 0.55 0.35"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision name="hub">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.2" length="0.42"/></geometry>
    </collision>
    <collision name="upper_arm">
      <origin xyz="0.425 0 0" rpy="0 0 0"/>
      <geometry><box size="1.1 0.25 0.3"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision name="elbow">
      <origin xyz="0.05 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.5 0.36 0.46"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision name="forearm">
      <origin xyz="0.35 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.13" length="0.6"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision name="wrist">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.11" length="0.25"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision name="flange_disc">
      <origin xyz="-0.015 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.08" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="flange"/>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" velocity="2.443460952792061" effort="2000"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.35 0 0.815" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.356194490192345" upper="0.6108652381980153" velocity="2.199114857512855" effort="2000"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.85 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.7576202181510405" velocity="2.443460952792061" effort="1000"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.145" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" velocity="4.537856055185257" effort="300"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.82 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.076941809873252" upper="2.076941809873252" velocity="4.276056667386108" effort="300"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.17 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" velocity="5.619960191421741" effort="200"/>
  </joint>
  <!-- The flange frame: z out of the mounting flange (along A6), x up at the zero position. -->
  <joint name="joint_a6-flange" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
