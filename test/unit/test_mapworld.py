"""Walls, rooms and hung pictures from a SLAM-like map (kidnap_recovery.mapworld)."""
import math

import numpy as np
import pytest

from kidnap_recovery.library import Library
from kidnap_recovery.mapworld import (MapWorldError, build, layout_along_wall, trace_walls,
                                      wall_at)
from kidnap_recovery.sim.geometry import point_segment_distance
from slam_map import BLOCK, CORRIDOR, DOOR_X, ROOM, SPECK, STREAK_Y, WALL_GAPS, slam_map


def rectangle(x0, y0, x1, y1):
    return np.array([[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]])


def samples(segments, step=0.1):
    pts = []
    for x0, y0, x1, y1 in segments:
        n = max(2, int(math.hypot(x1 - x0, y1 - y0) / step))
        u = np.linspace(0, 1, n)[:, None]
        pts.append(np.array([x0, y0]) * (1 - u) + np.array([x1, y1]) * u)
    return np.vstack(pts)


def nearest(points, segments):
    return np.array([point_segment_distance(x, y, segments.T).min() for x, y in points])


@pytest.fixture(scope="module")
def walls():
    return trace_walls(slam_map())


def test_walls_follow_the_room_the_block_and_bridge_the_dotted_wall(walls):
    segs = walls.segments
    x0, y0, x1, y1 = ROOM
    c0, top = CORRIDOR[1], CORRIDOR[3]
    expected = np.vstack([rectangle(x0, y0, x1, y1)[[0, 1, 3]],  # the room: S, E, W
                          rectangle(x0, c0, x1, top)[[1, 2, 3]],  # the corridor: E, N, W
                          [[x0, y1, DOOR_X[0], y1], [DOOR_X[1], y1, x1, y1],  # the partition
                           [x0, c0, DOOR_X[0], c0], [DOOR_X[1], c0, x1, c0],
                           [DOOR_X[0], y1, DOOR_X[0], c0], [DOOR_X[1], y1, DOOR_X[1], c0]],
                          rectangle(*BLOCK)])  # the unknown block is solid
    # every expected wall is traced (within a cell and a half), and nothing else is
    assert nearest(samples(expected), segs).max() < 0.08
    assert nearest(samples(segs), expected).max() < 0.08
    # the gaps the laser saw through are closed, the speck and the streak left no wall
    for x, n in WALL_GAPS:
        row_col = slam_map().world_to_cell(x + n * 0.025, (y1 + CORRIDOR[1]) / 2)
        assert not walls.free[row_col]
    assert nearest([SPECK], segs)[0] > 1.0
    assert segs[:, [0, 2]].max() < x1 + 0.1
    assert not walls.free[slam_map().world_to_cell(x1 + 1.0, STREAK_Y)]
    assert walls.traced_points > 10 * len(segs)  # simplification happened


def library(tmp_path, places, objects=None):
    import yaml

    data = {"triggers": {"trigger": {"width": 0.3, "height": 0.6}},
            "objects": objects or {"poster": {"width": 0.6, "height": 0.8},
                                   "door": {"width": 0.9, "height": 2.0}},
            "places": places}
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    return Library.load(str(path), check_images=False)


def test_markers_and_objects_are_hung_on_the_nearest_wall(tmp_path):
    lib = library(tmp_path, {"W": {"trigger": "trigger", "kind": "hallway",
                                   "marker": {"x": 0.1, "y": 3.0, "yaw": 0.05},
                                   "objects": ["poster", "door"]}})
    mw = build(slam_map(), lib, str(tmp_path))
    hung = {h.label: h for h in mw.hung}
    assert set(hung) == {"trigger", "poster", "door"}
    for h in hung.values():
        assert abs(h.x - ROOM[0]) < 0.05 and abs(h.yaw) < 1e-6  # on the west wall, facing east
        assert h.generated  # the library has no pictures: drawn
    ys = sorted((h.y - h.width / 2, h.y + h.width / 2) for h in hung.values())
    assert all(a[1] < b[0] for a, b in zip(ys, ys[1:]))  # side by side, not overlapping
    assert hung["door"].z == pytest.approx(1.0)  # a door stands on the floor
    assert mw.library.objects["poster"].image.endswith("images/poster.png")
    assert mw.data["rooms"] and all(h["generated"] for h in mw.data["objects"])


def test_each_trigger_design_is_drawn_as_a_printed_marker_of_its_own(tmp_path):
    """Several triggers, each its own branch of places (thesis §3.1.4): `world` draws every one
    as a grid marker of its own, its photo the print itself (the pose is taken from its
    corners), and the detector tells them apart (a trigger drawn as an object was a mottled
    picture photographed askew)."""
    import cv2
    import yaml

    from kidnap_recovery.matching import TriggerDetector
    data = {"triggers": {t: {"width": 0.3, "height": 0.6} for t in ("trigger", "trigger_2")},
            "objects": {"poster": {"width": 0.6, "height": 0.8}},
            "places": {"W": {"trigger": "trigger", "kind": "hallway", "objects": ["poster"],
                             "marker": {"x": 0.1, "y": 3.0, "yaw": 0.0}},
                       "E": {"trigger": "trigger_2", "kind": "hallway", "objects": ["poster"],
                             "marker": {"x": 9.9, "y": 3.0, "yaw": math.pi}}}}
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    mw = build(slam_map(), Library.load(str(path), check_images=False), str(tmp_path))
    triggers = mw.library.triggers
    prints = {t: cv2.imread(str(tmp_path / "textures" / f"{t}.png")) for t in triggers}
    for t, pattern in triggers.items():
        photo = cv2.imread(pattern.image)
        assert photo.shape == prints[t].shape  # not cropped, not warped
        assert np.abs(photo.astype(int) - prints[t]).mean() < 25  # only exposed and noised
        assert (prints[t][:5, :5] < 50).all() and (prints[t][:5, -5:] < 50).all()  # its border
    assert np.abs(prints["trigger"].astype(int) - prints["trigger_2"]).mean() > 40
    detector = TriggerDetector(triggers.values())
    for t, img in prints.items():
        frame = cv2.copyMakeBorder(img, 120, 120, 200, 200, cv2.BORDER_CONSTANT,
                                   value=(200, 200, 200))
        assert [d.id for d in detector.detect(frame)] == [t]


def test_the_library_written_with_the_world_has_its_poses_where_they_hang(tmp_path):
    """A marker given 0.1 m off the traced wall hangs on it; the library the evaluation uses
    says so (else the `ideal` profile would carry an unstated survey error)."""
    lib = library(tmp_path, {"W": {"trigger": "trigger", "kind": "hallway",
                                   "marker": {"x": 0.1, "y": 3.0, "yaw": 0.05},
                                   "objects": ["poster", "door"]}})
    mw = build(slam_map(), lib, str(tmp_path))
    trigger = next(h for h in mw.hung if h.label == "trigger")
    marker = mw.library.places["W"].marker
    assert (marker.x, marker.y, marker.yaw) == pytest.approx((trigger.x, trigger.y, trigger.yaw),
                                                             abs=1e-4)
    assert abs(trigger.x - 0.1) > 0.02  # it did move
    assert mw.moved_m == pytest.approx(math.hypot(trigger.x - 0.1, trigger.y - 3.0), abs=1e-4)
    layout = mw.library.places["W"].layout  # the library gave none: written where hung
    for h in mw.hung:
        if h.label in ("poster", "door"):
            pose = layout[h.label]
            assert (pose.x, pose.y, pose.yaw, pose.z) == pytest.approx((h.x, h.y, h.yaw, h.z),
                                                                       abs=1e-4)
    assert set(layout) == {"poster", "door"}


def test_a_marker_with_no_wall_near_it_is_named(tmp_path):
    lib = library(tmp_path, {"mid": {"trigger": "trigger", "kind": "hallway",
                                     "marker": {"x": 3.0, "y": 3.0, "yaw": 0.0},
                                     "objects": ["poster"]}})
    with pytest.raises(MapWorldError, match=r"lib.yaml: places.mid.marker: no wall within"):
        build(slam_map(), lib, str(tmp_path))


def test_objects_that_do_not_fit_on_their_wall_are_named(tmp_path, walls):
    wide = {f"p{i}": {"width": 1.0, "height": 0.8} for i in range(3)}
    # the block's west face is 1.5 m long: a trigger and three 1 m posters do not fit
    lib = library(tmp_path, {"B": {"trigger": "trigger", "kind": "hallway",
                                   "marker": {"x": BLOCK[0], "y": 1.75, "yaw": math.pi},
                                   "objects": list(wide)}}, objects=wide)
    with pytest.raises(MapWorldError, match=r"places.B: its trigger and 3 objects need 3.70 m"):
        build(slam_map(), lib, str(tmp_path))
    wall = wall_at(walls.segments, BLOCK[0], 1.75, math.pi, "m", "k")
    assert wall.left + wall.right == pytest.approx(BLOCK[3] - BLOCK[1], abs=0.1)
    assert layout_along_wall(wall, 0.3, [0.3, 0.3]) is not None


def test_kidnaps_land_where_both_the_map_and_the_world_have_floor(tmp_path):
    from kidnap_recovery.gridmap import FREE
    from kidnap_recovery.sim.simulation import Simulation
    from kidnap_recovery.sim.world import World

    grid = slam_map()
    path = tmp_path / "w.yaml"
    import yaml

    path.write_text(yaml.safe_dump(build(grid).data))
    world = World.load(str(path))
    sim = Simulation(world, seed=0, gridmap=grid)
    floor = sim.gridmap
    # the streak and the speck are free in the map; only the speck is floor in the world
    assert grid.value_at(ROOM[2] + 1.0, STREAK_Y) == FREE
    assert floor.value_at(ROOM[2] + 1.0, STREAK_Y) != FREE
    assert floor.value_at(2.0, 2.0) == FREE
    for _ in range(20):
        x, y, _ = sim.kidnap()
        assert ROOM[0] < x < ROOM[2] and ROOM[1] < y < CORRIDOR[3]
        assert not (BLOCK[0] - 0.1 < x < BLOCK[2] + 0.1 and BLOCK[1] - 0.1 < y < BLOCK[3] + 0.1)


def test_a_place_layout_puts_its_objects_where_it_says(tmp_path):
    """A library place may carry `layout` (object id -> map pose, as its marker): used as
    given, snapped onto the wall."""
    import types

    from kidnap_recovery.library import MarkerPose
    from kidnap_recovery.mapworld import Pictures, hang

    lib = library(tmp_path, {"W": {"trigger": "trigger", "kind": "hallway",
                                   "marker": {"x": 0.0, "y": 3.0, "yaw": 0.0},
                                   "objects": ["poster", "door"]}})
    place = lib.places["W"]
    laid = types.SimpleNamespace(**{k: getattr(place, k) for k in
                                    ("id", "trigger", "kind", "marker", "objects",
                                     "second_marker")},
                                 layout={"poster": MarkerPose(0.05, 5.0, 0.0, 1.5)})
    lib.places["W"] = laid
    hung = {h.label: h for h in hang(lib, trace_walls(slam_map()).segments,
                                     Pictures(str(tmp_path)))}
    assert hung["poster"].y == pytest.approx(5.0) and hung["poster"].z == pytest.approx(1.5)
    assert abs(hung["poster"].x - ROOM[0]) < 0.05  # snapped onto the west wall
    assert abs(hung["door"].y - 3.0) < 1.0  # the rest beside the trigger


def test_a_picture_reaching_round_a_corner_is_named(tmp_path):
    """A picture the library places itself (a layout object, a room's second marker) must fit
    on its straight wall: one reaching past the wall's end would hang round the corner."""
    import types

    from kidnap_recovery.library import MarkerPose
    from kidnap_recovery.mapworld import Pictures, hang, hung_on, overhang

    segments = trace_walls(slam_map()).segments
    lib = library(tmp_path, {"W": {"trigger": "trigger", "kind": "hallway",
                                   "marker": {"x": 0.0, "y": 3.0, "yaw": 0.0},
                                   "objects": ["poster", "door"]}})
    place = lib.places["W"]

    def laid_at(y):
        lib.places["W"] = types.SimpleNamespace(
            **{k: getattr(place, k) for k in ("id", "trigger", "kind", "marker", "objects",
                                              "second_marker")},
            layout={"poster": MarkerPose(0.05, y, 0.0, 1.5)})
        return hang(lib, segments, Pictures(str(tmp_path)))

    # the west wall ends at the room's north-west corner (y = 6): a 0.6 m poster centred
    # 0.2 m from it would reach round the corner; 0.5 m from it, it fits
    with pytest.raises(MapWorldError, match=r"places.W.layout.poster: a 0.60 m wide picture "
                                            r"at \(0.\d+, 5.80\) reaches past the end"):
        laid_at(ROOM[3] - 0.2)
    assert {h.label for h in laid_at(ROOM[3] - 0.5)} == {"trigger", "poster", "door"}
    wall = hung_on(segments, MarkerPose(0.05, ROOM[3] - 0.5, 0.0, 1.5), 0.6, "m", "k")
    assert overhang(wall, 0.6) is None and overhang(wall, 1.0) is not None


def test_wall_spots_line_every_straight_wall_facing_the_floor(walls):
    """Where markers could go on a SLAM map: spots spread along each straight stretch long
    enough, facing the floor, never two within half the spacing on one wall."""
    from kidnap_recovery.mapworld import wall_spots

    grid = slam_map()
    spots = wall_spots(grid, walls, 3.0, 1.0)
    for s in spots:
        front = np.array([s.x, s.y]) + 0.3 * np.array([math.cos(s.yaw), math.sin(s.yaw)])
        assert walls.free[grid.world_to_cell(*front)]  # faces the floor
        assert s.left + s.right >= 1.0
    south = [s for s in spots if abs(s.y - ROOM[1]) < 0.1 and abs(s.yaw - math.pi / 2) < 0.1]
    assert len(south) == 3  # the room's 10 m south wall, every 3 m
    assert np.diff(sorted(s.x for s in south)) == pytest.approx([10 / 3] * 2, abs=0.1)
    block = [s for s in spots if BLOCK[0] - 0.1 < s.x < BLOCK[2] + 0.1
             and BLOCK[1] - 0.1 < s.y < BLOCK[3] + 0.1]
    assert len(block) == 4  # one on each of the unmapped block's 1.5 m faces, facing out
    quarter = [math.degrees(s.yaw) / 90 for s in block]
    assert sorted(round(q) % 4 for q in quarter) == [0, 1, 2, 3]  # out of each face
    assert max(abs(q - round(q)) for q in quarter) * 90 < 2
    assert not wall_spots(grid, walls, 3.0, 11.0)  # no straight wall is 11 m long
