<?xml version="1.0"?>
<robot name="bad">
  <link name="a"><visual><origin xyz="1.0 abc 0"/><geometry><box size="1 1 1"/></geometry></visual></link>
</robot>
