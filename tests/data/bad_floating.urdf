<?xml version="1.0"?>
<!-- A floating joint (6-DOF free body) is not a serial-chain joint setik supports. -->
<robot name="floating">
  <link name="world"/>
  <link name="body"/>
  <link name="arm"/>
  <joint name="free_body" type="floating"><parent link="world"/><child link="body"/></joint>
  <joint name="j1" type="revolute"><parent link="body"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
