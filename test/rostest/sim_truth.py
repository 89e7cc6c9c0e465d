"""What the recovery rostests share: the simulator's truth, every /initialpose, kidnapping, and
waiting. Imported by the test nodes next to it (not a node itself)."""
import bisect
import json
import math
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import String
from std_srvs.srv import Trigger

from kidnap_recovery.pose2d import wrap
from kidnap_recovery.ros.conversions import pose_from_xy_yaw, xy_yaw_from_pose

POSE_LIMIT = (0.5, math.radians(5.0))  # /initialpose against the truth (m, rad)
START_FACING_A = (6.5, 1.5, math.pi)  # the world's start pose
FACING_B = (25.0, 1.5, 0.0)


def angle_diff(a, b):
    return wrap(a - b)


def error(pose, truth):
    return math.hypot(pose[0] - truth[0], pose[1] - truth[1]), abs(angle_diff(pose[2], truth[2]))


def wait_for(cond, timeout, what):
    """Wait (wall time) for cond(); AssertionError naming `what` after `timeout` s."""
    end = time.monotonic() + timeout
    while not cond():
        if rospy.is_shutdown() or time.monotonic() > end:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(0.05)


class Recorder:
    """Subscribes to the truth, /initialpose, the node's ~result and ~status; kidnaps."""

    def __init__(self, node="kidnap_recovery"):
        self.lock = threading.Lock()
        self.truth_t, self.truth = [], []  # stamps (s) and poses, in order
        self.poses = []  # (receipt time, stamp, pose) of every /initialpose
        self.results, self.statuses = [], []
        rospy.Subscriber("simulator/ground_truth", Odometry, self._on_truth, queue_size=50)
        rospy.Subscriber("initialpose", PoseWithCovarianceStamped, self._on_pose, queue_size=10)
        rospy.Subscriber(f"{node}/result", String,
                         lambda m: self.results.append(json.loads(m.data)), queue_size=10)
        self.said = []  # (receipt time, message) of every ~status
        rospy.Subscriber(f"{node}/status", DiagnosticStatus, self._on_status, queue_size=20)
        self.kidnap_pub = rospy.Publisher("simulator/kidnap_to", PoseStamped, queue_size=1,
                                          latch=True)
        rospy.wait_for_service(f"{node}/recover", timeout=60)
        self.recover = rospy.ServiceProxy(f"{node}/recover", Trigger)
        wait_for(lambda: self.truth, 60, "the simulator's ground truth")

    def _on_truth(self, msg):
        with self.lock:
            self.truth_t.append(msg.header.stamp.to_sec())
            self.truth.append(xy_yaw_from_pose(msg.pose.pose))

    def _on_status(self, msg):
        self.said.append((rospy.Time.now(), msg.message))
        self.statuses.append(msg)

    def said_last_before(self, stamp):
        """The last ~status message that came before `stamp` (None: none did)."""
        return next((m for t, m in reversed(list(self.said)) if t <= stamp), None)

    def _on_pose(self, msg):
        with self.lock:
            self.poses.append((rospy.Time.now(), msg.header.stamp,
                               xy_yaw_from_pose(msg.pose.pose)))

    @property
    def status(self):
        return self.statuses[-1] if self.statuses else None

    def status_values(self):
        return {kv.key: kv.value for kv in self.status.values} if self.status else {}

    def truth_at(self, stamp):
        with self.lock:
            i = bisect.bisect_left(self.truth_t, stamp.to_sec())
            return self.truth[min(i, len(self.truth) - 1)]

    def truths_at(self, stamp):
        """Every truth stamped as the first at or after `stamp`: a kidnap can share its clock
        tick with the truth from before it, and either is the truth of a frame of that tick."""
        with self.lock:
            i = min(bisect.bisect_left(self.truth_t, stamp.to_sec()), len(self.truth) - 1)
            j = bisect.bisect_right(self.truth_t, self.truth_t[i])
            return self.truth[i:j]

    def poses_since(self, stamp):
        with self.lock:
            return [p for p in self.poses if p[1] >= stamp]

    def kidnap(self, pose):
        """Teleport the robot; returns the stamp of the first truth at the new pose."""
        msg = PoseStamped()
        msg.header.frame_id, msg.header.stamp = "map", rospy.Time.now()
        msg.pose = pose_from_xy_yaw(*pose)
        n = len(self.truth)
        self.kidnap_pub.publish(msg)
        wait_for(lambda: len(self.truth) > n and error(self.truth[-1], pose)[0] < 1e-3, 10,
                 f"the simulator to kidnap the robot to {pose}")
        with self.lock:
            i = len(self.truth) - 1
            while i > n and error(self.truth[i - 1], pose)[0] < 1e-3:
                i -= 1
            return rospy.Time.from_sec(self.truth_t[i])

    def wrong_poses(self, shift=lambda rx, stamp: 0.0):
        """Every /initialpose off the truth at its stamp (moved by shift(receipt, stamp) s into
        the truth's timeline) by more than POSE_LIMIT."""
        with self.lock:
            poses = list(self.poses)
        out = []
        for rx, stamp, p in poses:
            dist, ang = min(error(p, truth) for truth in
                            self.truths_at(stamp + rospy.Duration(shift(rx, stamp))))
            if dist > POSE_LIMIT[0] or ang > POSE_LIMIT[1]:
                out.append(f"{p} at {stamp.to_sec():.2f}: off by {dist:.2f} m, "
                           f"{math.degrees(ang):.1f}°")
        return out
