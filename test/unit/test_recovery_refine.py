"""The scan check's gates: a marker estimate too vague for the scan to settle, or a scan that
fits best at another distance from the marker, is not published, and one that fits best many σ
from the marker's pose does not move it there (issue 16: in Broun Hall's look-alike hallways the refinement slid 2-23 m from a far
trigger's estimate)."""
import math
import os

import numpy as np
import pytest

from kidnap_recovery.geometry import PoseEstimate, covariance_6x6
from kidnap_recovery.recovery import Recoverer, Scan, ScanMatcher
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
MARKER_POSE = (20.0, 1.5, 0.0)  # the south hallway, facing B at its east end
SIGMA = (0.2, 0.2, math.radians(3))


@pytest.fixture(scope="module")
def recoverer(lib):
    return Recoverer(lib, WORLD.camera, WORLD.camera_mount, WORLD.to_gridmap())


@pytest.fixture(scope="module")
def place_b(lib):
    return lib.places["B"]


def scan_at(pose):
    laser = WORLD.laser
    return Scan(laser.scan(WORLD.segments, pose, np.random.default_rng(1)), laser.angles,
                laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))


def marker_estimate(place, sigma=SIGMA):
    """What PnP would say at MARKER_POSE looking at the place's trigger, with `sigma`."""
    x, y, yaw = MARKER_POSE
    cam_x = x + WORLD.camera_mount.translation[0]
    distance = math.hypot(place.marker.x - cam_x, place.marker.y - y)
    return PoseEstimate(x, y, yaw, covariance_6x6(np.diag(sigma) ** 2), distance, 0.0, "pnp")


def test_a_scan_taken_where_the_marker_says_keeps_the_pose(recoverer, place_b):
    pose, agreement, fit, rejected = recoverer.scan_check(place_b, marker_estimate(place_b),
                                                          scan_at((20.05, 1.45, 0.01)))
    assert rejected is None and agreement > 0.9 and fit.alias is None
    assert math.hypot(pose.x - 20.05, pose.y - 1.45) < 0.1


def test_a_scan_fit_many_sigma_from_the_marker_does_not_move_it_there(recoverer, place_b):
    # 1 m along the hallway is 5 σ of the marker's estimate: the scan alone would pull it there
    pose, _, _, _ = recoverer.scan_check(place_b, marker_estimate(place_b),
                                         scan_at((21.0, 1.5, 0.0)))
    assert pose.x - MARKER_POSE[0] < math.sqrt(ScanMatcher.GATE_CHI2) * SIGMA[0] + 0.01  # gate


def test_a_scan_fit_at_another_distance_from_the_marker_is_not_published(recoverer, place_b):
    # vague along the hallway (σ 1.5 m): 1.5 m on is inside its gate, but 15 % nearer to B
    vague = marker_estimate(place_b, (1.5, 0.2, math.radians(3)))
    _, _, _, rejected = recoverer.scan_check(place_b, vague, scan_at((21.5, 1.5, 0.0)))
    assert rejected is not None and "which measured 9.9 m" in rejected, rejected


def test_a_marker_estimate_vaguer_than_the_laser_reaches_is_not_refined(recoverer, place_b):
    laser_reach = WORLD.laser.range_max
    vague = marker_estimate(place_b, (laser_reach + 0.5, 0.5, 0.3))
    pose, _, _, rejected = recoverer.scan_check(place_b, vague, scan_at(MARKER_POSE))
    assert "farther than the laser reaches" in rejected
    assert (pose.x, pose.y) == MARKER_POSE[:2]  # not moved by the scan
    just = marker_estimate(place_b, (laser_reach - 0.5, 0.5, 0.3))
    _, _, _, rejected = recoverer.scan_check(place_b, just, scan_at(MARKER_POSE))
    assert rejected is None or "farther than the laser reaches" not in rejected


def test_a_recoverer_sharing_a_scan_matcher_refines_as_a_fresh_one(lib, place_b):
    # the evaluation's fresh Recoverer per trial shares the map's tables, not the random stream
    gridmap = WORLD.to_gridmap()
    first = Recoverer(lib, WORLD.camera, WORLD.camera_mount, gridmap)
    scan = scan_at((20.05, 1.45, 0.01))
    once = first.scan_check(place_b, marker_estimate(place_b), scan)[0]
    shared = Recoverer(lib, WORLD.camera, WORLD.camera_mount, gridmap,
                       recognizer=first.recognizer, scan_matcher=first.scan_matcher)
    assert shared.scan_matcher._log_tables is first.scan_matcher._log_tables
    again = shared.scan_check(place_b, marker_estimate(place_b), scan)[0]
    assert (again.x, again.y, again.yaw) == (once.x, once.y, once.yaw)
    twice = first.scan_check(place_b, marker_estimate(place_b), scan)[0]  # its stream moved on
    assert (twice.x, twice.y) != (once.x, once.y)
