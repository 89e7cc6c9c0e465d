#!/usr/bin/env python3
"""Checks on the running simulator: what it publishes, that it drives, that a kidnap fools
odometry."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from nav_msgs.srv import GetMap
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_srvs.srv import Trigger

from kidnap_recovery.ros.conversions import pose_from_xy_yaw, xy_yaw_from_pose

TIMEOUT = 30.0


def wait(topic, cls):
    return rospy.wait_for_message(topic, cls, timeout=TIMEOUT)


class SimulatorChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("simulator_checks")
        cls.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        cls.kidnap_to = rospy.Publisher("simulator/kidnap_to", PoseStamped, queue_size=1,
                                        latch=True)

    def test_a_map_is_served_like_map_server(self):
        m = wait("map", OccupancyGrid)
        self.assertEqual((m.info.width, m.info.height), (650, 450))
        self.assertAlmostEqual(m.info.resolution, 0.05, places=6)
        self.assertEqual(m.header.frame_id, "map")
        rospy.wait_for_service("static_map", timeout=TIMEOUT)
        served = rospy.ServiceProxy("static_map", GetMap)().map
        self.assertEqual(served.data, m.data)
        self.assertIn(100, m.data)
        self.assertIn(0, m.data)

    def test_b_camera_is_a_c920(self):
        info = wait("camera/camera_info", CameraInfo)
        img = wait("camera/image_raw", Image)
        self.assertEqual((img.width, img.height, img.encoding), (1280, 720, "bgr8"))
        self.assertEqual(img.header.frame_id, "camera_optical_frame")
        self.assertEqual(info.header.frame_id, img.header.frame_id)
        self.assertAlmostEqual(info.K[0], 3.67 / (4.80 / 1280), places=3)
        self.assertEqual(len(img.data), 1280 * 720 * 3)

    def test_c_scan_is_a_urg04lx(self):
        scan = wait("scan", LaserScan)
        self.assertEqual(scan.header.frame_id, "laser")
        self.assertEqual(len(scan.ranges), 513)
        r = np.array(scan.ranges)
        ok = np.isfinite(r)
        self.assertTrue(ok.any())
        self.assertTrue(np.all((r[ok] >= scan.range_min) & (r[ok] <= scan.range_max)))
        self.assertTrue(np.all(np.isposinf(r[~ok]) | np.isneginf(r[~ok])))

    def test_d_tf_tree_reaches_the_sensors(self):
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        for child in ("laser", "camera_optical_frame"):
            t = buf.lookup_transform("odom", child, rospy.Time(0), rospy.Duration(TIMEOUT))
            self.assertEqual(t.header.frame_id, "odom")
        cam = buf.lookup_transform("base_footprint", "camera_optical_frame", rospy.Time(0),
                                   rospy.Duration(TIMEOUT)).transform
        self.assertAlmostEqual(cam.translation.z, 0.45, places=6)
        # the optical axis (z) points forward along base_footprint's x
        q = cam.rotation
        z_axis_x = 2 * (q.x * q.z + q.w * q.y)
        self.assertAlmostEqual(z_axis_x, 1.0, places=6)

    def test_e_cmd_vel_drives_true_pose_and_odometry(self):
        truth0 = xy_yaw_from_pose(wait("simulator/ground_truth", Odometry).pose.pose)
        odom0 = xy_yaw_from_pose(wait("odom", Odometry).pose.pose)
        twist = Twist()
        twist.linear.x = 0.3
        end = time.time() + 2.0
        while time.time() < end:
            self.cmd.publish(twist)
            time.sleep(0.05)
        time.sleep(1.0)  # cmd_vel_timeout: it stops by itself
        truth1 = xy_yaw_from_pose(wait("simulator/ground_truth", Odometry).pose.pose)
        odom1 = xy_yaw_from_pose(wait("odom", Odometry).pose.pose)
        moved = math.hypot(truth1[0] - truth0[0], truth1[1] - truth0[1])
        odom_moved = math.hypot(odom1[0] - odom0[0], odom1[1] - odom0[1])
        self.assertGreater(moved, 0.3)
        self.assertLess(moved, 0.8)
        self.assertAlmostEqual(odom_moved, moved, delta=0.05 + 0.05 * moved)
        still = xy_yaw_from_pose(wait("simulator/ground_truth", Odometry).pose.pose)
        self.assertAlmostEqual(still[0], truth1[0], places=6)  # stopped after the timeout

    def test_f_kidnap_moves_the_robot_but_not_odometry(self):
        odom0 = xy_yaw_from_pose(wait("odom", Odometry).pose.pose)
        msg = PoseStamped()
        msg.header.frame_id = "map"
        msg.pose = pose_from_xy_yaw(15.0, 10.0, 1.0)
        self.kidnap_to.publish(msg)
        deadline = time.time() + TIMEOUT
        while time.time() < deadline:
            truth = xy_yaw_from_pose(wait("simulator/ground_truth", Odometry).pose.pose)
            if math.hypot(truth[0] - 15.0, truth[1] - 10.0) < 1e-3:
                break
        else:
            self.fail("ground truth did not jump to the kidnap pose")
        self.assertAlmostEqual(truth[2], 1.0, places=4)
        odom1 = xy_yaw_from_pose(wait("odom", Odometry).pose.pose)
        self.assertAlmostEqual(odom1[0], odom0[0], places=4)
        self.assertAlmostEqual(odom1[1], odom0[1], places=4)

        rospy.wait_for_service("simulator/kidnap_random", timeout=TIMEOUT)
        res = rospy.ServiceProxy("simulator/kidnap_random", Trigger)()
        self.assertTrue(res.success)
        x, y, yaw = (float(v) for v in res.message.split())
        time.sleep(0.2)
        truth = xy_yaw_from_pose(wait("simulator/ground_truth", Odometry).pose.pose)
        self.assertAlmostEqual(truth[0], x, places=2)
        self.assertAlmostEqual(truth[1], y, places=2)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "simulator_checks", SimulatorChecks)
