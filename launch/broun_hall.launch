<!-- Kidnapped-robot recovery in Broun Hall (the thesis's test area, §4.1).
     sim:=true   the simulated TurtleBot (simulator, our map server) - no hardware needed;
     sim:=false  the robot: urg_node (Hokuyo), usb_cam (the USB camera), map_server, as the
                 thesis's Figure 19.
     Either way: the localizer (builtin, or amcl), the recovery node, and rviz. -->
<launch>
  <arg name="sim" default="true" doc="true: simulated robot and building; false: the real TurtleBot's drivers"/>
  <arg name="rviz" default="true" doc="open rviz with rviz/broun_hall.rviz (false in tests and CI)"/>
  <arg name="localizer" default="builtin" doc="builtin (kidnap_recovery's amcl-like localizer) | amcl (ROS navigation's)"/>
  <arg name="library" default="$(find kidnap_recovery)/config/broun_hall/library.yaml" doc="feature library YAML"/>
  <arg name="map" default="$(find kidnap_recovery)/config/broun_hall/map.yaml" doc="map_server map YAML"/>
  <arg name="world" default="$(find kidnap_recovery)/config/broun_hall/world.yaml" doc="simulated world (sim:=true)"/>
  <arg name="pose_model" default="pnp" doc="pnp | thesis: how the pose is computed from the trigger marker"/>
  <arg name="publish_tf" default="false" doc="the recovery node publishes map->odom (only without a localizer owning it)"/>
  <arg name="demo" default="false" doc="run the scripted kidnapping (start lost, recover, kidnap, recover) and exit"/>
  <arg name="seed" default="-1" doc="simulator seed (-1: a fresh one)"/>
  <arg name="camera_rate" default="10" doc="simulated camera frames per second (sim:=true)"/>
  <arg name="image_width" default="1280" doc="camera video mode width; 1920 (with image_height 1080) recognises more from beyond 9 m (README); sim:=false needs a camera_info_url calibrated in that mode"/>
  <arg name="image_height" default="720" doc="camera video mode height"/>
  <arg name="use_sim_time" default="false" doc="the simulator is the clock (/clock; sim:=true)"/>
  <arg name="inputs_ns" default="" doc="prefix of every recovery node input (camera, scan, amcl_pose, /tf, /tf_static, /clock), e.g. 'faulty/' where a test injects faults"/>
  <arg name="camera_device" default="/dev/video0" doc="USB camera device (sim:=false)"/>
  <arg name="laser_port" default="/dev/ttyACM0" doc="Hokuyo serial port (sim:=false)"/>
  <arg name="camera_info_url" default="file://$(find kidnap_recovery)/config/broun_hall/camera.yaml" doc="camera calibration (sim:=false)"/>

  <group if="$(arg sim)">
    <include file="$(find kidnap_recovery)/launch/simulator.launch">
      <arg name="world" value="$(arg world)"/>
      <arg name="map" value="$(arg map)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="camera_rate" value="$(arg camera_rate)"/>
      <arg name="image_width" value="$(arg image_width)"/>
      <arg name="image_height" value="$(arg image_height)"/>
      <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    </include>
  </group>

  <group unless="$(arg sim)">
    <node pkg="urg_node" type="urg_node" name="urg_node" output="screen">
      <param name="serial_port" value="$(arg laser_port)"/>
      <param name="frame_id" value="laser"/>
      <!-- the front 180 degrees only, as the thesis mounts the URG-04LX (§2.4.1) -->
      <param name="angle_min" value="-1.5708"/>
      <param name="angle_max" value="1.5708"/>
    </node>
    <node pkg="usb_cam" type="usb_cam_node" name="camera" output="screen">
      <param name="video_device" value="$(arg camera_device)"/>
      <param name="image_width" value="$(arg image_width)"/>
      <param name="image_height" value="$(arg image_height)"/>
      <param name="pixel_format" value="yuyv"/>
      <param name="camera_frame_id" value="camera_optical_frame"/>
      <param name="camera_info_url" value="$(arg camera_info_url)"/>
    </node>
    <node pkg="map_server" type="map_server" name="map_server" args="$(arg map)"/>
    <!-- the TurtleBot's mounts: laser and camera on base_footprint (measure yours) -->
    <node pkg="tf2_ros" type="static_transform_publisher" name="laser_mount"
          args="0.05 0 0.30 0 0 0 base_footprint laser"/>
    <node pkg="tf2_ros" type="static_transform_publisher" name="camera_mount"
          args="0.10 0 0.45 -1.5708 0 -1.5708 base_footprint camera_optical_frame"/>
  </group>

  <include file="$(find kidnap_recovery)/launch/localizer.launch">
    <arg name="localizer" value="$(arg localizer)"/>
  </include>

  <node pkg="kidnap_recovery" type="recovery_node" name="kidnap_recovery" output="screen">
    <rosparam command="load" file="$(find kidnap_recovery)/config/recovery.yaml"/>
    <rosparam command="load" file="$(arg library)" ns="library"/>
    <param name="library_dir" value="$(eval arg('library').rsplit('/', 1)[0])"/>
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
        output="screen" required="true"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find kidnap_recovery)/rviz/broun_hall.rviz"/>
</launch>
