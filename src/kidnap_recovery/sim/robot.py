"""A differential-drive robot (a TurtleBot 2) with drifting wheel odometry, and its kidnapper.

The true pose follows the (clamped) velocity command exactly; odometry integrates what the wheel
encoders would report: the true motion with a systematic scale error (a wheel radius and a
wheel base that are slightly off) plus random slip whose variance grows with the distance
travelled and the angle turned, so the drift does not depend on the step size. A kidnap moves
the true pose and leaves odometry alone, as on the real robot.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..pose2d import wrap


def integrate(pose, ds, dtheta):
    """Pose (x, y, yaw) after driving ds along an arc that turns by dtheta (exact for an arc)."""
    x, y, yaw = pose
    mid = yaw + dtheta / 2
    # the chord of the arc: ds * sinc(dtheta / 2) along the mid heading
    chord = ds if abs(dtheta) < 1e-9 else ds * math.sin(dtheta / 2) / (dtheta / 2)
    return (x + chord * math.cos(mid), y + chord * math.sin(mid), wrap(yaw + dtheta))


@dataclass
class OdometryNoise:
    """Odometry error model. Variances per unit of motion, so drift is independent of dt."""

    trans_per_trans: float = 4e-4  # m²/m: 2 cm standard deviation per metre driven
    trans_per_rot: float = 1e-4  # m²/rad
    rot_per_rot: float = 4e-4  # rad²/rad: ~1.1° per radian turned
    rot_per_trans: float = 1e-4  # rad²/m: ~0.6° per metre driven
    trans_scale: float = 1.01  # systematic: odometry over-reads distance by 1 %
    rot_scale: float = 0.995  # systematic: and under-reads turns by 0.5 %


class Robot:
    """True pose and odometry of a differential-drive base; all poses are (x, y, yaw)."""

    def __init__(self, pose=(0.0, 0.0, 0.0), noise=None, rng=None, max_v=0.7, max_w=math.pi):
        self.pose = tuple(float(v) for v in pose)  # base_footprint in the map (ground truth)
        self.odom = (0.0, 0.0, 0.0)  # base_footprint in odom (starts at the origin, REP 105)
        self.noise = noise or OdometryNoise()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.max_v, self.max_w = max_v, max_w
        self.v = self.w = 0.0  # true velocities of the last step
        self.odom_v = self.odom_w = 0.0  # velocities odometry measured in the last step

    def step(self, v, w, dt):
        """Drive for dt seconds at the commanded forward speed v (m/s) and turn rate w (rad/s)."""
        if dt <= 0:
            return
        v = max(-self.max_v, min(self.max_v, float(v)))
        w = max(-self.max_w, min(self.max_w, float(w)))
        ds, dth = v * dt, w * dt
        self.pose = integrate(self.pose, ds, dth)
        n = self.noise
        sd_t = math.sqrt(n.trans_per_trans * abs(ds) + n.trans_per_rot * abs(dth))
        sd_r = math.sqrt(n.rot_per_rot * abs(dth) + n.rot_per_trans * abs(ds))
        ods = ds * n.trans_scale + (self.rng.normal(0.0, sd_t) if sd_t > 0 else 0.0)
        odth = dth * n.rot_scale + (self.rng.normal(0.0, sd_r) if sd_r > 0 else 0.0)
        self.odom = integrate(self.odom, ods, odth)
        self.v, self.w = v, w
        self.odom_v, self.odom_w = ods / dt, odth / dt

    def kidnap(self, pose):
        """Teleport the robot; odometry does not notice (it keeps integrating from where it was)."""
        self.pose = (float(pose[0]), float(pose[1]), wrap(float(pose[2])))
        self.v = self.w = self.odom_v = self.odom_w = 0.0


def wander(ranges, laser):
    """(v, w) of a robot left to roam so that a global localization can converge: forward,
    turning away from whatever is close in front."""
    r = np.where(np.isfinite(ranges) & (ranges > 0), ranges, laser.range_max)
    a = laser.angles
    if r[np.abs(a) < 0.35].min() < 0.8:
        return 0.0, 1.2 if r[a > 0].mean() > r[a < 0].mean() else -1.2
    return 0.5, 0.0


def random_free_pose(gridmap, rng, clearance=0.35):
    """A pose uniformly drawn over free cells at least `clearance` metres from any obstacle."""
    dist = gridmap.distance_to_obstacle()
    rows, cols = np.nonzero(gridmap.free & (dist >= clearance))
    if len(rows) == 0:
        raise ValueError(f"no free cell with {clearance} m clearance in the map")
    i = rng.integers(len(rows))
    x, y = gridmap.cell_to_world(rows[i], cols[i])
    jitter = rng.uniform(-0.5, 0.5, 2) * gridmap.resolution
    return (float(x + jitter[0]), float(y + jitter[1]), float(rng.uniform(-math.pi, math.pi)))
