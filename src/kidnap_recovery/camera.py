"""Pinhole camera intrinsics and the camera's mount on the robot.

Frames (REP 103): the robot frame base_footprint has x forward, y left, z up; the camera optical
frame has z forward (along the optical axis), x right, y down. Pixel (0, 0) is the centre of the
top-left pixel (OpenCV and sensor_msgs/CameraInfo convention).
"""
import functools
import math
from dataclasses import dataclass, field

import numpy as np
import yaml

from . import yamlfile
from .errors import InputError
from .yamlfile import is_number, shown


class CameraError(InputError):
    """Invalid camera intrinsics or calibration file."""


@dataclass
class CameraModel:
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion: np.ndarray = field(default_factory=lambda: np.zeros(5))  # plumb_bob k1 k2 p1 p2 k3
    frame_id: str = "camera_optical_frame"

    def __post_init__(self):
        self.distortion = np.asarray(self.distortion, dtype=float).ravel()
        if self.width <= 0 or self.height <= 0:
            raise CameraError(f"image size must be positive, got {self.width}x{self.height}")
        if not (self.fx > 0 and self.fy > 0):
            raise CameraError(f"focal lengths must be positive, got fx={self.fx} fy={self.fy}")

    @classmethod
    def from_sensor_geometry(cls, focal_mm=3.67, sensor_w_mm=4.80, sensor_h_mm=3.60, width=1280,
                             height=720, frame_id="camera_optical_frame"):
        """Ideal camera from the lens and sensor (defaults: Logitech C920, thesis §2.4.2).

        A 16:9 mode crops the 4:3 sensor vertically, so the pixel pitch comes from the width
        alone and pixels are square; sensor_h_mm only bounds the crop.
        """
        pitch = sensor_w_mm / width
        if height * pitch > sensor_h_mm * (1 + 1e-9):
            raise CameraError(f"{width}x{height} does not fit a {sensor_w_mm}x{sensor_h_mm} mm "
                              "sensor at square pixels")
        f = focal_mm / pitch
        return cls(width, height, f, f, width / 2.0, height / 2.0, np.zeros(5), frame_id)

    @classmethod
    def from_camera_info(cls, info, frame_id=None):
        """From sensor_msgs/CameraInfo fields (a dict or the message): K, D, width, height."""
        get = info.get if isinstance(info, dict) else (lambda k, d=None: getattr(info, k, d))
        k = np.asarray(get("K", ()), dtype=float)
        if k.size != 9:
            raise CameraError(f"camera_info K must have 9 values, got {k.size}")
        if k[0] == 0 or k[4] == 0 or k[8] == 0:
            raise CameraError("camera_info K has zeros on its diagonal: the camera is uncalibrated")
        if not np.isfinite(k).all():
            raise CameraError("camera_info K has values that are not finite numbers")
        d = get("D", None)
        d = np.zeros(5) if d is None or len(d) == 0 else np.asarray(d, dtype=float)
        header = get("header", None)
        if frame_id is None:
            frame_id = (header.get("frame_id") if isinstance(header, dict)
                        else getattr(header, "frame_id", None)) or "camera_optical_frame"
        return cls(int(get("width")), int(get("height")), k[0] / k[8], k[4] / k[8], k[2] / k[8],
                   k[5] / k[8], d, frame_id)

    @classmethod
    def load_yaml(cls, path, frame_id="camera_optical_frame"):
        """From a ROS camera_calibration YAML (image_width, camera_matrix: {data}, ...); its
        camera_name names the device, not a TF frame, so the frame is an argument."""
        data = yamlfile.read(path, lambda message: CameraError(f"{path}: {message}"))
        if not isinstance(data, dict):
            raise CameraError(f"{path}: expected a camera_calibration YAML (a mapping with "
                              "image_width, image_height, camera_matrix)")
        info = {}
        # OpenCV takes 4, 5, 8, 12 or 14 distortion coefficients; none means no distortion.
        for key, name, sizes in (("camera_matrix", "K", (9,)),
                                 ("distortion_coefficients", "D", (0, 4, 5, 8, 12, 14))):
            block = data.get(key, {"data": []} if name == "D" else None)
            if block is None:
                raise CameraError(f"{path}: {key}: missing (expected a camera_calibration YAML)")
            values = block.get("data") if isinstance(block, dict) else None
            if (not isinstance(values, list) or len(values) not in sizes
                    or not all(is_number(v) for v in values)):
                raise CameraError(f"{path}: {key}.data: expected a list of "
                                  f"{' or '.join(map(str, sizes))} numbers, got {shown(values)}")
            info[name] = values
        for key, name in (("image_width", "width"), ("image_height", "height")):
            value = data.get(key)
            if value is None:
                raise CameraError(f"{path}: {key}: missing (expected a camera_calibration YAML)")
            if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
                raise CameraError(f"{path}: {key}: expected a positive integer, got {shown(value)}")
            info[name] = value
        try:
            return cls.from_camera_info(info, frame_id=frame_id)
        except CameraError as e:
            raise CameraError(f"{path}: {e}") from None

    @property
    def K(self):
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def to_camera_info_dict(self):
        """sensor_msgs/CameraInfo fields (monocular: R = I, P = [K | 0])."""
        p = np.hstack([self.K, np.zeros((3, 1))])
        return {"header": {"frame_id": self.frame_id}, "width": self.width,
                "height": self.height, "distortion_model": "plumb_bob",
                "D": [float(v) for v in self.distortion], "K": [float(v) for v in self.K.ravel()],
                "R": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                "P": [float(v) for v in p.ravel()]}

    def save_yaml(self, path, camera_name="camera", comment=None):
        info = self.to_camera_info_dict()

        def matrix(rows, cols, data):
            return {"rows": rows, "cols": cols, "data": data}

        data = {"image_width": self.width, "image_height": self.height,
                "camera_name": camera_name, "camera_matrix": matrix(3, 3, info["K"]),
                "distortion_model": "plumb_bob",
                "distortion_coefficients": matrix(1, len(info["D"]), info["D"]),
                "rectification_matrix": matrix(3, 3, info["R"]),
                "projection_matrix": matrix(3, 4, info["P"])}
        with open(path, "w") as f:
            if comment:
                f.write("".join(f"# {line}\n" for line in comment.splitlines()))
            yaml.safe_dump(data, f, sort_keys=False, default_flow_style=None)

    def project(self, points_cam):
        """Optical-frame points (Nx3, z > 0) to pixels (Nx2), with the lens distortion."""
        import cv2
        pts = np.asarray(points_cam, dtype=float).reshape(-1, 3)
        px, _ = cv2.projectPoints(pts, np.zeros(3), np.zeros(3), self.K, self.distortion)
        return px.reshape(-1, 2)

    def undistort(self, pixels):
        """Where pixels (Nx2) of the distorted image would be without the lens (same K)."""
        import cv2
        pts = np.asarray(pixels, dtype=np.float64).reshape(-1, 1, 2)
        return cv2.undistortPoints(pts, self.K, self.distortion, P=self.K).reshape(-1, 2)


# Optical axes (columns: x right, y down, z forward) expressed in a REP 103 body frame.
_OPTICAL_IN_BODY = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@functools.lru_cache(maxsize=256)
def _mount_rotation(yaw, pitch):
    """CameraMount.rotation, built once per (yaw, pitch): a view's prediction and the pose fit
    transform points thousands of times per frame with a handful of mounts."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    r_yaw = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    r_pitch = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rotation = r_yaw @ r_pitch @ _OPTICAL_IN_BODY
    rotation.flags.writeable = False  # shared by every mount with these angles
    return rotation


@dataclass
class CameraMount:
    """Pose of the camera on the robot, base_footprint frame; pitch > 0 tilts it down (REP 103)."""

    x: float = 0.10
    y: float = 0.0
    z: float = 0.45
    yaw: float = 0.0
    pitch: float = 0.0

    @property
    def rotation(self):
        """R_base_optical: optical-frame vectors to base_footprint vectors (read-only)."""
        return _mount_rotation(self.yaw, self.pitch)

    @property
    def translation(self):
        return np.array([self.x, self.y, self.z])

    @property
    def matrix(self):
        """4x4 homogeneous T_base_optical (maps optical-frame points to base_footprint)."""
        t = np.eye(4)
        t[:3, :3], t[:3, 3] = self.rotation, self.translation
        return t

    def to_base(self, points_cam):
        pts = np.asarray(points_cam, dtype=float).reshape(-1, 3)
        return pts @ self.rotation.T + self.translation

    def to_camera(self, points_base):
        pts = np.asarray(points_base, dtype=float).reshape(-1, 3)
        return (pts - self.translation) @ self.rotation
