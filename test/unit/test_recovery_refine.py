"""The scan check's gates: a marker estimate too vague for the scan to settle, or a scan that
fits best many σ from the marker's pose, is not published (issue 16: in Broun Hall's look-alike
hallways the refinement slid 2-23 m from a far trigger's estimate)."""
import math
import os

import numpy as np
import pytest

from kidnap_recovery.geometry import PoseEstimate, covariance_6x6
from kidnap_recovery.recovery import (MAX_REFINE_MAHALANOBIS, RECOVERED, SCAN_REJECTED,
                                       Recoverer, Scan)
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
MARKER_POSE = (20.0, 1.5, 0.0)  # the south hallway, facing east, by the door recesses at x 21
SIGMA = (0.2, 0.2, math.radians(3))


@pytest.fixture(scope="module")
def recoverer(lib):
    return Recoverer(lib, WORLD.camera, WORLD.camera_mount, WORLD.to_gridmap())


def scan_at(pose):
    laser = WORLD.laser
    return Scan(laser.scan(WORLD.segments, pose, np.random.default_rng(1)), laser.angles,
                laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))


def marker_estimate(sigma=SIGMA):
    x, y, yaw = MARKER_POSE
    return PoseEstimate(x, y, yaw, covariance_6x6(np.diag(sigma) ** 2), 8.0, 0.0, "pnp")


def test_a_scan_taken_where_the_marker_says_keeps_the_pose_within_the_gate(recoverer):
    pose, moved = recoverer._refined(marker_estimate(), scan_at((20.05, 1.45, 0.01)))
    assert moved < 1.5 and math.hypot(pose.x - 20.05, pose.y - 1.45) < 0.1


def test_a_scan_taken_a_metre_on_moves_the_pose_beyond_the_gate(recoverer):
    # 1 m along the hallway is 5 σ of the marker's estimate: the scan alone pulls it there
    pose, moved = recoverer._refined(marker_estimate(), scan_at((21.0, 1.5, 0.0)))
    assert pose.x > 20.6 and moved > MAX_REFINE_MAHALANOBIS


def test_the_pose_is_published_when_the_scan_agrees(recoverer):
    status, _, pose, agreement = recoverer._checked("B", marker_estimate(),
                                                    scan_at((20.05, 1.45, 0.01)))
    assert status == RECOVERED and agreement > 0.9


def test_the_pose_is_not_published_when_the_scan_fits_far_from_the_marker(recoverer):
    status, reason, _, _ = recoverer._checked("B", marker_estimate(), scan_at((21.0, 1.5, 0.0)))
    assert status == SCAN_REJECTED and "from the marker's pose" in reason


def test_a_marker_estimate_vaguer_than_the_laser_reaches_is_not_refined(recoverer):
    laser_reach = WORLD.laser.range_max
    vague = marker_estimate((laser_reach + 1.0, 0.5, 0.3))
    status, reason, pose, _ = recoverer._checked("B", vague, scan_at(MARKER_POSE))
    assert status == SCAN_REJECTED and "farther than the laser reaches" in reason
    assert (pose.x, pose.y) == MARKER_POSE[:2]  # not moved by the scan
    just = marker_estimate((laser_reach - 1.0, 0.5, 0.3))
    assert recoverer._checked("B", just, scan_at(MARKER_POSE))[0] == RECOVERED
