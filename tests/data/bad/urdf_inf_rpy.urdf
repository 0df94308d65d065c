<?xml version="1.0"?>
<robot name="bad">
  <link name="a"><visual><origin rpy="0 inf 0"/><geometry><box size="1 1 1"/></geometry></visual></link>
</robot>
