import math

import numpy as np
import pytest

from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.sim.robot import OdometryNoise, Robot, random_free_pose
from kidnap_recovery.sim.world import World

EXACT = OdometryNoise(0, 0, 0, 0, 1.0, 1.0)


def test_true_pose_follows_the_command_exactly():
    r = Robot((1.0, 2.0, 0.0), noise=EXACT)
    for _ in range(100):
        r.step(0.5, 0.0, 0.02)  # 1 m ahead
    assert r.pose == pytest.approx((2.0, 2.0, 0.0))
    for _ in range(100):
        r.step(0.4 * math.pi / 2, math.pi / 2, 0.01)  # a quarter circle of radius 0.4 m, left
    assert r.pose == pytest.approx((2.4, 2.4, math.pi / 2))
    assert r.odom == pytest.approx((1.4, 0.4, math.pi / 2))  # odometry starts at its own origin


def test_commands_are_clamped_to_the_base_limits():
    r = Robot(noise=EXACT, max_v=0.7, max_w=1.0)
    r.step(5.0, -9.0, 1.0)
    assert (r.v, r.w) == (0.7, -1.0)


def _odometry_error(dt, trials=150, seconds=10.0, seed=1):
    rng = np.random.default_rng(seed)
    errors = []
    for _ in range(trials):
        r = Robot(noise=OdometryNoise(trans_scale=1.0, rot_scale=1.0), rng=rng)
        for _ in range(int(seconds / dt)):
            r.step(0.5, 0.0, dt)
        errors.append(r.odom[0] - r.pose[0])
    return np.std(errors)


def test_odometry_drifts_as_configured_whatever_the_step():
    # 5 m straight with 4e-4 m²/m: σ = sqrt(4e-4 * 5) ≈ 4.5 cm, for 10 or 100 steps per second
    coarse, fine = _odometry_error(0.1), _odometry_error(0.01, trials=60)
    assert 0.033 < coarse < 0.058
    assert 0.030 < fine < 0.062


def test_systematic_scale_error_accumulates():
    r = Robot(noise=OdometryNoise(0, 0, 0, 0, trans_scale=1.01, rot_scale=1.0))
    for _ in range(100):
        r.step(0.5, 0.0, 0.1)
    assert r.odom[0] == pytest.approx(5.05)
    assert r.pose[0] == pytest.approx(5.0)


def test_kidnap_teleports_without_telling_odometry():
    r = Robot(noise=EXACT)
    r.step(0.5, 0.0, 1.0)
    odom = r.odom
    r.kidnap((20.0, 10.0, 4.0))
    assert r.pose == pytest.approx((20.0, 10.0, 4.0 - 2 * math.pi))
    assert r.odom == odom
    r.step(0.5, 0.0, 1.0)
    assert r.odom == pytest.approx((1.0, 0.0, 0.0))


def test_random_free_pose_is_free_and_clear_of_walls():
    world = World.load("config/broun_hall/world.yaml")
    grid = world.to_gridmap()
    dist = grid.distance_to_obstacle()
    rng = np.random.default_rng(5)
    for _ in range(20):
        x, y, yaw = random_free_pose(grid, rng, clearance=0.35)
        row, col = grid.world_to_cell(x, y)
        assert grid.data[row, col] == 0
        assert dist[row, col] >= 0.3
        assert -math.pi <= yaw <= math.pi


def test_random_free_pose_refuses_a_map_without_room():
    grid = GridMap(np.full((10, 10), 100, dtype=np.int8), 0.05)
    with pytest.raises(ValueError):
        random_free_pose(grid, np.random.default_rng(0))
