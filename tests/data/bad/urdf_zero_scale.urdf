<?xml version="1.0"?>
<robot name="bad">
  <link name="a"><visual><geometry><mesh filename="urdf_zero_scale.urdf" scale="1 0 1"/></geometry></visual></link>
</robot>
