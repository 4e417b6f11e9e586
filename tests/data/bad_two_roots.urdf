<?xml version="1.0"?>
<!-- Two separate trees: base_1 -> arm_1 and base_2 -> arm_2. -->
<robot name="two_roots">
  <link name="base_1"/>
  <link name="arm_1"/>
  <link name="base_2"/>
  <link name="arm_2"/>
  <joint name="j1" type="revolute"><parent link="base_1"/><child link="arm_1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="base_2"/><child link="arm_2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
