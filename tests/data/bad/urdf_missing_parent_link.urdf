<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/>
  <joint name="j" type="fixed"><parent link="ghost"/><child link="a"/></joint>
</robot>
