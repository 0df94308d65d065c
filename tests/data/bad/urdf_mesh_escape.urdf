<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><visual><geometry><mesh filename="../../../../../../../../../../etc/hostname"/></geometry></visual></link>
</robot>
