import math

import numpy as np
import pytest

from kidnap_recovery.sim.laser import Laser
from kidnap_recovery.sim.world import World
from sim_helpers import square, write_world

SQUARE = np.array([[-2, -2, 2, -2], [2, -2, 2, 2], [2, 2, -2, 2], [-2, 2, -2, -2]], dtype=float)


def _square_ranges(x, y, angles, half=2.0):
    """Distance from (x, y) inside the square [-half, half]² to its wall along each angle."""
    c, s = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (half - x) / c, np.where(c < 0, (-half - x) / c, np.inf))
        ty = np.where(s > 0, (half - y) / s, np.where(s < 0, (-half - y) / s, np.inf))
    return np.minimum(tx, ty)


def test_default_is_a_urg04lx_front_half():
    laser = Laser()
    assert laser.count == 513
    assert laser.angles[0] == pytest.approx(-math.pi / 2)
    assert laser.angles[-1] == pytest.approx(math.pi / 2)
    assert laser.range_max == 5.6


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (0.7, -1.1, 2.5), (-1.5, 1.2, -2.0)])
def test_noise_free_ranges_match_the_geometry(pose):
    laser = Laser(x=0.12, y=-0.03, yaw=0.2)
    ox, oy, heading = laser.origin(pose)
    expected = _square_ranges(ox, oy, laser.angles + heading)
    assert np.allclose(laser.scan(SQUARE, pose), expected, atol=1e-5)


def test_noisy_ranges_match_within_the_noise():
    laser = Laser(noise_sigma=0.01)
    rng = np.random.default_rng(7)
    pose = (0.3, 0.4, 0.9)
    ox, oy, heading = laser.origin(pose)
    expected = _square_ranges(ox, oy, laser.angles + heading)
    residual = np.concatenate([laser.scan(SQUARE, pose, rng) - expected for _ in range(20)])
    assert abs(residual.mean()) < 0.002
    assert 0.008 < residual.std() < 0.012
    assert np.abs(residual).max() < 0.06


def test_out_of_range_beams_read_inf_and_too_close_minus_inf():
    laser = Laser(noise_sigma=0.0)
    far = np.array([[10, -10, 10, 10]], dtype=float)  # a wall 10 m ahead, beyond 5.6 m
    r = laser.scan(far, (0, 0, 0))
    assert np.all(np.isposinf(r))
    near = np.array([[0.01, -1, 0.01, 1]], dtype=float)  # 1 cm ahead, inside range_min
    r = laser.scan(near, (0, 0, 0))
    assert np.isneginf(r[laser.count // 2])
    # and beams that miss everything (open side) are +inf too, never NaN
    assert not np.any(np.isnan(r))


def test_world_laser_sees_the_broun_hall_hallway_walls():
    world = World.load("config/broun_hall/world.yaml")
    laser = world.laser
    # middle of the south hallway (y 0-3), facing east: the beams at ±90° hit the side walls
    r = laser.scan(world.segments, (10.0, 1.5, 0.0))
    assert r[0] == pytest.approx(1.5, abs=1e-3)   # right: the outer wall y = 0
    assert r[-1] == pytest.approx(1.5, abs=1e-3)  # left: the office block at y = 3
    assert np.isposinf(r[laser.count // 2])       # ahead: 20 m of hallway


def test_world_file_laser_parameters_are_validated(tmp_path):
    from kidnap_recovery.errors import InputError
    path = write_world(tmp_path, [square(2.0)], laser={"range_min": 6.0, "range_max": 5.6})
    with pytest.raises(InputError, match="laser"):
        World.load(path)
