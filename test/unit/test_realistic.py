"""The realistic profile's perturbations (each seeded, reproducible and switchable off), the
simulated mapping run's map against the world's, and the fiducial peer."""
import dataclasses
import json
import math
import os
import tempfile

import numpy as np
import pytest

from kidnap_recovery.cli import main
from kidnap_recovery.errors import InputError
from kidnap_recovery.evaluation import Evaluation, fiducial, summarize, views
from kidnap_recovery.evaluation.realistic import (MAPPING_CLEARANCE, PARTS, Profile,
                                                  _mapping_stops, load_profiles, map_difference,
                                                  mapping_run)
from kidnap_recovery.gridmap import FREE, OCCUPIED
from kidnap_recovery.library import PoseSigma
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.sim.geometry import point_segment_distance
from kidnap_recovery.sim.simulation import Simulation

from conftest import REPO

WORLD = os.path.join(REPO, "config/broun_hall/world.yaml")
LIB = os.path.join(REPO, "config/broun_hall/library.yaml")


def setup(world, library, parts, seed=3, asset_dir=None, **clutter):
    """The Setup of these parts; clutter: sizes of the clutter part that replace the file's."""
    profile = Profile.named("ideal", parts)
    sizes = dict(profile.sizes, clutter=dict(profile.sizes["clutter"], **clutter))
    profile = dataclasses.replace(profile, sizes=sizes)
    return profile.apply(world, library, world.camera, seed, asset_dir)  # only relief writes


def test_the_profiles_file_names_every_part():
    sizes, profiles = load_profiles()
    assert profiles["ideal"] == () and profiles["realistic"] == PARTS
    assert set(sizes) == set(PARTS)


def test_ideal_changes_nothing(world, library):
    s = setup(world, library, [])
    assert s.camera is world.camera and s.render_camera is world.camera
    assert s.mount == world.camera_mount and s.world is world
    assert s.map_world is None and not s.figures and not s.lamps and s.lighting is None
    assert np.array_equal(s.gridmap().data, world.to_gridmap().data)
    # the library's poses are the world's, and it says so (σ 0); the map's error is none
    assert not _marker_offsets(s.library, library).any()
    exact = PoseSigma(0.0, 0.0, 0.0, 0.0)
    assert all(p.marker.sigma == exact for p in s.library.places.values())
    assert s.library.places["F"].second_marker.sigma == exact
    assert s.map_sigma() == 0.0


def test_ideal_keeps_a_surveyed_marker_sigma(world, library):
    own = PoseSigma(0.01, 0.02, 0.003)
    place = library.places["A"]
    surveyed_lib = dataclasses.replace(library, places=dict(
        library.places, A=dataclasses.replace(place, marker=dataclasses.replace(
            place.marker, sigma=own))))
    assert setup(world, surveyed_lib, []).library.places["A"].marker.sigma == own


def _marker_offsets(lib, library):
    return np.array([[p.marker.x - library.places[k].marker.x,
                      math.degrees(p.marker.yaw - library.places[k].marker.yaw)]
                     for k, p in lib.places.items()])


def test_survey_moves_markers_by_its_sizes_and_is_seeded(world, library):
    a, b = setup(world, library, ["survey"]), setup(world, library, ["survey"])
    off = _marker_offsets(a.library, library)
    assert np.array_equal(off, _marker_offsets(b.library, library))  # the same seed
    assert np.all(off != 0) and np.all(np.abs(off[:, 0]) < 0.15) and np.all(np.abs(off[:, 1]) < 10)
    assert a.library.places["F"].second_marker != library.places["F"].second_marker
    # and the library states the survey's σ, the recovery's covariance holds it
    sizes = a.profile.sizes["survey"]
    assert a.library.places["A"].marker.sigma == PoseSigma(
        sizes["sigma_xy"], sizes["sigma_xy"], math.radians(sizes["sigma_yaw_deg"]),
        sizes["sigma_z"])
    other = setup(world, library, ["survey"], seed=4)
    assert not np.array_equal(off, _marker_offsets(other.library, library))
    # the world (the truth) keeps its markers; the other parts are off
    assert a.world is world and a.camera is world.camera


def _layout_offsets(lib, library):
    return np.array([[o.x - library.places[k].layout[oid].x, o.z - library.places[k].layout[oid].z,
                      math.degrees(o.yaw - library.places[k].layout[oid].yaw)]
                     for k, p in lib.places.items() for oid, o in (p.layout or {}).items()])


def test_survey_moves_the_layouts_objects_on_their_own_stream(world, library):
    a = setup(world, library, ["survey"])
    off = _layout_offsets(a.library, library)
    assert len(off) >= 5 and np.all(off != 0) and np.all(np.abs(off) < [0.15, 0.1, 10])
    assert np.array_equal(off, _layout_offsets(setup(world, library, ["survey"]).library, library))
    # an object several places hold was measured once: the same pose in each
    shared = {}
    for p in a.library.places.values():
        for oid, o in (p.layout or {}).items():
            truth = next(q.layout[oid] for q in library.places.values()
                         if q.layout and oid in q.layout and q.layout[oid] == library.places[
                             p.id].layout[oid])
            shared.setdefault((oid, truth), set()).add(o)
    assert all(len(poses) == 1 for poses in shared.values())
    # off with zero sizes, and the markers' draws the same either way
    profile = Profile.named("ideal", ["survey"])
    still = dataclasses.replace(profile, sizes=dict(profile.sizes, survey=dict(
        profile.sizes["survey"], layout_sigma_xy=0.0, layout_sigma_z=0.0,
        layout_sigma_yaw_deg=0.0))).apply(world, library, world.camera, 3)
    assert not np.any(_layout_offsets(still.library, library))
    assert np.array_equal(_marker_offsets(still.library, library),
                          _marker_offsets(a.library, library))


def test_calibration_gives_the_recovery_another_camera(world, library):
    s, again = setup(world, library, ["calibration"]), setup(world, library, ["calibration"])
    cam, true = s.camera, world.camera
    assert (cam.fx, cam.cx, s.mount) == (again.camera.fx, again.camera.cx, again.mount)
    assert 0 < abs(cam.fx / true.fx - 1) <= 0.02 and 0 < abs(cam.cy - true.cy) <= 10
    assert not np.any(cam.distortion) and np.any(s.render_camera.distortion)
    assert s.mount != world.camera_mount
    assert not _marker_offsets(s.library, library).any()  # the survey is not this part
    # the frames are rendered through the lens: straight walls bend
    sim = s.simulation(world, seed=1)
    plain = Simulation(world, seed=1)
    pose = (6.5, 1.5, math.pi)
    diff = np.abs(sim.renderer.render_clean(pose).astype(int)
                  - plain.renderer.render_clean(pose).astype(int))
    assert diff[:40].mean() > 2 * diff[300:420, 560:720].mean()  # the edges move, the centre not


def test_mapping_run_map_differs_from_the_worlds_as_listed(world, library):
    s = setup(world, library, ["mapping"])
    mapped, truth = s.gridmap(), world.to_gridmap()
    assert np.array_equal(mapped.data, setup(world, library, ["mapping"]).gridmap().data)
    d = map_difference(mapped, truth)
    assert 0.03 < d["wall_cells_missing"] < 0.4  # dotted walls
    assert 0.02 < d["free_cells_unknown"] < 0.3  # behind furniture, out of reach
    assert d["free_cells_occupied"] > 0.001  # the furniture
    # room 368's door (open in the world) was closed when mapped: a wall across the doorway
    r, c = mapped.world_to_cell(np.full(5, 27.0), np.linspace(11.7, 12.3, 5))
    door = mapped.data[r[:, None], c[:, None] + np.arange(-1, 2)]
    assert np.mean(np.any(door == OCCUPIED, axis=1)) >= 0.6
    assert not np.any(truth.data[r, c] == OCCUPIED)
    # the furniture is in the robot's world (the laser sees it), not drawn by the camera
    assert len(s.world.segments) > len(world.segments) and s.figures == []
    no_range = mapping_run(s.map_world, np.random.default_rng(0),
                           dict(s.profile.sizes["mapping"], dropout=0.0, range_sigma=0.0,
                                pose_sigma=0.0, spacing=1.0, beams=720))
    assert (map_difference(no_range, truth)["wall_cells_missing"]
            < d["wall_cells_missing"])  # the run's sizes make the difference


def test_mapping_run_stops_in_every_block_the_robot_can_stand_in(world, library):
    grid, spacing = world.to_gridmap(), 2.5
    stops = _mapping_stops(world, grid, np.random.default_rng(3), spacing)
    assert np.min(point_segment_distance(stops[:, 0:1], stops[:, 1:2], world.segments.T),
                  axis=1).min() > MAPPING_CLEARANCE
    rows, cols = np.nonzero(grid.data == FREE)
    x, y = grid.cell_to_world(rows, cols)
    standable = np.min(point_segment_distance(x[:, None], y[:, None], world.segments.T),
                       axis=1) > MAPPING_CLEARANCE + 2 * grid.resolution
    blocks = {(int(a // spacing), int(b // spacing)) for a, b in zip(x[standable], y[standable])}
    visited = {(int(a // spacing), int(b // spacing)) for a, b in stops}
    assert blocks <= visited and len(stops) == len(visited)
    again = _mapping_stops(world, grid, np.random.default_rng(4), spacing)
    assert not np.allclose(again, stops)  # drawn anywhere in a block, not at one corner


def test_mapping_run_states_its_walls_error(world, library):
    s = setup(world, library, ["mapping"])
    grid, sigma = s.gridmap(), s.map_sigma()
    assert sigma.shape == grid.data.shape
    walls = np.isfinite(sigma)
    assert walls[grid.data == OCCUPIED].all() and not walls[grid.data != OCCUPIED].all()
    pose_sigma = s.profile.sizes["mapping"]["pose_sigma"]
    # a stretch of wall is mapped by several stops: less than one stop's error, more than none
    rms = math.sqrt(np.mean(sigma[walls] ** 2))
    assert pose_sigma / 4 < rms < pose_sigma and sigma[walls].max() > rms
    assert np.array_equal(mapping_run(s.map_world, np.random.default_rng(s.map_seed),
                                      s.profile.sizes["mapping"]).data, grid.data)
    exact = mapping_run(s.map_world, np.random.default_rng(s.map_seed),
                        dict(s.profile.sizes["mapping"], pose_sigma=0.0), with_sigma=True)[1]
    # a wall mapped from exact poses is still only known to within the cell its returns fell in
    assert np.nanmax(exact) == pytest.approx(grid.resolution / math.sqrt(12), rel=1e-6)


def test_clutter_is_seen_by_the_laser_and_the_camera(world, library):
    s = setup(world, library, ["clutter"], walking=0.0, restand=False)
    assert len(s.figures) == 8 + 2 * len(library.places) and not s.walkers
    assert np.array_equal(s.world.segments,
                          setup(world, library, ["clutter"], walking=0.0,
                                restand=False).world.segments)
    assert s.gridmap().data.tobytes() == world.to_gridmap().data.tobytes()  # the map lacks it
    person = s.figures[-1]
    trigger = next(o for o in world.objects if o.label == "trigger" and o.place == "F")
    # behind the person, looking at the trigger: the laser hits the legs, the camera sees them
    pose = behind(person, trigger)
    *back, yaw = pose
    sim, plain = s.simulation(s.world, seed=1), Simulation(world, seed=1)
    assert np.min(s.world.laser.true_ranges(s.world.segments, pose)[240:274]) < 1.6
    img, ref = sim.renderer.render_clean(pose), plain.renderer.render_clean(pose)
    assert np.abs(img[200:500, 600:680].astype(int) - ref[200:500, 600:680]).mean() > 20
    # the share of the trigger the person hides (views.hidden_pictures, the field of view)
    assert sim.renderer.hidden(pose, trigger) > 0.5
    assert sim.renderer.hidden((*back, yaw + math.pi), trigger) == 0.0  # behind the camera
    # the camera sees the trigger past the legs (the person covers part of it, in the frame):
    # in view for naming its place, though rays against the laser's world meet the legs
    assert trigger in views.triggers_in_view(sim.renderer, pose, threshold=0.01)
    assert (views.in_view(sim.renderer, s.world.segments, pose, trigger)
            < views.in_view(sim.renderer, sim.renderer.world.segments, pose, trigger))


def behind(person, picture, distance=1.5):
    """The pose `distance` m behind a person, looking past them at a picture."""
    away = np.array([person.x - picture.x, person.y - picture.y])
    x, y = np.array([person.x, person.y]) + distance * away / np.hypot(*away)
    return x, y, math.atan2(person.y - y, person.x - x)


def test_a_trigger_a_person_stands_in_front_of_leaves_no_place_to_name(world, library,
                                                                      tmp_path):
    profile = Profile.named("ideal", ["clutter"])
    profile = dataclasses.replace(profile, sizes=dict(
        profile.sizes, clutter=dict(profile.sizes["clutter"], walking=0.0, restand=False)))
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path), profile=profile)
    case = views.place_case(ev.world, "F")
    pose = behind(ev.setup.figures[-1], case.target)
    sim = ev.sim(ev.world, "random")
    walls = world.segments  # the legs in ev.world's are full height to in_view
    assert views.in_view(sim.renderer, walls, pose, case.target) >= 0.999
    cover = views.Cover(sim.renderer, pose)
    assert views.in_view(sim.renderer, walls, pose, case.target, cover) < 0.5
    assert case.target.id in views.hidden_pictures(cover, case)
    assert views.answerable(case, library)
    assert not views.answerable(case, library, {case.target.id})
    # a trial there finds no trigger, and that is the right answer: none to name, not in view
    ev.kidnap = lambda *_: (case, pose, sim.scan_at(pose, np.random.default_rng(0)), {})
    r = ev.trial("random", 0, ev.recoverer())
    assert r["status"] == "no_trigger" and r["trigger_hidden"] > 0.5
    assert r["answerable"] is False and r["in_view"] is False
    s = summarize([r])
    assert s["answerable"] == 0 and s["right_answer_rate"] == 1.0


def test_walking_people_move_between_kidnaps_and_are_seen_where_they_are(world, library):
    s = setup(world, library, ["clutter"], walking=1.0)
    assert len(s.figures) == 8 and len(s.walkers) == 2 * len(library.places)
    assert [w.a for w in s.walkers] == [w.a for w in setup(world, library, ["clutter"],
                                                           walking=1.0).walkers]  # seeded
    lengths = [np.hypot(*np.subtract(w.b, w.a)) for w in s.walkers]
    assert max(lengths) <= 6.0 + 1e-9 and np.median(lengths) > 1.0
    walker = s.walkers[int(np.argmax(lengths))]
    a, b = np.array(walker.a), np.array(walker.b)
    # to and fro: the whole way there and back takes 2 length / speed
    period = 2 * np.hypot(*(b - a)) / walker.speed
    assert walker.at(0.0) == pytest.approx(walker.at(period))
    assert np.hypot(*np.subtract(walker.at(0.0), walker.at(period / 2))) > 0.5
    # the laser sees the legs where the walker is now (from 1.5 m off its path's middle), and
    # the camera its figure; between two kidnaps it walks on
    sim = s.simulation(s.world, seed=1)
    mid = (a + b) / 2
    side = np.array([-(b - a)[1], (b - a)[0]]) / np.hypot(*(b - a))
    pose = (*(mid + 1.5 * side), math.atan2(-side[1], -side[0]))
    sim.kidnap(pose)
    laser = s.world.laser
    places = []
    for _ in range(5):
        ranges = np.asarray(sim.scan_at(pose, np.random.default_rng(0)))
        x, y = walker.at(sim.clock)
        places.append((x, y))
        leg = np.array([x + 0.12, y]) - pose[:2]  # a beam at the middle would pass between
        k = int(np.argmin(np.abs(wrap(np.asarray(laser.angles) + laser.yaw + pose[2]
                                      - math.atan2(leg[1], leg[0])))))
        assert ranges[k] < np.hypot(*leg) + 0.1
        sim.image(pose)
        assert (x, y) in [(f.x, f.y) for f in sim.renderer.crowd]
    assert np.ptp(np.array(places), axis=0).max() > 0.5
    # the map lacks them, and the robot's world (the bumper's, the in-view checks') too
    assert len(s.world.segments) == len(setup(world, library, ["clutter"],
                                              people_per_place=0).world.segments)


def test_a_kidnap_is_the_same_whatever_the_recoveries_before_it_took(world, library):
    """Kidnap k meets the walkers where k alone puts them, and draws the robot's and the
    camera's noise from its own streams: a run whose first recovery turned and waited a while
    sees the second kidnap as one that did not."""
    s = setup(world, library, ["clutter"], walking=1.0)
    pose = (6.5, 1.5, math.pi)

    def second_kidnap(wait):
        sim = s.simulation(s.world, seed=1)
        sim.kidnap(pose)
        sim.scan_at(pose, np.random.default_rng(0))
        sim.image()  # a run's first frame draws the webcam's noise fields, once
        for _ in range(wait):  # the first recovery turns, drives, waits for people to pass
            sim.step(0.0, 0.5, 0.1)
            sim.scan()
            sim.image()
        sim.kidnap(pose)
        first = np.asarray(sim.scan_at(pose, np.random.default_rng(1)))
        return first, sim.positions(pose), np.asarray(sim.scan()), sim.image()

    quick, slow = second_kidnap(0), second_kidnap(40)
    assert np.array_equal(quick[0], slow[0]) and quick[1] == slow[1]
    assert np.array_equal(quick[2], slow[2]) and np.array_equal(quick[3], slow[3])


def test_standing_people_are_drawn_again_at_each_kidnap(world, library):
    s = setup(world, library, ["clutter"], walking=0.0)
    assert len(s.figures) == 8 and s.standing is not None  # the boxes; the people are the crowd's
    pose = (6.5, 1.5, math.pi)

    def kidnaps(n):
        sim = s.simulation(s.world, seed=1)
        out = []
        for _ in range(n):
            sim.scan_at(pose, np.random.default_rng(0))
            out.append(list(sim.standing_now))
        return sim, out

    sim, drawn = kidnaps(3)
    assert drawn == kidnaps(3)[1]  # seeded
    assert drawn[0] != drawn[1] != drawn[2]
    assert all(len(d) == 2 * len(library.places) for d in drawn)  # walking 0: all stand
    assert min(np.hypot(x - pose[0], y - pose[1]) for d in drawn for x, y in d) >= 0.58
    # the laser sees the last kidnap's legs, the camera their figures
    x, y = drawn[-1][0]
    assert np.min(point_segment_distance(x, y, sim.segments(pose).T)) < 0.1
    sim.image(pose)
    assert (x, y) in [(f.x, f.y) for f in sim.renderer.crowd]


def test_lighting_darkens_and_tints(world, library):
    s = setup(world, library, ["lighting"])
    assert s.lamps and s.lamps == setup(world, library, ["lighting"]).lamps
    pose = (6.5, 1.5, math.pi)
    img = s.simulation(world, seed=1).renderer.render_clean(pose).astype(float)
    ref = Simulation(world, seed=1).renderer.render_clean(pose).astype(float)
    assert img.mean() < 0.8 * ref.mean()
    assert img[..., 2].mean() / img[..., 0].mean() > ref[..., 2].mean() / ref[..., 0].mean()


def test_parts_draw_from_their_own_streams(world, library):
    """Switching one part on does not change what another draws."""
    both, alone = setup(world, library, ["survey", "calibration"]), setup(world, library,
                                                                          ["calibration"])
    assert both.camera.fx == alone.camera.fx and both.mount == alone.mount


def test_bad_profiles_and_parts(tmp_path):
    with pytest.raises(InputError, match="--perturb: unknown part 'fog'"):
        Profile.named("ideal", ["fog"])
    with pytest.raises(InputError, match="no profile 'best'"):
        Profile.named("best")
    bad = tmp_path / "p.yaml"
    bad.write_text("parts: {}\nprofiles: {ideal: [], realistic: []}\n")
    with pytest.raises(InputError, match=r"p.yaml: parts.survey: missing"):
        load_profiles(str(bad))


def test_a_realistic_evaluation_on_a_few_trials(tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["evaluate", "--world", WORLD, "--library", LIB, "--trials", "6", "--seed", "2",
                 "--out", str(out), "--profile", "realistic"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["settings"]["profile"]["name"] == "realistic"
    assert set(s["settings"]["profile"]["parts"]) == set(PARTS)
    assert "--profile realistic" in s["settings"]["command"]
    assert s["trials"] == 6 and s["recognition_rate"] >= 0.5  # not broken by the troubles
    # seed 2 puts people in front of A's trigger and C's door: fewer trials have a place to name
    assert s["answerable"] < s["trials"]
    assert "trials with a place to name" in (out / "report.md").read_text()
    assert "trigger_hidden" in (out / "trials.csv").read_text().splitlines()[0]
    assert "random (realistic)" in capsys.readouterr().out
    assert main(["evaluate", "--world", WORLD, "--library", LIB, "--trials", "2", "--seed", "2",
                 "--out", str(out), "--perturb", "survey,fog"]) == 2


def test_the_fiducial_campaign_runs_both_on_the_same_frames(world, library, tmp_path):
    ev = Evaluation(world, library, seed=5, asset_dir=str(tmp_path))
    recs = ev.run("fiducial", 4)
    assert [r["case"] for r in recs] == list(library.places)[:4]
    for r in recs:
        assert r["peer_time_s"] > 0 and r["peer_outcome"] in ("recovered", "wrong_id", "failure")
    found = [r for r in recs if r["peer_outcome"] == "recovered"]
    assert found and all(r["peer_position_error_m"] is not None for r in found)
    # far from a 0.16 m tag the peer's pose can be far off: counted confidently wrong
    assert all(r["peer_confidently_wrong"] == (r["peer_position_error_m"] > 0.5
                                               or r["peer_heading_error_deg"] > 10)
               for r in found)
    block = fiducial.side_by_side(recs)
    assert block["trials"] == 4 and block["time_per_frame_s"]["ratio"] > 0
    # the same kidnaps as the random campaign's
    again = Evaluation(world, library, seed=5, asset_dir=str(tmp_path)).run("random", 4)
    assert [(r["true_x"], r["true_y"]) for r in again] == [(r["true_x"], r["true_y"])
                                                            for r in recs]


def test_the_peer_locates_the_robot_from_a_clean_frame(world, library, tmp_path):
    tags = fiducial.tags(world, library, str(tmp_path))
    tagged = dataclasses.replace(world, objects=world.objects + list(tags.values()))
    sim = Simulation(tagged, seed=1, effects=False)
    peer = fiducial.TagPeer(tags, world.camera, world.camera_mount)
    pose = (27.0, 1.6, -0.05)  # 3 m in front of B
    tag_id, est, _ = peer.locate(sim.renderer.render_clean(pose))
    assert tag_id == list(library.places).index("B")
    assert math.hypot(est[0] - pose[0], est[1] - pose[1]) < 0.1
    assert abs(math.degrees(est[2] - pose[2])) < 1.0
    assert fiducial.peer_scores((tag_id, est, 0.01), pose, {tag_id + 1})["peer_outcome"] == \
        "wrong_id"


def test_relief_folds_the_listed_pictures_out_of_the_wall(world, library, tmp_path):
    s = setup(world, library, ["relief"], asset_dir=str(tmp_path))
    labels = set(s.profile.sizes["relief"]["objects"])
    halves = [o for o in s.world.objects if o.label in labels]
    assert len(halves) == 2 * sum(o.label in labels for o in world.objects)
    again = setup(world, library, ["relief"], asset_dir=str(tmp_path))
    assert [(o.id, o.yaw) for o in halves] == [(o.id, o.yaw) for o in again.world.objects
                                               if o.label in labels]
    fold = math.radians(s.profile.sizes["relief"]["fold_deg"])
    for o in world.objects:
        if o.label in labels:
            left, right = (s.world.object(f"{o.id}_{k}") for k in ("left", "right"))
            turns = sorted(abs(math.remainder(h.yaw - o.yaw, 2 * math.pi)) for h in (left, right))
            assert turns == pytest.approx([0.0, fold])  # one half on the wall, one turned out
            assert left.width == right.width == o.width / 2
    assert setup(world, library, []).world.objects == world.objects


def test_pictures_cut_without_a_directory_given_go_to_a_temporary_one(world, library, tmp_path,
                                                                        monkeypatch):
    work, temp = tmp_path / "work", tmp_path / "temp"
    work.mkdir(), temp.mkdir()
    monkeypatch.chdir(work)  # not into the working directory (a checkout, say)
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    halves = [o for o in setup(world, library, ["relief"]).world.objects
              if o.id.endswith("_left")]
    assert halves and all(os.path.isfile(o.texture) and o.texture.startswith(str(temp))
                          for o in halves)
    assert Evaluation(world, library).asset_dir.startswith(str(temp))
    assert os.listdir(work) == []


def test_a_walker_steps_round_the_robot_never_through_it(world):
    from kidnap_recovery.evaluation.realistic import LEG, CrowdSimulation, Walker
    from kidnap_recovery.sim.simulation import ROBOT_RADIUS

    robot = (10.0, 1.5, 0.0)
    through = Walker((8.0, 1.5), (12.0, 1.5), 1.0, 0.0)  # walks straight across the robot
    sim = CrowdSimulation(world, [through], 1.0, seed=1)
    nearest = []
    for _ in range(40):
        sim.clock += 0.1
        (x, y), = sim.positions(robot)
        nearest.append(math.hypot(x - robot[0], y - robot[1]) - LEG[1] - LEG[0])
    assert min(nearest) > ROBOT_RADIUS
    assert max(nearest) > 1.0  # it did walk past
