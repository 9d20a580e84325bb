<?xml version="1.0"?>
<!--
  KUKA KR 5 sixx R650, written for binpick from the published kinematic dimensions:
  OPW parameters a1 = 0.075, a2 = -0.090, b = 0, c1 = 0.335, c2 = 0.270, c3 = 0.295,
  c4 = 0.080 m (derived from the published DH table).
  Joint ranges and speeds as given in KUKA's specification for the KR 5 sixx R650:
  A1 +-170, A2 -190..+45, A3 -119..+165, A4 +-190, A5 +-120, A6 +-358 deg;
  375, 300, 375, 410, 410, 660 deg/s.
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
<robot name="kr5_sixx_r650">
  <link name="base_link">
    <collision name="base_plate">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.32 0.32 0.05"/></geometry>
    </collision>
    <collision name="base_column">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision name="column">
      <origin xyz="0 0 0.235" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.17"/></geometry>
    </collision>
    <collision name="shoulder">
      <origin xyz="0.04 0 0.33" rpy="0 0 0"/>
      <geometry><box size="0.22 0.22 0.16"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision name="hub">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.075" length="0.17"/></geometry>
    </collision>
    <collision name="upper_arm">
      <origin xyz="0.135 0 0" rpy="0 0 0"/>
      <geometry><box size="0.39 0.11 0.12"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision name="elbow">
      <origin xyz="0.03 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.18 0.13 0.2"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision name="forearm">
      <origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision name="wrist">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision name="flange_disc">
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.032" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="flange"/>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="6.544984694978735" effort="100"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.075 0 0.335" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.3161255787892263" upper="0.7853981633974483" velocity="5.235987755982989" effort="100"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.27 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.076941809873252" upper="2.8797932657906435" velocity="6.544984694978735" effort="100"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.3161255787892263" upper="3.3161255787892263" velocity="7.155849933176751" effort="20"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.295 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="7.155849933176751" effort="20"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.2482787221397" upper="6.2482787221397" velocity="11.519173063162574" effort="10"/>
  </joint>
  <!-- The flange frame: z out of the mounting flange (along A6), x up at the zero position. -->
  <joint name="joint_a6-flange" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
