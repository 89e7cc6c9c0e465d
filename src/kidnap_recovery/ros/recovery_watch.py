"""Between recoveries: the recovery node's signs of a kidnap, fed to the KidnapWatch policy.

The localizer's covariance, the scan's agreement with the map at the localizer's pose (reused
while neither moves), and the periodic camera check (a trigger in sight whose pose disagrees
with the localizer's is a kidnap the scan alone misses where hallways look alike); the camera
feed is closed while nothing needs it. Runs on the node's main loop only.
"""
import numpy as np
import rospy

from ..policy.health import camera_feed
from ..policy.kidnap import view_signature
from .conversions import ImageError, image_to_bgr
from .recovery_robot import InputFault


class Watching:
    def __init__(self, node):
        self.node, self.watch = node, node.watch
        self.scans_seen = 0  # how many scans were looked at

    def news(self):
        """Whether a scan or a localizer pose came since the last look (call under the lock)."""
        inputs = self.node.inputs
        return inputs.scan_seq != self.scans_seen or bool(inputs.localizer_poses)

    def step(self, now):
        node = self.node
        for pose in node.inputs.take_localizer_poses():
            c = pose.pose.covariance
            node.ask(self.watch.on_localizer(now, pose.header.stamp.to_sec(), c[0] + c[7]))
        with node.lock:
            scan, seen, self.scans_seen = node.inputs.scan, self.scans_seen, node.inputs.scan_seq
        if scan is not None and self.scans_seen != seen:
            node.ask(self._scan_check(now, scan))
        self._camera_check(now, scan)
        self._close_feed_when_unneeded(now)

    def _scan_check(self, now, msg):
        recoverer, stamp = self.node.recoverer, msg.header.stamp
        if recoverer is None or recoverer.scan_matcher is None or self.watch.quiet(stamp.to_sec()):
            return None
        ranges = np.asarray(msg.ranges, dtype=float)
        agreement = self.watch.scan_agreement(now, ranges, self.node.map_id)
        if agreement is None:
            frames = self.node.frames
            pose = frames.pose(frames.map_frame, stamp, timeout=0.2)
            scan = frames.scan(msg) if pose is not None else None
            if scan is None:
                return None  # no localizer pose to check against
            agreement = recoverer.scan_matcher.agreement(pose, scan)
            if agreement is None:
                return None
            self.watch.scan_checked_now(now, ranges, self.node.map_id, agreement)
        return self.watch.on_scan(stamp.to_sec(), agreement)

    def _camera_check(self, now, scan):
        node = self.node
        if self.watch.checking:
            msg = node.feed.fresh()
            if self.watch.take_frame(now, msg and msg.header.stamp.to_sec()) == "check":
                self._verify(msg, now)
        elif self.watch.check_due(now):
            pose = node.frames.pose(node.frames.map_frame)
            ranges = None if scan is None else np.asarray(scan.ranges, dtype=float)
            if self.watch.camera_check(now, pose, ranges):
                node.feed.open()

    def _verify(self, msg, now):
        node = self.node
        if not node.ensure_recoverer():
            return
        frames = node.frames
        pose = frames.pose(frames.map_frame, msg.header.stamp, timeout=0.2)
        try:
            image = image_to_bgr(msg)
            scan = node.robot.scan_at(msg.header.stamp) if node.gridmap is not None else None
        except (ImageError, InputFault):
            return  # the health check reports it
        if pose is None:
            return
        ranges = None if scan is None else scan.ranges
        view = view_signature(image)
        if self.watch.view_unchanged(now, pose, ranges, view):
            return
        result = node.recoverer.recover(image, scan)
        reason = self.watch.judge(now, pose, ranges, view, result)
        if reason:
            rospy.loginfo(f"recovery: {reason}")
            node.publish(msg.header.stamp, result, reason)
            node.outputs.debug(image, result, msg)

    def _close_feed_when_unneeded(self, now):
        node, feed = self.node, self.node.feed
        with node.lock:
            info_problem = node.outputs.health.get("camera_info")
            needed = self.watch.checking or node.request.pending
            verdict = node.inputs.camera_verdict(feed, now) if feed.is_open else None
        action = camera_feed(feed.is_open, needed, info_problem, verdict,
                             feed.fresh() is not None)
        if action == "open":
            feed.open()
        elif action == "close":
            feed.close()
