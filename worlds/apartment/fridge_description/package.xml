<?xml version="1.0"?>
<package format="3">
  <name>fridge_description</name>
  <version>0.1.0</version>
  <description>The fridge of articover's apartment world, as a ROS description package.</description>
  <maintainer email="articover@example.org">articover</maintainer>
  <license>same as articover</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>xacro</exec_depend>
  <export><build_type>ament_cmake</build_type></export>
</package>
