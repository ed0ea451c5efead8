<?xml version="1.0"?>
<!-- A UR5-class 6-axis arm written from the UR5's public standard DH parameters (Universal Robots:
     d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m; alpha =
     pi/2, 0, 0, pi/2, -pi/2, 0), as a user would bring it: link k's frame is DH frame k-1 turned by
     theta_k, so each joint's origin is the previous row's Tz(d) Tx(a) Rx(alpha) and tool0 is the
     last row's. Masses are the UR5's public link masses; collision cylinders are rough. Limits
     +-2 pi, 3.15 rad/s, 150 / 28 N m. maintbot's tests check its FK against the DH closed form. -->
<robot name="ur5">
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="4.0"/>
      <inertia ixx="0.00775833" ixy="0" ixz="0" iyy="0.00775833" iyz="0" izz="0.01125"/></inertial>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.08"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="3.7"/>
      <inertia ixx="0.00777" ixy="0" ixz="0" iyy="0.00777" iyz="0" izz="0.00666"/></inertial>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="-0.2125 0 0.07" rpy="0 1.5707963267948966 0"/><mass value="8.393"/>
      <inertia ixx="0.0814121" ixy="0" ixz="0" iyy="0.0814121" iyz="0" izz="0.0104913"/></inertial>
    <collision><origin xyz="-0.2125 0 0.07" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.33"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.196 0 0.01" rpy="0 1.5707963267948966 0"/><mass value="2.275"/>
      <inertia ixx="0.0179725" ixy="0" ixz="0" iyy="0.0179725" iyz="0" izz="0.00182"/></inertial>
    <collision><origin xyz="-0.196 0 0.01" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.219"/>
      <inertia ixx="0.00131042" ixy="0" ixz="0" iyy="0.00131042" iyz="0" izz="0.0009752"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.219"/>
      <inertia ixx="0.00131042" ixy="0" ixz="0" iyy="0.00131042" iyz="0" izz="0.0009752"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.09"/></geometry></collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 0.06" rpy="0 0 0"/><mass value="0.1879"/>
      <inertia ixx="8.25977e-05" ixy="0" ixz="0" iyy="8.25977e-05" iyz="0" izz="0.000115089"/></inertial>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.04"/></geometry></collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="tool0"/>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>
