#!/usr/bin/env python3
"""Checks on the live survey node: standing in front of place A, it surveys A's marker back to
its true pose, and ~save writes the library and its report."""
import math
import os
import time
import unittest

import rospy
import rostest
import yaml
from std_srvs.srv import Empty, Trigger

from kidnap_recovery.library import Library
from kidnap_recovery.survey import report_path

TIMEOUT = 60.0
A_TRUE = (0.0, 1.5, 0.0)  # config/broun_hall/world.yaml


class SurveyChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("survey_checks")
        cls.output = rospy.get_param("/survey/output")
        if os.path.exists(cls.output):
            os.remove(cls.output)
        rospy.wait_for_service("/survey/save", timeout=TIMEOUT)
        cls.save = rospy.ServiceProxy("/survey/save", Trigger)
        # the robot stands still: no filter update comes by itself, and the survey skips frames
        # while the localizer's covariance is the initial one (RViz's 0.5 m)
        rospy.wait_for_service("/request_nomotion_update", timeout=TIMEOUT)
        update = rospy.ServiceProxy("/request_nomotion_update", Empty)
        for _ in range(15):
            update()
            time.sleep(0.3)

    def test_save_writes_the_surveyed_marker(self):
        deadline = time.monotonic() + TIMEOUT
        while True:  # frames come at 2 Hz; the survey needs three sightings of A
            time.sleep(5.0)
            answer = self.save()
            self.assertTrue(answer.success, answer.message)
            marker = Library.load(self.output).places["A"].marker
            if marker.sigma is not None or time.monotonic() > deadline:
                break
        self.assertIsNotNone(marker.sigma, answer.message)
        # from one standpoint the localizer's error there is in every sighting (1-3 cm over
        # runs): the survey's accuracy over a drive is test/unit/test_survey_bag.py's
        self.assertLess(math.hypot(marker.x - A_TRUE[0], marker.y - A_TRUE[1]), 0.05, marker)
        self.assertLess(abs(marker.yaw - A_TRUE[2]), math.radians(1.5), marker)
        with open(report_path(self.output)) as f:
            rep = yaml.safe_load(f)
        entry = next(e for e in rep["surveyed"] if (e["place"], e["what"]) == ("A", "marker"))
        # the correction undoes the library's 0.3 m, to the position's own tolerance above
        self.assertAlmostEqual(entry["correction"]["distance"], 0.3, delta=0.05)
        self.assertIn("places.B.marker: 0 sightings (at least 3 needed): kept the library's pose",
                      rep["warnings"])


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "survey_checks", SurveyChecks)
