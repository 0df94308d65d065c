<?xml version="1.0"?>
<robot name="bad">
  <link name="a"><visual><origin xyz="0 0 0"/></visual></link>
</robot>
