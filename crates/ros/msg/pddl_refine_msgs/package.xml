<?xml version="1.0"?>
<package format="2">
  <name>pddl_refine_msgs</name>
  <version>0.0.0</version>
  <description>The control service of pddl-refine's ROS nodes (experiment driving).</description>
  <maintainer email="dev@pddl-refine.invalid">pddl-refine</maintainer>
  <license>MIT OR Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
