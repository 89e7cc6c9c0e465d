"""A SLAM map often draws a wall as unknown cells between the floor and the occupied ones
(Willow Garage's grey walls: 0.3-0.5 m of them). `kidnap_recovery world` makes them solid; the
scan matcher scores a beam ending on their face as on a wall (mapworld.with_wall_faces)."""
import math
import os

import numpy as np

from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from kidnap_recovery.mapworld import with_wall_faces
from kidnap_recovery.recovery import Scan, ScanMatcher
from kidnap_recovery.sim.world import World

from conftest import REPO


def grey_room():
    """A 2 m square of floor (x, y in 1-3 m) in 0.8 m of unknown, in an occupied frame."""
    data = np.full((80, 80), OCCUPIED, dtype=np.int8)
    data[4:76, 4:76] = UNKNOWN
    data[20:60, 20:60] = FREE
    return GridMap(data, 0.05, (0.0, 0.0, 0.0), "grey room")


def scan_from_the_middle():
    """The scan at the room's middle: every beam ends on the floor's edge, 1 m away square."""
    angles = np.linspace(-math.pi, math.pi, 180, endpoint=False)
    ranges = 1.0 / np.maximum(np.abs(np.cos(angles)), np.abs(np.sin(angles)))
    return Scan(ranges, angles, 0.05, 5.6)


def test_the_unknown_walls_face_is_a_wall_to_the_scan():
    grid = grey_room()
    faced = with_wall_faces(grid)
    assert faced.occupied[19, 30] and faced.occupied[30, 60]  # the cells beside the floor
    assert not faced.occupied[10, 30] and faced.free[30, 30]  # not those behind, nor the floor
    pose = (2.0, 2.0, 0.0)
    assert ScanMatcher(grid).agreement(pose, scan_from_the_middle()) == 1.0
    # the occupied cells alone: no beam within reach of a wall, a right pose contradicted
    field = grid.distance_to_obstacle()
    assert field[20, 30] > 0.5


def test_a_map_whose_walls_are_occupied_is_unchanged():
    grid = World.load(os.path.join(REPO, "config", "broun_hall_marked", "world.yaml")).to_gridmap()
    assert with_wall_faces(grid) is grid
