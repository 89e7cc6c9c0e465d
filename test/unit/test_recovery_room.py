"""The thesis's room model through the pipeline (§3.4.2): room F's trigger, a turn, the room
marker in a second frame, one pose; rendered frames of simulated Broun Hall."""
import math
import os

import pytest

from kidnap_recovery.pose2d import wrap
from kidnap_recovery.recovery import NEEDS_SECOND, RECOVERED, Recoverer, Scan
from kidnap_recovery.sim.simulation import Simulation
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
IN_ROOM_F = (23.0, 11.0, math.pi / 2 - 0.3)  # facing F's trigger on the room's north wall


@pytest.fixture(scope="module")
def sim():
    return Simulation(WORLD, seed=3, effects=False)


def recoverer(lib, sim, model):
    return Recoverer(lib, sim.camera, WORLD.camera_mount, WORLD.to_gridmap(), pose_model=model)


def scan(sim):
    laser = WORLD.laser
    return Scan(sim.scan(), laser.angles, laser.range_min, laser.range_max,
                (laser.x, laser.y, laser.yaw))


def test_the_room_model_turns_to_the_second_marker_and_recovers(lib, sim):
    rec = recoverer(lib, sim, "thesis")
    sim.kidnap(IN_ROOM_F)
    first = rec.recover(sim.image(), scan(sim))
    assert first.status == NEEDS_SECOND and first.pose is None
    assert first.place == "F"
    # the room marker (west wall) is to the robot's left
    assert math.radians(45) < first.turn < math.radians(120)
    x, y, yaw = sim.robot.pose
    sim.kidnap((x, y, yaw + first.turn))
    result = rec.recover_second(first, sim.image(), first.turn, scan(sim))
    assert result.status == RECOVERED, result.reason
    p = result.pose
    assert math.hypot(p.x - x, p.y - y) < 0.15
    assert abs(wrap(p.yaw - (yaw + first.turn))) < math.radians(2)  # heading at the 2nd frame


def test_without_the_room_marker_in_sight_it_asks_to_search_on(lib, sim):
    rec = recoverer(lib, sim, "thesis")
    sim.kidnap(IN_ROOM_F)
    first = rec.recover(sim.image(), scan(sim))
    again = rec.recover_second(first, sim.image(), 0.0, scan(sim))  # still facing the trigger
    assert again.status == NEEDS_SECOND and again.turn is None and again.pose is None
    assert "room marker is not in sight" in again.reason


def test_pnp_needs_no_second_sighting(lib, sim):
    sim.kidnap(IN_ROOM_F)
    result = recoverer(lib, sim, "pnp").recover(sim.image(), scan(sim))
    assert result.status == RECOVERED, result.reason
