<?xml version="1.0"?>
<!-- Joint j1's axis is the zero vector. -->
<robot name="zero_axis">
  <link name="base"/>
  <link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
