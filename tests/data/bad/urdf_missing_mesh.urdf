<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><visual><geometry><mesh filename="meshes/missing.stl"/></geometry></visual></link>
</robot>
