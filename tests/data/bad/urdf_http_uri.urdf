<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><visual><geometry><mesh filename="http://example.com/a.stl"/></geometry></visual></link>
</robot>
