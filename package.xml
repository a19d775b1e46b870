<?xml version="1.0"?>
<!-- Lets roslaunch find this folder as the ROS package "attention_bt"
     (scripts/env.sh puts it on ROS_PACKAGE_PATH); nothing is built with catkin. -->
<package format="2">
  <name>attention_bt</name>
  <version>0.1.0</version>
  <description>Behaviour-tree attention controller for Pepper (overtAttention replacement).</description>
  <maintainer email="attention-bt@users.noreply.github.com">attention-bt</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
</package>
