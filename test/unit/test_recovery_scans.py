"""scans_alike: what lets the recovery node skip taking camera frames while nothing moves."""
import math
import os

import numpy as np

from kidnap_recovery.recovery import scans_alike
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))


def scan_at(pose, seed):
    return WORLD.laser.scan(WORLD.segments, pose, np.random.default_rng(seed))


def test_two_noisy_scans_from_one_pose_are_alike():
    pose = (5.0, 1.5, math.pi)
    assert scans_alike(scan_at(pose, 1), scan_at(pose, 2))


def test_a_passer_by_is_no_change():
    a = scan_at((5.0, 1.5, math.pi), 1)
    b = a.copy()
    b[100:130] = 0.6  # someone walking past, 30 of the beams
    assert scans_alike(a, b)


def test_a_robot_carried_a_metre_or_turned_is_a_change():
    a = scan_at((5.0, 1.5, math.pi), 1)
    assert not scans_alike(a, scan_at((6.0, 1.5, math.pi), 2))
    assert not scans_alike(a, scan_at((5.0, 1.5, math.pi - math.radians(20)), 2))


def test_beams_going_out_of_range_count_as_moved():
    a = np.full(100, 3.0)
    b = a.copy()
    b[:20] = np.inf
    assert not scans_alike(a, b)
    assert scans_alike(b, b.copy())


def test_scans_of_different_lasers_are_not_alike():
    assert not scans_alike(np.ones(10), np.ones(11))
    assert not scans_alike([], [])
