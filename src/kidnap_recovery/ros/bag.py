"""Bags in and out: the camera frames of a rosbag with what the robot knew at each, and bags
recorded from the simulator.

Why here, in ros/: rosbag and the message classes import rospy, which the core never does
(README, architecture). No master is needed for either direction: the commands (recognize
--bag, replay, record) import this module inside their run(), so `kidnap_recovery --help` and
the core stay free of ROS.

Interface (stable; the survey codes against it):

    read_frames(bag_path, image_topic=None, every=1) -> iterator of BagFrame
        Every `every`-th message of the image topic (sensor_msgs/Image or CompressedImage;
        default /camera/image_raw, else /camera/image_raw/compressed, else the bag's only
        image topic), with:
    BagFrame.stamp            float s: the image's header stamp (its bag time when zero)
             .image           BGR uint8 ndarray (mono and Bayer converted, JPEG decoded)
             .camera          CameraModel of the camera_info beside the topic (…/camera_info)
                              nearest in time
             .mount           CameraMount of the camera_info's frame in the robot's base frame
                              (the root of the static TF tree above the camera: base_footprint
                              on a TurtleBot), from /tf_static (or /tf)
             .scan            recovery.Scan of the LaserScan (/scan, else the only LaserScan
                              topic) nearest in time within MAX_SCAN_GAP, its mount from TF;
                              None without one
             .robot_pose      (x, y, yaw) of the base in map at the stamp: TF map -> odom ->
                              base interpolated (tf2), else the latest amcl_pose before the stamp
                              carried over odometry's motion since; None when unknown
             .robot_covariance  3x3 (x, y, yaw) of the latest amcl_pose at or before the stamp,
                              or None
             .truth_pose      (x, y, yaw) of the base in map from the ground-truth topic
                              (TRUTH_TOPICS: Odometry or PoseStamped) interpolated, or None
    Bad input (InputError, one line "BAG: TOPIC: what"): an unreadable or truncated bag, an
    image topic that does not exist or holds no images, no camera_info beside it, no TF from
    the base to the camera's (or the laser's) frame, an image that cannot be decoded.

    record(world, route, out_path, *, camera_hz, compressed, seed, gridmap=None,
           localizer_config=None, camera=None, jpeg_quality=90, effects=True) -> RecordSummary
        Drives the simulated robot along the route, localized by the built-in localizer
        (sim/drive.py; localizer_config: default config/localizer.yaml's), and writes what
        `rosbag record` of the live robot holds (/tf, /tf_static, /scan, /amcl_pose,
        /camera/camera_info and the images) and the simulator's ground truth on
        /ground_truth/pose (geometry_msgs/PoseStamped of base_footprint in map), for scoring
        only. compressed: JPEG
        /camera/image_raw/compressed instead of the raw /camera/image_raw (2.7 MB a 1280x720
        frame). Stamps start at START_STAMP; map -> odom is stamped with its scan (not
        future-dated as amcl does: offline, the next one is in the bag).
"""
import bisect
import itertools
import math
import os
import time
from dataclasses import dataclass
from typing import Optional

import cv2
import numpy as np
import rosbag
import rospy
import tf2_py
from sensor_msgs.msg import CompressedImage
from tf2_msgs.msg import TFMessage

from ..camera import CameraModel, CameraMount
from ..errors import InputError
from ..pose2d import compose, inverse, wrap
from ..recovery import Scan
from ..sim.drive import drive
from .conversions import (ImageError, bgr_to_image, camera_info_msg, image_to_bgr,
                          laser_scan_msg, planar_transform, pose_stamped, pose_with_covariance,
                          scan_from_msg, sensor_transforms, transform_stamped, xy_yaw_from_pose,
                          xy_yaw_from_transform)
from .recovery_inputs import mount_from_transform

IMAGE_TOPICS = ("/camera/image_raw", "/camera/image_raw/compressed")
IMAGE_TYPES = ("sensor_msgs/Image", "sensor_msgs/CompressedImage")
SCAN_TOPIC = "/scan"
LOCALIZER_TOPIC = "/amcl_pose"
# the recording's, then the live simulator's ~ground_truth (nav_msgs/Odometry) as recorded
TRUTH_TOPICS = ("/ground_truth/pose", "/simulator/ground_truth", "/ground_truth")
TRUTH_TOPIC = TRUTH_TOPICS[0]
MAP_FRAME = "map"
MAX_SCAN_GAP = 0.25  # s: a scan further from the image than this was taken somewhere else
MAX_TRUTH_GAP = 0.1  # s: truth further from the image than this is not interpolated across
MAX_ROLL = math.radians(2.0)  # a camera mount has no roll in CameraMount
FRAMES = {"map": "map", "odom": "odom", "base": "base_footprint", "camera": "camera_link"}
START_STAMP = 1.0  # s: the recording's first stamp (0 would read as "latest" to TF)


class BagError(InputError):
    """A bag that cannot give what is asked of it; str() names the bag and the topic."""

    def __init__(self, bag_path, topic, message):
        super().__init__(f"{bag_path}: {topic}: {message}" if topic else
                         f"{bag_path}: {message}")


@dataclass
class BagFrame:
    stamp: float
    image: np.ndarray
    camera: CameraModel
    mount: CameraMount
    scan: Optional[Scan]
    robot_pose: Optional[tuple]
    robot_covariance: Optional[np.ndarray]
    truth_pose: Optional[tuple]


def open_bag(bag_path):
    """rosbag.Bag for reading; BagError (one line) when it is missing, not a bag or truncated."""
    if not os.path.isfile(bag_path):
        raise BagError(bag_path, "", "no such file")
    try:
        return rosbag.Bag(bag_path, "r")
    except rosbag.ROSBagUnindexedException:
        raise BagError(bag_path, "", "truncated or unindexed (recording interrupted?): "
                                     "`rosbag reindex` it first") from None
    except (rosbag.ROSBagException, rosbag.ROSBagFormatException, OSError, ValueError) as e:
        raise BagError(bag_path, "", f"not a readable bag: {_one_line(e)}") from None


def _one_line(e):
    text = str(e).strip() or type(e).__name__
    return text.splitlines()[0]


def _stamp(msg, t):
    s = msg.header.stamp
    return s.to_sec() if not s.is_zero() else t.to_sec()


class _Reader:
    """Everything but the images, read once; lookups at an image's stamp."""

    def __init__(self, bag, path, image_topic):
        self.bag, self.path = bag, path
        try:
            topics = bag.get_type_and_topic_info().topics
        except Exception as e:  # rosbag raises anything on a damaged index
            raise BagError(path, "", f"not a readable bag: {_one_line(e)}") from None
        self.types = {t: info.msg_type for t, info in topics.items()}
        self.image_topic = self._image_topic(image_topic)
        self.compressed = self.types[self.image_topic] == "sensor_msgs/CompressedImage"
        base = self.image_topic[:-len("/compressed")] if self.compressed else self.image_topic
        self.info_topic = base.rsplit("/", 1)[0] + "/camera_info"
        if self.types.get(self.info_topic) != "sensor_msgs/CameraInfo":
            raise BagError(path, self.info_topic, "no sensor_msgs/CameraInfo for "
                           f"{self.image_topic} (the camera's calibration: record it too)")
        self.scan_topic = self._only(SCAN_TOPIC, "sensor_msgs/LaserScan")
        self.pose_topic = self._only(LOCALIZER_TOPIC, "geometry_msgs/PoseWithCovarianceStamped")
        self.truth_topic = next((t for t in TRUTH_TOPICS if self.types.get(t) in (
            "nav_msgs/Odometry", "geometry_msgs/PoseStamped")), None)
        self.infos, self.scans, self.poses, self.truths = [], [], [], []
        self.parents = {}  # frame -> parent frame, from every transform in the bag
        self.static = {}  # the same from /tf_static
        duration = max(bag.get_end_time() - bag.get_start_time(), 1.0) if topics else 1.0
        self.tf = tf2_py.BufferCore(rospy.Duration(duration + 60.0))
        self._read()

    def _image_topic(self, wanted):
        images = sorted(t for t, ty in self.types.items() if ty in IMAGE_TYPES)
        listed = ", ".join(images) or "none"
        if wanted is not None:
            if wanted not in self.types:
                raise BagError(self.path, wanted, f"no such topic (image topics: {listed})")
            if self.types[wanted] not in IMAGE_TYPES:
                raise BagError(self.path, wanted, f"holds {self.types[wanted]}, not images "
                                                  f"(image topics: {listed})")
            return wanted
        found = [t for t in IMAGE_TOPICS if t in images] or (images if len(images) == 1 else [])
        if not found:
            raise BagError(self.path, IMAGE_TOPICS[0],
                           "no such topic" + (f"; choose one with --topic: {listed}" if images
                                              else " and no other image topic"))
        return found[0]

    def _only(self, preferred, msg_type):
        """The topic of this type: the usual name, else the only one; None without one."""
        if self.types.get(preferred) == msg_type:
            return preferred
        others = [t for t, ty in self.types.items() if ty == msg_type]
        return others[0] if len(others) == 1 else None

    def _read(self):
        wanted = {self.info_topic: self.infos, self.scan_topic: self.scans,
                  self.pose_topic: self.poses, self.truth_topic: self.truths}
        wanted.pop(None, None)
        topics = list(wanted) + [t for t in ("/tf", "/tf_static") if t in self.types]
        for topic, msg, t in self._messages(topics):
            if topic in ("/tf", "/tf_static"):
                for tr in msg.transforms:
                    self._add_transform(topic, tr)
            else:
                wanted[topic].append((_stamp(msg, t), msg))
        for items in wanted.values():
            items.sort(key=lambda item: item[0])
        if not self.infos:
            raise BagError(self.path, self.info_topic, "no messages")

    def _messages(self, topics):
        try:
            yield from self.bag.read_messages(topics=topics)
        except Exception as e:  # a damaged chunk: rosbag raises its own or struct/zlib errors
            raise BagError(self.path, ", ".join(topics) if len(topics) == 1 else "",
                           f"unreadable message: {_one_line(e)}") from None

    def _add_transform(self, topic, msg):
        parent, child = msg.header.frame_id.lstrip("/"), msg.child_frame_id.lstrip("/")
        p, q = msg.transform.translation, msg.transform.rotation
        # tf2 takes geometry_msgs' own classes, not the bag's generated ones
        tr = transform_stamped(parent, child, p.x, p.y, p.z, (q.x, q.y, q.z, q.w),
                               msg.header.stamp)
        self.parents[child] = parent
        try:
            if topic == "/tf_static":
                self.static[child] = parent
                self.tf.set_transform_static(tr, "bag")
            else:
                self.tf.set_transform(tr, "bag")
        except tf2_py.TransformException as e:
            raise BagError(self.path, topic, f"{parent} -> {child}: {_one_line(e)}") from None

    # -- lookups at an image's stamp ------------------------------------------------------------
    def base_frame(self, frame):
        """The root of the static transforms above `frame` (the robot's base)."""
        while frame in self.static:
            frame = self.static[frame]
        return frame

    def lookup(self, target, source, stamp):
        """TransformStamped target <- source at stamp (0: the latest), or None."""
        try:
            return self.tf.lookup_transform_core(target, source, rospy.Time.from_sec(stamp))
        except tf2_py.TransformException:
            return None

    def mount(self, frame, what, topic):
        base = self.base_frame(frame)
        t = self.lookup(base, frame, 0.0) if base != frame else None
        if t is None:
            known = ", ".join(sorted(set(self.parents) | set(self.parents.values()))) or "none"
            raise BagError(self.path, "/tf_static", f"no transform from the robot's base to "
                           f"{what} frame '{frame}' of {topic} (frames in the bag's TF: {known})")
        return base, t.transform

    def camera(self, stamp):
        _, info = _nearest(self.infos, stamp)
        try:
            return CameraModel.from_camera_info(info)
        except InputError as e:
            raise BagError(self.path, self.info_topic, str(e)) from None

    def scan(self, stamp, base):
        found = _nearest(self.scans, stamp)
        if found is None or abs(found[0] - stamp) > MAX_SCAN_GAP:
            return None
        t_scan, msg = found
        frame = msg.header.frame_id.lstrip("/")
        t = self.lookup(base, frame, t_scan) or self.lookup(base, frame, 0.0)
        if t is None:
            self.mount(frame, "the laser's", self.scan_topic)  # raises, naming what is missing
        return scan_from_msg(msg, xy_yaw_from_transform(t.transform))

    def localizer(self, stamp):
        """The latest amcl_pose at or before stamp: (stamp, pose, 3x3 covariance) or None."""
        i = bisect.bisect_right([s for s, _ in self.poses], stamp)
        if i == 0:
            return None
        s, msg = self.poses[i - 1]
        cov = np.asarray(msg.pose.covariance, dtype=float).reshape(6, 6)
        return s, xy_yaw_from_pose(msg.pose.pose), cov[np.ix_([0, 1, 5], [0, 1, 5])]

    def robot_pose(self, stamp, base, localizer):
        t = self.lookup(MAP_FRAME, base, stamp)
        if t is not None:
            return xy_yaw_from_transform(t.transform)
        if localizer is None:
            return None
        then, pose, _ = localizer
        odom = self.parents.get(base)
        a, b = (self.lookup(odom, base, then), self.lookup(odom, base, stamp)) if odom else (
            None, None)
        if a is None or b is None:
            return pose
        # the pose held at the localizer's stamp: carry it over the odometry since
        return compose(pose, compose(inverse(xy_yaw_from_transform(a.transform)),
                                     xy_yaw_from_transform(b.transform)))

    def truth(self, stamp):
        stamps = [s for s, _ in self.truths]
        i = bisect.bisect_left(stamps, stamp)
        near = [j for j in (i - 1, i) if 0 <= j < len(stamps)
                and abs(stamps[j] - stamp) <= MAX_TRUTH_GAP]
        if not near:
            return None
        poses = [_truth_pose(self.truths[j][1]) for j in near]
        if len(near) == 1 or stamps[near[1]] == stamps[near[0]]:
            return poses[np.argmin([abs(stamps[j] - stamp) for j in near])]
        f = (stamp - stamps[near[0]]) / (stamps[near[1]] - stamps[near[0]])
        (x0, y0, a0), (x1, y1, a1) = poses
        return (x0 + f * (x1 - x0), y0 + f * (y1 - y0), wrap(a0 + f * wrap(a1 - a0)))


def _truth_pose(msg):
    return xy_yaw_from_pose(msg.pose.pose if hasattr(msg.pose, "pose") else msg.pose)


def _nearest(items, stamp):
    """The (stamp, msg) of sorted items nearest to stamp, or None."""
    if not items:
        return None
    i = bisect.bisect_left([s for s, _ in items], stamp)
    near = [items[j] for j in (i - 1, i) if 0 <= j < len(items)]
    return min(near, key=lambda item: abs(item[0] - stamp))


def decode_image(msg, compressed):
    """BGR uint8 of an Image or CompressedImage message; ImageError when it cannot be."""
    if compressed:
        img = cv2.imdecode(np.frombuffer(bytes(msg.data), dtype=np.uint8), cv2.IMREAD_COLOR)
        if img is None:
            raise ImageError(f"cannot decode the {msg.format or 'unnamed'} compressed image "
                             f"({len(msg.data)} bytes)")
        return img
    img = image_to_bgr(msg)
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img


def read_frames(bag_path, image_topic=None, every=1):
    """BagFrames of every `every`-th image of the bag (module docstring). The bag and its topics
    are checked here, at the call; each frame's camera_info, TF and image as it is read."""
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise InputError(f"every: expected a positive integer, got {every!r}")
    bag = open_bag(bag_path)
    try:
        reader = _Reader(bag, bag_path, image_topic)
    except BaseException:
        bag.close()
        raise
    return _frames(reader, every)


def _frames(reader, every):
    path, topic = reader.path, reader.image_topic
    try:
        count = 0
        for _, msg, t in reader._messages([topic]):
            count += 1
            if (count - 1) % every:
                continue
            stamp = _stamp(msg, t)
            try:
                image = decode_image(msg, reader.compressed)
            except ImageError as e:
                raise BagError(path, topic, f"image at {stamp:.3f} s: {e}") from None
            camera = reader.camera(stamp)
            if (image.shape[1], image.shape[0]) != (camera.width, camera.height):
                raise BagError(path, reader.info_topic, f"camera_info is {camera.width}x"
                               f"{camera.height} but the image at {stamp:.3f} s is "
                               f"{image.shape[1]}x{image.shape[0]}")
            frame_id = (msg.header.frame_id or camera.frame_id).lstrip("/")
            base, transform = reader.mount(frame_id, "the camera's", reader.info_topic)
            mount = _camera_mount(transform, path)
            localizer = reader.localizer(stamp)
            yield BagFrame(stamp, image, camera, mount, reader.scan(stamp, base),
                           reader.robot_pose(stamp, base, localizer),
                           None if localizer is None else localizer[2], reader.truth(stamp))
        if count == 0:
            raise BagError(path, topic, "no messages")
    finally:
        reader.bag.close()


def first_checked(frames):
    """The frames with the first one read now: a bag whose first frame is bad (no TF, a
    camera_info that does not fit) is refused before a command spends time on anything else."""
    first = next(frames, None)
    return iter(()) if first is None else itertools.chain([first], frames)


def _camera_mount(transform, bag_path):
    """CameraMount of TF base -> optical frame; a rolled camera cannot be one."""
    mount = mount_from_transform(transform)
    q = transform.rotation
    # the optical frame's x axis (image right) must lie level in the base frame
    right_z = 2 * (q.x * q.z - q.y * q.w)
    roll = math.asin(max(-1.0, min(1.0, right_z)))
    if abs(roll) > MAX_ROLL:
        raise BagError(bag_path, "/tf_static", f"the camera is rolled by "
                       f"{math.degrees(roll):.1f}° (more than {math.degrees(MAX_ROLL):.0f}°: "
                       "the recovery assumes a level image)")
    return mount


# -- recording ---------------------------------------------------------------------------------
@dataclass
class RecordSummary:
    path: str
    frames: int
    simulated_s: float
    wall_s: float
    size_bytes: int
    topics: tuple


def record(world, route, out_path, *, camera_hz, compressed, seed, gridmap=None,
           localizer_config=None, camera=None, jpeg_quality=90, effects=True):
    """Drive the route in the simulator and write the bag (module docstring)."""
    if not 1 <= jpeg_quality <= 100:
        raise InputError(f"JPEG quality: expected 1-100, got {jpeg_quality}")
    if localizer_config is None:  # the package's tuned amcl parameters, as the launch files
        from ..evaluation.campaigns import mcl_params

        localizer_config = mcl_params()[0]
    frames = dict(FRAMES, laser=world.laser.frame_id,
                  optical=(camera or world.camera).frame_id)
    image_topic = IMAGE_TOPICS[1] if compressed else IMAGE_TOPICS[0]
    laser = world.laser
    t0 = time.perf_counter()
    samples = drive(world, route, camera_hz=camera_hz, seed=seed, gridmap=gridmap,
                    localizer_config=localizer_config, camera=camera, effects=effects)
    first = next(samples)  # validates the route and the rate before the file is created
    active = out_path + ".active"  # as rosbag record: the name says it is not finished
    try:
        bag = rosbag.Bag(active, "w")
    except (OSError, rosbag.ROSBagException) as e:
        raise InputError(f"{out_path}: cannot write: {_one_line(e)}") from None
    n_frames, last_t = 0, 0.0
    info = None
    try:
        static_stamp = rospy.Time.from_sec(START_STAMP)
        mount = world.camera_mount
        bag.write("/tf_static", TFMessage(sensor_transforms(frames, laser, mount, static_stamp)),
                  static_stamp)
        for s in itertools.chain([first], samples):
            stamp = rospy.Time.from_sec(START_STAMP + s.t)
            last_t = s.t
            if s.kind == "tick":
                bag.write("/tf", TFMessage([planar_transform(frames["odom"], frames["base"],
                                                             s.odom, stamp)]), stamp)
                bag.write(TRUTH_TOPIC, pose_stamped(frames["map"], stamp, s.truth), stamp)
            elif s.kind == "scan":
                bag.write("/scan", laser_scan_msg(laser, s.ranges, stamp, frames["laser"],
                                                  laser.rate), stamp)
            elif s.kind == "estimate":
                cov = np.zeros((6, 6))
                cov[np.ix_([0, 1, 5], [0, 1, 5])] = s.covariance
                bag.write("/amcl_pose", pose_with_covariance(frames["map"], stamp, *s.pose,
                                                             cov.ravel()), stamp)
            elif s.kind == "map_to_odom":
                bag.write("/tf", TFMessage([planar_transform(frames["map"], frames["odom"],
                                                             s.map_to_odom, stamp)]), stamp)
            elif s.kind == "image":
                if info is None:
                    info = camera_info_msg(camera or world.camera, frames["optical"])
                info.header.stamp = stamp
                bag.write("/camera/camera_info", info, stamp)
                bag.write(image_topic, _image_msg(s.image, stamp, frames["optical"], compressed,
                                                  jpeg_quality), stamp)
                n_frames += 1
        bag.close()
    except BaseException:
        bag.close()
        os.remove(active)  # a drive that stopped half-way is no recording of the route
        raise
    os.replace(active, out_path)
    return RecordSummary(out_path, n_frames, last_t, time.perf_counter() - t0,
                         os.path.getsize(out_path),
                         (image_topic, "/camera/camera_info", "/scan", "/tf", "/tf_static",
                          "/amcl_pose", TRUTH_TOPIC))


def _image_msg(img, stamp, frame_id, compressed, quality):
    if not compressed:
        return bgr_to_image(img, stamp, frame_id)
    msg = CompressedImage()
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    msg.format = "bgr8; jpeg compressed bgr8"  # image_transport's compressed format string
    _, data = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    msg.data = data.tobytes()
    return msg
