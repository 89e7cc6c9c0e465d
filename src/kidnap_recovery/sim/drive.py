"""Driving the simulated robot along a route, localized, for a recording (`kidnap_recovery record`).

A route file (ROUTE.yaml) lists waypoints in the map frame and the speed to drive between them:

    speed: 0.3                      # m/s, forward (the world's max_v at most)
    waypoints:
      - {x: 6.5, y: 1.5}            # metres, map frame
      - {x: 9.0, y: 1.5, yaw: 3.14, pause: 2.0}   # then turn to yaw (rad) and stand pause s

`drive()` steps the core simulator (sim/simulation.py) at a fixed tick and runs the built-in
localizer (localizer.py) on its scans, as the live simulator and localizer nodes do together,
and yields what those nodes would publish, in time order. No ROS here: ros/bag.py writes the
samples to a bag.
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from .. import yamlfile
from ..errors import InputError
from ..footprint import ROBOT_RADIUS
from ..gridmap import FREE
from ..localizer import Localizer
from ..pose2d import compose, inverse, wrap
from ..yamlfile import is_number, shown
from .geometry import point_segment_distance
from .simulation import Simulation
from .world import WorldError

TICK = 0.02  # s: odometry, TF and ground truth at 50 Hz, as the simulator node
ARRIVED = 0.10  # m: a waypoint is reached within this distance
ALIGNED = math.radians(2.0)  # a waypoint's yaw is reached within this angle
TURN_IN_PLACE = math.radians(30.0)  # heading error above which the robot turns before driving
TURN_GAIN = 2.0  # 1/s: turn rate per radian of heading error
MIN_TURN_RATE = 0.15  # rad/s: turns never crawl below this
STALLED = 30.0  # s without coming PROGRESS closer to the waypoint: it cannot be reached
PROGRESS = 0.05  # m
START_COVARIANCE = np.diag([0.05 ** 2, 0.05 ** 2, math.radians(2.0) ** 2])  # "localized"


class RouteError(WorldError):
    """Invalid route file; str() names the file and the key path, as for a world file."""


@dataclass
class Waypoint:
    x: float
    y: float
    yaw: Optional[float] = None  # turn to this heading on arrival
    pause: float = 0.0  # s standing still on arrival (after the turn)


@dataclass
class Route:
    waypoints: List[Waypoint]
    speed: float
    source: str = "<route>"

    @classmethod
    def load(cls, path):
        data = yamlfile.read(path, lambda message: RouteError(path, "", message))
        return _Parser(path).route(data)


class _Parser(yamlfile.Checker):
    error = RouteError

    def number(self, value, key, positive=False, minimum=None):
        if not is_number(value):
            self.fail(key, f"expected a number, got {shown(value)}")
        if positive and not value > 0:
            self.fail(key, f"expected a positive number, got {shown(value)}")
        if minimum is not None and value < minimum:
            self.fail(key, f"expected at least {minimum}, got {shown(value)}")
        return float(value)

    def route(self, data):
        self.mapping(data, "", required=("speed", "waypoints"))
        speed = self.number(data["speed"], "speed", positive=True)
        points = data["waypoints"]
        if not isinstance(points, list) or not points:
            self.fail("waypoints", f"expected a non-empty list of {{x, y[, yaw, pause]}}, "
                                   f"got {shown(points)}")
        waypoints = []
        for i, p in enumerate(points):
            key = f"waypoints[{i}]"
            self.mapping(p, key, required=("x", "y"), optional=("yaw", "pause"))
            yaw = p.get("yaw")
            waypoints.append(Waypoint(
                self.number(p["x"], f"{key}.x"), self.number(p["y"], f"{key}.y"),
                None if yaw is None else self.number(yaw, f"{key}.yaw"),
                self.number(p.get("pause", 0.0), f"{key}.pause", minimum=0.0)))
        return Route(waypoints, speed, self.source)


def check_route(route, world, clearance):
    """RouteError unless every waypoint is on the world's floor and clear of its walls (the
    bumper would stop the robot short of it forever)."""
    floor = world.to_gridmap()
    xmin, ymin, xmax, ymax = world.bounds
    for i, w in enumerate(route.waypoints):
        inside = xmin <= w.x <= xmax and ymin <= w.y <= ymax  # a cell index of 1e40 overflows
        if not inside or floor.value_at(w.x, w.y) != FREE:
            raise RouteError(route.source, f"waypoints[{i}]",
                             f"({w.x:g}, {w.y:g}) is not on the floor of {world.source} "
                             "(inside a wall or outside the building)")
        d = float(np.min(point_segment_distance(w.x, w.y, world.segments.T)))
        if d < clearance:
            raise RouteError(route.source, f"waypoints[{i}]",
                             f"({w.x:g}, {w.y:g}) is {d:.2f} m from a wall of {world.source} "
                             f"(the robot needs {clearance:.2f} m)")


class RouteFollower:
    """(v, w) commands that take a differential-drive robot through the waypoints in turn: turn
    towards the next one, drive to it steering, then turn to its yaw and pause if it has them."""

    def __init__(self, route, max_v, max_w):
        self.route = route
        self.speed = min(route.speed, max_v)
        self.max_w = max_w
        self.index = 0
        self.phase = "go"  # go -> align -> pause -> next waypoint
        self.paused = 0.0
        self.closest, self.stalled = math.inf, 0.0  # towards the current waypoint

    @property
    def done(self):
        return self.index >= len(self.route.waypoints)

    def _turn(self, error):
        rate = max(MIN_TURN_RATE, min(self.max_w, TURN_GAIN * abs(error)))
        return math.copysign(rate, error)

    def command(self, pose, dt):
        """The command for the next dt seconds from the true pose (the simulator's driver sees
        the truth: the route is followed exactly, whatever the localizer thinks)."""
        while not self.done:
            w = self.route.waypoints[self.index]
            if self.phase == "go":
                dx, dy = w.x - pose[0], w.y - pose[1]
                dist = math.hypot(dx, dy)
                if dist > ARRIVED:
                    self._check_progress(dist, dt, pose)
                    err = wrap(math.atan2(dy, dx) - pose[2])
                    if abs(err) > TURN_IN_PLACE:
                        return 0.0, self._turn(err)
                    return self.speed, TURN_GAIN * err
                self.phase = "align"
            if self.phase == "align":
                if w.yaw is not None:
                    err = wrap(w.yaw - pose[2])
                    if abs(err) > ALIGNED:
                        return 0.0, self._turn(err)
                self.phase, self.paused = "pause", 0.0
            if self.phase == "pause" and self.paused < w.pause:
                self.paused += dt
                return 0.0, 0.0
            self.index, self.phase = self.index + 1, "go"
            self.closest, self.stalled = math.inf, 0.0
        return 0.0, 0.0

    def _check_progress(self, dist, dt, pose):
        """RouteError when the robot has not come closer for STALLED s (a wall in the way: the
        follower drives straight, it does not plan)."""
        if dist < self.closest - PROGRESS:
            self.closest, self.stalled = dist, 0.0
            return
        self.stalled += dt
        if self.stalled > STALLED:
            w = self.route.waypoints[self.index]
            raise RouteError(self.route.source, f"waypoints[{self.index}]",
                             f"({w.x:g}, {w.y:g}) not reached: stuck at ({pose[0]:.2f}, "
                             f"{pose[1]:.2f}) for {STALLED:g} s (a wall in the straight line "
                             "from the waypoint before? add a waypoint around it)")


@dataclass
class Sample:
    """One thing the nodes would publish at time t (s since the start of the drive).

    kind "tick": odom (base in odom) and truth (base in map) every TICK;
    "scan": ranges (float32, the world's laser);
    "estimate": the localizer's pose and 3x3 covariance and map_to_odom, when it publishes
                (amcl's rule: on resampling and on the first update);
    "map_to_odom": the latest map -> odom at every scan, as the localizer's TF;
    "image": the camera frame (BGR)."""

    kind: str
    t: float
    odom: Optional[Tuple[float, float, float]] = None
    truth: Optional[Tuple[float, float, float]] = None
    ranges: Optional[np.ndarray] = None
    pose: Optional[Tuple[float, float, float]] = None
    covariance: Optional[np.ndarray] = None
    map_to_odom: Optional[Tuple[float, float, float]] = None
    image: Optional[np.ndarray] = None


def drive(world, route, *, camera_hz, seed, gridmap=None, localizer_config=None, camera=None,
          effects=True):
    """Samples (in time order) of the robot driving `route` in `world` from its first waypoint.

    The robot starts on the first waypoint facing the second (or the first's yaw), localized
    there (START_COVARIANCE); gridmap is the map the localizer uses (default the world's own).
    camera_hz: frames per second; deterministic for a seed. RouteError when a waypoint is off
    the floor or the robot gets stuck on the way to one."""
    if not (is_number(camera_hz) and camera_hz > 0):
        raise InputError(f"camera rate: expected a positive number of frames per second, got "
                         f"{camera_hz}")
    check_route(route, world, ROBOT_RADIUS)
    first = route.waypoints[0]
    if first.yaw is not None or len(route.waypoints) == 1:
        yaw0 = first.yaw or 0.0
    else:
        nxt = route.waypoints[1]
        yaw0 = math.atan2(nxt.y - first.y, nxt.x - first.x)
    sim = Simulation(world, seed=seed, camera=camera, effects=effects)
    sim.robot.kidnap((first.x, first.y, yaw0))
    gridmap = gridmap if gridmap is not None else world.to_gridmap()
    loc = Localizer(gridmap, localizer_config, rng=np.random.default_rng((seed, 1)),
                    pose=sim.robot.pose, cov=START_COVARIANCE)
    laser = world.laser
    laser_pose = (laser.x, laser.y, laser.yaw)
    follower = RouteFollower(route, world.max_v, world.max_w)
    scan_every = max(1, round(1.0 / (laser.rate * TICK)))
    frame_period = 1.0 / camera_hz
    next_frame, last_frame = 0.0, -frame_period
    map_to_odom = None
    step = 0
    while True:
        t = step * TICK
        robot = sim.robot
        yield Sample("tick", t, odom=robot.odom, truth=robot.pose)
        if step % scan_every == 0:
            ranges = sim.scan()
            yield Sample("scan", t, ranges=ranges)
            updated = loc.update(robot.odom, ranges, laser.angles, laser_pose, laser.range_min,
                                 laser.range_max)
            if updated and (loc.resampled or loc.resample_count == 1):
                est = loc.estimate()
                map_to_odom = compose(tuple(est.pose), inverse(tuple(loc.odom)))
                yield Sample("estimate", t, pose=tuple(float(v) for v in est.pose),
                             covariance=est.covariance[np.ix_([0, 1, 5], [0, 1, 5])],
                             map_to_odom=map_to_odom)
            if map_to_odom is not None:
                yield Sample("map_to_odom", t, map_to_odom=map_to_odom)
        if t + 1e-9 >= next_frame:
            yield Sample("image", t, image=sim.image(dt=t - last_frame, yaw_rate=robot.w))
            last_frame = t
            next_frame += frame_period
        if follower.done:
            return
        sim.step(*follower.command(robot.pose, TICK), TICK)
        step += 1
