<?xml version="1.0"?>
<!-- Kinova Jaco2 7-DOF spherical wrist, 3-finger hand (j2s7s300).
     Kinematics (joint origins, axes, limits, speeds) from kinova-ros kinova_description/urdf/j2s7s300.xacro.
     Geometry: primitives sized from the actuator and link dimensions (big actuators 0.083 m in
     diameter, wrist 0.063 m, hand 0.093 x 0.105 x 0.121 m). Visual = nominal size; collision = 1 cm
     larger all round, like the boxes the paper used for robot self-filtering. The fingers are
     folded into the hand box. Joint angles are Kinova actuator angles: all joints at pi is the
     straight vertical pose. -->
<robot name="j2s7s300">
  <link name="j2s7s300_link_base">
    <visual><origin xyz="0 0 0.0785" rpy="0 0 0"/><geometry><cylinder radius="0.0450" length="0.1570"/></geometry></visual>
    <collision><origin xyz="0 0 0.0785" rpy="0 0 0"/><geometry><cylinder radius="0.0550" length="0.1770"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_1">
    <visual><origin xyz="0 0.0008 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.0415" length="0.1600"/></geometry></visual>
    <collision><origin xyz="0 0.0008 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.0515" length="0.1800"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_2">
    <visual><origin xyz="0 -0.1025 0" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.0415" length="0.2500"/></geometry></visual>
    <collision><origin xyz="0 -0.1025 0" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.0515" length="0.2700"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_3">
    <visual><origin xyz="0 0 -0.1025" rpy="0 0 0"/><geometry><cylinder radius="0.0415" length="0.2500"/></geometry></visual>
    <collision><origin xyz="0 0 -0.1025" rpy="0 0 0"/><geometry><cylinder radius="0.0515" length="0.2700"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_4">
    <visual><origin xyz="0 0.10365 -0.0057" rpy="-1.57079633 0 0"/><geometry><cylinder radius="0.0415" length="0.2500"/></geometry></visual>
    <collision><origin xyz="0 0.10365 -0.0057" rpy="-1.57079633 0 0"/><geometry><cylinder radius="0.0515" length="0.2700"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_5">
    <visual><origin xyz="0 0 -0.051875" rpy="0 0 0"/><geometry><cylinder radius="0.0315" length="0.1350"/></geometry></visual>
    <collision><origin xyz="0 0 -0.051875" rpy="0 0 0"/><geometry><cylinder radius="0.0415" length="0.1550"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_6">
    <visual><origin xyz="0 0.051875 0" rpy="-1.57079633 0 0"/><geometry><cylinder radius="0.0315" length="0.1350"/></geometry></visual>
    <collision><origin xyz="0 0.051875 0" rpy="-1.57079633 0 0"/><geometry><cylinder radius="0.0415" length="0.1550"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_7">
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.0315" length="0.0600"/></geometry></visual>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.093 0.105 0.121"/></geometry></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.0415" length="0.0800"/></geometry></collision>
    <collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.113 0.125 0.141"/></geometry></collision>
  </link>
  <link name="j2s7s300_end_effector">
  </link>
  <joint name="j2s7s300_joint_1" type="continuous">
    <parent link="j2s7s300_link_base"/><child link="j2s7s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.14159265 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.628318531"/>
  </joint>
  <joint name="j2s7s300_joint_2" type="revolute">
    <parent link="j2s7s300_link_1"/><child link="j2s7s300_link_2"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.820304748" upper="5.462880559" effort="40" velocity="0.628318531"/>
  </joint>
  <joint name="j2s7s300_joint_3" type="continuous">
    <parent link="j2s7s300_link_2"/><child link="j2s7s300_link_3"/>
    <origin xyz="0 -0.205 0" rpy="-1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.628318531"/>
  </joint>
  <joint name="j2s7s300_joint_4" type="revolute">
    <parent link="j2s7s300_link_3"/><child link="j2s7s300_link_4"/>
    <origin xyz="0 0 -0.205" rpy="1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.523598776" upper="5.759586532" effort="40" velocity="0.628318531"/>
  </joint>
  <joint name="j2s7s300_joint_5" type="continuous">
    <parent link="j2s7s300_link_4"/><child link="j2s7s300_link_5"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.837758041"/>
  </joint>
  <joint name="j2s7s300_joint_6" type="revolute">
    <parent link="j2s7s300_link_5"/><child link="j2s7s300_link_6"/>
    <origin xyz="0 0 -0.10375" rpy="1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.134464014" upper="5.148721293" effort="40" velocity="0.837758041"/>
  </joint>
  <joint name="j2s7s300_joint_7" type="continuous">
    <parent link="j2s7s300_link_6"/><child link="j2s7s300_link_7"/>
    <origin xyz="0 0.10375 0" rpy="-1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.837758041"/>
  </joint>
  <joint name="j2s7s300_joint_end_effector" type="fixed">
    <parent link="j2s7s300_link_7"/><child link="j2s7s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.14159265 0 1.57079633"/>
  </joint>
</robot>
