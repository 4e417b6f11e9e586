<?xml version="1.0"?>
<!-- Joint j1's upper limit is infinite. -->
<robot name="inf_limit">
  <link name="base"/>
  <link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="inf" effort="1" velocity="1"/></joint>
</robot>
