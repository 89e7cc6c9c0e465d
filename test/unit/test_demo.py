"""The scripted demo's kidnaps in any building (evaluation/demo.py): the world's own, or two drawn
from it that make the robot turn to find a place, then face one."""
import dataclasses
import math
import os

import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery.evaluation.demo import DemoError, demo_kidnaps
from kidnap_recovery.evaluation.views import free_pose, place_case, sees_case, triggers_in_view
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.sim.simulation import Simulation
from kidnap_recovery.sim.world import World

CONFIG = os.path.join(REPO, "config")
# every shipped building, its demo's kidnaps drawn (Broun Hall's own left out), and its map
BUILDINGS = [("broun_hall", None), ("atrium_hall", None),
             ("broun_hall_marked", os.path.join(CONFIG, "broun_hall_marked", "map.yaml"))]


@pytest.fixture(scope="module", params=BUILDINGS, ids=[b for b, _ in BUILDINGS])
def building(request):
    name, map_path = request.param
    world = World.load(os.path.join(CONFIG, name, "world.yaml"))
    gridmap = GridMap.load(map_path) if map_path else None
    return dataclasses.replace(world, kidnaps=()), gridmap


@pytest.mark.parametrize("seed", [0, 1])
def test_drawn_kidnaps_make_the_robot_turn_then_face_a_place(building, seed):
    world, gridmap = building
    (away_label, away), (facing_label, facing) = demo_kidnaps(world, gridmap, seed)
    sim = Simulation(world, seed=0, effects=False, gridmap=gridmap)
    cases = {o.place: place_case(world, o.place) for o in world.objects
             if o.label == "trigger" and o.place is not None}
    for x, y, _ in (away, facing):
        assert free_pose(sim, sim.gridmap, x, y)  # on the floor the robot localizes on
    # the first faces no trigger, not even partly; a place shows only after a turn of 90° or more
    assert "facing away from every trigger" in away_label
    assert not triggers_in_view(sim.renderer, away, 0.05)
    turns = [a for a in np.radians(np.arange(0, 360, 10)) if any(
        sees_case(sim.renderer, c, (away[0], away[1], away[2] + a), 8.0)
        for c in cases.values())]
    assert turns and min(abs(wrap(a)) for a in turns) >= math.radians(90.0) - 1e-9
    # the second faces the place it names, its trigger and objects in view
    pid = facing_label.split("place ")[1].split("'s trigger")[0]
    case = cases[pid]
    assert sees_case(sim.renderer, case, facing)
    d = math.hypot(facing[0] - case.target.x, facing[1] - case.target.y)
    assert 3.0 <= d <= 6.0 and f"{d:.1f} m in front" in facing_label


def test_drawn_kidnaps_are_the_same_for_a_seed_and_differ_between_seeds(building):
    world, gridmap = building
    assert demo_kidnaps(world, gridmap, 3) == demo_kidnaps(world, gridmap, 3)
    assert demo_kidnaps(world, gridmap, 3) != demo_kidnaps(world, gridmap, 4)


def test_a_world_that_lists_its_kidnaps_gets_them(world):
    assert demo_kidnaps(world) == list(world.kidnaps) and len(world.kidnaps) == 2
    assert world.kidnaps[0] == ("kidnapped to the east hallway, facing the wall", (28.5, 14.5, 0.0))


def test_a_world_without_a_place_to_recover_by_is_said(world):
    bare = dataclasses.replace(world, kidnaps=(), objects=[
        o for o in world.objects if o.label != "trigger"])
    with pytest.raises(DemoError, match=f"^{world.source}: no place's trigger hangs in the world"):
        demo_kidnaps(bare)
