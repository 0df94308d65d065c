<?xml version="1.0"?>
<robot name="bad">
  <xacro:property name="w" value="1"/><link name="a"/>
</robot>
