#!/usr/bin/env python3
"""Checks on the running localizer (the built-in one, or amcl: localizer.test localizer:=amcl)
with the simulator and the map server: an /initialpose 0.3 m and 5 degrees off converges, in
amcl_pose and in the map -> odom TF, to the simulator's ground truth while the robot drives;
standing still, amcl_pose comes only from request_nomotion_update, one per resample; global
localization spreads the particles; a stamped /initialpose is carried over the motion since."""
import math
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry
from std_srvs.srv import Empty

from kidnap_recovery.pose2d import wrap
from kidnap_recovery.ros.conversions import (pose_with_covariance, xy_yaw_from_pose,
                                             xy_yaw_from_transform)

TIMEOUT = 30.0
# Converged: half the initial 0.3 m offset. Along a hallway only door recesses and end walls fix
# the position, so a few centimetres of odometry scale error can linger (bench/localizer.py).
TOLERANCE_M = 0.15
TOLERANCE_RAD = math.radians(3)
RVIZ_COV = [0.0] * 36
RVIZ_COV[0], RVIZ_COV[7], RVIZ_COV[35] = 0.25, 0.25, (math.pi / 12) ** 2


class LocalizerChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("localizer_checks")
        cls.lock = threading.Lock()
        cls.truth = []  # (stamp, x, y, yaw)
        cls.poses = []  # amcl_pose messages
        cls.clouds = []
        cls.cloud_count = 0
        cls.localizer = rospy.get_param("~localizer", "/localizer")  # the node's name
        rospy.Subscriber("simulator/ground_truth", Odometry, cls.on_truth, queue_size=50)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, cls.on_pose, queue_size=10)
        rospy.Subscriber("particlecloud", PoseArray, cls.on_cloud, queue_size=2)
        cls.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        cls.initial = rospy.Publisher("initialpose", PoseWithCovarianceStamped, queue_size=1,
                                      latch=True)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth.append((msg.header.stamp.to_sec(), *xy_yaw_from_pose(msg.pose.pose)))
            del cls.truth[:-500]

    @classmethod
    def on_pose(cls, msg):
        with cls.lock:
            cls.poses.append(msg)

    @classmethod
    def on_cloud(cls, msg):
        with cls.lock:
            cls.clouds.append(msg)
            cls.cloud_count += 1
            del cls.clouds[:-2]

    def truth_at(self, stamp):
        with self.lock:
            t = np.array(self.truth)
        self.assertTrue(len(t), "no ground truth from the simulator")
        return t[np.argmin(np.abs(t[:, 0] - stamp)), 1:]

    def wait_for(self, predicate, what, timeout=TIMEOUT):
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end or rospy.is_shutdown():
                self.fail(f"timed out waiting for {what}")
            time.sleep(0.05)

    def drive(self, seconds, v=0.3):
        end = time.monotonic() + seconds
        t0 = time.monotonic()
        while time.monotonic() < end:
            tw = Twist()
            tw.linear.x, tw.angular.z = v, 0.15 * math.cos(0.5 * (time.monotonic() - t0))
            self.cmd.publish(tw)
            time.sleep(0.05)
        self.cmd.publish(Twist())

    def test_1_initial_pose_converges_to_the_ground_truth(self):
        self.wait_for(lambda: len(self.truth) > 0, "simulator/ground_truth")
        self.wait_for(lambda: self.initial.get_num_connections() > 0, "the localizer's "
                      "initialpose subscription")
        x, y, yaw = self.truth_at(rospy.Time.now().to_sec())
        with self.lock:
            n = len(self.poses)

        def from_sent(p):  # the update that follows the reset (its scan may predate `sent`)
            px, py, _ = xy_yaw_from_pose(p.pose.pose)
            return math.hypot(px - (x - 0.3), py - y) < 0.3 and p.pose.covariance[0] > 0.05

        self.initial.publish(pose_with_covariance("map", rospy.Time.now(), x - 0.3, y,
                                                  yaw + math.radians(5), RVIZ_COV))
        self.wait_for(lambda: any(from_sent(p) for p in self.poses[n:]),
                      "amcl_pose from the initial pose")
        with self.lock:
            n = len(self.poses)
        self.drive(10.0)  # ~3 m along the south hallway
        time.sleep(1.0)
        with self.lock:
            last = self.poses[-1]
            # a pose every resample_interval (2) updates, an update every 0.1 m of the 3 m
            self.assertGreater(len(self.poses) - n, 5, "amcl_pose while driving")
        ex, ey, eyaw = xy_yaw_from_pose(last.pose.pose)
        tx, ty, tyaw = self.truth_at(last.header.stamp.to_sec())
        rospy.loginfo("localizer_checks: amcl_pose %.3f %.3f %.3f, truth %.3f %.3f %.3f: off by "
                      "%.3f m, %.2f deg", ex, ey, eyaw, tx, ty, tyaw, math.hypot(ex - tx, ey - ty),
                      math.degrees(abs(wrap(eyaw - tyaw))))
        self.assertEqual(last.header.frame_id, "map")
        self.assertLess(math.hypot(ex - tx, ey - ty), TOLERANCE_M, "amcl_pose position")
        self.assertLess(abs(wrap(eyaw - tyaw)), TOLERANCE_RAD, "amcl_pose heading")
        cov = np.array(last.pose.covariance).reshape(6, 6)
        # from RViz's 0.25 + 0.25 m²; along the hallway the set stays wider than across it
        self.assertLess(cov[0, 0] + cov[1, 1], 0.25, "covariance shrinks as it converges")
        self.assertGreater(cov[0, 0], 0.0)

        # map -> odom, chained with the simulator's odom -> base_footprint, is the true pose
        tf = self.tf.lookup_transform("map", "base_footprint", rospy.Time(0),
                                      rospy.Duration(2.0))
        bx, by, byaw = xy_yaw_from_transform(tf.transform)
        tx, ty, tyaw = self.truth_at(tf.header.stamp.to_sec())
        self.assertLess(math.hypot(bx - tx, by - ty), TOLERANCE_M, "map -> base_footprint position")
        self.assertLess(abs(wrap(byaw - tyaw)), TOLERANCE_RAD, "map -> base_footprint heading")
        odom = self.tf.lookup_transform("map", "odom", rospy.Time(0)).header.stamp
        self.assertGreater(odom, rospy.Time.now() - rospy.Duration(1.0), "map -> odom is fresh")

        with self.lock:
            cloud = self.clouds[-1]
        self.assertEqual(cloud.header.frame_id, "map")
        xy = np.array([(p.position.x, p.position.y) for p in cloud.poses])
        self.assertLess(np.hypot(*(xy.mean(axis=0) - (tx, ty))), 0.3, "the cloud is on the robot")
        # KLD sampling shrank the set from the 5000 of the reset as it converged
        self.assertTrue(100 <= len(xy) < 5000, len(xy))

    def test_2_standing_still_amcl_pose_comes_from_nomotion_updates_when_resampling(self):
        # amcl updates only after update_min_d / update_min_a of motion or when asked with
        # request_nomotion_update, and publishes amcl_pose only when it resamples (every
        # resample_interval updates): six updates, three poses (real amcl: 1, 0, 1, 0, 1, 0).
        rospy.wait_for_service("request_nomotion_update", timeout=TIMEOUT)
        interval = rospy.get_param(self.localizer + "/resample_interval")
        time.sleep(1.0)  # the last update of the drive is out
        with self.lock:
            n = len(self.poses)
        time.sleep(2.0)
        self.assertEqual(len(self.poses), n, "no amcl_pose while standing still")
        update = rospy.ServiceProxy("request_nomotion_update", Empty)
        for _ in range(3 * interval):
            with self.lock:
                clouds = self.cloud_count
            update()
            # particlecloud after each update: the next call gets a scan of its own
            self.wait_for(lambda: self.cloud_count > clouds, "particlecloud after "
                          "request_nomotion_update", 5.0)
        time.sleep(0.5)
        with self.lock:
            self.assertEqual(len(self.poses) - n, 3, "one amcl_pose per resample_interval "
                             "nomotion updates")

    def test_3_global_localization_spreads_particles_over_the_map(self):
        rospy.wait_for_service("global_localization", timeout=TIMEOUT)
        rospy.ServiceProxy("global_localization", Empty)()
        rospy.ServiceProxy("request_nomotion_update", Empty)()
        self.wait_for(lambda: self.clouds and len(self.clouds[-1].poses) > 1000
                      and np.std([p.position.x for p in self.clouds[-1].poses]) > 3.0,
                      "a particle cloud spread over the building", 10.0)

    def test_4_initial_pose_from_the_past_is_carried_over_the_motion_since(self):
        # The recovery node stamps /initialpose with its image's time: the robot has moved on
        # by the time it arrives (here 1 s at 0.3 m/s), and that motion must not be lost.
        driving = threading.Thread(target=self.drive, args=(5.0,))
        driving.start()
        time.sleep(2.5)
        with self.lock:
            then = np.array(self.truth)
        then = then[np.argmin(np.abs(then[:, 0] - (then[-1, 0] - 1.0)))]
        cov = [0.0] * 36
        cov[0], cov[7], cov[35] = 0.01, 0.01, 0.001
        with self.lock:
            n = len(self.poses)

        def from_sent(p):  # not an update of the spread-out set from before the reset
            return p.pose.covariance[0] + p.pose.covariance[7] < 0.1

        self.initial.publish(pose_with_covariance("map", rospy.Time.from_sec(then[0]),
                                                  *then[1:], cov))
        self.wait_for(lambda: any(from_sent(p) for p in self.poses[n:]),
                      "amcl_pose after a stamped initial pose", 5.0)
        with self.lock:
            first = next(p for p in self.poses[n:] if from_sent(p))
        driving.join()
        ex, ey, _ = xy_yaw_from_pose(first.pose.pose)
        tx, ty, _ = self.truth_at(first.header.stamp.to_sec())
        # without carrying it over, the estimate would lag by the 0.3 m driven since its stamp
        self.assertLess(math.hypot(ex - tx, ey - ty), TOLERANCE_M)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "localizer_checks", LocalizerChecks)
