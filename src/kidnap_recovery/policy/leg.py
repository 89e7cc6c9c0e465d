"""Where to drive when a full turn showed no usable view: the most open heading, by the laser alone.

The robot is lost, so there is no map to plan on. It turns in place, so the scans of a full
turn's stops are all taken from one spot: Surroundings pools their endpoints in the frame of
the search's start (headings by odometry). A heading is open as far as a disc of the robot's
radius plus MARGIN can travel along it before it reaches an endpoint; where nothing echoes it is
open only to the laser's range (no further is known), and a heading no scan looked along is not
open at all. The leg goes along the most open heading, up to the leg length; of those equally
open, the one passing farthest from the walls beside it. A heading back where the last leg came
from (within BACK_SECTOR) is taken only when no other is open for a full leg: in a dead end.
The recovery node checks the laser ahead while it drives (clear_ahead), the evaluation the
simulated world's walls.
"""
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..footprint import ROBOT_RADIUS
from ..pose2d import wrap

MARGIN = 0.10  # m kept between the robot's edge and any laser endpoint (the URG's ±30 mm, a cell)
BAND = ROBOT_RADIUS + MARGIN  # m: what the robot's centre keeps from any endpoint
BACK_SECTOR = math.radians(60.0)  # headings this close to the way the last leg came from
HEADING_STEP = math.radians(5.0)  # candidate headings
TIE = 0.05  # m: headings this close in clearance are equally open; the smaller turn wins


@dataclass(frozen=True)
class Leg:
    heading: float  # rad, in the search's start frame (CCW > 0)
    distance: float  # m to drive along it
    clear: float  # m the robot could drive along it before reaching what the laser shows


def endpoints(scan):
    """A Scan's valid beam endpoints in the base frame (N×2), and the base-frame angles its beams
    span (min, max). Beams outside [range_min, range_max] are no echo; those within the robot's
    radius met the robot itself."""
    r = np.asarray(scan.ranges, dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max) & (r > ROBOT_RADIUS)
    mx, my, myaw = scan.mount
    a = np.asarray(scan.angles, dtype=float) + myaw
    points = np.column_stack([mx + r[ok] * np.cos(a[ok]), my + r[ok] * np.sin(a[ok])])
    return points, (float(a.min()), float(a.max()))


def turned_back(points, rotation):
    """Base-frame points (N×2) in the frame the base had before it turned by `rotation` (rad)."""
    c, s = math.cos(rotation), math.sin(rotation)
    return points @ np.array([[c, s], [-s, c]])


def clear_along(points, heading, reach):
    """m the robot's centre can travel along `heading` (rad, the points' frame) before it comes
    within BAND of a point; at most `reach`."""
    u = np.array([math.cos(heading), math.sin(heading)])
    along = points @ u
    across = np.abs(points @ np.array([-u[1], u[0]]))
    ahead = (along > 0) & (across < BAND)
    if not ahead.any():
        return reach
    return float(min(reach, np.min(along[ahead] - np.sqrt(BAND ** 2 - across[ahead] ** 2))))


def clear_ahead(scan):
    """m the robot can drive straight ahead before it comes within BAND of what this scan shows
    (the laser's range less BAND when nothing echoes ahead)."""
    points, _ = endpoints(scan)
    return clear_along(points, 0.0, scan.range_max - BAND)


class Surroundings:
    """The scans of one spot, each with the robot's heading when it was taken."""

    def __init__(self):
        self._points, self._views, self._reach, self._scans = [], [], None, []

    def add(self, scan, yaw):
        """A Scan (recovery.Scan, or None when there is none) taken at heading `yaw` (rad)."""
        if scan is None:
            return
        self._scans.append((yaw, scan))
        points, (lo, hi) = endpoints(scan)
        self._points.append(turned_back(points, yaw))
        self._views.append((yaw + lo, hi - lo))
        reach = scan.range_max - BAND
        self._reach = reach if self._reach is None else min(self._reach, reach)

    def about(self, yaw):
        """The scans as (rotation from heading `yaw`, Scan) pairs (Recoverer.recover's around)."""
        return tuple((wrap(y - yaw), scan) for y, scan in self._scans)

    def seen(self, heading):
        """Whether some scan looked along `heading`."""
        return any(wrap(heading - start) % (2 * math.pi) <= width for start, width in self._views)

    def leg(self, yaw, leg_length, min_leg, came_from=None):
        """The Leg to drive from here (the robot now at heading `yaw`), or None when no heading
        a scan looked along is open for min_leg m. came_from: the heading back along the last
        leg, taken only when no other heading is open for a full leg (a dead end)."""
        if not self._views:
            return None
        points = np.vstack(self._points)
        open_ = []  # (clear, room to the side along the leg, heading, whether it leads back)
        for heading in np.arange(-math.pi, math.pi, HEADING_STEP):
            if not self.seen(heading):
                continue
            clear = clear_along(points, heading, self._reach)
            if clear >= min_leg:
                behind = came_from is not None and abs(wrap(heading - came_from)) < BACK_SECTOR
                open_.append((clear, side_room(points, heading, min(clear, leg_length)),
                              float(heading), behind))
        choices = [c for c in open_ if not c[3] and c[0] >= leg_length] or open_
        if not choices:
            return None
        # the most open; of those equally open, the one with the most room to its sides (along
        # a corridor's axis, not across a corner), then the smallest turn
        for rank in (0, 1):
            most = max(c[rank] for c in choices)
            choices = [c for c in choices if c[rank] >= most - TIE]
        clear, _, heading, _ = min(choices, key=lambda c: abs(wrap(c[2] - yaw)))
        return Leg(heading, min(leg_length, clear), clear)


def side_room(points, heading, distance):
    """m from the path of `distance` m along `heading` to the nearest endpoint beside it (inf
    when none): how far the robot keeps from the walls it passes."""
    u = np.array([math.cos(heading), math.sin(heading)])
    along = points @ u
    beside = (along > 0) & (along < distance)
    if not beside.any():
        return math.inf
    return float(np.min(np.abs(points[beside] @ np.array([-u[1], u[0]]))))
