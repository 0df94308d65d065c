<?xml version="1.0" encoding="utf-8"?>
<!-- Written by articover's world builder (sim/src/generator/) in the conventions of SolidWorks' URDF exporter; regenerate, do not edit. -->
<robot
  name="dining_table">
  <link
    name="base_link">
    <inertial>
      <origin
        xyz="0 0 -0.015"
        rpy="0 0 0" />
      <mass
        value="21.84" />
      <inertia
        ixx="1.166438"
        ixy="0"
        ixz="0"
        iyy="3.568838"
        iyz="0"
        izz="4.732" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/base_link.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.55 0.4 0.25 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/base_link.STL" />
      </geometry>
    </collision>
  </link>
  <link
    name="leg_1">
    <inertial>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <mass
        value="0.918916" />
      <inertia
        ixx="0.039841"
        ixy="0"
        ixz="0"
        iyy="0.039841"
        iyz="0"
        izz="0.000287" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_1.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.55 0.4 0.25 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_1.STL" />
      </geometry>
    </collision>
  </link>
  <link
    name="leg_2">
    <inertial>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <mass
        value="0.918916" />
      <inertia
        ixx="0.039841"
        ixy="0"
        ixz="0"
        iyy="0.039841"
        iyz="0"
        izz="0.000287" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_2.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.55 0.4 0.25 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_2.STL" />
      </geometry>
    </collision>
  </link>
  <link
    name="leg_3">
    <inertial>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <mass
        value="0.918916" />
      <inertia
        ixx="0.039841"
        ixy="0"
        ixz="0"
        iyy="0.039841"
        iyz="0"
        izz="0.000287" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_3.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.55 0.4 0.25 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_3.STL" />
      </geometry>
    </collision>
  </link>
  <link
    name="leg_4">
    <inertial>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <mass
        value="0.918916" />
      <inertia
        ixx="0.039841"
        ixy="0"
        ixz="0"
        iyy="0.039841"
        iyz="0"
        izz="0.000287" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_4.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.55 0.4 0.25 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://dining_table/meshes/leg_4.STL" />
      </geometry>
    </collision>
  </link>
  <joint
    name="leg_1_joint"
    type="fixed">
    <origin
      xyz="-0.64 -0.34 -0.39"
      rpy="0 0 0" />
    <parent
      link="base_link" />
    <child
      link="leg_1" />
    <axis
      xyz="0 0 0" />
    <limit
      lower="0"
      upper="0"
      effort="0"
      velocity="0" />
  </joint>
  <joint
    name="leg_2_joint"
    type="fixed">
    <origin
      xyz="0.64 -0.34 -0.39"
      rpy="0 0 0" />
    <parent
      link="base_link" />
    <child
      link="leg_2" />
    <axis
      xyz="0 0 0" />
    <limit
      lower="0"
      upper="0"
      effort="0"
      velocity="0" />
  </joint>
  <joint
    name="leg_3_joint"
    type="fixed">
    <origin
      xyz="-0.64 0.34 -0.39"
      rpy="0 0 0" />
    <parent
      link="base_link" />
    <child
      link="leg_3" />
    <axis
      xyz="0 0 0" />
    <limit
      lower="0"
      upper="0"
      effort="0"
      velocity="0" />
  </joint>
  <joint
    name="leg_4_joint"
    type="fixed">
    <origin
      xyz="0.64 0.34 -0.39"
      rpy="0 0 0" />
    <parent
      link="base_link" />
    <child
      link="leg_4" />
    <axis
      xyz="0 0 0" />
    <limit
      lower="0"
      upper="0"
      effort="0"
      velocity="0" />
  </joint>
</robot>
