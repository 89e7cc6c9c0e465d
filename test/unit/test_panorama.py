"""panorama: the scans of a turn in place as one scan from where the turn began, each scan's
rotation by odometry registered on the scans before it."""
import math
import os

import numpy as np
import pytest

from kidnap_recovery.panorama import panorama
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.recovery import Scan, ScanMatcher
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
MATCHER = ScanMatcher(WORLD.to_gridmap())
POSE = (5.0, 1.5, math.pi)  # in Broun Hall's hallway


def scan_at(pose, mount=(0.0, 0.0, 0.0), seed=1):
    laser = WORLD.laser
    mx, my, myaw = mount
    c, s = math.cos(pose[2]), math.sin(pose[2])
    at = (pose[0] + c * mx - s * my, pose[1] + s * mx + c * my, pose[2] + myaw)
    return Scan(laser.scan(WORLD.segments, at, np.random.default_rng(seed)), laser.angles,
                laser.range_min, laser.range_max, mount)


def turn(pose, odometry_error, mount=(0.0, 0.0, 0.0)):
    """A full turn's scans at 40° steps, each with the rotation odometry measured."""
    return [(wrap(t * (1 + odometry_error)),
             scan_at((pose[0], pose[1], pose[2] + t), mount, seed=k))
            for k, t in enumerate(np.radians(40.0) * np.arange(1, 9), start=2)]


@pytest.mark.parametrize("mount", [(0.0, 0.0, 0.0), (0.1, 0.0, 0.0)])
def test_a_turn_with_odometry_2_percent_off_fits_the_map_all_round(mount):
    front = scan_at(POSE, mount)
    turned = turn(POSE, 0.02, mount)
    wide = panorama(front, turned, ScanMatcher.MAX_RANGE_TOLERANCE)
    assert MATCHER.agreement(POSE, wide) > 0.97
    # as odometry has it (registration undone: each scan taken alone at its odometry heading)
    odometry_only = [MATCHER.agreement((POSE[0], POSE[1], POSE[2] + r), scan)
                     for r, scan in turned]
    assert min(odometry_only) < 0.9
    # its beams go all round (but along the hallway behind, out of range), ordered by bearing,
    # and every one is an echo
    assert wide.angles.max() - wide.angles.min() > math.radians(320)
    assert np.all(np.diff(wide.angles) >= 0)
    assert np.all(np.isfinite(wide.ranges))
    assert wide.ranges.max() < wide.range_max - ScanMatcher.MAX_RANGE_TOLERANCE
    assert wide.mount == front.mount and len(wide.ranges) > 5 * len(front.ranges[
        np.isfinite(front.ranges) & (front.ranges < front.range_max)])


def test_a_scan_sharing_nothing_with_the_others_keeps_odometry_rotation():
    front = scan_at(POSE)
    empty = Scan(np.full(5, np.inf), np.linspace(-1.0, 1.0, 5), 0.1, 5.6)
    lone = Scan(np.array([1.0]), np.array([0.0]), 0.1, 5.6)  # one echo 1 m ahead
    wide = panorama(front, [(math.pi / 2, empty), (math.pi / 2, lone)])
    # the lone echo, turned a quarter turn by odometry alone: 1 m to the left
    k = int(np.argmin(np.abs(wide.angles - math.pi / 2)))
    assert wide.angles[k] == pytest.approx(math.pi / 2) and wide.ranges[k] == pytest.approx(1.0)
