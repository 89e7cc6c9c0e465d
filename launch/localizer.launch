<!-- The localizer that refines the recovered pose: amcl's topics (scan, initialpose, map, amcl_pose,
     particlecloud, map -> odom TF, global_localization) either way.
     localizer:=builtin  kidnap_recovery's own (config/localizer.yaml); runs anywhere.
     localizer:=amcl     ROS navigation's amcl (config/amcl.yaml, same values); needs ros-noetic-amcl. -->
<launch>
  <arg name="localizer" default="builtin" doc="builtin | amcl"/>
  <arg name="initial_pose_x" default="0.0"/>
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="scan" default="scan" doc="the LaserScan topic"/>
  <!-- refuse anything else by name instead of silently starting no localizer -->
  <arg name="_valid_localizer" value="$(eval ['builtin', 'amcl'].index(localizer))"/>

  <arg name="pkg" value="$(eval 'kidnap_recovery' if localizer == 'builtin' else 'amcl')"/>
  <arg name="type" value="$(eval 'localizer' if localizer == 'builtin' else 'amcl')"/>
  <arg name="config" value="$(eval 'localizer' if localizer == 'builtin' else 'amcl')"/>

  <node pkg="$(arg pkg)" type="$(arg type)" name="$(arg type)" output="screen">
    <rosparam command="load" file="$(find kidnap_recovery)/config/$(arg config).yaml"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>
</launch>
