<?xml version="1.0"?>
<!--
  Unimation PUMA 560, kinematics after Corke & Armstrong-Helouvry (1994) as in
  Corke's Robotics Toolbox (models/DH/Puma560.py, standard DH, d1 = 0.672 m
  from the mounting surface to the shoulder axis). Every URDF link frame is the
  DH frame {i-1} turned by q_i; joint i+1's origin is Tz(d_i) Tx(a_i) Rx(alpha_i).
  Joint angles are the toolbox's: q = 0 is the "L" pose (upper arm horizontal
  along +x, forearm vertical): right/below, and wrist-singular (q5 = 0).
  Sources of every number: README.md beside this file.
-->
<robot name="puma560">
  <material name="puma_grey"><color rgba="0.75 0.75 0.72 1"/></material>
  <material name="puma_dark"><color rgba="0.25 0.25 0.25 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.015"/>
      <geometry><box size="0.36 0.36 0.03"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.29"/>
      <geometry><cylinder radius="0.1" length="0.52"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.015"/>
      <geometry><box size="0.36 0.36 0.03"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.29"/>
      <geometry><cylinder radius="0.1" length="0.52"/></geometry>
    </collision>
  </link>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" velocity="1.7453292519943295" effort="97.6"/>
  </joint>

  <link name="link_1">
    <inertial>
      <origin xyz="0 0 0.65"/>
      <mass value="1.0"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0.35"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.65"/>
      <geometry><cylinder radius="0.12" length="0.2"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0.06 0.672" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.24"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.65"/>
      <geometry><cylinder radius="0.12" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.06 0.672" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.24"/></geometry>
    </collision>
  </link>

  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.672" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" velocity="1.6580627893946132" effort="186.4"/>
  </joint>

  <link name="link_2">
    <inertial>
      <origin xyz="0.2159 0 0.08"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08"/>
      <geometry><cylinder radius="0.12" length="0.1"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <visual>
      <origin xyz="0.2159 0 0.08"/>
      <geometry><box size="0.4318 0.13 0.1"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <visual>
      <origin xyz="0.4318 0 0.08"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08"/>
      <geometry><cylinder radius="0.12" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2159 0 0.08"/>
      <geometry><box size="0.4318 0.13 0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.4318 0 0.08"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" velocity="1.7453292519943295" effort="89.4"/>
  </joint>

  <link name="link_3">
    <inertial>
      <origin xyz="0.0203 0.13 0.15005"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <visual>
      <origin xyz="0.0203 0.13 0.15005"/>
      <geometry><box size="0.1 0.46 0.09"/></geometry>
      <material name="puma_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0203 0.13 0.15005"/>
      <geometry><box size="0.1 0.46 0.09"/></geometry>
    </collision>
  </link>

  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="2.6179938779914944" effort="24.2"/>
  </joint>

  <link name="link_4">
    <inertial>
      <origin xyz="0 0 0.37"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.37"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.37"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="2.2689280275926285" effort="20.1"/>
  </joint>

  <link name="link_5">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" velocity="1.9198621771937625" effort="21.3"/>
  </joint>

  <link name="link_6">
    <inertial>
      <origin xyz="0 0 0.032"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="0.00004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04125"/>
      <geometry><cylinder radius="0.032" length="0.03"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04125"/>
      <geometry><cylinder radius="0.032" length="0.03"/></geometry>
    </collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.05625" rpy="0 0 0"/>
  </joint>

  <link name="flange"/>
</robot>
