"""The pose must hang the winner's pictures on the map's walls (recovery.Recoverer.
pictures_off_the_walls). In the marked Broun Hall (seed 4, trial 178) the trigger detected was
G's, cut by the frame's edge, while the objects matched beside it were A's, 56 deg off A's
axis: the pose from G's trigger taken for A's put the robot 3.4 m from the truth with scan
agreement 0.68, and A's fiducial, placed from that pose, 1.45 m from any wall."""
import math
import os
from types import SimpleNamespace

import numpy as np
import pytest

from kidnap_recovery.geometry import PoseEstimate, covariance_6x6, picture_in_map
from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from kidnap_recovery.library import Library
from kidnap_recovery.mapworld import floor_edge_distance
from kidnap_recovery.recognition import Recognition
from kidnap_recovery.recovery import NO_POSE, RECOVERED, Recoverer
from kidnap_recovery.sim.world import World
from kidnap_recovery.voting import Report, VoteResult

from conftest import REPO

BASE = os.path.join(REPO, "config", "broun_hall_marked")
WORLD = World.load(os.path.join(BASE, "world.yaml"))
TRUTH = (1.6867, 3.9569, -2.1675)  # trial 178's robot, looking at A's wall 56 deg off its axis
WRONG = (3.8816, 2.1418, 2.7595)  # the pose from G's trigger taken for A's
# that estimate's covariance (x, y, yaw), long along its arc about the marker
COVARIANCE = np.array([[0.00578, -0.01605, -0.00430], [-0.01605, 0.10270, 0.02666],
                       [-0.00430, 0.02666, 0.00729]])


@pytest.fixture(scope="module")
def lib():
    return Library.load(os.path.join(BASE, "world_library.yaml"))


@pytest.fixture(scope="module")
def recoverer(lib):
    return Recoverer(lib, WORLD.camera, WORLD.camera_mount, WORLD.to_gridmap())


def seen_from(pose, label, place):
    """A matched report of the world's picture `label` of `place` as the camera at `pose`
    sees it (its corners in the frame)."""
    o = next(o for o in WORLD.objects if o.label == label and o.place == place)
    world = o.corners() - np.array([pose[0], pose[1], 0.0])
    c, s = math.cos(pose[2]), math.sin(pose[2])
    base = world @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    corners = WORLD.camera.project(WORLD.camera_mount.to_camera(base))
    return Report(label, True, 0.8, {"corners": corners})


def recognition(lib, place, reports):
    return SimpleNamespace(place=lib.places[place], vote=SimpleNamespace(reports=reports),
                           confirmations=[])


def estimate(pose):
    return PoseEstimate(*pose, covariance_6x6(COVARIANCE), 3.0, 0.0, "pnp")


def test_a_picture_seen_from_the_truth_lands_on_its_wall():
    report = seen_from(TRUTH, "fiducial_1", "A")
    o = next(o for o in WORLD.objects if o.label == "fiducial_1" and o.place == "A")
    x, y, rng = picture_in_map(report.details["corners"], (o.width, o.height), TRUTH,
                               WORLD.camera, WORLD.camera_mount)
    assert math.hypot(x - o.x, y - o.y) < 0.01
    assert rng == pytest.approx(math.dist(TRUTH[:2], (o.x, o.y)), abs=0.2)


def test_the_true_pose_hangs_the_winners_pictures_on_the_walls(recoverer, lib):
    rec = recognition(lib, "A", [seen_from(TRUTH, "fiducial_1", "A"),
                                 seen_from(TRUTH, "poster_3", "A")])
    assert recoverer.pictures_off_the_walls(rec, estimate(TRUTH)) is None


def test_a_pose_from_another_places_trigger_is_refused(recoverer, lib):
    # the pose trial 178 published: G's trigger, head-on, taken for A's
    rec = recognition(lib, "A", [seen_from(TRUTH, "fiducial_1", "A")])
    why = recoverer.pictures_off_the_walls(rec, estimate(WRONG))
    assert why is not None and "fiducial_1" in why and "from any wall" in why


def test_only_the_winners_matched_pictures_are_placed(recoverer, lib):
    # a miss, or another place's object, says nothing about where the winner's pictures hang
    missed = Report("fiducial_1", False, 0.9, {})
    other = seen_from(TRUTH, "fiducial_1", "A")
    other = Report("door", True, 0.8, other.details)
    rec = recognition(lib, "A", [missed, other])
    assert recoverer.pictures_off_the_walls(rec, estimate(WRONG)) is None


def test_without_a_map_nothing_is_checked(lib):
    rec = recognition(lib, "A", [seen_from(TRUTH, "fiducial_1", "A")])
    blind = Recoverer(lib, WORLD.camera, WORLD.camera_mount)
    assert blind.pictures_off_the_walls(rec, estimate(WRONG)) is None


def test_the_refusal_is_a_recovery_without_a_pose_nor_a_place(recoverer, lib, monkeypatch):
    reports = [seen_from(TRUTH, "fiducial_1", "A")]
    rec = Recognition(SimpleNamespace(id="trigger"), VoteResult("A", 1.0, 1.0, False, 1, [],
                                                                 reports), lib.places["A"])
    monkeypatch.setattr("kidnap_recovery.recovery.estimate_pose",
                        lambda *a, **k: estimate(WRONG))
    result = recoverer._posed(rec, None, None, {}, 0.0)
    assert result.status == NO_POSE and result.pose is None
    assert "not this place's" in result.reason
    # the map refutes A as another copy of the trigger would: not named, still the candidate
    assert result.place is None and result.candidate == "A"
    assert "not this place's" in result.recognition.refuted["A"]


def test_a_picture_matched_with_few_inliers_is_not_placed(recoverer, lib):
    # its outline hardly fixes its scale: a low-texture picture matched with 6 inliers where
    # its place predicts it was put a metre off its wall from the right pose
    from kidnap_recovery.recovery import MIN_PLACED_INLIERS
    report = seen_from(TRUTH, "fiducial_1", "A")
    for n, refused in ((MIN_PLACED_INLIERS - 1, False), (MIN_PLACED_INLIERS, True)):
        rec = recognition(lib, "A", [Report("fiducial_1", True, 0.8,
                                            dict(report.details, n_inliers=n))])
        assert (recoverer.pictures_off_the_walls(rec, estimate(WRONG)) is not None) == refused


def test_a_picture_cut_by_the_frames_edge_is_not_placed(recoverer, lib):
    # its outline is extrapolated from the part in view: a right pose misplaced such a
    # whiteboard by 0.6 m
    report = seen_from(TRUTH, "fiducial_1", "A")
    cut = np.asarray(report.details["corners"]) - [700.0, 0.0]  # its left edge out of the frame
    assert cut[:, 0].min() < 0 < cut[:, 0].max()
    rec = recognition(lib, "A", [Report("fiducial_1", True, 0.8, {"corners": cut})])
    assert recoverer.pictures_off_the_walls(rec, estimate(WRONG)) is None
    rec = recognition(lib, "A", [Report("fiducial_1", True, 0.8,
                                        {"corners": cut + [699.0, 0.0]})])
    assert recoverer.pictures_off_the_walls(rec, estimate(WRONG)) is not None


def test_a_place_told_apart_by_the_scan_passes_the_same_final_check(recoverer, lib, monkeypatch):
    """The scan's tie-break names a place the camera could not (Recoverer._scan_tiebreak): its
    pose is published only if it too hangs the winner's pictures on the walls."""
    reports = [seen_from(TRUTH, "fiducial_1", "A")]
    rec = Recognition(SimpleNamespace(id="trigger"), VoteResult("A", 0.5, 0.5, False, 1, [],
                                                                 reports), None)
    monkeypatch.setattr(recoverer, "recognizer", SimpleNamespace(recognize=lambda image, scan=None: rec))

    def told_apart(pose):
        tiebreak = {"candidates": ["A", "G"], "checks": {}, "place": "A", "why": None}
        return lambda *a: (tiebreak, (estimate(pose), 1.0, None))
    monkeypatch.setattr(recoverer, "_scan_tiebreak", told_apart(TRUTH))
    assert recoverer.recover(None).status == RECOVERED
    monkeypatch.setattr(recoverer, "_scan_tiebreak", told_apart(WRONG))
    result = recoverer.recover(None)
    assert result.status == NO_POSE and result.pose is None and "not this place's" in result.reason
    assert result.tiebreak["place"] == "A"


def grey_walled(grid):
    """`grid` as a SLAM map draws faint walls: every occupied cell unknown (Willow Garage's
    grey walls, 0.3-0.5 m of unknown between the floor and the nearest occupied cell)."""
    data = grid.data.copy()
    data[data == OCCUPIED] = UNKNOWN
    return GridMap(data, grid.resolution, grid.origin, grid.source)


def test_a_grey_wall_holds_its_pictures_and_still_refuses_a_wrong_pose(lib):
    # the walls are where the floor ends (mapworld.floor_edge_distance), as `world` traces them
    grey = Recoverer(lib, WORLD.camera, WORLD.camera_mount, grey_walled(WORLD.to_gridmap()))
    assert not grey.gridmap.occupied.any()
    seen = [seen_from(TRUTH, "fiducial_1", "A"), seen_from(TRUTH, "poster_3", "A")]
    assert grey.pictures_off_the_walls(recognition(lib, "A", seen), estimate(TRUTH)) is None
    why = grey.pictures_off_the_walls(recognition(lib, "A", seen[:1]), estimate(WRONG))
    assert why is not None and "fiducial_1" in why


def test_the_floor_edge_is_measured_from_either_side():
    # a 0.8 m room of floor, 0.4 m of unknown round it, then an occupied wall
    data = np.full((40, 40), OCCUPIED, dtype=np.int8)
    data[4:36, 4:36] = UNKNOWN
    data[12:28, 12:28] = FREE
    grid = GridMap(data, 0.05, (0.0, 0.0, 0.0), "room")
    edge = floor_edge_distance(grid)
    assert edge[20, 20] == pytest.approx(0.4, abs=0.03)  # the room's middle: 8 cells in
    assert max(edge[20, 12], edge[20, 11]) < 0.051  # either side of the edge: a cell
    assert edge[20, 5] == pytest.approx(0.35, abs=0.03)  # deep in the unknown, behind the wall
    assert grid.distance_to_obstacle()[20, 12] == pytest.approx(0.45, abs=0.03)  # 9 cells


def test_the_floor_ends_at_the_maps_border_too():
    # a map all floor (a SLAM map cropped at its walls): its border is where `world` hangs
    grid = GridMap(np.full((20, 30), FREE, dtype=np.int8), 0.05, (0.0, 0.0, 0.0), "cropped")
    edge = floor_edge_distance(grid)
    assert edge[0, 15] < 0.051 and edge[10, 29] < 0.051
    assert edge[10, 15] == pytest.approx(0.5, abs=0.03)  # 10 cells from the bottom and the top


def test_a_dotted_wall_the_floor_leaks_past_still_holds_its_pictures(lib):
    # a mapping run's sparse wall: cells too far apart to close and each a speck, so the floor
    # runs on through it and its edge lies beyond; its occupied cells are a wall all the same
    data = np.full((40, 60), FREE, dtype=np.int8)
    data[20, ::5] = OCCUPIED  # one cell in five along the wall: 0.2 m gaps
    grid = GridMap(data, 0.05, (0.0, 0.0, 0.0), "dotted")
    assert floor_edge_distance(grid)[20, 30] > 0.5  # no floor edge near the wall
    walls = Recoverer(lib, WORLD.camera, WORLD.camera_mount, grid).wall_distance
    assert walls[20, 30] < 0.051 and walls[20, 32] < 0.11
    assert walls[5, 30] == pytest.approx(0.3, abs=0.03)  # the map's border, 6 cells, is nearer
