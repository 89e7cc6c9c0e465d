"""The culled ray caster (sim/geometry.cast_rays) against every-ray-against-every-segment: the
same hits, bit for bit, so the renderer draws the same image and the laser reads the same ranges
as with the brute-force caster it replaced."""
import math
import os

import numpy as np
import pytest

from kidnap_recovery.sim import geometry, laser as laser_module, renderer as renderer_module
from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World

BROUN_HALL = os.path.join(os.path.dirname(__file__), "..", "..", "config", "broun_hall",
                          "world.yaml")


def brute_force_cast(origin, directions, segments, reach=math.inf):
    """Every ray against every segment (the caster before the culling); `reach` is ignored."""
    d = np.asarray(directions, dtype=float).reshape(-1, 2)
    seg = np.asarray(segments, dtype=float).reshape(-1, 4)
    m = len(d)
    if len(seg) == 0:
        return np.full(m, np.inf), np.full(m, -1), np.zeros(m)
    p = seg[:, :2] - np.asarray(origin, dtype=float)[:2]
    e = seg[:, 2:] - seg[:, :2]
    denom = d[:, 0:1] * e[None, :, 1] - d[:, 1:2] * e[None, :, 0]
    pxe = p[:, 0] * e[:, 1] - p[:, 1] * e[:, 0]
    pxd = p[None, :, 0] * d[:, 1:2] - p[None, :, 1] * d[:, 0:1]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = pxe[None, :] / denom
        s = pxd / denom
    ok = (np.abs(denom) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1)
    t = np.where(ok, t, np.inf)
    idx = np.argmin(t, axis=1)
    rows = np.arange(m)
    best = t[rows, idx]
    hit = np.isfinite(best)
    return best, np.where(hit, idx, -1), np.where(hit, s[rows, idx], 0.0)


def test_same_hits_as_brute_force_on_random_segments():
    rng = np.random.default_rng(3)
    for trial in range(200):
        seg = rng.uniform(-5, 5, (int(rng.integers(1, 60)), 4))
        if trial % 4 == 0:  # through the origin, ending at it, of zero length, shared ends
            seg[0] = [-1, -1, 1, 1]
            seg[-1] = [0, 0, 0, 2]
            seg[len(seg) // 2] = [1, 0, 1, 0]
        m = int(rng.integers(1, 300))
        angles = (np.linspace(-math.pi, math.pi, m) if trial % 2
                  else rng.uniform(-4, 4, m))  # sorted and evenly spaced, or anything
        d = np.column_stack([np.cos(angles), np.sin(angles)]) * rng.uniform(0.5, 2, (m, 1))
        origin = (0.0, 0.0) if trial % 4 == 0 else tuple(rng.uniform(-2, 2, 2))
        for got, want in zip(geometry.cast_rays(origin, d, seg),
                             brute_force_cast(origin, d, seg)):
            assert np.array_equal(got, want), trial


def test_ties_go_to_the_lower_index_and_reach_drops_only_far_walls():
    seg = np.array([[1.0, -1, 1, 1], [1.0, -1, 1, 1], [9.0, -1, 9, 1]])
    t, index, _ = geometry.cast_rays((0, 0), [[1.0, 0.0], [-1.0, 0.0]], seg)
    assert index.tolist() == [0, -1] and t[0] == 1.0
    t, index, _ = geometry.cast_rays((0, 0), [[1.0, 0.0]], seg[2:], reach=5.0)
    assert index.tolist() == [-1] and t[0] == np.inf
    t, index, _ = geometry.cast_rays((0, 0), [[1.0, 0.0]], seg[2:], reach=9.5)
    assert index.tolist() == [0]


@pytest.fixture(scope="module")
def broun_hall():
    return World.load(BROUN_HALL)


POSES = [(3.0, 1.5, math.pi), (15.0, 1.4, 0.2), (28.5, 9.0, math.pi / 2), (23.5, 12.0, 2.0),
         (23.5, 12.0, -2.5), (10.0, 1.5, -1.3)]


def test_broun_hall_renders_pixel_identical_to_brute_force(broun_hall, monkeypatch):
    culled = Renderer(broun_hall)
    images = [culled.render_clean(p) for p in POSES]
    monkeypatch.setattr(renderer_module, "cast_rays", brute_force_cast)
    full = Renderer(broun_hall)
    for pose, image in zip(POSES, images):
        assert np.array_equal(image, full.render_clean(pose)), pose


def test_broun_hall_laser_reads_the_same_ranges_as_brute_force(broun_hall, monkeypatch):
    laser = broun_hall.laser
    culled = [laser.scan(broun_hall.segments, p, np.random.default_rng(1)) for p in POSES]
    monkeypatch.setattr(laser_module, "cast_rays", brute_force_cast)
    for pose, ranges in zip(POSES, culled):
        full = laser.scan(broun_hall.segments, pose, np.random.default_rng(1))
        assert np.array_equal(ranges, full), pose
        assert np.isfinite(ranges).sum() > 100  # the poses see walls
