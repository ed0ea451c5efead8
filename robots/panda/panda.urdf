<?xml version="1.0"?>
<!-- A 7-axis Franka-Panda-class arm written for maintbot from Franka's public kinematic facts
     (modified DH, Craig's convention: a = 0, 0, 0, 0.0825, -0.0825, 0, 0.088 m; d = 0.333, 0,
     0.316, 0, 0.384, 0, 0 m; alpha = 0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2; flange d = 0.107 m),
     so joint k's origin is Rx(alpha) Tx(a) Tz(d): xyz = (a, -d sin alpha, d cos alpha), rpy =
     (alpha, 0, 0). Joint limits, velocity limits (2.175 / 2.61 rad/s) and torque limits (87 / 12
     N m) are Franka's datasheet values. Link masses follow published identification (about 21 kg
     in all); inertias and the collision cylinders are rough, not Franka's meshes. The tip link
     panda_link8 is the flange: maintbot puts its tool-changer plate there. -->
<robot name="panda">
  <link name="panda_link0">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="2.8"/>
      <inertia ixx="0.028" ixy="0" ixz="0" iyy="0.028" iyz="0" izz="0.0168"/></inertial>
    <collision><origin xyz="0 0 0.07" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <inertial><origin xyz="0 -0.03 -0.07" rpy="0 0 0"/><mass value="4.97"/>
      <inertia ixx="0.0497" ixy="0" ixz="0" iyy="0.0497" iyz="0" izz="0.02982"/></inertial>
    <collision><origin xyz="0 0 -0.12" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry></collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link2">
    <inertial><origin xyz="0 -0.07 0.03" rpy="0 0 0"/><mass value="0.646"/>
      <inertia ixx="0.00646" ixy="0" ixz="0" iyy="0.00646" iyz="0" izz="0.003876"/></inertial>
    <collision><origin xyz="0 -0.13 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry></collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link3">
    <inertial><origin xyz="0.04 0.03 -0.07" rpy="0 0 0"/><mass value="3.229"/>
      <inertia ixx="0.03229" ixy="0" ixz="0" iyy="0.03229" iyz="0" izz="0.01937"/></inertial>
    <collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 1.93494194265e-17" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link4">
    <inertial><origin xyz="-0.05 0.05 0.03" rpy="0 0 0"/><mass value="3.588"/>
      <inertia ixx="0.03588" ixy="0" ixz="0" iyy="0.03588" iyz="0" izz="0.02153"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <link name="panda_link5">
    <inertial><origin xyz="0 0.04 -0.11" rpy="0 0 0"/><mass value="1.226"/>
      <inertia ixx="0.01226" ixy="0" ixz="0" iyy="0.01226" iyz="0" izz="0.007356"/></inertial>
    <collision><origin xyz="0 0.02 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 2.35132185436e-17" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link6">
    <inertial><origin xyz="0.05 -0.01 -0.01" rpy="0 0 0"/><mass value="1.667"/>
      <inertia ixx="0.01667" ixy="0" ixz="0" iyy="0.01667" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.08"/></geometry></collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link7">
    <inertial><origin xyz="0 0 0.08" rpy="0 0 0"/><mass value="0.735"/>
      <inertia ixx="0.00735" ixy="0" ixz="0" iyy="0.00735" iyz="0" izz="0.00441"/></inertial>
    <collision><origin xyz="0 0 0.055" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.05"/></geometry></collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link8"/>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
