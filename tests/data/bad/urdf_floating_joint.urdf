<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/><link name="b"/>
  <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>
</robot>
