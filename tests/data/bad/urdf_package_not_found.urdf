<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><visual><geometry><mesh filename="package://no_such_pkg/meshes/a.stl"/></geometry></visual></link>
</robot>
