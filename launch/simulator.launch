<!-- The simulated TurtleBot in simulated Broun Hall, and the map of the building.
     Topics: scan, camera/image_raw, camera/camera_info, odom, /tf, /map, simulator/ground_truth;
     drive it with cmd_vel, kidnap it with simulator/kidnap_to or simulator/kidnap_random. -->
<launch>
  <arg name="world" default="$(find kidnap_recovery)/config/broun_hall/world.yaml"
       doc="world file (docs/world_format.md)"/>
  <arg name="map" default="$(find kidnap_recovery)/config/broun_hall/map.yaml"
       doc="map_server YAML of the same world (kidnap_recovery map --world W -o M)"/>
  <arg name="map_server_pkg" default="kidnap_recovery"
       doc="package of the map server: 'map_server' (ROS's, where installed) or 'kidnap_recovery' (ours, same interface)"/>
  <arg name="use_sim_time" default="false"
       doc="run on simulated time: the simulator publishes /clock at time_factor x real time"/>
  <arg name="time_factor" default="1.0" doc="simulated seconds per real second (use_sim_time only)"/>
  <arg name="seed" default="-1" doc="random seed of noise, drift and kidnaps (-1: a fresh one each run)"/>
  <arg name="image_width" default="0" doc="camera video mode width, e.g. 1920 (0: the world's, 1280)"/>
  <arg name="image_height" default="0" doc="camera video mode height, e.g. 1080 (0: the world's, 720)"/>
  <arg name="camera_rate" default="10" doc="camera frames per second"/>
  <arg name="scan_rate" default="10" doc="laser scans per second (URG-04LX: 10)"/>
  <arg name="odom_rate" default="50" doc="odometry and TF updates per second (the physics step)"/>
  <arg name="effects" default="true" doc="webcam effects: exposure wander, blur, noise, vignetting"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="kidnap_recovery" type="simulator" name="simulator" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="map" value="$(arg map)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="scan_rate" value="$(arg scan_rate)"/>
    <param name="odom_rate" value="$(arg odom_rate)"/>
    <param name="effects" value="$(arg effects)"/>
    <param name="time_factor" value="$(arg time_factor)"/>
  </node>

  <node pkg="$(arg map_server_pkg)" type="map_server" name="map_server" args="$(arg map)"/>
</launch>
