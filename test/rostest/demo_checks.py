#!/usr/bin/env python3
"""demo_any_building.test: `demo:=true`'s script (ros/kidnap_demo.py) in Atrium Hall, whose world
lists no kidnaps: the two it draws, and every recovery within the demo's limits."""
import unittest

import rospy
import rostest

from kidnap_recovery.ros.kidnap_demo import Demo, scenario


class DemoChecks(unittest.TestCase):
    def test_the_drawn_kidnaps_are_recovered(self):
        rospy.init_node("demo_checks")
        steps = scenario()
        self.assertEqual(len(steps), 3, steps)
        self.assertIn("facing away from every trigger", steps[1][0])
        self.assertIn("in front of place", steps[2][0])
        self.assertTrue(Demo(steps).run(), "a recovery failed (the test's output says which)")


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "demo_checks", DemoChecks)
