"""The flood-coverage marking planner (thesis §3.1.2-§3.1.4, §4.1).

The thesis's walk-through (Tables 7-10) is checked on abstract sets as far as it is consistent;
the planner's properties are checked on generated buildings (a straight corridor, a symmetric
loop, a corridor with rooms).
"""
import dataclasses
import json
import math
import os
from collections import deque

import numpy as np
import pytest
import yaml

from kidnap_recovery import cli, marking
from kidnap_recovery.errors import InputError
from kidnap_recovery.evaluation import views
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.library import Library, MarkerPose, set_distance
from kidnap_recovery.marking import (ALL_FAILED, COVERED, NO_CANDIDATE, THIN, UNFIT, Candidates,
                                     FieldOfView, choose_place, flood_order, plan, visible_cells)
from kidnap_recovery.matching import TRIGGER_MAX_OFF_AXIS_DEG

from conftest import REPO

FOV = FieldOfView(2.0, 14.0, math.radians(60))
E, N, W, S = 0.0, math.pi / 2, math.pi, -math.pi / 2


# -- the thesis's walk-through on abstract sets (§4.1) -------------------------------------------
# Table 8's sets without the trigger (it is shared by the branch and never voted).
A = {"fiducial_1", "fire_alarm"}
B = {"fire_alarm", "fire_extinguisher", "door"}
D = {"door", "poster_1"}
# §4.1: "E has fire alarm and a poster different from poster 1, H a door and a fire alarm";
# C "has a door", G "only a fire alarm"; F is room 368.
E_ = {"fire_alarm", "poster_2"}
H_ = {"door", "fire_alarm"}
C_ = {"door"}
G_ = {"fire_alarm"}
F_ = {"door", "road_block", "chair_2", "turtlebot"}


def test_table9_follows_the_formula_not_the_printed_figures():
    e = [set_distance(E_, s) for s in (A, B, D)]
    h = [set_distance(H_, s) for s in (A, B, D)]
    assert e == pytest.approx([2 / 3, 3 / 4, 1.0])
    assert h == pytest.approx([2 / 3, 1 / 3, 2 / 3])
    # The thesis prints E 0.75/0.6/0.8 and H 0.6667/0.5/0.75: neither its sets without the
    # trigger (above) nor with it give those figures.
    printed = {"E": [0.75, 0.6, 0.8], "H": [0.6667, 0.5, 0.75]}
    t = {"trigger"}
    with_trigger = {k: [set_distance(s | t, o | t) for o in (A, B, D)]
                    for k, s in (("E", E_), ("H", H_))}
    assert with_trigger["E"] == pytest.approx([0.5, 0.6, 0.8])  # and E would fail against A
    assert with_trigger["H"] == pytest.approx([0.5, 0.25, 0.5])
    for k, got in (("E", e), ("H", h)):
        assert got != pytest.approx(printed[k], abs=1e-3)
        assert with_trigger[k] != pytest.approx(printed[k], abs=1e-3)
    # The decision is the thesis's: H fails the 0.6 threshold against B, E passes everything.
    assert min(e) >= 0.6 > min(h)


def test_position_3_chooses_E_without_a_fiducial():
    ch = choose_place([E_, H_], [A, B, D], 0.6, used_fiducials=["fiducial_1"],
                      new_fiducials=["fiducial_2"])
    assert ch.option == 0 and ch.fiducials == ()
    assert ch.total == pytest.approx(2 / 3 + 3 / 4 + 1)


def test_position_5_reuses_fiducial_1_for_C_and_G_still_fails():
    # Both fail alone (C against D, G against A); with fiducial 1 G equals A, C passes.
    assert choose_place([C_, G_], [A, B, D, E_], 0.6) is None
    ch = choose_place([C_, G_], [A, B, D, E_], 0.6, used_fiducials=["fiducial_1"],
                      new_fiducials=["fiducial_2"])
    assert (ch.option, ch.fiducials) == (0, ("fiducial_1",))
    assert set_distance(G_ | {"fiducial_1"}, A) == 0
    # Had no fiducial been in the library, a new one would have been taken.
    ch = choose_place([C_, G_], [B, D, E_], 0.6, new_fiducials=["fiducial_2"])
    assert ch.fiducials == ("fiducial_2",) and ch.option == 0
    ch = choose_place([G_], [A, B, D, E_], 0.6, used_fiducials=["fiducial_1"],
                      new_fiducials=["fiducial_2"])
    assert ch.fiducials == ("fiducial_2",)


def test_table10_is_the_walk_through_and_the_broun_hall_library():
    lib = [A, B, D]
    for options in ([E_, H_], [C_, G_], [F_]):
        ch = choose_place(options, lib, 0.6, used_fiducials=["fiducial_1"])
        assert ch is not None
        lib.append(set(options[ch.option]) | set(ch.fiducials))
    table10 = {"A": A, "B": B, "C": C_ | {"fiducial_1"}, "D": D, "E": E_, "F": F_}
    assert lib == [table10[k] for k in "ABDECF"]
    broun = Library.load(os.path.join(REPO, "config/broun_hall/library.yaml"), check_images=False)
    assert {k: set(p.objects) for k, p in broun.places.items()} == table10
    d = broun.pairwise_distances()
    assert min(d.values()) >= 0.6


def test_greatest_total_distance_wins_not_least():
    # Both pass; the thesis's text ("least") would take E, the most similar to the library.
    other = {"poster_2", "poster_3"}
    ch = choose_place([E_, other], [A, B, D], 0.6)
    assert ch.option == 1 and ch.total == pytest.approx(3.0)
    # Equal totals: the greater minimum, then the earlier option.
    assert choose_place([{"x", "a"}, {"y"}], [{"a", "b"}, {"c"}], 0.1).option == 1
    assert choose_place([{"y"}, {"z"}], [{"a"}], 0.5).option == 0


def test_first_place_of_an_empty_library_is_the_first_option():
    assert choose_place([{"a"}, {"b", "c"}], [], 0.6).option == 0
    # An empty set is no place: it needs a fiducial, even in an empty library.
    ch = choose_place([set()], [], 0.6, new_fiducials=["f1"])
    assert ch.fiducials == ("f1",)


def test_fiducials_reused_in_combination_before_a_new_one():
    # {b} needs two extra elements against {b}; f1 and f2 are both in the library already.
    lib = [{"a", "f1"}, {"c", "f2"}, {"b"}]
    ch = choose_place([{"b"}], lib, 0.6, used_fiducials=["f1", "f2"], new_fiducials=["f3", "f4"])
    assert ch.fiducials == ("f1", "f2")
    # Reusing both would make it too like {a, f1, f2}: one reused and one new, not two new.
    lib = [{"a", "f1", "f2"}, {"b"}]
    ch = choose_place([{"b"}], lib, 0.6, used_fiducials=["f1", "f2"], new_fiducials=["f3", "f4"])
    assert ch.fiducials == ("f1", "f3")
    assert min(ch.distances) >= 0.6
    # When the library's ones would make it too like a place, new ones are taken.
    lib = [{"a", "f1"}, {"b"}, {"b", "f1"}]
    ch = choose_place([{"b"}], lib, 0.6, used_fiducials=["f1"], new_fiducials=["f3", "f4"])
    assert set(ch.fiducials) == {"f3", "f4"} and min(ch.distances) >= 0.6
    assert choose_place([{"b"}], [{"b"}], 0.6, new_fiducials=["f3"], max_fiducials=1) is None


# -- generated buildings -------------------------------------------------------------------------
RES = 0.1


def blank(w_m, h_m):
    return np.full((round(h_m / RES), round(w_m / RES)), 100, np.int8)


def carve(g, x0, y0, x1, y1, value=0):
    g[round(y0 / RES):round(y1 / RES), round(x0 / RES):round(x1 / RES)] = value


def cands(spec, fiducials=("f1", "f2", "f3", "f4", "f5", "f6"), **extra):
    """spec: id -> (x, y, yaw, objects[, extra keys])."""
    objects = sorted({o for v in spec.values() for o in v[3]} - set(fiducials))
    out = {}
    for k, v in spec.items():
        c = {"kind": "hallway", "marker": {"x": v[0], "y": v[1], "yaw": v[2]},
             "objects": list(v[3])}
        if len(v) > 4:
            c.update(v[4])
        out[k] = c
    data = {"triggers": {"t": {"width": 0.3, "height": 0.6}},
            "objects": {o: {"width": 0.2, "height": 0.3} for o in objects},
            "fiducials": {f: {"width": 0.3, "height": 0.3} for f in fiducials},
            "candidates": out, **extra}
    return Candidates.from_dict(data, source="gen.yaml")


def corridor():
    """28 m x 2 m, markers at both ends and two facing each other across the middle."""
    g = blank(28.4, 2.4)
    carve(g, 0.2, 0.2, 28.2, 2.2)
    spec = {"W": (0.2, 1.2, E, ["fire_alarm", "poster_1"]),
            "E": (28.2, 1.2, W, ["door", "poster_2"]),
            "M1": (14.2, 2.2, S, ["fire_alarm", "door"]),
            "M2": (14.2, 0.2, N, ["extinguisher", "bench"])}
    return GridMap(g, RES, (0.0, 0.0, 0.0), "corridor"), cands(spec), (1.0, 1.2)


def loop(objects=None):
    """A symmetric ring (30 m x 20 m, corridors 2 m wide), two candidates per corner."""
    g = blank(30.4, 20.4)
    carve(g, 0.2, 0.2, 30.2, 20.2)
    carve(g, 2.2, 2.2, 28.2, 18.2, 100)
    lo, x1, y1 = 0.2, 30.2, 20.2
    objs = objects or {}
    corners = {"A": (lo, 1.2, E), "B": (1.2, lo, N), "C": (x1, 1.2, W), "D": (29.2, lo, N),
               "E": (x1, 19.2, W), "F": (29.2, y1, S), "G": (lo, 19.2, E), "H": (1.2, y1, S)}
    spec = {k: (x, y, yaw, objs.get(k, ["door"])) for k, (x, y, yaw) in corners.items()}
    return GridMap(g, RES, (0.0, 0.0, 0.0), "loop"), spec, (1.2, 1.2)


def rooms():
    """A corridor along the south with two 6 m x 5 m rooms on its north side, doors 1 m."""
    g = blank(16.4, 8.4)
    carve(g, 0.2, 0.2, 16.2, 2.2)
    carve(g, 0.2, 2.4, 7.9, 8.2)
    carve(g, 8.1, 2.4, 16.2, 8.2)
    carve(g, 3.0, 2.2, 4.0, 2.4)
    carve(g, 11.0, 2.2, 12.0, 2.4)
    room = {"kind": "room"}
    spec = {"HW": (0.2, 1.2, E, ["fire_alarm", "poster_1"]),
            "HE": (16.2, 1.2, W, ["fire_alarm", "extinguisher"]),
            "R1": (4.0, 8.2, S, ["chair", "desk"],
                   {**room, "room": "101", "second_marker": {"x": 0.2, "y": 5.0, "yaw": E},
                    "fov": [1.0, 14.0]}),
            "R2": (12.0, 8.2, S, ["chair", "desk"],
                   {**room, "room": "102", "second_marker": {"x": 16.2, "y": 5.0, "yaw": W},
                    "fov": [1.0, 14.0]}),
            "R2b": (8.1, 5.0, E, ["bookshelf", "vase"], {**room, "room": "102",
                                                         "second_marker": {"x": 12.0, "y": 2.4,
                                                                           "yaw": N}})}
    return (GridMap(g, RES, (0.0, 0.0, 0.0), "rooms"),
            cands(spec, room_marker={"width": 0.3, "height": 0.3}), (1.0, 1.0))


def check_properties(grid, c, m, threshold=0.6):
    """Every cell that sees any candidate sees a chosen place; every pair passes the threshold."""
    seen = np.zeros(grid.data.size, bool)
    for cid, v in m.visible.items():
        seen[v] |= cid not in m.report.unfit_candidates
    chosen = np.zeros(grid.data.size, bool)
    for pid in m.library.places:
        chosen[m.visible[pid]] = True
    assert not (seen & ~chosen).any(), "cells see a candidate but no chosen place"
    assert ((m.status.ravel() == COVERED) == (chosen & m.floor.ravel())).all()
    assert not (m.floor & ~grid.free).any()
    d = m.library.pairwise_distances()
    assert all(v >= threshold - 1e-9 for v in d.values()), d
    if d:
        assert m.report.min_distance == pytest.approx(min(d.values()))
    for p in m.library.places.values():
        assert set(p.objects) - set(c.fiducials) <= set(c.candidates[p.id].objects)


def test_corridor_distinct_objects_need_no_fiducial(tmp_path):
    grid, c, start = corridor()
    m = plan(grid, c, FOV, 0.6, start)
    check_properties(grid, c, m)
    assert m.report.fiducials_used == []
    assert all(p.fiducials_added == () for p in m.report.places)
    # The ends cover the corridor between them; the middle pair is not needed.
    assert [p.id for p in m.report.places] == ["W", "E"]
    assert ALL_FAILED not in m.report.uncovered
    # Only the cells within the 2 m near limit of the end markers see nothing.
    blind = np.flatnonzero(m.status.ravel() >= 0)
    x, _ = grid.cell_to_world(blind // grid.width, blind % grid.width)
    assert blind.size and ((x < 2.2) | (x > 26.2)).all()
    assert m.report.coverage > 0.8
    path = tmp_path / "lib.yaml"
    m.library.save(str(path))
    back = Library.load(str(path), check_images=False)
    assert list(back.places) == [p.id for p in m.report.places]
    assert back.extra["marking"]["fiducials_used"] == []
    # the first place of a branch has no distance to the places before it: left out, not null
    # (roslaunch cannot set a null parameter, and the node's library is loaded as parameters)
    assert m.report.places[0].min_distance is None
    assert "min_distance" not in back.extra["marking"]["places"][0]
    assert "null" not in path.read_text()


def test_a_choice_goes_to_the_candidate_without_a_poor_object():
    """Two candidates at the corridor's west end: the first (nearest in file order) holds the
    moon, a poor choice; told to avoid it, the planner takes the other, and where only a
    candidate with it passes, that one still."""
    grid, _, start = corridor()
    spec = {"Wm": (0.2, 1.2, E, ["moon", "poster_1"]), "Wc": (0.2, 1.2, E, ["coins", "poster_1"]),
            "E": (28.2, 1.2, W, ["moon", "poster_2"])}
    assert [p.id for p in plan(grid, cands(spec), FOV, 0.6, start).report.places] == ["Wm", "E"]
    m = plan(grid, cands(spec), FOV, 0.6, start, avoid={"moon"})
    assert [p.id for p in m.report.places] == ["Wc", "E"]


def test_symmetric_loop_gets_fiducials_and_stays_distinct():
    grid, spec, start = loop()  # every corner holds only a door: the objects cannot separate
    c = cands(spec, fiducials=[f"f{i}" for i in range(1, 13)])
    m = plan(grid, c, FOV, 0.6, start)
    check_properties(grid, c, m)
    r = m.report
    assert r.fiducials_used and r.places[0].fiducials_added == ()
    # Reuse: fewer fiducial kinds in the library than fiducials placed on walls.
    placed = sum(len(p.fiducials_added) for p in r.places)
    assert len(r.fiducials_used) < placed
    assert r.uncovered.get(ALL_FAILED, 0) == 0


def test_loop_with_separating_objects_needs_no_fiducial():
    objs = {"A": ["a1", "a2"], "B": ["b1", "b2"], "C": ["c1", "c2"], "D": ["d1", "d2"],
            "E": ["e1", "e2"], "F": ["f1x", "f2x"], "G": ["g1", "g2"], "H": ["h1", "h2"]}
    grid, spec, start = loop(objs)
    c = cands(spec)
    m = plan(grid, c, FOV, 0.6, start)
    check_properties(grid, c, m)
    assert m.report.fiducials_used == []


def test_report_names_candidates_nobody_sees_and_unmarked_rooms():
    grid, c, start = corridor()
    spec = {"W": (0.2, 1.2, E, ["fire_alarm"]),
            "WALL": (10.0, 0.2, S, ["door"]),  # faces into its own wall
            "ROOM": (8.0, 0.2, N, ["desk"], {"room": 7})}
    m = plan(grid, cands(spec), FOV, 0.6, start)
    assert m.report.unseen_candidates == ["WALL"]
    assert m.report.rooms == {"7": []}  # ROOM's cells all see W as well: it was never needed


def test_too_few_fiducials_reports_failed_cells():
    grid, spec, start = loop()
    c = cands(spec, fiducials=["f1"])
    m = plan(grid, c, FOV, 0.6, start)
    r = m.report
    assert r.uncovered[ALL_FAILED] > 0 and r.failed_candidates
    assert ALL_FAILED in r.uncovered_examples
    d = m.library.pairwise_distances()
    assert all(v >= 0.6 for v in d.values())


def test_rooms_get_second_markers_and_are_covered():
    grid, c, start = rooms()
    m = plan(grid, c, FOV, 0.6, start)
    check_properties(grid, c, m)
    lib = m.library
    assert lib.room_marker is not None
    room_places = [p for p in lib.places.values() if p.kind == "room"]
    assert room_places and all(p.second_marker is not None for p in room_places)
    assert set(m.report.rooms) == {"101", "102"} and all(m.report.rooms.values())
    # A room place covers only cells that see both its markers and each object beside them.
    room_fov = FieldOfView(1, 14, FOV.angle_limit)
    both = np.intersect1d(visible_cells(grid, c.candidates["R1"].marker, room_fov),
                          visible_cells(grid, c.candidates["R1"].second_marker, room_fov))
    hung = marking._hung_objects(marking._segments(grid), c, c.candidates["R1"])
    assert set(hung) == {"chair", "desk"}
    for oid, pose in hung.items():  # both ends of each
        half = c.objects[oid].width / 2
        for end in (-half, half):
            at = MarkerPose(pose.x - end * math.sin(pose.yaw), pose.y + end * math.cos(pose.yaw),
                            pose.yaw, pose.z)
            both = np.intersect1d(both, visible_cells(grid, at, room_fov))
    assert np.array_equal(m.visible["R1"], np.intersect1d(both, np.flatnonzero(m.floor)))
    Library.from_dict(lib.to_dict(), check_images=False)  # valid as the node loads it


def test_same_input_same_library(tmp_path):
    grid, c, start = rooms()
    a, b = (plan(grid, c, FOV, 0.6, start) for _ in range(2))
    pa, pb = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.library.save(str(pa))
    b.library.save(str(pb))
    assert pa.read_bytes() == pb.read_bytes()
    assert np.array_equal(a.owner, b.owner)


# -- the grid geometry ---------------------------------------------------------------------------
def brute_visible(grid, pose, fov):
    """Reference: each cell's own straight line to the marker, sampled every quarter cell."""
    h, w = grid.data.shape
    r, c = np.nonzero(grid.free)
    x, y = grid.cell_to_world(r, c)
    d = np.hypot(x - pose.x, y - pose.y)
    b = (np.arctan2(y - pose.y, x - pose.x) - pose.yaw + np.pi) % (2 * np.pi) - np.pi
    keep = (d >= fov.min_range) & (d <= fov.max_range) & (np.abs(b) <= fov.angle_limit)
    r, c, x, y, d = r[keep], c[keep], x[keep], y[keep], d[keep]
    t = np.arange(0, fov.max_range, grid.resolution / 4)[None, :] / d[:, None]
    rr, cc = grid.world_to_cell(pose.x + t * (x - pose.x)[:, None],
                                pose.y + t * (y - pose.y)[:, None])
    on = (t < 1) & (t * d[:, None] >= 2 * grid.resolution)
    blocked = grid.occupied[np.clip(rr, 0, h - 1), np.clip(cc, 0, w - 1)] & on
    ok = ~blocked.any(axis=1)
    return set((r[ok] * w + c[ok]).tolist())


def test_visibility_matches_a_per_cell_ray_cast():
    rng = np.random.default_rng(3)
    g = np.zeros((60, 80), np.int8)
    g[0, :] = g[-1, :] = g[:, 0] = g[:, -1] = 100
    for _ in range(12):
        r, c = rng.integers(5, 55), rng.integers(10, 75)
        g[r:r + rng.integers(1, 6), c:c + rng.integers(1, 6)] = 100
    grid = GridMap(g, RES, (0.0, 0.0, 0.0), "blocks")
    fov = FieldOfView(0.5, 6.0, math.radians(50))
    for pose in (MarkerPose(0.1, 3.0, E), MarkerPose(4.0, 5.9, S), MarkerPose(7.9, 0.1, 2.4)):
        fast = set(visible_cells(grid, pose, fov).tolist())
        ref = brute_visible(grid, pose, fov)
        assert len(ref) > 500
        assert len(fast ^ ref) <= 0.05 * len(ref), (pose, len(fast - ref), len(ref - fast))
        # They differ only where the line of sight grazes an obstacle (within a cell of its
        # centre) or runs along the edge of the sector.
        ox, oy = grid.cell_to_world(*np.nonzero(grid.occupied))
        for i in fast ^ ref:
            x, y = grid.cell_to_world(*divmod(i, g.shape[1]))
            b = math.atan2(y - pose.y, x - pose.x) - pose.yaw
            edge = abs(abs((b + math.pi) % (2 * math.pi) - math.pi) - fov.angle_limit)
            if edge * math.hypot(x - pose.x, y - pose.y) < RES:
                continue
            t = np.clip(((ox - pose.x) * (x - pose.x) + (oy - pose.y) * (y - pose.y))
                        / ((x - pose.x) ** 2 + (y - pose.y) ** 2), 0, 1)
            gap = np.hypot(pose.x + t * (x - pose.x) - ox, pose.y + t * (y - pose.y) - oy)
            assert gap[t * math.hypot(x - pose.x, y - pose.y) > 2 * RES].min() < RES, (pose, x, y)


def test_visibility_range_angle_and_walls():
    g = np.zeros((100, 200), np.int8)
    g[:, 100] = 100  # a wall across the middle, x = 10 m
    grid = GridMap(g, RES, (0.0, 0.0, 0.0), "open")
    pose = MarkerPose(0.0, 5.0, E)
    v = visible_cells(grid, pose, FieldOfView(2.0, 14.0, math.radians(30)))
    x, y = grid.cell_to_world(v // 200, v % 200)
    d = np.hypot(x - 0.0, y - 5.0)
    assert d.min() >= 2.0 and (x < 10.0).all()  # nothing behind the wall
    assert np.abs(np.degrees(np.arctan2(y - 5.0, x))).max() <= 30.0
    assert d.max() > 9.5  # but up to the wall
    assert visible_cells(grid, MarkerPose(0.0, 5.0, W), FOV).size == 0  # facing off the map


def test_flood_is_breadth_first_over_the_connected_free_cells():
    grid, c, start = rooms()
    r0, c0 = (int(v) for v in grid.world_to_cell(*start))
    order = flood_order(grid, (r0, c0))
    h, w = grid.data.shape
    dist = np.full(h * w, -1)
    dist[r0 * w + c0] = 0
    q = deque([(r0, c0)])
    while q:
        r, col = q.popleft()
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            rr, cc = r + dr, col + dc
            if 0 <= rr < h and 0 <= cc < w and grid.free[rr, cc] and dist[rr * w + cc] < 0:
                dist[rr * w + cc] = dist[r * w + col] + 1
                q.append((rr, cc))
    assert sorted(order.tolist()) == sorted(np.flatnonzero(dist >= 0).tolist())
    assert (np.diff(dist[order]) >= 0).all()


# -- bad input -----------------------------------------------------------------------------------
def one_line(exc):
    s = str(exc.value)
    assert "\n" not in s and s
    return s


def test_start_in_a_wall_or_off_the_map():
    grid, c, _ = corridor()
    with pytest.raises(InputError) as e:
        plan(grid, c, FOV, 0.6, (0.05, 0.05))
    assert "start (0.05, 0.05)" in one_line(e) and "wall" in one_line(e)
    with pytest.raises(InputError) as e:
        plan(grid, c, FOV, 0.6, (-5, 1))
    assert "off the map" in one_line(e)


def test_candidate_off_the_map():
    grid, _, start = corridor()
    c = cands({"X": (55.0, 1.0, W, ["door"])})
    with pytest.raises(InputError) as e:
        plan(grid, c, FOV, 0.6, start)
    assert "gen.yaml: candidates.X.marker: (55, 1) is off the map" in one_line(e)


@pytest.mark.parametrize("mutate,expected", [
    (lambda d: d["candidates"]["A"]["objects"].append("unicorn"),
     "candidates.A.objects[1]: unknown object 'unicorn'"),
    (lambda d: d["candidates"]["A"].update(kind="attic"), "candidates.A.kind: expected one of"),
    (lambda d: d["candidates"]["A"].update(kind="room"),
     "candidates.A.second_marker: missing"),
    (lambda d: d["candidates"]["A"]["marker"].pop("yaw"), "candidates.A.marker.yaw: missing"),
    (lambda d: d["candidates"]["A"].update(colour="red"), "candidates.A.colour: unknown key"),
    (lambda d: d["fiducials"].update(door={"width": 0.3, "height": 0.3}),
     "fiducials.door: id already used in objects"),
    (lambda d: d["candidates"]["A"].update(fov=[5, 1]), "candidates.A.fov: expected 0 <= min"),
])
def test_bad_candidates_files(tmp_path, mutate, expected):
    d = {"triggers": {"t": {"width": 0.3, "height": 0.6}},
         "objects": {"door": {"width": 0.9, "height": 2.0}},
         "fiducials": {"f1": {"width": 0.3, "height": 0.3}},
         "candidates": {"A": {"kind": "hallway", "marker": {"x": 1, "y": 1, "yaw": 0},
                              "objects": ["door"]}}}
    mutate(d)
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(InputError) as e:
        Candidates.load(str(path))
    assert one_line(e) == f"{path}: {expected}" or one_line(e).startswith(f"{path}: {expected}")


def test_malformed_candidates_file(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("triggers: {t: {width: 0.3, height: 0.6}\ncandidates: [\n")
    with pytest.raises(InputError) as e:
        Candidates.load(str(path))
    assert one_line(e).startswith(f"{path}: not valid YAML at line")
    with pytest.raises(InputError) as e:
        Candidates.load(str(tmp_path / "missing.yaml"))
    assert "cannot read" in one_line(e)


@pytest.mark.parametrize("fov,threshold,message", [
    (FieldOfView(5, 2, 1.0), 0.6, "expected 0 <= MIN < MAX"),
    (FieldOfView(2, 14, math.radians(120)), 0.6, "angle limit must be in (0, 90]"),
    (FOV, 1.5, "threshold: expected a set distance in (0, 1]"),
    (FOV, 0.0, "threshold: expected a set distance in (0, 1]"),
])
def test_bad_parameters(fov, threshold, message):
    grid, c, start = corridor()
    with pytest.raises(InputError) as e:
        plan(grid, c, fov, threshold, start)
    assert message in one_line(e)


# -- the command ---------------------------------------------------------------------------------
def write_inputs(tmp_path):
    grid, c, start = rooms()
    grid.save(str(tmp_path / "map.yaml"))
    data = {"triggers": {t: {"width": p.width, "height": p.height} for t, p in c.triggers.items()},
            "room_marker": {"width": 0.3, "height": 0.3},
            "objects": {o: {"width": p.width, "height": p.height} for o, p in c.objects.items()},
            "fiducials": {o: {"width": p.width, "height": p.height}
                          for o, p in c.fiducials.items()},
            "candidates": {}}
    for k, v in c.candidates.items():
        e = {"kind": v.kind, "marker": {"x": v.marker.x, "y": v.marker.y, "yaw": v.marker.yaw},
             "objects": list(v.objects)}
        if v.second_marker:
            sm = v.second_marker
            e["second_marker"] = {"x": sm.x, "y": sm.y, "yaw": sm.yaw}
        data["candidates"][k] = e
    (tmp_path / "cands.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return start


def test_cli_writes_library_report_and_plot(tmp_path, capsys):
    import cv2

    start = write_inputs(tmp_path)
    out, png = tmp_path / "lib.yaml", tmp_path / "m.png"
    rc = cli.main(["mark", "--map", str(tmp_path / "map.yaml"), "--candidates",
                   str(tmp_path / "cands.yaml"), "--fov", "2,14", "--angle", "60",
                   "--threshold", "0.6", "--start", f"{start[0]},{start[1]}", "-o", str(out),
                   "--plot", str(png), "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    lib = Library.load(str(out), check_images=False)
    assert [p["id"] for p in report["places"]] == list(lib.places)
    assert 0 < report["coverage"] <= 1
    img = cv2.imread(str(png))
    assert img is not None and img.shape[1] > 1000  # two panels side by side


def test_cli_plans_within_the_trigger_detectors_angle_by_default(tmp_path, capsys):
    """Without --angle the plan counts a cell as seeing a marker only as obliquely as the
    trigger detector finds one, the limit the evaluation's views use too; a wider --angle
    covers more on paper and is warned about."""
    start = write_inputs(tmp_path)
    args = ["mark", "--map", str(tmp_path / "map.yaml"), "--candidates",
            str(tmp_path / "cands.yaml"), "--fov", "2,14", "--start", f"{start[0]},{start[1]}",
            "--json"]
    assert cli.main(args + ["-o", str(tmp_path / "default.yaml")]) == 0
    default = json.loads(capsys.readouterr().out)
    marking = yaml.safe_load((tmp_path / "default.yaml").read_text())["marking"]
    assert marking["angle_deg"] == TRIGGER_MAX_OFF_AXIS_DEG == math.degrees(views.MAX_OFF_AXIS)
    assert cli.main(args + ["--angle", "60", "-o", str(tmp_path / "wide.yaml")]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out)["coverage"] > default["coverage"]
    assert "warning: --angle 60 is beyond the trigger detector's 50 deg" in out.err


def test_cli_warns_of_a_place_of_one_object(tmp_path, capsys):
    start = write_inputs(tmp_path)
    data = yaml.safe_load((tmp_path / "cands.yaml").read_text())
    first = next(iter(data["candidates"].values()))
    first["objects"] = first["objects"][:1]  # one candidate offers one object
    (tmp_path / "cands.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "lib.yaml"
    assert cli.main(["mark", "--map", str(tmp_path / "map.yaml"), "--candidates",
                     str(tmp_path / "cands.yaml"), "--fov", "2,14", "--start",
                     f"{start[0]},{start[1]}", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    lib = Library.load(str(out), check_images=False)
    single = [p.id for p in lib.places.values() if len(p.objects) == 1]
    assert single and len(single) < len(lib.places)
    for pid in lib.places:
        assert (f"warning: place {pid} has one object: a stray trigger beside a copy of its "
                "picture" in printed) == (pid in single)


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys):
    write_inputs(tmp_path)
    rc = cli.main(["mark", "--map", str(tmp_path / "map.yaml"), "--candidates",
                   str(tmp_path / "cands.yaml"), "--fov", "2,14", "--angle", "60",
                   "--start", "0.05,0.05", "-o", str(tmp_path / "lib.yaml")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "kidnap_recovery mark: start" in err
    assert not (tmp_path / "lib.yaml").exists()


def test_broun_hall_candidates_mark_the_simulated_floor(tmp_path):
    """config/broun_hall: the planner's library is valid and covers every cell that can see a
    candidate; the places the world has keep Table 10's objects where the flood allows."""
    base = os.path.join(REPO, "config/broun_hall")
    grid = GridMap.load(os.path.join(base, "map.yaml"))
    c = Candidates.load(os.path.join(base, "candidates.yaml"))
    m = plan(grid, c, FOV, 0.6, (2.2, 1.5))  # §4.1's position 1: A is the first place
    check_properties(grid, c, m)
    assert m.report.places[0].id == "A"
    # M1-M3 face the office blocks' short walls: a door does not fit beside the trigger there
    assert set(m.report.unfit_candidates) == {"M1", "M2", "M3"}
    # (every object wholly in view as well as the trigger: 91.5 %, against 96.5 % with the
    # trigger alone)
    assert set(m.report.uncovered) == {NO_CANDIDATE, UNFIT} and m.report.coverage > 0.9
    assert m.report.rooms == {"368": ["F2", "F"]}
    out = tmp_path / "marked.yaml"
    m.library.save(str(out))
    lib = Library.load(str(out))  # images resolve relative to the new file
    assert lib.places["A"].objects == ("fiducial_1", "fire_alarm")
    assert lib.places["F"].second_marker is not None and lib.room_marker is not None


def test_a_place_covers_only_the_cells_that_see_its_objects_within_their_reach():
    """The vote needs every object: a cell that sees the trigger but not an object beside it
    (round a corner, or farther than SIFT matches it) does not count as seeing the place."""
    grid, c, start = rooms()
    hw = c.candidates["HW"]
    hung = marking._hung_objects(marking._segments(grid), c, hw)
    assert set(hung) == {"fire_alarm", "poster_1"}
    for pose in hung.values():  # beside the marker on its wall, facing the same way
        assert pose.yaw == pytest.approx(hw.marker.yaw, abs=0.05) and abs(pose.x - 0.2) < 0.1
        assert 0.1 < abs(pose.y - hw.marker.y) < 1.0
    trigger_only = visible_cells(grid, hw.marker, FOV)
    m = plan(grid, c, FOV, 0.6, start)
    assert 0 < len(m.visible["HW"]) <= len(np.intersect1d(trigger_only, np.flatnonzero(m.floor)))
    near = plan(grid, c, FOV, 0.6, start, reach={"poster_1": 5.0})
    cells = near.visible["HW"]
    assert 0 < len(cells) < len(m.visible["HW"])
    x, y = grid.cell_to_world(*np.unravel_index(cells, grid.data.shape))
    poster = hung["poster_1"]
    assert np.hypot(x - poster.x, y - poster.y).max() <= 5.0 + RES
    assert not plan(grid, c, FOV, 0.6, start, reach={"poster_1": 1.5}).visible["HW"].size


def test_the_plan_records_the_distances_it_counts_each_place_seen_from(tmp_path):
    """Each place's band: the field of view (a candidate's own, where it gives one), the far
    end brought in to the nearest reach of its objects; saved with the library and read back
    as the evaluation reads it."""
    grid, c, start = rooms()
    m = plan(grid, c, FOV, 0.6, start, reach={"poster_1": 5.0, "chair": 9.0})
    bands = {p.id: p.distance_m for p in m.report.places}
    assert bands["HW"] == (2.0, 5.0)  # poster_1's reach, not fire_alarm's (none: the fov's)
    assert bands["HE"] == (2.0, 14.0)
    assert bands["R1"] == (1.0, 9.0)  # its own fov, chair's reach
    out = tmp_path / "marked.yaml"
    m.library.save(str(out))
    assert marking.planned_distances(Library.load(str(out))) == bands


def test_a_place_is_counted_seen_no_farther_than_its_trigger_is_found():
    """The trigger's reach ends its places' bands and coverage as an object's does, a
    candidate's own field of view included; a trigger found no farther than the near end
    covers nothing."""
    grid, c, start = rooms()
    m = plan(grid, c, FOV, 0.6, start, reach={"chair": 9.0}, trigger_reach={"t": 7.0})
    bands = {p.id: p.distance_m for p in m.report.places}
    assert bands["HW"] == bands["HE"] == (2.0, 7.0) and bands["R1"] == (1.0, 7.0)
    assert m.library.extra["marking"]["trigger_reach"] == {"t": 7.0}
    full = plan(grid, c, FOV, 0.6, start)
    for cid in ("HW", "HE"):
        marker = c.candidates[cid].marker
        cells = m.visible[cid]
        assert 0 < len(cells) < len(full.visible[cid])
        x, y = grid.cell_to_world(*np.unravel_index(cells, grid.data.shape))
        assert np.hypot(x - marker.x, y - marker.y).max() <= 7.0 + RES
    blind = plan(grid, c, FOV, 0.6, start, trigger_reach={"t": 1.5})
    assert not blind.library.places and not any(v.size for v in blind.visible.values())


@pytest.mark.parametrize("record, key", [
    ({"id": "HW", "distance_m": [5.0, 2.0]}, "marking.places[0].distance_m"),
    ({"id": "HW", "distance_m": "far"}, "marking.places[0].distance_m"),
    ({"id": "HW", "distance_m": [2.0, float("inf")]}, "marking.places[0].distance_m"),
    ({"id": "nowhere", "distance_m": [2.0, 5.0]}, "marking.places[0].id"),
    ("HW", "marking.places[0]")])
def test_a_wrong_plan_record_is_one_line_naming_file_and_key(tmp_path, record, key):
    grid, c, start = rooms()
    m = plan(grid, c, FOV, 0.6, start)
    m.library.extra["marking"]["places"] = [record]
    out = tmp_path / "marked.yaml"
    m.library.save(str(out))
    with pytest.raises(InputError) as e:
        marking.planned_distances(Library.load(str(out)))
    assert str(e.value).startswith(f"{out}: {key}: ") and "\n" not in str(e.value)


def test_a_library_without_a_plan_record_has_no_planned_distances(tmp_path):
    grid, c, start = rooms()
    m = plan(grid, c, FOV, 0.6, start)
    for p in m.library.extra["marking"]["places"]:
        del p["distance_m"]  # planned before the record existed
    assert marking.planned_distances(m.library) == {}
    m.library.extra.clear()  # marked by hand
    assert marking.planned_distances(m.library) == {}


def test_each_trigger_is_its_own_branch():
    # Hallway and room triggers: the same objects under different triggers need no fiducial.
    grid, c, start = rooms()
    data = {"triggers": {t: {"width": 0.3, "height": 0.6} for t in ("hall", "room")},
            "room_marker": {"width": 0.3, "height": 0.3},
            "objects": {o: {"width": 0.2, "height": 0.2} for o in ("chair", "desk")},
            "fiducials": {"f1": {"width": 0.3, "height": 0.3}},
            "candidates": {}}
    for k, v in c.candidates.items():
        e = {"kind": v.kind, "marker": {"x": v.marker.x, "y": v.marker.y, "yaw": v.marker.yaw},
             "objects": ["chair", "desk"], "trigger": "room" if v.kind == "room" else "hall"}
        if v.second_marker:
            sm = v.second_marker
            e["second_marker"] = {"x": sm.x, "y": sm.y, "yaw": sm.yaw}
        data["candidates"][k] = e
    m = plan(grid, Candidates.from_dict(data, source="two.yaml"), FOV, 0.6, start)
    first_room = next(p for p in m.report.places if p.kind == "room")
    assert first_room.fiducials_added == () and first_room.min_distance is None
    assert {p.trigger for p in m.library.places.values()} == {"hall", "room"}
    # One trigger for all: the same room candidate now has to differ from the hallway place.
    for v in data["candidates"].values():
        v["trigger"] = "hall"
    m = plan(grid, Candidates.from_dict(data, source="one.yaml"), FOV, 0.6, start)
    assert not any(p.kind == "room" and p.fiducials_added == () for p in m.report.places)
    with pytest.raises(InputError) as e:
        del data["candidates"]["HW"]["trigger"]
        Candidates.from_dict(data, source="two.yaml")
    assert "candidates.HW.trigger: missing" in one_line(e)


def test_unknown_regions_block_sight_and_streaks_are_not_floor():
    """A SLAM map (slam_map.py): the planner does not see through the unmapped block, nor
    count the laser streak or the unreachable as floor; an unknown speck does not block."""
    from slam_map import BLOCK, ROOM, SPECK, STREAK_Y, slam_map

    grid = slam_map()
    spec = {"W": (ROOM[0], 1.75, E, ["a", "b"])}  # looks east straight at the block
    m = plan(grid, cands(spec), FieldOfView(0.5, 14.0, math.radians(20)), 0.6, (1.0, 4.0))
    x, y = grid.cell_to_world(*np.divmod(m.visible["W"], grid.width))
    assert ((x > BLOCK[0] - 0.2) & (x < BLOCK[0])).any()  # up to the block
    assert not ((x > BLOCK[2]) & (y > BLOCK[1] + 0.2) & (y < BLOCK[3] - 0.2)).any()  # not behind
    # the speck (a 0.1 m unknown square) hides nothing: cells just behind it are seen
    spec = {"S": (ROOM[0], SPECK[1] + 0.05, E, ["a", "b"])}
    m = plan(grid, cands(spec), FieldOfView(0.5, 14.0, math.radians(5)), 0.6, (1.0, 4.0))
    behind = np.ravel_multi_index(grid.world_to_cell(SPECK[0] + 0.5, SPECK[1] + 0.05),
                                  grid.data.shape)
    assert behind in set(m.visible["S"].tolist())
    streak = grid.world_to_cell(ROOM[2] + 1.0, STREAK_Y)
    assert grid.free[streak] and not m.floor[streak]
    assert m.report.free_cells == m.floor.sum() < grid.free.sum()
    assert set(m.report.not_floor) == {THIN}


def test_a_place_whose_objects_do_not_fit_on_its_wall_is_named(tmp_path):
    from slam_map import BLOCK, slam_map

    grid = slam_map()
    spec = {"B": (BLOCK[0], 1.75, W, ["wide_1", "wide_2"]),  # the block's 1.5 m west face
            "R": (0.0, 3.0, E, ["wide_1", "wide_2"])}  # the room's 6 m west wall
    c = cands(spec)
    c.objects.update({k: dataclasses.replace(v, width=1.0) for k, v in c.objects.items()})
    m = plan(grid, c, FOV, 0.6, (1.0, 4.0))
    assert list(m.library.places) == ["R"]
    assert "2.60 m along the wall" in m.report.unfit_candidates["B"]


def test_a_layout_object_reaching_round_a_corner_is_unfit():
    """A candidate's layout object must fit on its own wall, as `world` hangs it: the west
    wall ends at the room's north-west corner (y = 6)."""
    from slam_map import ROOM, slam_map

    grid = slam_map()
    corner = {"layout": {"poster": {"x": 0.0, "y": ROOM[3] - 0.2, "yaw": E}}}
    c = cands({"R": (0.0, 3.0, E, ["poster", "door"], corner),
               "S": (5.0, 0.0, N, ["poster", "bench"])})
    c.objects["poster"] = dataclasses.replace(c.objects["poster"], width=0.6)
    m = plan(grid, c, FOV, 0.6, (1.0, 4.0))
    assert "R" not in m.library.places and "S" in m.library.places
    assert "layout.poster" not in m.report.unfit_candidates["R"]  # the key is not the reason
    assert "reaches past the end of its wall" in m.report.unfit_candidates["R"]


def test_plot_labels_do_not_overlap_with_many_places():
    from kidnap_recovery.commands.mark import _Labels

    panel = np.full((600, 900, 3), 255, np.uint8)
    rng = np.random.default_rng(0)  # 48 places along the walls of a floor, some close together
    points = [(int(x), int(y)) for x, y in rng.uniform((20, 20), (880, 580), (48, 2))]
    labels = _Labels(panel, points)
    boxes = [labels.put(f"P{k}+fiducial_{k % 7}", p, 0.45, (0, 0, 0))
             for k, p in enumerate(points)]
    assert all(b is not None for b in boxes)  # every chosen place is labelled
    clear = [b for b in boxes if sum(_area(b, p) for p in boxes if p is not b) == 0]
    assert len(clear) == len(boxes), len(clear)
    # an optional label goes where there is room, or not at all
    for k, p in enumerate(points):
        box = labels.put(f"candidate_{k}", p, 0.35, (0, 0, 0), required=False)
        assert box is None or sum(_area(box, b) for b in boxes) == 0
        boxes.append(box or (0, 0, 0, 0))


def test_plot_labels_keep_off_the_markers_arrows():
    """Two markers by a corner, each arrow pointing where its label would go first (right):
    the labels go elsewhere, and every label stays clear of both arrows."""
    from kidnap_recovery.commands.mark import _Labels

    panel = np.full((200, 200, 3), 255, np.uint8)
    points, tips = [(100, 100), (112, 106)], [(122, 100), (134, 106)]
    arrows = list(zip(points, tips))
    labels = _Labels(panel, points, arrows)
    boxes = [labels.put(f"L{k}", p, 0.45, (0, 0, 0)) for k, p in enumerate(points)]
    arrow_boxes = [(min(a[0], b[0]), min(a[1], b[1]), max(a[0], b[0]), max(a[1], b[1]))
                   for a, b in arrows]
    assert all(_area(b, a) == 0 for b in boxes for a in arrow_boxes)


def _area(a, b):
    return max(0, min(a[2], b[2]) - max(a[0], b[0])) * max(0, min(a[3], b[3]) - max(a[1], b[1]))
