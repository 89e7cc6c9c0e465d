#!/usr/bin/env python3
"""Recovery with ROS navigation's amcl and map_server (recovery_amcl.test): the real map_server
serves the map our map server would; each kidnap is recovered, the nomotion refinement settles
and agrees, and amcl's pose is then within 0.1 m / 2 degrees of the simulator's truth."""
import math
import os
import unittest

import numpy as np
import rospkg
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid

from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.ros.conversions import gridmap_from_msg, xy_yaw_from_pose
from sim_truth import FACING_B, Recorder, error, wait_for

AMCL_LIMIT = (0.1, math.radians(2.0))
FACING_E = (15.0, 12.0, math.pi / 2)  # the cross hallway, facing place E's trigger
FACING_WALL = (28.5, 14.5, 0.0)  # no trigger in sight: the node turns to find one


class RecoveryAmclChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_amcl_checks")
        cls.rec = Recorder()
        cls.amcl = None
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, cls._on_amcl, queue_size=5)
        wait_for(lambda: cls.rec.results, 90, "the start-up recovery's result")

    @classmethod
    def _on_amcl(cls, msg):
        cls.amcl = xy_yaw_from_pose(msg.pose.pose)

    def test_a_map_server_serves_our_map(self):
        msg = rospy.wait_for_message("map", OccupancyGrid, timeout=30)
        ours = GridMap.load(os.path.join(rospkg.RosPack().get_path("kidnap_recovery"),
                                         "config", "broun_hall", "map.yaml"))
        served = gridmap_from_msg(msg)
        self.assertEqual((served.width, served.height), (ours.width, ours.height))
        self.assertAlmostEqual(served.resolution, ours.resolution, places=6)
        np.testing.assert_array_equal(served.occupied, ours.occupied)
        np.testing.assert_array_equal(served.free, ours.free)

    def check(self, label, pose, results_before):
        wait_for(lambda: len(self.rec.results) > results_before, 60, f"{label}: a result")
        result = self.rec.results[results_before]
        self.assertEqual(result["status"], "recovered", f"{label}: {result.get('reason')}")
        ref = result["refinement"]
        self.assertEqual(ref["status"], "settled", f"{label}: {ref}")
        self.assertTrue(ref["agrees"], f"{label}: {ref}")
        truth = self.rec.truth[-1]  # the robot stands still after the recovery
        dist, ang = error(self.amcl, truth)
        p = result["pose"]
        rdist, rang = error((p["x"], p["y"], p["yaw"]), truth)
        rospy.loginfo(f"{label}: /initialpose off by {rdist:.3f} m {math.degrees(rang):.2f}°, "
                      f"amcl after {ref['nomotion_updates']} nomotion updates "
                      f"({ref['time']:.1f} s) by {dist:.3f} m {math.degrees(ang):.2f}°")
        self.assertLessEqual(dist, AMCL_LIMIT[0], f"{label}: amcl {self.amcl} off by {dist:.3f} m")
        self.assertLessEqual(ang, AMCL_LIMIT[1],
                             f"{label}: amcl off by {math.degrees(ang):.2f}°")

    def test_b_start_up(self):
        self.check("start-up", None, 0)

    def test_c_kidnaps(self):
        for label, pose in (("facing place B", FACING_B), ("facing place E", FACING_E),
                            ("facing a wall", FACING_WALL)):
            n = len(self.rec.results)
            self.rec.kidnap(pose)
            res = self.rec.recover()
            self.assertTrue(res.success, f"{label}: ~recover: {res.message}")
            self.check(label, pose, n)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_amcl_checks", RecoveryAmclChecks)
