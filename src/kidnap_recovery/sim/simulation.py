"""The simulated robot in its world: drive it, read its laser and camera, kidnap it.

No ROS here; ros/simulator.py publishes what this produces. A bumper keeps the robot out of the
walls: a step that would bring the base's footprint into a wall only turns the robot.
"""
from dataclasses import replace

import numpy as np

from ..footprint import ROBOT_RADIUS
from .geometry import point_segment_distance
from .renderer import Renderer
from .robot import Robot, random_free_pose


class Simulation:
    def __init__(self, world, seed=None, camera=None, effects=True, gridmap=None):
        """gridmap: the map random kidnaps land in (free there and clear of the world's walls);
        default the world's own (World.to_gridmap), else e.g. the SLAM map it was made from."""
        self.world = world
        self.robot = Robot(world.start, noise=world.odometry, max_v=world.max_v,
                           max_w=world.max_w)
        self.laser = world.laser
        effects_cfg = world.effects if effects else _no_effects(world.effects)
        self.renderer = Renderer(world, camera=camera, effects=effects_cfg)
        self.seed = None if seed is None else [int(v) for v in np.atleast_1d(seed)]
        self.kidnaps = 0
        self.reseed(seed)
        self.bumped = False
        self._map = gridmap
        self._gridmap = None

    def reseed(self, seed):
        """The robot's (motion, laser) and the camera's noise drawn from `seed` on; the camera
        renders in its own thread in the node, so it gets its own stream."""
        motion_seed, camera_seed = np.random.SeedSequence(seed).spawn(2)
        self.rng = self.robot.rng = np.random.default_rng(motion_seed)
        self.renderer.webcam.restart(np.random.default_rng(camera_seed))

    @property
    def camera(self):
        return self.renderer.camera

    @property
    def gridmap(self):
        """Where random kidnaps land: the world's own map, or the given map where the world
        has floor too."""
        if self._gridmap is None:
            own = self.world.to_gridmap()
            self._gridmap = own if self._map is None else self._map.restricted_to(own)
        return self._gridmap

    def clearance(self, x, y):
        """Distance from (x, y) to the nearest wall."""
        return float(np.min(point_segment_distance(x, y, self.world.segments.T)))

    def step(self, v, w, dt):
        """Advance the robot dt seconds under the command (v, w); True if the bumper hit."""
        before_pose, before_odom = self.robot.pose, self.robot.odom
        self.robot.step(v, w, dt)
        after = self.clearance(*self.robot.pose[:2])
        # against a wall, only moves that get away from it are allowed
        self.bumped = after < ROBOT_RADIUS and after < self.clearance(*before_pose[:2])
        if self.bumped:
            # undo the move and replay only the turn: the wheels spin on the spot
            self.robot.pose, self.robot.odom = before_pose, before_odom
            self.robot.step(0.0, w, dt)
        return self.bumped

    def scan(self):
        return self.laser.scan(self.world.segments, self.robot.pose, self.rng)

    def scan_at(self, pose, rng):
        """The scan a robot kidnapped to `pose` takes first, drawn from `rng`; the kidnap's
        own noise from here on (next_kidnap)."""
        self.next_kidnap()
        return self.laser.scan(self.world.segments, pose, rng)

    def next_kidnap(self):
        """The number k of the kidnap starting now (0, 1, ...): with a seed, the robot's and
        the camera's noise are drawn from kidnap k's own streams from here on, however long the
        recoveries before it took, so that a change to the recovery changes only the trials it
        changes (docs/evaluation.md)."""
        k = self.kidnaps
        if self.seed is not None:
            self.reseed(self.seed + [k])
        self.kidnaps += 1
        return k

    def image(self, pose=None, dt=0.1, yaw_rate=None):
        """A camera frame at the robot's pose (or `pose`), with the robot's turn rate's blur."""
        pose = self.robot.pose if pose is None else pose
        rate = self.robot.w if yaw_rate is None else yaw_rate
        return self.renderer.render(pose, dt=dt, yaw_rate=rate)

    def kidnap(self, pose=None):
        """Teleport to `pose`, or to a random free pose; returns the pose. Odometry is not told."""
        if pose is None:
            pose = random_free_pose(self.gridmap, self.rng, clearance=ROBOT_RADIUS + 0.1)
        elif self.clearance(pose[0], pose[1]) < ROBOT_RADIUS:
            raise ValueError(f"({pose[0]:.2f}, {pose[1]:.2f}) is inside or against a wall")
        self.robot.kidnap(pose)
        return self.robot.pose


def _no_effects(effects):
    return replace(effects, exposure_sigma=0.0, blur_sigma=0.0, exposure_time=0.0,
                   vignetting=0.0, noise_sigma=0.0, jpeg_quality=0)
