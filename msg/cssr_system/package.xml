<?xml version="1.0"?>
<package format="2">
  <name>cssr_system</name>
  <version>0.0.0</version>
  <description>Interface definitions of cssr_system needed by the attention node (generated locally by attention-bt; never installed over a real cssr_system).</description>
  <maintainer email="attention-bt@users.noreply.github.com">attention-bt</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib_msgs</depend>
</package>
