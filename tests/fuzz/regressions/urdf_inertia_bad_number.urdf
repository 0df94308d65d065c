<?xml version="1.0"?>
<!-- fuzz_urdf finding: a bad number inside <inertia> threw out of an Eigen comma initializer,
     whose destructor asserted (abort) instead of the InputError reaching the caller. -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="x1" iyz="0" izz="1"/>
    </inertial>
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
</robot>
