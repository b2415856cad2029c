<?xml version="1.0"?>
<!--
  Makes this folder a ROS package, so roslaunch finds the node wrapper
  nodes/pddl_refine_node (put this folder on ROS_PACKAGE_PATH). Nothing here
  is built by catkin: the nodes are the pddl-refine binary.
-->
<package format="2">
  <name>pddl_refine</name>
  <version>0.0.0</version>
  <description>pddl-refine's ROS 1 nodes: the simulated NAO and ADKRA.</description>
  <maintainer email="dev@pddl-refine.invalid">pddl-refine</maintainer>
  <license>MIT OR Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
