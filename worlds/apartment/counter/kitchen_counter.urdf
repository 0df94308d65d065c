<?xml version="1.0"?>
<!-- Written by articover's world builder (sim/src/generator/) in the conventions of ReplicaCAD/Habitat; regenerate, do not edit. -->
<robot name="kitchen_counter">
  <link name="base"/>
  <link name="cupboard">
    <inertial><origin xyz="0, 0.2874, -0.321851" rpy="0, 0, 0"/><mass value="45.21323"/><inertia ixx="5.202462" ixy="0" ixz="0" iyy="3.23286" iyz="0.009587" izz="5.797945"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="cupboard.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="side_l"><origin xyz="-0.291, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.291, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.109, -0.3" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.6"/></geometry></collision>
    <collision name="top"><origin xyz="0, 0.861, -0.3" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.6"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.485, -0.596" rpy="0, 0, 0"/><geometry><box size="0.564, 0.734, 0.008"/></geometry></collision>
    <collision name="plinth"><origin xyz="0, 0.05, -0.32" rpy="0, 0, 0"/><geometry><box size="0.6, 0.1, 0.52"/></geometry></collision>
    <collision name="s0_stop_l"><origin xyz="-0.272, 0.485, -0.029" rpy="0, 0, 0"/><geometry><box size="0.02, 0.734, 0.018"/></geometry></collision>
    <collision name="s0_stop_r"><origin xyz="0.272, 0.485, -0.029" rpy="0, 0, 0"/><geometry><box size="0.02, 0.734, 0.018"/></geometry></collision>
    <collision name="s0_stop_b"><origin xyz="0, 0.123, -0.029" rpy="0, 0, 0"/><geometry><box size="0.524, 0.01, 0.018"/></geometry></collision>
    <collision name="s0_stop_t"><origin xyz="0, 0.842, -0.029" rpy="0, 0, 0"/><geometry><box size="0.524, 0.02, 0.018"/></geometry></collision>
    <collision name="s0_shelf_0"><origin xyz="0, 0.447, -0.325" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.534"/></geometry></collision>
  </link>
  <link name="cupboard_door">
    <inertial><origin xyz="-0.28174, 0.366814, -0.00883" rpy="0, 0, 0"/><mass value="4"/><inertia ixx="0.178256" ixy="0.001692" ixz="0.000159" iyy="0.105508" iyz="-0.000166" izz="0.283514"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="cupboard_door.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="panel"><origin xyz="-0.28, 0.365, -0.009" rpy="0, 0, 0"/><geometry><box size="0.56, 0.73, 0.018"/></geometry></collision>
    <collision name="handle"><origin xyz="-0.515, 0.61, 0.014" rpy="0, 0, 0"/><geometry><box size="0.014, 0.14, 0.028"/></geometry></collision>
  </link>
  <link name="drawers">
    <inertial><origin xyz="0, 0.304871, -0.320654" rpy="0, 0, 0"/><mass value="48.975014"/><inertia ixx="5.561767" ixy="0" ixz="0" iyy="3.421238" iyz="0.005771" izz="6.137"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="drawers.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="side_l"><origin xyz="-0.291, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.291, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.109, -0.3" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.6"/></geometry></collision>
    <collision name="top"><origin xyz="0, 0.861, -0.3" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.6"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.485, -0.596" rpy="0, 0, 0"/><geometry><box size="0.564, 0.734, 0.008"/></geometry></collision>
    <collision name="plinth"><origin xyz="0, 0.05, -0.32" rpy="0, 0, 0"/><geometry><box size="0.6, 0.1, 0.52"/></geometry></collision>
    <collision name="divider_0"><origin xyz="0, 0.359667, -0.296" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.592"/></geometry></collision>
    <collision name="divider_1"><origin xyz="0, 0.610333, -0.296" rpy="0, 0, 0"/><geometry><box size="0.564, 0.018, 0.592"/></geometry></collision>
  </link>
  <link name="drawer_3">
    <inertial><origin xyz="0, 0.081295, -0.200814" rpy="0, 0, 0"/><mass value="4"/><inertia ixx="0.141852" ixy="0" ixz="0" iyy="0.265035" iyz="-0.007602" izz="0.157493"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="drawer_3.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="front"><origin xyz="0, 0.116333, -0.009" rpy="0, 0, 0"/><geometry><box size="0.56, 0.228667, 0.018"/></geometry></collision>
    <collision name="side_l"><origin xyz="-0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.101333, -0.462" rpy="0, 0, 0"/><geometry><box size="0.514, 0.182667, 0.012"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.015, -0.237" rpy="0, 0, 0"/><geometry><box size="0.514, 0.01, 0.438"/></geometry></collision>
    <collision name="handle"><origin xyz="0, 0.162667, 0.014" rpy="0, 0, 0"/><geometry><box size="0.2, 0.014, 0.028"/></geometry></collision>
  </link>
  <link name="drawer_2">
    <inertial><origin xyz="0, 0.081295, -0.200814" rpy="0, 0, 0"/><mass value="3.5"/><inertia ixx="0.12412" ixy="0" ixz="0" iyy="0.231905" iyz="-0.006651" izz="0.137806"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="drawer_3.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="front"><origin xyz="0, 0.116333, -0.009" rpy="0, 0, 0"/><geometry><box size="0.56, 0.228667, 0.018"/></geometry></collision>
    <collision name="side_l"><origin xyz="-0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.101333, -0.462" rpy="0, 0, 0"/><geometry><box size="0.514, 0.182667, 0.012"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.015, -0.237" rpy="0, 0, 0"/><geometry><box size="0.514, 0.01, 0.438"/></geometry></collision>
    <collision name="handle"><origin xyz="0, 0.162667, 0.014" rpy="0, 0, 0"/><geometry><box size="0.2, 0.014, 0.028"/></geometry></collision>
  </link>
  <link name="drawer_1">
    <inertial><origin xyz="0, 0.081295, -0.200814" rpy="0, 0, 0"/><mass value="3"/><inertia ixx="0.106389" ixy="0" ixz="0" iyy="0.198776" iyz="-0.005701" izz="0.11812"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="drawer_3.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="front"><origin xyz="0, 0.116333, -0.009" rpy="0, 0, 0"/><geometry><box size="0.56, 0.228667, 0.018"/></geometry></collision>
    <collision name="side_l"><origin xyz="-0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.263, 0.101333, -0.243" rpy="0, 0, 0"/><geometry><box size="0.012, 0.182667, 0.45"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.101333, -0.462" rpy="0, 0, 0"/><geometry><box size="0.514, 0.182667, 0.012"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.015, -0.237" rpy="0, 0, 0"/><geometry><box size="0.514, 0.01, 0.438"/></geometry></collision>
    <collision name="handle"><origin xyz="0, 0.162667, 0.014" rpy="0, 0, 0"/><geometry><box size="0.2, 0.014, 0.028"/></geometry></collision>
  </link>
  <link name="sink">
    <inertial><origin xyz="0, 0.276663, -0.322241" rpy="0, 0, 0"/><mass value="57.193822"/><inertia ixx="6.585276" ixy="0" ixz="0" iyy="5.727637" iyz="0.017595" izz="8.956955"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="sink.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="side_l"><origin xyz="-0.391, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="side_r"><origin xyz="0.391, 0.485, -0.3" rpy="0, 0, 0"/><geometry><box size="0.018, 0.77, 0.6"/></geometry></collision>
    <collision name="bottom"><origin xyz="0, 0.109, -0.3" rpy="0, 0, 0"/><geometry><box size="0.764, 0.018, 0.6"/></geometry></collision>
    <collision name="top"><origin xyz="0, 0.861, -0.3" rpy="0, 0, 0"/><geometry><box size="0.764, 0.018, 0.6"/></geometry></collision>
    <collision name="back"><origin xyz="0, 0.485, -0.596" rpy="0, 0, 0"/><geometry><box size="0.764, 0.734, 0.008"/></geometry></collision>
    <collision name="plinth"><origin xyz="0, 0.05, -0.32" rpy="0, 0, 0"/><geometry><box size="0.8, 0.1, 0.52"/></geometry></collision>
    <collision name="s0_stop_l"><origin xyz="-0.372, 0.485, -0.029" rpy="0, 0, 0"/><geometry><box size="0.02, 0.734, 0.018"/></geometry></collision>
    <collision name="s0_stop_r"><origin xyz="0.372, 0.485, -0.029" rpy="0, 0, 0"/><geometry><box size="0.02, 0.734, 0.018"/></geometry></collision>
    <collision name="s0_stop_b"><origin xyz="0, 0.123, -0.029" rpy="0, 0, 0"/><geometry><box size="0.724, 0.01, 0.018"/></geometry></collision>
    <collision name="s0_stop_t"><origin xyz="0, 0.842, -0.029" rpy="0, 0, 0"/><geometry><box size="0.724, 0.02, 0.018"/></geometry></collision>
    <collision name="s0_stop_m"><origin xyz="0, 0.48, -0.029" rpy="0, 0, 0"/><geometry><box size="0.04, 0.704, 0.018"/></geometry></collision>
    <collision name="s0_shelf_0"><origin xyz="0, 0.447, -0.325" rpy="0, 0, 0"/><geometry><box size="0.764, 0.018, 0.534"/></geometry></collision>
  </link>
  <link name="sink_door_l">
    <inertial><origin xyz="0.191075, 0.36767, -0.008749" rpy="0, 0, 0"/><mass value="3"/><inertia ixx="0.133867" ixy="-0.001145" ixz="-0.000107" iyy="0.036294" iyz="-0.000182" izz="0.169962"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="sink_door_l.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="panel"><origin xyz="0.1895, 0.365, -0.009" rpy="0, 0, 0"/><geometry><box size="0.379, 0.73, 0.018"/></geometry></collision>
    <collision name="handle"><origin xyz="0.334, 0.61, 0.014" rpy="0, 0, 0"/><geometry><box size="0.014, 0.14, 0.028"/></geometry></collision>
  </link>
  <link name="sink_door_r">
    <inertial><origin xyz="-0.191075, 0.36767, -0.008749" rpy="0, 0, 0"/><mass value="3"/><inertia ixx="0.133867" ixy="0.001145" ixz="0.000107" iyy="0.036294" iyz="-0.000182" izz="0.169962"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="sink_door_r.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="panel"><origin xyz="-0.1895, 0.365, -0.009" rpy="0, 0, 0"/><geometry><box size="0.379, 0.73, 0.018"/></geometry></collision>
    <collision name="handle"><origin xyz="-0.334, 0.61, 0.014" rpy="0, 0, 0"/><geometry><box size="0.014, 0.14, 0.028"/></geometry></collision>
  </link>
  <link name="countertop">
    <inertial><origin xyz="0, 0.885, -0.29" rpy="0, 0, 0"/><mass value="24.18"/><inertia ixx="0.77638" ixy="0" ixz="0" iyy="8.834566" iyz="0" izz="8.061814"/></inertial>
    <visual><origin xyz="0, 0, 0" rpy="0, 0, 0"/><geometry><mesh filename="countertop.glb" scale="1, 1, 1"/></geometry></visual>
    <collision name="top"><origin xyz="0, 0.885, -0.29" rpy="0, 0, 0"/><geometry><box size="2, 0.03, 0.62"/></geometry></collision>
  </link>
  <joint name="cupboard_joint" type="fixed">
    <parent link="base"/><child link="cupboard"/>
    <origin xyz="-0.7, 0, 0" rpy="0, 0, 0"/>
  </joint>
  <joint name="cupboard_door_hinge" type="revolute">
    <parent link="cupboard"/><child link="cupboard_door"/>
    <origin xyz="0.28, 0.12, 0" rpy="0, 0, 0"/>
    <axis xyz="0, 1, 0"/>
    <limit lower="0" upper="1.6" effort="20" velocity="1.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <joint name="drawers_joint" type="fixed">
    <parent link="base"/><child link="drawers"/>
    <origin xyz="-0.1, 0, 0" rpy="0, 0, 0"/>
  </joint>
  <joint name="drawer_3_slide" type="prismatic">
    <parent link="drawers"/><child link="drawer_3"/>
    <origin xyz="0, 0.118, 0" rpy="0, 0, 0"/>
    <axis xyz="0, 0, 1"/>
    <limit lower="0" upper="0.45" effort="60" velocity="0.5"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="drawer_2_slide" type="prismatic">
    <parent link="drawers"/><child link="drawer_2"/>
    <origin xyz="0, 0.368667, 0" rpy="0, 0, 0"/>
    <axis xyz="0, 0, 1"/>
    <limit lower="0" upper="0.45" effort="60" velocity="0.5"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="drawer_1_slide" type="prismatic">
    <parent link="drawers"/><child link="drawer_1"/>
    <origin xyz="0, 0.619333, 0" rpy="0, 0, 0"/>
    <axis xyz="0, 0, 1"/>
    <limit lower="0" upper="0.45" effort="60" velocity="0.5"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="sink_joint" type="fixed">
    <parent link="base"/><child link="sink"/>
    <origin xyz="0.6, 0, 0" rpy="0, 0, 0"/>
  </joint>
  <joint name="sink_door_l_hinge" type="revolute">
    <parent link="sink"/><child link="sink_door_l"/>
    <origin xyz="-0.38, 0.12, 0" rpy="0, 0, 0"/>
    <axis xyz="0, -1, 0"/>
    <limit lower="0" upper="1.6" effort="20" velocity="1.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <joint name="sink_door_r_hinge" type="revolute">
    <parent link="sink"/><child link="sink_door_r"/>
    <origin xyz="0.38, 0.12, 0" rpy="0, 0, 0"/>
    <axis xyz="0, 1, 0"/>
    <limit lower="0" upper="1.6" effort="20" velocity="1.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <joint name="countertop_joint" type="fixed">
    <parent link="base"/><child link="countertop"/>
    <origin xyz="0, 0, 0" rpy="0, 0, 0"/>
  </joint>
</robot>
