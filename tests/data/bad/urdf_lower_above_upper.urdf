<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/><link name="b"/>
  <joint name="hinge" type="revolute"><parent link="a"/><child link="b"/><limit lower="1.0" upper="-1.0"/></joint>
</robot>
