"""A small map with the defects SLAM leaves (for the map -> world tests): a 10 x 6 m room whose
walls are dotted (one- and two-cell gaps), gaps the laser saw through in the wall between it
and a corridor 2 m wide on its north side (joined by a door), an unmapped 1.5 m block inside
it, an unknown speck in the middle, and a laser streak out through the east wall into unknown
space."""
import numpy as np

from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap

RES = 0.05
ROOM = (0.0, 0.0, 10.0, 6.0)  # x0, y0, x1, y1: the room's free space
BLOCK = (7.0, 1.0, 8.5, 2.5)  # unknown inside the room
SPECK = (5.0, 3.0)  # a 2 x 2 cell unknown speck
STREAK_Y = 3.0  # the streak leaves the room along this line, eastward, 3 m
CORRIDOR = (0.0, 6.3, 10.0, 8.3)  # free, north of the room's north wall (6.0-6.3)
DOOR_X = (4.0, 5.0)
WALL_GAPS = ((2.0, 1), (7.0, 1), (8.0, 2))  # (x, cells): where the laser saw through the wall
ORIGIN = (-2.0, -2.0)
SHAPE = (240, 320)  # rows (y), cols (x): 12 x 16 m


def cell(x, y):
    return int(round((y - ORIGIN[1]) / RES)), int(round((x - ORIGIN[0]) / RES))


def box(data, x0, y0, x1, y1, value):
    r0, c0 = cell(x0, y0)
    r1, c1 = cell(x1, y1)
    data[r0:r1, c0:c1] = value


def slam_map(source="<slam map>"):
    data = np.full(SHAPE, UNKNOWN, dtype=np.int8)
    x0, y0, x1, y1 = ROOM
    box(data, x0 - 0.1, y0 - 0.1, x1 + 0.1, CORRIDOR[3] + 0.1, OCCUPIED)
    box(data, x0, y0, x1, y1, FREE)
    box(data, *CORRIDOR, FREE)
    box(data, DOOR_X[0], y1, DOOR_X[1], CORRIDOR[1], FREE)
    # dotted walls: every 5th wall cell not seen, every 11th with its neighbour
    wall = (data == OCCUPIED)
    rr, cc = np.nonzero(wall)
    k = rr + cc
    data[rr[k % 5 == 0], cc[k % 5 == 0]] = UNKNOWN
    data[rr[k % 11 == 0], cc[k % 11 == 0] + 1] = np.where(
        wall[rr[k % 11 == 0], cc[k % 11 == 0] + 1], UNKNOWN,
        data[rr[k % 11 == 0], cc[k % 11 == 0] + 1])
    for x, n in WALL_GAPS:
        box(data, x, y1, x + n * RES, CORRIDOR[1], FREE)
    box(data, *BLOCK, UNKNOWN)
    box(data, SPECK[0], SPECK[1], SPECK[0] + 2 * RES, SPECK[1] + 2 * RES, UNKNOWN)
    r, c0 = cell(x1 - 1.0, STREAK_Y)
    _, c1 = cell(x1 + 3.0, STREAK_Y)
    data[r, c0:c1] = FREE
    return GridMap(data, RES, (*ORIGIN, 0.0), source)
