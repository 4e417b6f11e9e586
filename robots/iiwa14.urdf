<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820, 7-DOF.
     Kinematics (joint origins and axes) from the public iiwa_description URDF (iiwa14.xacro):
     link offsets 0.1575 + 0.2025 = 0.36 m (base to shoulder), 0.2045 + 0.2155 = 0.42 m (shoulder
     to elbow), 0.1845 + 0.2155 = 0.40 m (elbow to wrist), 0.081 + 0.045 = 0.126 m (wrist to
     flange); every joint axis is its local z. At q = 0 the arm stands straight up, flange at
     z = 1.306 m.
     Limits from the KUKA LBR iiwa 14 R820 datasheet: A1, A3, A5 +-170 deg; A2, A4, A6 +-120 deg;
     A7 +-175 deg; speeds A1 85, A2 85, A3 100, A4 75, A5 130, A6 135, A7 135 deg/s.
     Geometry: primitives, not the vendor meshes. Each link is a cylinder along the segment to the
     next joint plus a sphere at that joint (a capsule-like shape); radii from the link sizes
     (base 0.20 m across, shoulder/upper arm about 0.14 m, forearm 0.13 m, wrist 0.11-0.12 m,
     flange 0.08 m). Visual = nominal size; collision = 1 cm larger all round. -->
<robot name="iiwa14">
  <link name="iiwa_link_0">
    <visual><origin xyz="0 0 0.07875" rpy="0 0 0"/><geometry><cylinder radius="0.1000" length="0.1575"/></geometry></visual>
    <collision><origin xyz="0 0 0.07875" rpy="0 0 0"/><geometry><cylinder radius="0.1100" length="0.1775"/></geometry></collision>
  </link>
  <link name="iiwa_link_1">
    <visual><origin xyz="0 0 0.10125" rpy="0 0 0"/><geometry><cylinder radius="0.0700" length="0.2025"/></geometry></visual>
    <visual><origin xyz="0 0 0.2025" rpy="0 0 0"/><geometry><sphere radius="0.0700"/></geometry></visual>
    <collision><origin xyz="0 0 0.10125" rpy="0 0 0"/><geometry><cylinder radius="0.0800" length="0.2225"/></geometry></collision>
    <collision><origin xyz="0 0 0.2025" rpy="0 0 0"/><geometry><sphere radius="0.0800"/></geometry></collision>
  </link>
  <link name="iiwa_link_2">
    <visual><origin xyz="0 0.10225 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0700" length="0.2045"/></geometry></visual>
    <visual><origin xyz="0 0.2045 0" rpy="0 0 0"/><geometry><sphere radius="0.0700"/></geometry></visual>
    <collision><origin xyz="0 0.10225 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0800" length="0.2245"/></geometry></collision>
    <collision><origin xyz="0 0.2045 0" rpy="0 0 0"/><geometry><sphere radius="0.0800"/></geometry></collision>
  </link>
  <link name="iiwa_link_3">
    <visual><origin xyz="0 0 0.10775" rpy="0 0 0"/><geometry><cylinder radius="0.0650" length="0.2155"/></geometry></visual>
    <visual><origin xyz="0 0 0.2155" rpy="0 0 0"/><geometry><sphere radius="0.0650"/></geometry></visual>
    <collision><origin xyz="0 0 0.10775" rpy="0 0 0"/><geometry><cylinder radius="0.0750" length="0.2355"/></geometry></collision>
    <collision><origin xyz="0 0 0.2155" rpy="0 0 0"/><geometry><sphere radius="0.0750"/></geometry></collision>
  </link>
  <link name="iiwa_link_4">
    <visual><origin xyz="0 0.09225 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0650" length="0.1845"/></geometry></visual>
    <visual><origin xyz="0 0.1845 0" rpy="0 0 0"/><geometry><sphere radius="0.0650"/></geometry></visual>
    <collision><origin xyz="0 0.09225 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0750" length="0.2045"/></geometry></collision>
    <collision><origin xyz="0 0.1845 0" rpy="0 0 0"/><geometry><sphere radius="0.0750"/></geometry></collision>
  </link>
  <link name="iiwa_link_5">
    <visual><origin xyz="0 0 0.10775" rpy="0 0 0"/><geometry><cylinder radius="0.0600" length="0.2155"/></geometry></visual>
    <visual><origin xyz="0 0 0.2155" rpy="0 0 0"/><geometry><sphere radius="0.0600"/></geometry></visual>
    <collision><origin xyz="0 0 0.10775" rpy="0 0 0"/><geometry><cylinder radius="0.0700" length="0.2355"/></geometry></collision>
    <collision><origin xyz="0 0 0.2155" rpy="0 0 0"/><geometry><sphere radius="0.0700"/></geometry></collision>
  </link>
  <link name="iiwa_link_6">
    <visual><origin xyz="0 0.0405 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0550" length="0.0810"/></geometry></visual>
    <visual><origin xyz="0 0.081 0" rpy="0 0 0"/><geometry><sphere radius="0.0550"/></geometry></visual>
    <collision><origin xyz="0 0.0405 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0650" length="0.1010"/></geometry></collision>
    <collision><origin xyz="0 0.081 0" rpy="0 0 0"/><geometry><sphere radius="0.0650"/></geometry></collision>
  </link>
  <link name="iiwa_link_7">
    <visual><origin xyz="0 0 0.0225" rpy="0 0 0"/><geometry><cylinder radius="0.0400" length="0.0450"/></geometry></visual>
    <collision><origin xyz="0 0 0.0225" rpy="0 0 0"/><geometry><cylinder radius="0.0500" length="0.0650"/></geometry></collision>
  </link>
  <link name="iiwa_link_ee"/>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="320" velocity="1.483529864"/>
  </joint>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="320" velocity="1.483529864"/>
  </joint>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="176" velocity="1.745329252"/>
  </joint>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="176" velocity="1.308996939"/>
  </joint>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="110" velocity="2.268928028"/>
  </joint>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="40" velocity="2.356194490"/>
  </joint>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326191" upper="3.054326191" effort="40" velocity="2.356194490"/>
  </joint>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/><child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
</robot>
