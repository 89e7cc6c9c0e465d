<?xml version="1.0"?>
<package format="3">
  <name>kidnap_recovery</name>
  <version>0.1.0</version>
  <description>
    Kidnapped-robot recovery for ROS 1: recognises the place from a trigger marker and the objects
    around it (ORB trigger, SIFT+FLANN match-then-vote), estimates the pose from the marker and
    publishes it on /initialpose for amcl to refine.
  </description>
  <maintainer email="maintainers@kidnap-recovery.dev">kidnap_recovery maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <url type="repository">https://github.com/kidnap-recovery/kidnap_recovery</url>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <!-- the bag tools (kidnap_recovery record, replay, recognize with a bag): rosbag.Bag and an
       offline tf2 buffer, no master -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_py</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- what the launch files start besides this package's nodes (test/unit/test_launch.py):
       ROS navigation's localizer and map server (localizer:=amcl, map_server:=ros) and the
       TurtleBot's sensor drivers (sim:=false); Debian has none of them, and the launch files'
       defaults start the built-in parts instead (docs/turtlebot.md) -->
  <exec_depend>amcl</exec_depend>
  <exec_depend>map_server</exec_depend>
  <exec_depend>urg_node</exec_depend>
  <exec_depend>usb_cam</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>xvfb</test_depend>
</package>
