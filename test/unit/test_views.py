"""Campaign cases from any building: stray triggers on its own bare walls, off-centre lines in
front of its own places, the thesis's tables only in the thesis's building."""
import dataclasses
import math
import os

import numpy as np
import pytest

from kidnap_recovery.evaluation import EvaluationError
from kidnap_recovery.evaluation import views
from kidnap_recovery.evaluation.report import legend
from kidnap_recovery.gridmap import FREE
from kidnap_recovery.library import Library
from kidnap_recovery.sim.geometry import point_segment_distance
from kidnap_recovery.sim.world import World

from conftest import REPO

BUILDINGS = ("broun_hall", "atrium_hall")


@pytest.fixture(scope="module", params=BUILDINGS)
def building(request):
    base = os.path.join(REPO, "config", request.param)
    world = World.load(os.path.join(base, "world.yaml"))
    return world, Library.load(os.path.join(base, "library.yaml")), world.to_gridmap()


def strays(cases):
    return [c for c in cases if c.place is None]


def test_stray_triggers_hang_on_bare_walls_of_the_building(building, tmp_path):
    world, library, grid = building
    cases = views.adversarial_cases(world, library, str(tmp_path), grid)
    assert len(strays(cases)) == 5
    sets = [set(p.objects) for p in library.places.values()]
    for c in strays(cases):
        for o in [c.target] + c.objects:  # on a wall line of this world
            assert point_segment_distance(o.x, o.y, world.segments.T).min() <= views.ON_WALL
        ahead = np.arange(0.3, views.ROOM_IN_FRONT, 0.05)
        n = c.target.normal
        assert np.all(grid.value_at(c.target.x + ahead * n[0], c.target.y + ahead * n[1]) == FREE)
        # nothing of the building's own hangs there
        assert all(math.hypot(o.x - c.target.x, o.y - c.target.y) >= views.BARE_RADIUS
                   or abs(o.yaw - c.target.yaw) > 0.1 for o in world.objects)
        labels = {o.label for o in c.objects if o.label}
        assert not any(s <= labels for s in sets), c.name  # never a whole place's set
    lookalikes = [c for c in cases if c.place is not None and "look-alike" in c.name]
    assert len(lookalikes) == 1


def test_twins_are_places_under_a_symmetry_of_the_floor(building):
    world, library, grid = building
    sites = views.stray_sites(world, library, grid)
    assert len(sites) == 3 and all(s.why == "twin" for s in sites)
    for s in sites:
        m = library.places[s.place].marker
        images = [(c + mat @ (np.array([m.x, m.y]) - c)) for _, mat, c in
                  views.floor_symmetries(world)]
        assert min(math.hypot(*(p - [s.x, s.y])) for p in images) < 1e-6


def test_broun_hall_keeps_the_issue_10_cases(tmp_path):
    base = os.path.join(REPO, "config", "broun_hall")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "library.yaml"))
    cases = strays(views.adversarial_cases(world, library, str(tmp_path)))
    where = [(c.target.x, c.target.y, sorted(round(o.x, 2) for o in c.objects)) for c in cases]
    assert where == [(15.0, 0.0, []), (15.0, 0.0, [15.8]), (15.0, 0.0, [14.15, 15.8]),
                     (1.5, 0.0, [2.4]), (28.5, 0.0, [27.6, 29.3])]
    assert all(c.target.yaw == math.pi / 2 for c in cases)


def test_without_twins_strays_go_to_the_barest_walls(monkeypatch, tmp_path):
    base = os.path.join(REPO, "config", "atrium_hall")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "library.yaml"))
    monkeypatch.setattr(views, "floor_symmetries", lambda w: [])  # a building with no symmetry
    grid = world.to_gridmap()
    sites = views.stray_sites(world, library, grid)
    assert len(sites) == 3 and all(s.why == "bare wall" for s in sites)
    for a in sites:
        assert min(math.hypot(o.x - a.x, o.y - a.y) for o in world.objects) >= 2.0
    assert len(strays(views.adversarial_cases(world, library, str(tmp_path), grid))) == 5


def test_a_site_the_campaign_cannot_view_is_passed_over(building, tmp_path):
    """stray_sites' `seen`: a site whose stray trigger and pictures no kidnap pose views (an
    aisle the robot does not fit in) gives way to the next one, whose case views them."""
    world, library, grid = building
    first = views.stray_sites(world, library, grid)
    asked = []

    def seen(case):
        asked.append(case)
        return (case.target.x, case.target.y) != (first[0].x, first[0].y)
    sites = views.stray_sites(world, library, grid, seen=seen)
    assert len(sites) == 3 and (first[0].x, first[0].y) not in [(s.x, s.y) for s in sites]
    assert [(s.x, s.y) for s in sites[:2]] == [(s.x, s.y) for s in first[1:]]
    case = asked[0]  # the first site's trigger, with its place's pictures at their offsets
    assert case.place is None and case.target.id == "stray_trigger_0"
    assert len(case.objects) == len(library.places[first[0].place].objects)


def test_lookalike_of_a_photograph_is_its_mirror_image(tmp_path):
    import cv2

    world = World.load(os.path.join(REPO, "config", "atrium_hall", "world.yaml"))
    moon = next(o for o in world.objects if o.label == "moon")
    fake = cv2.imread(views.lookalike_texture(str(tmp_path), moon, 1))
    assert np.array_equal(fake, cv2.flip(cv2.imread(moon.texture), 1))


def test_offcentre_lines_in_front_of_the_buildings_places(building):
    world, library, grid = building
    ids = views.offcentre_places(world, library, grid, 8.0, (0.0, 0.2, 0.5, 1.0))
    if views.is_thesis_library(library):
        assert "B" in ids and "F" not in ids  # room 368 is 6 m deep
    else:
        assert "room_201" not in ids and len(ids) >= 6
    with pytest.raises(EvaluationError, match="no place has a free line 40 m"):
        views.offcentre_places(world, library, grid, 40.0, (0.0, 1.0))


def test_only_the_thesis_library_is_the_thesis_building(building):
    world, library, _ = building
    assert views.is_thesis_library(library) == (world.name == "broun_hall_west_wing_3f")


def test_the_plot_legend_wraps_many_long_place_ids():
    labels = [f"hallway_{k}_by_the_long_wall" for k in range(40)]
    strip = legend(900, labels, [(0, 0, 0)] * 40)
    assert strip.shape[1] == 900 and strip.shape[0] > 8 * 22  # many rows
    ink = np.where((strip < 200).any(axis=2).any(axis=0))[0]
    assert ink.max() < 900 - 6  # nothing runs off the right edge


def test_a_case_has_a_place_to_name_only_when_what_shows_singles_it_out(tmp_path):
    base = os.path.join(REPO, "config", "broun_hall")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "library.yaml"))
    cases = {c.name: c for c in views.adversarial_cases(world, library, str(tmp_path))}
    told = {name: views.answerable(c, library) for name, c in cases.items()}
    assert told["A without fire_alarm"] is False  # fiducial_1 alone: C's too
    assert told["A without fiducial_1"] is False  # the fire alarm alone: B's and E's too
    assert told["B without door"] is True  # the extinguisher is B's alone
    assert told["E without fire_alarm"] is True  # poster 2 is E's alone
    assert not any(told[c.name] for c in strays(cases.values()))
    assert all(views.answerable(views.place_case(world, p), library) for p in library.places)
    # a person in front hides a picture as the paper covers it; hiding the trigger, everything
    a, b = views.place_case(world, "A"), views.place_case(world, "B")
    assert views.answerable(a, library, {"A_fire_alarm"}) is False
    assert views.answerable(b, library, {"B_door"}) is True
    assert views.answerable(b, library, {b.target.id}) is False


def test_where_strays_may_hang_a_twinned_place_needs_more_pictures_showing_than_gone(tmp_path):
    """Broun Hall's hallway is the same under a half turn: a stray trigger at E's twin with
    poster 2 shows the camera and the laser what E shows with its fire alarm covered."""
    base = os.path.join(REPO, "config", "broun_hall")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "library.yaml"))
    twinned = views.twinned_places(world, library, world.to_gridmap())
    assert twinned == {"A", "B", "C", "D", "E", "F"}  # F's room: its far wall, seen both ways
    cases = {c.name: c for c in views.adversarial_cases(world, library, str(tmp_path))}
    told = {name: views.answerable(c, library, (), twinned) for name, c in cases.items()}
    assert told["E without fire_alarm"] is False and told["D without door"] is False
    assert told["B without door"] is True  # two of its three pictures show
    assert all(told[f"F without {o}"] for o in library.places["F"].objects)  # 3 of 4 show
    assert not any(told[c.name] for c in strays(cases.values()))
    # nothing is gone at a place itself; a person in front is no absence
    assert all(views.answerable(views.place_case(world, p), library, (), twinned)
               for p in library.places)
    assert views.answerable(views.place_case(world, "E"), library, {"E_fire_alarm"}, twinned)


def test_strays_in_a_building_traced_from_its_map_face_the_floor_and_are_seen(tmp_path):
    """Walls `world` traces from a map have both faces a cell or two apart: a picture on the
    far face facing the wall's back left the floor beyond it free in the grid, and the campaign
    stopped at "no pose 2.0-8.0 m ... sees it" (the marked Broun Hall's L6 bare wall)."""
    from kidnap_recovery.gridmap import GridMap
    from kidnap_recovery.sim.geometry import cast_rays
    from kidnap_recovery.sim.simulation import Simulation

    base = os.path.join(REPO, "config", "broun_hall_marked")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "world_library.yaml"))
    grid = GridMap.load(os.path.join(base, "map.yaml"))
    rng = np.random.default_rng(1)
    for c in strays(views.adversarial_cases(world, library, str(tmp_path), grid)):
        t = c.target
        hit, _, _ = cast_rays(np.array([t.x, t.y]) + 0.01 * t.normal, t.normal, world.segments)
        assert hit[0] >= views.ROOM_IN_FRONT, c.name
        views.sample_in_view(rng, Simulation(c.world), grid, c, distance=(2.0, 8.0))


def test_the_error_plot_takes_a_stray_trigger_trial_recovered_from_a_real_place_in_view():
    from kidnap_recovery.evaluation.report import plot_errors
    base = {"outcome": "recovered", "distance_true_m": 3.0, "position_error_m": 0.02,
            "heading_error_deg": 0.3}
    records = [dict(base, true_place="A", place="A"), dict(base, true_place="", place="L6")]
    assert plot_errors(records).shape[1] == 900  # L6 has a colour of its own


def test_a_twin_is_any_wall_spot_where_the_laser_sees_the_same_in_front_of_it():
    """Marked Broun Hall: F2's trigger on the south wall of a room the same both ways; L7's at a
    stretch of hallway like L1's. Not twins of the floor's symmetries (the building is not the
    same under a half turn there), yet a stray trigger at the room's north wall shows the
    laser what F2 shows: F2 with its desk gone has no place to name. Behind the wall, which
    the laser does not see, is not compared."""
    from kidnap_recovery.gridmap import GridMap
    base = os.path.join(REPO, "config", "broun_hall_marked")
    world = World.load(os.path.join(base, "world.yaml"))
    library = Library.load(os.path.join(base, "world_library.yaml"), check_images=False)
    grid = GridMap.load(os.path.join(base, "map.yaml"))
    assert {"F2", "L7"} <= views.twinned_places(world, library, grid)
    f2 = views.place_case(world, "F2")
    without_desk = dataclasses.replace(f2, objects=[o for o in f2.objects if o.label != "desk"])
    assert not views.answerable(without_desk, library, (), views.twinned_places(
        world, library, grid))
    assert views.answerable(without_desk, library)  # where no stray may hang
    # a spot is no twin of itself (nor of the wall next to it: BARE_RADIUS)
    trig = f2.target
    spots = views._wall_spots(world, grid, views.TWIN_STEP)
    near = np.hypot(spots[:, 0] - trig.x, spots[:, 1] - trig.y) < views.BARE_RADIUS
    assert not views._twin_along_the_walls(grid, np.array([trig.x, trig.y]),
                                           np.asarray(trig.normal, float), spots[near])
