<!-- Kidnapped-robot recovery in Broun Hall (the thesis's test area, §4.1), or in any building
     given its world, library and map (atrium_hall.launch and broun_hall_marked.launch set them
     to the other shipped buildings; yours: README, "On your robot, in your building").
     sim:=true   the simulated TurtleBot (simulator, map server) - no hardware needed;
     sim:=false  the robot: urg_node (Hokuyo), usb_cam (the USB camera), the map server and the
                 sensors' mounts, as the thesis's Figure 19; the base driver (odom ->
                 base_footprint) is yours (docs/turtlebot.md).
     Either way: the map server (builtin, or ros: map_server's), the localizer (builtin, or amcl),
     the recovery node, and rviz. -->
<launch>
  <arg name="sim" default="true" doc="true: simulated robot and building; false: the real TurtleBot's drivers"/>
  <arg name="rviz" default="true" doc="open rviz with rviz/broun_hall.rviz (false in tests and CI)"/>
  <arg name="localizer" default="builtin" doc="builtin (kidnap_recovery's amcl-like localizer) | amcl (ROS navigation's)"/>
  <arg name="map_server" default="builtin" doc="builtin (kidnap_recovery's) | ros (ROS navigation's map_server)"/>
  <!-- refuse anything else by name instead of silently starting no map server -->
  <arg name="_valid_map_server" value="$(eval ['builtin', 'ros'].index(map_server))"/>
  <arg name="_map_server_pkg" value="$(eval 'kidnap_recovery' if map_server == 'builtin' else 'map_server')"/>
  <arg name="library" default="$(find kidnap_recovery)/config/broun_hall/library.yaml" doc="feature library YAML"/>
  <arg name="map" default="$(find kidnap_recovery)/config/broun_hall/map.yaml" doc="map_server map YAML"/>
  <arg name="world" default="$(find kidnap_recovery)/config/broun_hall/world.yaml" doc="simulated world (sim:=true)"/>
  <arg name="pose_model" default="pnp" doc="pnp | thesis: how the pose is computed from the trigger marker"/>
  <arg name="publish_tf" default="false" doc="the recovery node publishes map->odom (only without a localizer owning it)"/>
  <arg name="demo" default="false" doc="run the scripted kidnapping (start lost, recover, kidnapped twice: the world's robot.kidnaps, or two drawn from it) and exit"/>
  <arg name="seed" default="-1" doc="simulator seed (-1: a fresh one)"/>
  <arg name="camera_rate" default="10" doc="camera frames per second (the simulator's, or usb_cam framerate)"/>
  <arg name="image_width" default="1280" doc="camera video mode width; 1920 (with image_height 1080) recognises more from beyond 9 m (README); sim:=false needs a camera_info_url calibrated in that mode"/>
  <arg name="image_height" default="720" doc="camera video mode height"/>
  <arg name="use_sim_time" default="false" doc="the simulator is the clock (/clock; sim:=true)"/>
  <arg name="inputs_ns" default="" doc="prefix of every recovery node input (camera, scan, amcl_pose, /tf, /tf_static, /clock), e.g. 'faulty/' where a test injects faults"/>
  <!-- sim:=false: the drivers (urg_node 0.1.x and usb_cam 0.3.x, as released for Noetic) -->
  <arg name="laser_port" default="/dev/ttyACM0" doc="Hokuyo serial port (urg_node serial_port)"/>
  <arg name="camera_device" default="/dev/video0" doc="USB camera device (usb_cam video_device)"/>
  <arg name="pixel_format" default="yuyv" doc="usb_cam pixel_format: yuyv | mjpeg | uyvy | ... (a C920 sends 1280x720 yuyv at 10 fps, mjpeg at 30)"/>
  <arg name="camera_name" default="camera" doc="usb_cam camera_name: the name camera_calibration's commit writes into the calibration file"/>
  <arg name="camera_info_url" default="" doc="calibration file (file:///...); empty: camera_info_manager's ~/.ros/camera_info/CAMERA_NAME.yaml, where camera_calibration's commit writes it"/>
  <!-- the TurtleBot's mounts on base_footprint (m, rad; REP 103): the defaults are the
       simulated robot's (config/broun_hall/world.yaml), measure yours -->
  <arg name="laser_x" default="0.0" doc="laser mount: forward of base_footprint (m)"/>
  <arg name="laser_y" default="0.0" doc="laser mount: left (m)"/>
  <arg name="laser_z" default="0.30" doc="laser mount: height (m)"/>
  <arg name="laser_yaw" default="0.0" doc="laser mount: heading (rad)"/>
  <arg name="laser_roll" default="0.0" doc="laser mount: roll (rad; 3.1416 mounted upside down)"/>
  <arg name="camera_x" default="0.10" doc="camera mount: forward of base_footprint (m)"/>
  <arg name="camera_y" default="0.0" doc="camera mount: left (m)"/>
  <arg name="camera_z" default="0.45" doc="camera mount: height of the lens (m)"/>
  <arg name="camera_yaw" default="0.0" doc="camera mount: heading (rad)"/>
  <arg name="camera_pitch" default="0.0" doc="camera mount: tilt (rad, positive looks down)"/>

  <group if="$(arg sim)">
    <include file="$(find kidnap_recovery)/launch/simulator.launch">
      <arg name="world" value="$(arg world)"/>
      <arg name="map" value="$(arg map)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="camera_rate" value="$(arg camera_rate)"/>
      <arg name="image_width" value="$(arg image_width)"/>
      <arg name="image_height" value="$(arg image_height)"/>
      <arg name="use_sim_time" value="$(arg use_sim_time)"/>
      <arg name="map_server_pkg" value="$(arg _map_server_pkg)"/>
    </include>
  </group>

  <group unless="$(arg sim)">
    <!-- urg_node reads these from its private namespace (frame_id and the angles through its
         dynamic_reconfigure server) -->
    <node pkg="urg_node" type="urg_node" name="urg_node" output="screen">
      <param name="serial_port" value="$(arg laser_port)"/>
      <param name="frame_id" value="laser"/>
      <!-- the front 180 degrees only, as the thesis mounts the URG-04LX (§2.4.1) -->
      <param name="angle_min" value="-1.5708"/>
      <param name="angle_max" value="1.5708"/>
      <param name="publish_intensity" value="false"/>
    </node>
    <!-- usb_cam publishes camera/image_raw and camera/camera_info (its private topics) -->
    <node pkg="usb_cam" type="usb_cam_node" name="camera" output="screen">
      <param name="video_device" value="$(arg camera_device)"/>
      <param name="image_width" value="$(arg image_width)"/>
      <param name="image_height" value="$(arg image_height)"/>
      <param name="pixel_format" value="$(arg pixel_format)"/>
      <param name="framerate" value="$(arg camera_rate)"/>
      <param name="camera_frame_id" value="camera_optical_frame"/>
      <param name="camera_name" value="$(arg camera_name)"/>
      <param name="camera_info_url" value="$(arg camera_info_url)"/>
      <!-- a fixed focus: autofocus hunting blurs the frames the recognition needs -->
      <param name="autofocus" value="false"/>
    </node>
    <node pkg="$(arg _map_server_pkg)" type="map_server" name="map_server" args="$(arg map)"/>
    <!-- args: x y z yaw pitch roll parent child -->
    <node pkg="tf2_ros" type="static_transform_publisher" name="laser_mount"
          args="$(arg laser_x) $(arg laser_y) $(arg laser_z) $(arg laser_yaw) 0 $(arg laser_roll) base_footprint laser"/>
    <node pkg="tf2_ros" type="static_transform_publisher" name="camera_mount"
          args="$(arg camera_x) $(arg camera_y) $(arg camera_z) $(arg camera_yaw) $(arg camera_pitch) 0 base_footprint camera_link"/>
    <!-- camera_link (x forward, z up) -> the optical frame (z forward, x right, y down) -->
    <node pkg="tf2_ros" type="static_transform_publisher" name="camera_optical"
          args="0 0 0 -1.5708 0 -1.5708 camera_link camera_optical_frame"/>
  </group>

  <include file="$(find kidnap_recovery)/launch/localizer.launch">
    <arg name="localizer" value="$(arg localizer)"/>
  </include>

  <node pkg="kidnap_recovery" type="recovery_node" name="kidnap_recovery" output="screen">
    <rosparam command="load" file="$(find kidnap_recovery)/config/recovery.yaml"/>
    <param name="library_file" value="$(arg library)"/>
    <param name="pose_model" value="$(arg pose_model)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <remap from="image_raw" to="$(arg inputs_ns)camera/image_raw"/>
    <remap from="camera_info" to="$(arg inputs_ns)camera/camera_info"/>
    <remap from="scan" to="$(arg inputs_ns)scan"/>
    <remap from="amcl_pose" to="$(arg inputs_ns)amcl_pose"/>
    <remap from="/tf" to="/$(arg inputs_ns)tf"/>
    <remap from="/tf_static" to="/$(arg inputs_ns)tf_static"/>
    <remap from="/clock" to="/$(arg inputs_ns)clock"/>
  </node>

  <node if="$(arg demo)" pkg="kidnap_recovery" type="kidnap_demo" name="kidnap_demo"
        output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="map" value="$(arg map)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find kidnap_recovery)/rviz/broun_hall.rviz"/>
</launch>
