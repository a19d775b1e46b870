<?xml version="1.0"?>
<package format="2">
  <name>attention_msgs</name>
  <version>0.1.0</version>
  <description>Interface definitions of attention-bt's own (not cssr_system's): the events of the attention node on /overtAttention/events (generated locally by attention-bt).</description>
  <maintainer email="attention-bt@users.noreply.github.com">attention-bt</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
</package>
