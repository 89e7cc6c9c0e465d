"""The scan refinement's gate: a scan that fits best many σ from the marker's pose is not
published (issue 16: in the symmetric hallways it slid 2-23 m to a look-alike stretch)."""
import math
import os

import numpy as np
import pytest

from kidnap_recovery.geometry import PoseEstimate, covariance_6x6
from kidnap_recovery.recovery import MAX_REFINE_MAHALANOBIS, Recoverer, Scan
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


def marker_estimate():
    x, y, yaw = MARKER_POSE
    return PoseEstimate(x, y, yaw, covariance_6x6(np.diag(SIGMA) ** 2), 8.0, 0.0, "pnp")


def test_a_scan_taken_where_the_marker_says_keeps_the_pose_within_the_gate(recoverer):
    pose, moved = recoverer._refined(marker_estimate(), scan_at((20.05, 1.45, 0.01)))
    assert moved < 1.5 and math.hypot(pose.x - 20.05, pose.y - 1.45) < 0.1


def test_a_scan_taken_a_metre_on_moves_the_pose_beyond_the_gate(recoverer):
    # 1 m along the hallway is 5 σ of the marker's estimate: the scan alone pulls it there
    pose, moved = recoverer._refined(marker_estimate(), scan_at((21.0, 1.5, 0.0)))
    assert pose.x > 20.6 and moved > MAX_REFINE_MAHALANOBIS
