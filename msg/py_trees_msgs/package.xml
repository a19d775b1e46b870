<?xml version="1.0"?>
<package format="2">
  <name>py_trees_msgs</name>
  <version>0.3.7</version>
  <description>Interface definitions of py_trees_msgs 0.3.x (Behaviour, BehaviourTree) that the attention node publishes its tree with, as py_trees_ros 0.5.x does, for rqt_py_trees (generated locally by attention-bt; never installed over a real py_trees_msgs).</description>
  <maintainer email="attention-bt@users.noreply.github.com">attention-bt</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>uuid_msgs</depend>
</package>
