"""The scans of a turn in place as one scan from where the turn began (or ended).

A laser that sees the front half only shows a bare wall and a place alike where their front
halves are alike; the room behind the robot tells them apart. The search turns the robot in
place and hands the scans of the turn's stops over with the rotation odometry measured for each
(policy/search.py); odometry's turn is off by about 1° a radian, 2-3° over a full turn, which at
5 m puts a beam 0.2 m aside, so each scan's rotation is registered on the scans before it (they
overlap by the laser's field of view less one step) before its beams join the front scan's.
"""
import math
from dataclasses import replace

import cv2
import numpy as np

from .policy.leg import endpoints, turned_back

CELL = 0.02  # m: the raster the registration scores endpoints on
NEAR = 0.05  # m: an endpoint this close to one seen before is seen again
# the rotation searched about odometry's: its error over a full turn (the simulated TurtleBot's:
# 3σ of 1.1° per √rad is 8°, and it under-reads turns by 0.5 %, 2°)
SEARCH = math.radians(10.0)
COARSE, FINE = math.radians(0.5), math.radians(0.05)
MIN_SHARED = 20  # endpoints' worth seen again (_Seen.shared) below which odometry's rotation stays


class _Seen:
    """The endpoints registered so far, as a distance raster about the robot."""

    def __init__(self, reach):
        self.half = int(math.ceil(reach / CELL)) + 1
        self.marks = np.full((2 * self.half, 2 * self.half), 255, np.uint8)

    def _cells(self, points):
        ij = np.floor(points / CELL).astype(int) + self.half
        inside = ((ij >= 0) & (ij < 2 * self.half)).all(axis=1)
        return ij[inside]

    def add(self, points):
        ij = self._cells(points)
        self.marks[ij[:, 1], ij[:, 0]] = 0
        self.distance = cv2.distanceTransform(self.marks, cv2.DIST_L2, 3) * CELL

    def shared(self, points):
        """How many of `points` fall on those seen: each within NEAR counts, the nearer the more
        (a count alone is flat over the rotations that keep every point within NEAR)."""
        ij = self._cells(points)
        d = self.distance[ij[:, 1], ij[:, 0]]
        return float(np.sum(np.maximum(0.0, 1.0 - (d / NEAR) ** 2)))


def _registered(seen, points, rotation):
    """The rotation about odometry's `rotation` at which most of a scan's endpoints `points`
    fall on those seen before (coarse, then fine); odometry's where too few do."""
    best, best_shared = rotation, -1
    for step, reach in ((COARSE, SEARCH), (FINE, COARSE)):
        centre = best
        for r in centre + np.arange(-reach, reach + step / 2, step):
            shared = seen.shared(turned_back(points, r))
            if shared > best_shared:
                best, best_shared = float(r), shared
    return best if best_shared >= MIN_SHARED else rotation


def panorama(front, turned, range_margin=0.0):
    """One Scan (recovery.Scan) in `front`'s laser frame holding its echoes and those of
    `turned`, (rotation, Scan) pairs: each scan taken after the robot turned in place by
    rotation (rad, CCW > 0, by odometry) from where `front` was taken, registered on the scans
    before it, the least turned first. A beam within range_margin of the laser's range is taken
    for no echo (ScanMatcher's rule). Its beams are ordered by bearing, so that neighbours are
    neighbours on the walls (ScanMatcher.told_apart reads their spread in that order). Every
    beam in it is an echo: its range is the front scan's lengthened by what the mount's offset
    from the turn's axis can add and the margin, so that none is taken for a no-echo."""
    mx, my, myaw = (float(v) for v in front.mount)
    reach = front.range_max if np.isfinite(front.range_max) else 30.0
    seen = _Seen(reach + math.hypot(mx, my))

    def echoes(scan):
        return endpoints(replace(scan, range_max=scan.range_max - range_margin))[0]

    points = [echoes(front)]
    seen.add(points[0])
    for rotation, scan in sorted(turned, key=lambda t: abs(t[0])):
        own = echoes(scan)
        points.append(turned_back(own, _registered(seen, own, rotation)))
        seen.add(points[-1])
    p = np.vstack(points) - (mx, my)
    ranges = np.hypot(p[:, 0], p[:, 1])
    bearing = np.arctan2(p[:, 1], p[:, 0]) - myaw
    angles = np.arctan2(np.sin(bearing), np.cos(bearing))
    order = np.argsort(angles)
    return replace(front, ranges=ranges[order], angles=angles[order],
                   range_max=front.range_max + 2 * math.hypot(mx, my) + range_margin)
