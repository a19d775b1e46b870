<?xml version="1.0"?>
<package format="2">
  <name>uuid_msgs</name>
  <version>1.0.6</version>
  <description>Interface definition of uuid_msgs (UniqueID, from ros-geographic-info's unique_identifier) that py_trees_msgs needs (generated locally by attention-bt; never installed over a real uuid_msgs).</description>
  <maintainer email="attention-bt@users.noreply.github.com">attention-bt</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
</package>
