"""Message <-> core conversions shared by the nodes and the bag tools (poses, covariances,
images, scans, the simulated robot's sensors and TF)."""
import math

import numpy as np
from geometry_msgs.msg import (Pose, PoseStamped, PoseWithCovarianceStamped, Quaternion,
                               Transform, TransformStamped)
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image, LaserScan

from ..errors import InputError
from ..gridmap import GridMap
from ..recovery import Scan

# camera_link (x forward, z up) -> optical frame (z forward, x right, y down): REP 103
OPTICAL_QUATERNION = (-0.5, 0.5, -0.5, 0.5)
# Kobuki-like odometry covariances (x, y, yaw diagonal; the rest unused in 2-D)
POSE_COVARIANCE = [0.01, 0.01, 1e6, 1e6, 1e6, 0.05]
TWIST_COVARIANCE = [0.01, 0.01, 1e6, 1e6, 1e6, 0.05]


def quaternion_from_yaw(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def yaw_from_quaternion(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def pose_from_xy_yaw(x, y, yaw):
    p = Pose()
    p.position.x, p.position.y = float(x), float(y)
    p.orientation = quaternion_from_yaw(yaw)
    return p


def xy_yaw_from_pose(pose):
    return pose.position.x, pose.position.y, yaw_from_quaternion(pose.orientation)


def transform_from_xy_yaw(x, y, yaw):
    t = Transform()
    t.translation.x, t.translation.y = float(x), float(y)
    t.rotation = quaternion_from_yaw(yaw)
    return t


def xy_yaw_from_transform(t):
    return t.translation.x, t.translation.y, yaw_from_quaternion(t.rotation)


def pose_stamped(frame_id, stamp, pose):
    msg = PoseStamped()
    msg.header.frame_id, msg.header.stamp = frame_id, stamp
    msg.pose = pose_from_xy_yaw(*pose)
    return msg


def pose_with_covariance(frame_id, stamp, x, y, yaw, covariance):
    msg = PoseWithCovarianceStamped()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.pose.pose = pose_from_xy_yaw(x, y, yaw)
    msg.pose.covariance = [float(c) for c in covariance]
    return msg


class ImageError(ValueError):
    """An Image message that cannot be turned into a picture; str() says why in one line."""


_CHANNELS = {"bgr8": 3, "rgb8": 3, "bgra8": 4, "rgba8": 4, "mono8": 1, "mono16": 1,
             "8UC1": 1, "8UC3": 3, "16UC1": 1, "yuv422": 2, "uyvy": 2, "yuyv": 2,
             "yuv422_yuy2": 2}
# OpenCV names a Bayer pattern by its second row's pixels (as cv_bridge maps them)
_BAYER = {"bayer_rggb8": "BG", "bayer_bggr8": "RG", "bayer_gbrg8": "GR", "bayer_grbg8": "GB"}


MIN_SIDE = 16  # px: nothing a trigger could be recognised in is smaller
MAX_SIDE = 8192  # px: 8K; larger is a corrupt header, not a camera


def check_image(msg: Image):
    """(channels, dtype, bytes per row) of a usable Image message, without converting it; ImageError if it is
    empty, tiny, huge, truncated or of an encoding no camera driver sends."""
    enc, w, h = msg.encoding, msg.width, msg.height
    if w == 0 or h == 0:
        raise ImageError(f"empty image ({w}x{h})")
    if w < MIN_SIDE or h < MIN_SIDE:
        raise ImageError(f"image too small ({w}x{h}, under {MIN_SIDE} px a side)")
    if w > MAX_SIDE or h > MAX_SIDE:
        raise ImageError(f"image too large ({w}x{h}, over {MAX_SIDE} px a side)")
    if enc in _BAYER:
        channels, depth = 1, np.uint8
    elif enc in _CHANNELS:
        channels = _CHANNELS[enc]
        depth = np.uint16 if enc in ("mono16", "16UC1") else np.uint8
    else:
        raise ImageError(f"unsupported image encoding '{enc}'")
    if channels == 2 and w % 2:
        raise ImageError(f"{enc} image of odd width {w} (two pixels share their chroma)")
    row_bytes = w * channels * np.dtype(depth).itemsize
    if msg.step < row_bytes or len(msg.data) < msg.step * h:
        raise ImageError(f"truncated image: {len(msg.data)} bytes for {w}x{h} {enc} with step "
                         f"{msg.step}")
    return channels, depth, row_bytes


def image_to_bgr(msg: Image):
    """A BGR8 (or gray8) numpy image from any encoding a camera driver sends; ImageError if not."""
    import cv2

    enc = msg.encoding
    channels, depth, row_bytes = check_image(msg)
    buf = np.frombuffer(msg.data, dtype=np.uint8, count=msg.step * msg.height)
    rows = buf.reshape(msg.height, msg.step)[:, :row_bytes]
    img = rows.copy().view(depth).reshape(msg.height, msg.width, channels)
    if depth == np.uint16:
        if msg.is_bigendian != (np.little_endian is False):
            img = img.byteswap()
        return (img[:, :, 0] >> 8).astype(np.uint8)
    if enc in _BAYER:
        return cv2.cvtColor(img[:, :, 0], getattr(cv2, f"COLOR_Bayer{_BAYER[enc]}2BGR"))
    if channels == 2:
        code = cv2.COLOR_YUV2BGR_UYVY if enc in ("yuv422", "uyvy") else cv2.COLOR_YUV2BGR_YUY2
        return cv2.cvtColor(img, code)
    if enc == "rgb8":
        return img[:, :, ::-1].copy()
    if enc == "rgba8":
        return cv2.cvtColor(img, cv2.COLOR_RGBA2BGR)
    if enc == "bgra8":
        return cv2.cvtColor(img, cv2.COLOR_BGRA2BGR)
    return img[:, :, 0] if channels == 1 else img


def bgr_to_image(img, stamp=None, frame_id=""):
    """sensor_msgs/Image (bgr8 or mono8) from a numpy image."""
    msg = Image()
    if stamp is not None:
        msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    img = np.ascontiguousarray(img)
    msg.height, msg.width = img.shape[:2]
    msg.encoding = "mono8" if img.ndim == 2 else "bgr8"
    msg.is_bigendian = 0
    msg.step = msg.width * (1 if img.ndim == 2 else 3)
    msg.data = img.tobytes()
    return msg


def gridmap_from_msg(msg):
    """GridMap from a nav_msgs/OccupancyGrid; InputError when its size or resolution is bad."""
    info = msg.info
    data = np.asarray(msg.data, dtype=np.int8)
    if data.size != info.width * info.height:
        raise InputError(f"map: {data.size} cells for {info.width}x{info.height}")
    if not info.resolution > 0:
        raise InputError(f"map: resolution: expected a positive number, got {info.resolution}")
    return GridMap(data.reshape(info.height, info.width), float(info.resolution),
                   xy_yaw_from_pose(info.origin), "map")


def _diagonal(values):
    cov = [0.0] * 36
    for i, v in enumerate(values):
        cov[i * 7] = v
    return cov


def camera_info_msg(camera, frame_id, stamp=None):
    """sensor_msgs/CameraInfo of a CameraModel."""
    d = camera.to_camera_info_dict()
    msg = CameraInfo()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.width, msg.height = d["width"], d["height"]
    msg.distortion_model = d["distortion_model"]
    msg.D, msg.K, msg.R, msg.P = d["D"], d["K"], d["R"], d["P"]
    return msg


def transform_stamped(parent, child, x, y, z, q, stamp):
    """geometry_msgs/TransformStamped parent -> child; q an (x, y, z, w) tuple."""
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, \
        t.transform.rotation.w = q
    return t


def planar_transform(parent, child, pose, stamp):
    """TransformStamped of a planar (x, y, yaw) pose of child in parent."""
    q = quaternion_from_yaw(pose[2])
    return transform_stamped(parent, child, pose[0], pose[1], 0.0, (q.x, q.y, q.z, q.w), stamp)


def sensor_transforms(frames, laser, mount, stamp):
    """The static TF of the simulated robot's sensors: base -> laser, base -> camera_link ->
    optical frame; frames maps "base", "laser", "camera", "optical" to frame ids."""
    cy, sy = math.cos(mount.yaw / 2), math.sin(mount.yaw / 2)
    cp, sp = math.cos(mount.pitch / 2), math.sin(mount.pitch / 2)
    yaw_pitch = (-sy * sp, cy * sp, sy * cp, cy * cp)  # q(yaw about z) * q(pitch about y)
    q = quaternion_from_yaw(laser.yaw)
    return [transform_stamped(frames["base"], frames["laser"], laser.x, laser.y, laser.z,
                              (q.x, q.y, q.z, q.w), stamp),
            transform_stamped(frames["base"], frames["camera"], mount.x, mount.y, mount.z,
                              yaw_pitch, stamp),
            transform_stamped(frames["camera"], frames["optical"], 0.0, 0.0, 0.0,
                              OPTICAL_QUATERNION, stamp)]


def odometry_msg(frame, child, pose, v, w, stamp):
    """nav_msgs/Odometry of a planar pose and its velocities, with Kobuki-like covariances."""
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    msg.child_frame_id = child
    msg.pose.pose = pose_from_xy_yaw(*pose)
    msg.pose.covariance = _diagonal(POSE_COVARIANCE)
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
    msg.twist.covariance = _diagonal(TWIST_COVARIANCE)
    return msg


def laser_scan_msg(laser, ranges, stamp, frame_id, rate):
    """sensor_msgs/LaserScan of a simulated Laser's ranges, as urg_node publishes them."""
    msg = LaserScan()
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    msg.angle_min, msg.angle_max = laser.angle_min, laser.angle_min + laser.angle_increment * (
        laser.count - 1)
    msg.angle_increment = laser.angle_increment
    msg.scan_time = 1.0 / rate
    # the URG-04LX sweeps 1024 steps per turn in scan_time; our scan is instantaneous
    msg.time_increment = msg.scan_time / (2 * math.pi / laser.angle_increment)
    msg.range_min, msg.range_max = laser.range_min, laser.range_max
    msg.ranges = np.asarray(ranges, dtype=float).tolist()
    return msg


def scan_from_msg(msg, mount):
    """The core's Scan of a LaserScan; mount: the laser's (x, y, yaw) on the base."""
    angles = msg.angle_min + msg.angle_increment * np.arange(len(msg.ranges))
    return Scan(np.asarray(msg.ranges, dtype=float), angles, msg.range_min, msg.range_max, mount)
