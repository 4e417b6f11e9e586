<?xml version="1.0"?>
<!-- A cycle without a root: a -> b -> c -> a. -->
<robot name="cycle">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j_ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j_bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j_ca" type="fixed"><parent link="c"/><child link="a"/></joint>
</robot>
