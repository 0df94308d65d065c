<?xml version="1.0"?>
<robot name="bad">
  <link name="a"><visual><geometry><capsule radius="1" length="2"/></geometry></visual></link>
</robot>
