import math

import numpy as np
import pytest

from kidnap_recovery.sim.simulation import ROBOT_RADIUS, Simulation
from kidnap_recovery.sim.world import World


@pytest.fixture(scope="module")
def world():
    return World.load("config/broun_hall/world.yaml")


def test_the_bumper_keeps_the_robot_out_of_the_wall(world):
    sim = Simulation(world, seed=1)
    sim.kidnap((1.0, 1.5, math.pi))  # facing the west wall of the south hallway, 1 m away
    for _ in range(100):
        sim.step(0.5, 0.0, 0.05)  # 2.5 m worth of driving
    x = sim.robot.pose[0]
    assert sim.bumped
    assert ROBOT_RADIUS - 0.03 <= x < ROBOT_RADIUS + 0.03
    # turning on the spot still works, and driving away again too
    sim.step(0.0, 1.0, 0.5)
    assert sim.robot.pose[2] == pytest.approx(math.pi + 0.5 - 2 * math.pi)
    sim.kidnap((x, 1.5, 0.0))
    sim.step(0.5, 0.0, 0.5)
    assert sim.robot.pose[0] > x + 0.2


def test_kidnap_refuses_a_pose_in_a_wall_and_finds_random_free_ones(world):
    sim = Simulation(world, seed=2)
    with pytest.raises(ValueError):
        sim.kidnap((0.05, 1.5, 0.0))
    for _ in range(5):
        x, y, _ = sim.kidnap()
        assert sim.clearance(x, y) >= ROBOT_RADIUS


def test_same_seed_same_run(world):
    a, b = Simulation(world, seed=4), Simulation(world, seed=4)
    for sim in (a, b):
        for _ in range(20):
            sim.step(0.3, 0.2, 0.1)
    assert a.robot.odom == b.robot.odom
    assert np.array_equal(a.scan(), b.scan())
    assert np.array_equal(a.image(), b.image())


def test_images_without_effects_are_the_clean_rendering(world):
    sim = Simulation(world, seed=5, effects=False)
    assert np.array_equal(sim.image(), sim.renderer.render_clean(sim.robot.pose))


def test_a_kidnap_draws_its_own_noise_whatever_the_recoveries_before_it_took(world):
    """The evaluation's trials compare one by one only if trial k sees the same frames and
    scans whatever trial k - 1 did: its camera and motion noise come from kidnap k's streams."""
    pose = (6.5, 1.5, math.pi)

    def second_kidnap(frames_before):
        sim = Simulation(world, seed=[1, 0])
        sim.kidnap(pose)
        sim.scan_at(pose, np.random.default_rng(0))
        for _ in range(frames_before):  # the first recovery turns, scans, takes frames
            sim.step(0.0, 0.5, 0.1)
            sim.scan()
            sim.image()
        sim.kidnap(pose)
        sim.scan_at(pose, np.random.default_rng(1))
        frame, scan = sim.image(), sim.scan()
        sim.step(0.3, 0.2, 0.5)
        return frame, scan, sim.robot.pose

    quick, slow = second_kidnap(1), second_kidnap(12)
    assert np.array_equal(quick[0], slow[0]) and np.array_equal(quick[1], slow[1])
    assert quick[2] == slow[2]
