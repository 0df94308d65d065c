<?xml version="1.0"?>
<!-- Written by articover's world builder (sim/src/generator/) in the conventions of ROS description packages, as xacro expands them; regenerate, do not edit. -->
<robot name="fridge">
  <link name="world"/>
  <link name="fridge_body">
    <inertial><origin xyz="0 0.367291 0.92934" rpy="0 0 0"/><mass value="104.514176"/><inertia ixx="45.238855" ixy="0" ixz="0" iyy="49.1081" iyz="0.022498" izz="13.276728"/></inertial>
    <visual><geometry><mesh filename="package://fridge_description/meshes/visual/fridge_body.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://fridge_description/meshes/collision/fridge_body.stl"/></geometry></collision>
  </link>
  <link name="freezer_drawer">
    <inertial><origin xyz="0 0.24886 0.178305" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.333066" ixy="0" ixz="0" iyy="0.327081" iyz="0.013691" izz="0.478424"/></inertial>
    <visual><geometry><mesh filename="package://fridge_description/meshes/visual/freezer_drawer.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://fridge_description/meshes/collision/freezer_drawer.stl"/></geometry></collision>
  </link>
  <link name="fridge_door">
    <inertial><origin xyz="-0.310605 0.017129 0.649" rpy="0 0 0"/><mass value="8"/><inertia ixx="1.114656" ixy="-0.000774" ixz="0" iyy="1.36962" iyz="0" izz="0.256823"/></inertial>
    <visual><geometry><mesh filename="package://fridge_description/meshes/visual/fridge_door.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://fridge_description/meshes/collision/fridge_door.stl"/></geometry></collision>
  </link>
  <joint name="fridge_body_joint" type="fixed">
    <parent link="world"/>
    <child link="fridge_body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="freezer_drawer_slide" type="prismatic">
    <parent link="fridge_body"/>
    <child link="freezer_drawer"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.48" effort="60" velocity="0.5"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <!-- <transmission name="freezer_drawer_slide_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="freezer_drawer_slide"/></transmission> -->
  <joint name="fridge_door_hinge" type="revolute">
    <parent link="fridge_body"/>
    <child link="fridge_door"/>
    <origin xyz="0.308 0 0.53" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="20" velocity="1.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <!-- <transmission name="fridge_door_hinge_transmission"><type>transmission_interface/SimpleTransmission</type><joint name="fridge_door_hinge"/></transmission> -->
  <gazebo>
    <plugin name="joint_state_publisher" filename="libgazebo_ros_joint_state_publisher.so"><update_rate>30</update_rate></plugin>
  </gazebo>
</robot>
