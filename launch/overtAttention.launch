<!-- Start the attention node (a drop-in replacement for cssr_system's overtAttention).
     Use: source scripts/env.sh && roslaunch launch/overtAttention.launch platform:=robot
     Any configuration key can be passed as a private parameter of the node. -->
<launch>
  <arg name="platform" default="robot" doc="robot (pepperTopics.dat) or simulator"/>
  <arg name="config" default="$(dirname)/../config/overtAttentionConfiguration.ini"/>
  <arg name="verbose" default="false"/>
  <node name="overtAttention" pkg="attention_bt" type="overtAttention" output="screen" required="false">
    <param name="platform" value="$(arg platform)"/>
    <param name="config" value="$(arg config)"/>
    <param name="verboseMode" value="$(arg verbose)"/>
  </node>
</launch>
