<?xml version="1.0"?>
<!-- A tiny cupboard: a body with a shelf, a hinged door and a drawer. Test input. -->
<robot name="cupboard">
  <material name="wood"><color rgba="0.6 0.4 0.2 1"/></material>
  <link name="world"/>
  <link name="body">
    <visual name="left"><origin xyz="0 -0.3 0.5"/><geometry><box size="0.4 0.02 1"/></geometry><material name="wood"/></visual>
    <visual name="right"><origin xyz="0 0.3 0.5"/><geometry><box size="0.4 0.02 1"/></geometry><material name="wood"/></visual>
    <visual name="shelf"><origin xyz="0 0 0.5"/><geometry><box size="0.4 0.6 0.02"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><box size="0.4 0.62 1"/></geometry></collision>
  </link>
  <link name="door">
    <visual><origin xyz="0 0.3 0.5"/><geometry><box size="0.02 0.6 1"/></geometry><material name="wood"/></visual>
  </link>
  <link name="drawer">
    <visual><geometry><box size="0.35 0.55 0.15"/></geometry></visual>
  </link>
  <joint name="world_to_body" type="fixed"><parent link="world"/><child link="body"/><origin xyz="0 0 0"/></joint>
  <joint name="door_hinge" type="revolute">
    <parent link="body"/><child link="door"/><origin xyz="0.21 -0.3 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5707963" upper="0"/>
  </joint>
  <joint name="drawer_slide" type="prismatic">
    <parent link="body"/><child link="drawer"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="50" velocity="0.5"/>
  </joint>
</robot>
