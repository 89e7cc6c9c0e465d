#!/usr/bin/env python3
"""The thesis's pose model in the node (recovery_thesis.test): in a hallway one frame gives the
pose; in room F the node turns to the room marker and the pose comes from both sightings."""
import math
import unittest

import rospy
import rostest

from sim_truth import FACING_B, POSE_LIMIT, Recorder, angle_diff, error, wait_for

IN_ROOM_F = (23.0, 11.0, math.pi / 2 - 0.3)  # facing F's trigger; its room marker to the left


class ThesisChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_thesis_checks")
        cls.rec = Recorder()
        # the start-up recovery (place A in sight) must be over before kidnapping
        wait_for(lambda: cls.rec.status and cls.rec.status.message.startswith("recovered"), 90,
                 "the start-up recovery")

    def recover_at(self, pose, place):
        before = len(self.rec.results)
        kidnapped = self.rec.kidnap(pose)
        res = self.rec.recover()
        self.assertTrue(res.success, res.message)
        wait_for(lambda: self.rec.poses_since(kidnapped), 2, "/initialpose")
        _, stamp, p = self.rec.poses_since(kidnapped)[0]
        truth = self.rec.truth_at(stamp)
        dist, ang = error(p, truth)
        self.assertLessEqual(dist, POSE_LIMIT[0], f"{p} against the truth {truth}")
        self.assertLessEqual(ang, POSE_LIMIT[1], f"{p} against the truth {truth}")
        wait_for(lambda: any(r["place"] == place for r in self.rec.results[before:]), 2,
                 f"~result of place {place}")
        result = next(r for r in self.rec.results[before:] if r["place"] == place)
        self.assertEqual(result["pose"]["model"], "thesis+scan")
        return truth

    def test_a_hallway_from_the_trigger_alone(self):
        truth = self.recover_at(FACING_B, "B")
        self.assertLess(abs(angle_diff(truth[2], FACING_B[2])), math.radians(5), "it turned")

    def test_b_room_from_both_markers(self):
        truth = self.recover_at(IN_ROOM_F, "F")
        turned = angle_diff(truth[2], IN_ROOM_F[2])
        self.assertGreater(turned, math.radians(45), "the pose came without the second marker")


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_thesis_checks", ThesisChecks)
