"""The recovery node's inputs: the latest message of each subscription, and TF.

Inputs: the subscription callbacks store the latest camera_info (as a CameraModel), scan,
localizer pose and map here, note the arrival with the InputHealth policy and wake the main
loop; they decide nothing. Everything in it is read and written under the node's one lock.
Frames: TF lookups turned into the core's plain values (poses, the camera mount, Scans).
"""
import collections
import hashlib
import math

import numpy as np
import rospy
import tf2_ros

from ..camera import CameraModel, CameraMount
from ..errors import InputError
from ..policy.health import Frame, Transforms
from ..recovery import Scan
from .conversions import ImageError, check_image, xy_yaw_from_transform


def map_digest(msg):
    """What identifies a map's content (a republished map with a new stamp is the same map)."""
    info, p, q = msg.info, msg.info.origin.position, msg.info.origin.orientation
    h = hashlib.sha1(np.asarray(msg.data, dtype=np.int8).tobytes())
    h.update(repr((info.width, info.height, info.resolution, p.x, p.y, p.z, q.x, q.y, q.z,
                   q.w)).encode())
    return h.hexdigest()


def frame_summary(msg, rx):
    """A camera frame as InputHealth judges it."""
    try:
        check_image(msg)
        problem = None
    except ImageError as e:
        problem = str(e)
    return Frame(msg.header.stamp.to_sec(), rx.to_sec(), msg.width, msg.height, problem)


class Inputs:
    def __init__(self, lock, health, wake):
        self.lock, self.health, self.wake = lock, health, wake
        self.scan, self.scan_seq = None, 0  # the latest scan, and how many came
        # the localizer's poses not yet looked at: each is a sign (covariance) to weigh
        self.localizer_poses = collections.deque(maxlen=50)
        self.camera = self.camera_frame = None  # camera_info as a CameraModel, and its frame
        self.camera_key = None  # the calibration of self.camera, to skip repeats cheaply
        self.map = None  # (GridMap, digest) of the latest map that fits the library

    def on_camera_info(self, msg):
        key = (msg.width, msg.height, tuple(msg.K), tuple(msg.D))
        with self.lock:
            now = rospy.Time.now().to_sec()
            self.camera_frame = msg.header.frame_id
            if key == self.camera_key and self.camera is not None:
                self.health.camera_info(now)
                return  # the same calibration as every frame's
        try:
            camera, problem = CameraModel.from_camera_info(msg), None
        except InputError as e:
            # a driver that lost its calibration: no pose from it until a good one returns
            camera, problem = None, f"refused: {e}"
        with self.lock:
            self.camera, self.camera_key = camera, key
            self.health.camera_info(now, problem)

    def on_scan(self, msg):
        with self.lock:
            self.scan, self.scan_seq = msg, self.scan_seq + 1
            self.health.scan(rospy.Time.now().to_sec())
            self.wake.notify_all()

    def on_localizer_pose(self, msg):
        with self.lock:
            self.localizer_poses.append(msg)
            self.wake.notify_all()

    def take_localizer_poses(self):
        with self.lock:
            poses = list(self.localizer_poses)
            self.localizer_poses.clear()
            return poses

    def new_map(self, gridmap, digest):
        with self.lock:
            self.map = (gridmap, digest)
            self.health.map_received()
            self.wake.notify_all()

    @property
    def map_id(self):
        with self.lock:
            return self.map[1] if self.map is not None else None

    def forget(self):
        """The clock jumped back: what came belongs to another timeline."""
        with self.lock:
            self.scan = None
            self.health.forget()

    def report(self, feed, frames, localizer_running):
        """InputHealth's report on every input now."""
        with self.lock:
            now = rospy.Time.now().to_sec()
            mounts = {f for f in (self.camera_frame, self.scan and self.scan.header.frame_id)
                      if f}
            return self.health.report(now, self.camera_verdict(feed, now), frames.state(mounts),
                                      localizer_running)

    def camera_verdict(self, feed, now):
        """InputHealth's verdict on the frames the feed took since it was opened."""
        msg, rx = feed.latest()
        opened = feed.opened.to_sec() if feed.opened is not None else now
        frame = frame_summary(msg, rx) if msg is not None and rx.to_sec() >= opened else None
        with self.lock:
            cam = self.camera
            return self.health.camera(now, feed.is_open, opened, frame,
                                      (cam.width, cam.height) if cam else None)


class Frames:
    def __init__(self, map_frame, odom_frame, base_frame):
        self.map_frame, self.odom_frame, self.base_frame = map_frame, odom_frame, base_frame
        self.buffer = tf2_ros.Buffer(rospy.Duration(30))
        self.listener = tf2_ros.TransformListener(self.buffer)

    def restart(self):
        """Clears TF, static transforms included: a new subscription gets the latched
        /tf_static again (the clock jumped back)."""
        self.listener.unregister()
        self.buffer.clear()
        self.listener = tf2_ros.TransformListener(self.buffer)

    def pose(self, parent, stamp=None, timeout=0.0):
        """(x, y, yaw) of the base frame in `parent` at `stamp` (None: the latest), or None."""
        try:
            t = self.buffer.lookup_transform(parent, self.base_frame, stamp or rospy.Time(0),
                                             rospy.Duration(timeout))
        except tf2_ros.TransformException:
            return None
        return xy_yaw_from_transform(t.transform)

    def odom_yaw(self):
        pose = self.pose(self.odom_frame, timeout=0.2)
        return None if pose is None else pose[2]

    def mount(self, frame):
        """CameraMount of `frame` (the camera's optical frame) on the base, or None."""
        try:
            t = self.buffer.lookup_transform(self.base_frame, frame, rospy.Time(0),
                                             rospy.Duration(1.0))
        except tf2_ros.TransformException:
            return None
        return mount_from_transform(t.transform)

    def scan(self, msg):
        """The core's Scan of a LaserScan with the laser's mount, or None (no TF)."""
        try:
            t = self.buffer.lookup_transform(self.base_frame, msg.header.frame_id, rospy.Time(0),
                                             rospy.Duration(0.2))
        except tf2_ros.TransformException:
            return None
        angles = msg.angle_min + msg.angle_increment * np.arange(len(msg.ranges))
        return Scan(np.asarray(msg.ranges, dtype=float), angles, msg.range_min, msg.range_max,
                    xy_yaw_from_transform(t.transform))

    def state(self, mount_frames):
        """What InputHealth needs of TF: missing sensor mounts, odometry's and the
        localizer's stamps."""
        missing = tuple(f for f in mount_frames
                        if not self.buffer.can_transform(self.base_frame, f, rospy.Time(0)))
        return Transforms(missing, self._stamp(self.odom_frame), self._stamp(self.map_frame))

    def _stamp(self, parent):
        try:
            t = self.buffer.lookup_transform(parent, self.base_frame, rospy.Time(0))
        except tf2_ros.TransformException:
            return None
        return t.header.stamp.to_sec()


def mount_from_transform(t):
    """CameraMount from TF base_frame -> camera optical frame (translation + rotation)."""
    q = t.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    forward = rot[:, 2]  # the optical axis in the base frame
    yaw = math.atan2(forward[1], forward[0])
    pitch = math.atan2(-forward[2], math.hypot(forward[0], forward[1]))
    tr = t.translation
    return CameraMount(tr.x, tr.y, tr.z, yaw, pitch)
