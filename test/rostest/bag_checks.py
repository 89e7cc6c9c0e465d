#!/usr/bin/env python3
"""`rosbag record` of the live simulator and localizer while the robot drives towards place A;
then kidnap_recovery.ros.bag.read_frames on that bag (no master needed for the reading)."""
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist

from kidnap_recovery.ros.bag import read_frames
from kidnap_recovery.sim.world import World

TOPICS = ["/camera/image_raw", "/camera/camera_info", "/scan", "/tf", "/tf_static",
          "/amcl_pose", "/simulator/ground_truth"]
DURATION = 8  # s of recording
SPEED = 0.25  # m/s towards place A, 6.5 m ahead at the start


class BagChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("bag_checks")
        cls.dir = tempfile.mkdtemp(prefix="kr_bag_")
        cls.bag = os.path.join(cls.dir, "drive.bag")
        rospy.wait_for_message("amcl_pose", rospy.AnyMsg, timeout=60)
        rospy.wait_for_message("camera/image_raw", rospy.AnyMsg, timeout=60)
        record = subprocess.Popen(["rosbag", "record", f"--duration={DURATION}", "-O", cls.bag]
                                  + TOPICS, stdout=subprocess.DEVNULL)
        cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        rate = rospy.Rate(10)
        while record.poll() is None and not rospy.is_shutdown():
            t = Twist()
            t.linear.x = SPEED
            cmd.publish(t)
            rate.sleep()
        cmd.publish(Twist())
        cls.returncode = record.wait(timeout=30)
        world = os.path.join(rospkg.RosPack().get_path("kidnap_recovery"), "config",
                             "broun_hall", "world.yaml")
        cls.world = World.load(world)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_frames_read_back_with_what_the_robot_knew(self):
        self.assertEqual(self.returncode, 0)
        frames = list(read_frames(self.bag))
        # 2 Hz for 8 s, less what a busy machine drops
        self.assertGreaterEqual(len(frames), 8)
        mount = self.world.camera_mount
        moved = math.hypot(frames[-1].truth_pose[0] - frames[0].truth_pose[0],
                           frames[-1].truth_pose[1] - frames[0].truth_pose[1])
        self.assertGreater(moved, 0.5)  # the robot drove while recording
        for f in frames:
            self.assertEqual(f.image.shape, (720, 1280, 3))
            self.assertAlmostEqual(f.camera.fx, self.world.camera.fx, places=3)
            self.assertAlmostEqual(f.mount.x, mount.x, places=6)
            self.assertAlmostEqual(f.mount.z, mount.z, places=6)
            self.assertAlmostEqual(f.mount.yaw, mount.yaw, places=6)
            self.assertIsNotNone(f.scan)
            self.assertEqual(len(f.scan.ranges), self.world.laser.count)
            # the localizer's TF (future-dated by amcl's transform_tolerance) at the image:
            # the localizer's belief, which trails the truth while driving (0.03-0.12 m in six
            # runs here; a CI run failed with 0.15 m); odometry without map -> odom is metres off
            self.assertIsNotNone(f.robot_pose, f.stamp)
            self.assertIsNotNone(f.robot_covariance)
            self.assertLess(math.hypot(f.robot_pose[0] - f.truth_pose[0],
                                       f.robot_pose[1] - f.truth_pose[1]), 0.3, f.stamp)
            self.assertLess(abs(math.remainder(f.robot_pose[2] - f.truth_pose[2], math.tau)),
                            math.radians(3), f.stamp)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "bag_checks", BagChecks)
