<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/><link name="b"/>
  <joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>
</robot>
