<?xml version="1.0"?>
<!--
  KUKA LWR4+ (7 DoF) with a gripper tool, for the safedoor stack.

  Sources
  - Lengths, joint ranges, velocity and torque limits: KUKA LWR4+ datasheet / specification
    (base to A2 0.3105 m = 0.11 + 0.2005, A2 to A4 0.40 m, A4 to A6 0.39 m, A6 to flange 0.078 m;
    +-170 deg on A1, A3, A5, A7 and +-120 deg on A2, A4, A6; 110 110 128 128 204 184 184 deg/s;
    176 176 100 100 100 38 38 Nm).
  - Link masses: in line with the published CAD-derived dynamic identification of the LWR4+
    (Jubien, Gautier, Janot, "Dynamic identification of the Kuka LightWeight robot: comparison
    between actual and confidential Kuka's parameters", AIM 2014).
  - Centres of mass and inertias are APPROXIMATIONS (cylinder-like links, CoM near the middle of
    each link, small products of inertia), physically valid but not identified values.

  Conventions (the authors' lab): every joint frame is aligned with the base at q = 0, the arm then
  points straight up along +z; A1, A3, A5, A7 turn about +z, A2 and A6 about +y, A4 about -y.
  Frames: base_link (0), flange (W), tcp (E, the task frame). The tcp is 0.10 m beyond the flange
  along the flange z axis and turned by pi about x, so that its z axis points back from the gripped
  handle towards the robot: the pulling direction of the door-opening task.

  The MJCF twin of this file is lwr4plus.xml; test/kinematics proves that both agree.
-->
<robot name="lwr4plus">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0027" ixy="0" ixz="0" iyy="0.0027" iyz="0" izz="0.0029"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.055"/>
      <geometry><cylinder radius="0.07" length="0.11"/></geometry>
    </visual>
  </link>

  <joint name="a1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" velocity="1.9198622" effort="176"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.010 0.125" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0130" ixy="0" ixz="0" iyy="0.0127" iyz="0.0004" izz="0.0044"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.06" length="0.2005"/></geometry>
    </visual>
  </link>

  <joint name="a2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.2005" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="1.9198622" effort="176"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0.012 0.075" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0122" ixy="0" ixz="0" iyy="0.0119" iyz="-0.0005" izz="0.0042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.06" length="0.20"/></geometry>
    </visual>
  </link>

  <joint name="a3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.20" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" velocity="2.2340214" effort="100"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.010 0.125" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0130" ixy="0" ixz="0" iyy="0.0127" iyz="0.0004" izz="0.0044"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.06" length="0.20"/></geometry>
    </visual>
  </link>

  <joint name="a4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.20" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="2.2340214" effort="100"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 -0.012 0.075" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0122" ixy="0" ixz="0" iyy="0.0119" iyz="-0.0005" izz="0.0042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.095"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
    </visual>
  </link>

  <joint name="a5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" velocity="3.5604717" effort="100"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0.008 0.120" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0080" ixy="0" ixz="0" iyy="0.0077" iyz="0.0003" izz="0.0028"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.055" length="0.20"/></geometry>
    </visual>
  </link>

  <joint name="a6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.20" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="3.2114058" effort="38"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0.004 0.012" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0036" ixy="0" ixz="0" iyy="0.0035" iyz="0.0001" izz="0.0030"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.039"/>
      <geometry><cylinder radius="0.05" length="0.078"/></geometry>
    </visual>
  </link>

  <joint name="a7" type="revolute">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" velocity="3.2114058" effort="38"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 -0.008" rpy="0 0 0"/>
      <mass value="0.11"/>
      <inertia ixx="0.000046" ixy="0" ixz="0" iyy="0.000046" iyz="0" izz="0.000088"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.008"/>
      <geometry><cylinder radius="0.04" length="0.016"/></geometry>
    </visual>
  </link>

  <joint name="tool_mount" type="fixed">
    <parent link="flange"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.03" length="0.10"/></geometry>
    </visual>
  </link>

  <joint name="tcp_offset" type="fixed">
    <parent link="tool"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.10" rpy="3.14159265358979 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
