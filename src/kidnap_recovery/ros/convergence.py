"""The refinement after a recovery, on ROS: request_nomotion_update once per scan and the
localizer's amcl_pose back, as policy.convergence.ConvergencePolicy decides (amcl or the built-in
localizer alike). Parameters: the node's ~converge_* (config/recovery.yaml). Timed on the wall
clock: a simulated clock that pauses or jumps back (a bag restarted) must not hold it up."""
import threading
import time

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

from ..policy.convergence import ConvergencePolicy
from .conversions import xy_yaw_from_pose


class Convergence:
    def __init__(self, config):
        self.config = config  # policy.params.ConvergeParams
        self.lock = threading.Condition()
        self.policy = None  # the refinement under way
        self.scans = 0
        self.nomotion = rospy.ServiceProxy("request_nomotion_update", Empty)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self._on_pose, queue_size=5)
        rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=1)

    def _on_pose(self, msg):
        with self.lock:
            if self.policy is not None:
                cov = msg.pose.covariance
                self.policy.on_pose(xy_yaw_from_pose(msg.pose.pose), cov[0] + cov[7],
                                    time.monotonic())
                self.lock.notify_all()

    def _on_scan(self, _msg):
        with self.lock:
            self.scans += 1
            self.lock.notify_all()

    def refine(self, pose, interrupted):
        """Right after publishing `pose` (x, y, yaw) on /initialpose: drive the localizer to
        converge where the robot stands, until done or interrupted() (a new recovery asked
        for). Returns the Refinement, or None when switched off."""
        if self.config.timeout <= 0:
            return None
        with self.lock:
            self.policy = policy = ConvergencePolicy(self.config, pose, time.monotonic())
            seen = self.scans
        try:
            while not rospy.is_shutdown():
                with self.lock:
                    self.lock.wait_for(
                        lambda: self.scans != seen or policy.finished_at is not None, 0.1)
                    if interrupted():
                        policy.interrupt(time.monotonic())
                    call = self.scans != seen and policy.on_scan(time.monotonic())
                    seen = self.scans
                    if policy.done(time.monotonic()):
                        break
                if call:
                    self._request_update()
            return policy.verdict(time.monotonic())
        finally:
            with self.lock:
                self.policy = None

    def _request_update(self):
        try:
            self.nomotion()
        except (rospy.ServiceException, rospy.ROSException) as e:
            rospy.logwarn_throttle(10.0, f"refinement: request_nomotion_update: {e}")
