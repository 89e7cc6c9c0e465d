#!/usr/bin/env python3
"""The recovery node under stress (recovery_stress.test). Its map comes from this node: first
not at all (the start-up recovery waits for it, says so on ~status and publishes no pose), then
republished in a loop, unchanged and changed, while the robot is kidnapped and recovered; then
~recover is called while an automatic recovery runs, and in a burst. Every call is answered,
the node stays up, and every /initialpose is right at its stamp."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log

from sim_truth import FACING_B, START_FACING_A, Recorder, error, wait_for

PLACES = [START_FACING_A, FACING_B, (1.5, 15.0, 1.5708), (28.5, 15.0, 1.5708),
          (15.0, 14.0, 1.5708)]
MAP_CHANGED = "the map changed during the recovery"


class MapLoop:
    """Publishes the node's map over and over (new stamps), alternating with `other` if given."""

    def __init__(self, pub, maps, rate_hz):
        self.pub, self.maps, self.period = pub, maps, 1.0 / rate_hz
        self.count, self.running = 0, True
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while self.running and not rospy.is_shutdown():
            msg = self.maps[self.count % len(self.maps)]
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            self.count += 1
            time.sleep(self.period)

    def stop(self):
        self.running = False
        self.thread.join()


class StressChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_stress_checks")
        cls.map = rospy.wait_for_message("/map", OccupancyGrid, timeout=60)
        cls.pub_map = rospy.Publisher("stress/map", OccupancyGrid, queue_size=2, latch=True)
        cls.pub_localizer = rospy.Publisher("amcl_pose", PoseWithCovarianceStamped,
                                            queue_size=1)
        cls.log = []  # the recovery node's log lines
        rospy.Subscriber("/rosout", Log, lambda m: m.name == "/kidnap_recovery"
                         and cls.log.append(m.msg), queue_size=50)
        cls.rec = Recorder()

    def changed_map(self):
        """The map with a corner cell flipped: another map to the node, as good as the first."""
        msg = OccupancyGrid(header=self.map.header, info=self.map.info, data=list(self.map.data))
        msg.data[0] = 100 if msg.data[0] != 100 else -1
        return msg

    def recover_all(self, places, allowed=("",)):
        """Kidnap to each place and call ~recover: each call answered, with success or one of
        the `allowed` failures."""
        for pose in places:
            since = self.rec.kidnap(pose)
            res = self.rec.recover()
            if res.success:
                wait_for(lambda: self.rec.poses_since(since), 5, "the /initialpose")
            else:
                self.assertIn(res.message, allowed, f"at {pose}")

    def test_a_waits_for_its_map(self):
        wait_for(lambda: "waiting for" in self.rec.status_values().get("map", ""), 30,
                 "~status to say the map is missing")
        wait_for(lambda: self.rec.status.message.startswith("recovery waiting for the map"), 10,
                 f"the waiting start-up recovery (last: {self.rec.status.message})")
        # after a start-up's grace the wait is reported; never a pose without the map
        wait_for(lambda: self.rec.results, 20, "the waiting recovery on ~result")
        self.assertEqual(self.rec.results[-1]["status"], "failed")
        self.assertIn("map: waiting for", self.rec.results[-1]["reason"])
        # ~status follows ~result (recovery_node._fail): on another topic it may arrive later
        wait_for(lambda: self.rec.status.level == DiagnosticStatus.ERROR, 5,
                 f"~status to report the failure (last: {self.rec.status.message})")
        res = self.rec.recover()
        self.assertFalse(res.success)
        self.assertIn("map", res.message)
        self.assertEqual(self.rec.poses, [], "a pose before the map")
        self.pub_map.publish(self.map)  # the pending recovery resumes by itself
        wait_for(lambda: self.rec.poses, 30, "the recovery once the map came")
        self.assertEqual(self.rec.status_values().get("map"), "ok")

    def test_b_map_republished_during_recoveries(self):
        loop = MapLoop(self.pub_map, [self.map], rate_hz=10)
        try:
            self.recover_all(PLACES)  # the same map: no recovery disturbed
        finally:
            loop.stop()
        self.assertGreater(loop.count, 10)

    def test_c_map_changing_during_recoveries(self):
        loop = MapLoop(self.pub_map, [self.map, self.changed_map()], rate_hz=2)
        try:
            self.recover_all(PLACES, allowed=(MAP_CHANGED,))
        finally:
            loop.stop()
        self.pub_map.publish(self.map)
        # a recovery under way when the last change came may still be refused, once
        answers = [self.rec.recover() for _ in range(2)]
        self.assertTrue(answers[-1].success, answers)

    def test_d_recover_called_while_an_automatic_recovery_runs(self):
        rospy.sleep(6.0)  # past quiet_after_recovery: the node listens to the localizer
        since = self.rec.kidnap(FACING_B)
        lost = PoseWithCovarianceStamped()
        lost.header.frame_id, lost.header.stamp = "map", rospy.Time.now()
        lost.pose.covariance = [0.0] * 36
        lost.pose.covariance[0] = lost.pose.covariance[7] = 4.0  # the localizer is lost
        self.pub_localizer.publish(lost)  # the node starts a recovery at once...
        rospy.sleep(0.1)
        answers = self.burst(3)  # ... which these calls find running
        self.assertTrue(all(a is not None and a.success for a in answers), answers)
        wait_for(lambda: self.rec.poses_since(since), 5, "the /initialpose")
        wait_for(lambda: any("covariance grew to 8.00" in m for m in self.log), 5,
                 "the automatic recovery in the node's log")

    def test_e_burst_of_calls(self):
        self.rec.kidnap(PLACES[3])
        answers = self.burst(10)
        self.assertTrue(all(a is not None and a.success for a in answers), answers)

    def burst(self, n):
        answers = [None] * n

        def call(i):
            answers[i] = self.rec.recover()

        threads = [threading.Thread(target=call, args=(i,)) for i in range(n)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(70)
        return answers

    def test_z_alive_and_never_wrong(self):
        self.rec.kidnap(START_FACING_A)
        self.assertTrue(self.rec.recover().success)
        self.assertGreaterEqual(len(self.rec.poses), 10)
        self.assertEqual(self.rec.wrong_poses(), [])
        for _, stamp, p in self.rec.poses:
            self.assertLess(error(p, self.rec.truth_at(stamp))[0], 0.5)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_stress_checks", StressChecks)
