"""A Hokuyo URG-04LX as urg_node publishes it (thesis §2.4.1), ray-cast against wall segments.

Defaults: the front 180° of the 240° scanner (urg_node's min_ang/max_ang = ∓π/2), the sensor's
native step 2π/1024 (513 beams), 0.02-5.6 m, 10 Hz, σ = 10 mm Gaussian range noise (the data
sheet's ±30 mm read as 3σ).

No-return convention: a beam that hits nothing within range_max reads +inf (REP 117: "no
return"); a beam whose true range is below range_min reads -inf. Consumers should, as amcl
does, ignore every reading outside [range_min, range_max]: a real URG-04LX under urg_node
reports the same cases as error codes of 0.000-0.019 m (below range_min) instead, so code that
skips out-of-interval readings works with both.
"""
import math
from dataclasses import dataclass

import numpy as np

from .geometry import cast_rays


@dataclass
class Laser:
    angle_min: float = -math.pi / 2
    angle_max: float = math.pi / 2
    angle_increment: float = 2 * math.pi / 1024
    range_min: float = 0.02
    range_max: float = 5.6
    noise_sigma: float = 0.01  # metres, Gaussian
    rate: float = 10.0  # scans per second
    x: float = 0.0  # mount on base_footprint (REP 103); the URG sits on the TurtleBot's plate
    y: float = 0.0
    z: float = 0.30
    yaw: float = 0.0
    frame_id: str = "laser"

    def __post_init__(self):
        if not self.angle_increment > 0:
            raise ValueError("angle_increment must be positive")
        if not self.angle_max > self.angle_min:
            raise ValueError("angle_max must exceed angle_min")
        if not 0 <= self.range_min < self.range_max:
            raise ValueError("need 0 <= range_min < range_max")

    @property
    def count(self):
        """Beams per scan: angle_min + i * angle_increment for i < count, as LaserScan reads."""
        return int(math.floor((self.angle_max - self.angle_min) / self.angle_increment + 1e-9)) + 1

    @property
    def angles(self):
        """Beam angles in the laser frame."""
        return self.angle_min + self.angle_increment * np.arange(self.count)

    @property
    def scan_time(self):
        return 1.0 / self.rate

    def origin(self, pose):
        """Laser frame origin and heading in the map for base_footprint pose (x, y, yaw)."""
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        return x + c * self.x - s * self.y, y + s * self.x + c * self.y, yaw + self.yaw

    @property
    def reach(self):
        """Farthest wall a reading can come from: range_max plus a 10 sigma noise margin."""
        return self.range_max + 10 * self.noise_sigma

    def true_ranges(self, segments, pose):
        """Noise-free distance along every beam to the nearest wall (inf where none within
        `reach`: walls beyond it read as no return anyway, so they are not ray-cast)."""
        ox, oy, heading = self.origin(pose)
        a = self.angles + heading
        t, _, _ = cast_rays((ox, oy), np.column_stack([np.cos(a), np.sin(a)]), segments,
                            reach=self.reach)
        return np.where(t <= self.reach, t, np.inf)

    def scan(self, segments, pose, rng=None):
        """One scan (float32 ranges, laser frame) with noise and the no-return convention above.

        pose is base_footprint's (x, y, yaw) in the map; rng a numpy Generator (None: noise-free).
        """
        r = self.true_ranges(segments, pose)
        if rng is not None and self.noise_sigma > 0:
            r = r + rng.normal(0.0, self.noise_sigma, r.shape)
        r = np.where(r > self.range_max, np.inf, r)
        r = np.where(r < self.range_min, -np.inf, r)
        return r.astype(np.float32)
