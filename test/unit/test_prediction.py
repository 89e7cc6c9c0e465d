"""Predicted views and guided matching in the simulated Broun Hall: outlines against the
renderer's truth, objects not testable from here left untested, a match landing elsewhere
refused, and the matcher leaving OpenCV's random stream alone."""
import dataclasses
import math
import os

import cv2
import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery.matching import TriggerDetector, to_gray
from kidnap_recovery.prediction import OCCLUDED, OUT_OF_VIEW, ViewPredictor
from kidnap_recovery import recognition
from kidnap_recovery.recognition import Recognizer
from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
GRID = WORLD.to_gridmap()
CLEAN = {"exposure_sigma": 0, "blur_sigma": 0, "vignetting": 0, "noise_sigma": 0,
         "exposure_time": 0}


def facing(lib, place, distance, lateral, turn=0.1):
    """A robot `distance` m in front of `place`'s marker, `lateral` m to its side, looking at
    it (turned by `turn` rad)."""
    m = lib.places[place].marker
    x = m.x + distance * math.cos(m.yaw) - lateral * math.sin(m.yaw)
    y = m.y + distance * math.sin(m.yaw) + lateral * math.cos(m.yaw)
    return x, y, math.atan2(m.y - y, m.x - x) + turn


def world_object(place, label, world=WORLD):
    return next(o for o in world.objects if o.place == place and o.label == label)


@pytest.fixture(scope="module")
def guided(lib):
    renderer = Renderer(WORLD)
    return Recognizer(lib, camera=renderer.camera, mount=renderer.mount, gridmap=GRID)


@pytest.mark.parametrize("place", "ABDE")
def test_predicted_outlines_match_the_renderers_truth(lib, place):
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, GRID)
    errors, worst = [], []
    for distance in (2.5, 4.0, 6.0, 8.0, 10.0):
        for lateral in (-0.5, 0.4):
            pose = facing(lib, place, distance, lateral)
            found = detector.detect(to_gray(renderer.render_clean(pose)))
            assert found, (place, distance, lateral)
            views = predictor.predict(found[0], lib.branch("trigger"))
            for oid in lib.places[place].objects:
                truth = renderer.project(pose, world_object(place, oid).corners())
                errors.append(float(np.abs(views[(place, oid)].corners - truth).max()))
                if views[(place, oid)].status is None:  # to be matched
                    size = math.sqrt(cv2.contourArea(truth.astype(np.float32)))
                    worst.append(errors[-1] / max(9.0, 0.05 * size))
    # the PnP fits the camera's pitch: near the marker (its top out of the frame) SIFT's own
    # scatter reads as a fifth of a degree, some 3 % of a large neighbour's size
    assert np.median(errors) <= 3.0 and max(worst) <= 1.0, (errors, worst)


def test_out_of_view_and_far_objects(lib):
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, GRID)
    # 2.5 m from A, to the fire alarm's side and turned away from it: out of frame
    pose = facing(lib, "A", 2.5, 0.6, turn=0.25)
    views = predictor.predict(detector.detect(to_gray(renderer.render_clean(pose)))[0],
                              lib.branch("trigger"))
    assert views[("A", "fire_alarm")].status == OUT_OF_VIEW
    assert views[("A", "fiducial_1")].testable
    # at 10 m the fire alarm is 25 px: small, still testable
    far = facing(lib, "A", 10.0, 0.0)
    views = predictor.predict(detector.detect(to_gray(renderer.render_clean(far)))[0],
                              lib.branch("trigger"))
    assert views[("A", "fire_alarm")].testable and views[("A", "fire_alarm")].size_px < 30


def test_occluded_when_the_map_hides_it(lib):
    """A's fire alarm said to hang up the west hallway, in frame but round the office block's
    corner: the map hides it (and without a map nothing does)."""
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    pose = facing(lib, "A", 6.0, 0.0, turn=-0.3)
    found = detector.detect(to_gray(renderer.render_clean(pose)))[0]
    a = lib.places["A"]
    hidden = dataclasses.replace(a.layout["fire_alarm"], x=0.0, y=7.5)
    moved = dataclasses.replace(lib, places={"A": dataclasses.replace(
        a, layout={**a.layout, "fire_alarm": hidden})})
    views = ViewPredictor(moved, renderer.camera, renderer.mount, GRID).predict(found, [
        moved.places["A"]])
    assert views[("A", "fire_alarm")].status == OCCLUDED
    assert ViewPredictor(moved, renderer.camera, renderer.mount, None).predict(found, [
        moved.places["A"]])[("A", "fire_alarm")].status != OCCLUDED


def _alarm_from_afar(lib, share):
    """(renderer, the trigger found 9.5 m in front of A, the point 1/share of the way from A's
    fire alarm to the camera)."""
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    pose = facing(lib, "A", 9.5, 0.0, turn=0.0)
    found = detector.detect(to_gray(renderer.render_clean(pose)))[0]
    (cx, cy, _), _ = renderer.camera_pose(pose)
    alarm = lib.places["A"].layout["fire_alarm"]
    return renderer, found, (np.array([alarm.x, alarm.y])
                             + (np.array([cx, cy]) - [alarm.x, alarm.y]) / share)


def _with_post(at, radius):
    """GRID with an occupied disc of `radius` m at `at`."""
    grid = dataclasses.replace(GRID, data=GRID.data.copy())
    rows, cols = np.mgrid[0:grid.height, 0:grid.width]
    x, y = grid.cell_to_world(rows, cols)
    grid.data[np.hypot(x - at[0], y - at[1]) < radius] = 100
    return grid


def test_far_away_nothing_hides_what_the_arc_about_the_marker_may_see(lib, monkeypatch):
    """9.5 m from A, a post on the map a third of the way from the fire alarm to the camera
    hides it from the estimated camera and its 1-σ points, not from the pose turned about the
    marker by the arc PnP leaves open there: not occluded (with no arc it would be)."""
    from kidnap_recovery import prediction
    renderer, found, post = _alarm_from_afar(lib, 3)
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, _with_post(post, 0.25))
    assert predictor.predict(found, [lib.places["A"]])[("A", "fire_alarm")].testable
    monkeypatch.setattr(prediction, "ARC_PER_M", 0.0)
    assert predictor.predict(found, [lib.places["A"]])[("A", "fire_alarm")].status == OCCLUDED


def test_a_speck_on_the_map_hides_nothing(lib, monkeypatch):
    """A SLAM map's speck (a chair leg, 0.1 m across) on the rays from the camera to A's fire
    alarm hides no more of it than the leg does: what hides an object is what `world` makes
    walls of (mapworld.wall_mask), as what blocks the planner's sight is."""
    from kidnap_recovery import prediction
    monkeypatch.setattr(prediction, "ARC_PER_M", 0.0)  # the estimated camera and its σ points
    # near the alarm, where its rays from every σ point of the camera are within the speck
    renderer, found, at = _alarm_from_afar(lib, 10)

    def with_post(radius):
        predictor = ViewPredictor(lib, renderer.camera, renderer.mount, _with_post(at, radius))
        return predictor.predict(found, [lib.places["A"]])[("A", "fire_alarm")].status
    assert with_post(0.06) is None  # a speck: tested
    assert with_post(0.25) == OCCLUDED  # a post


def test_an_object_out_of_view_is_not_tested(lib, guided):
    pose = facing(lib, "A", 2.5, 0.6, turn=0.25)
    r = guided.recognize(Renderer(WORLD).render(pose))
    alarm = next(x for x in r.vote.reports + r.confirmations + r.untested
                 if x.object == "fire_alarm")
    assert alarm.details["predicted"]["A"] == OUT_OF_VIEW and "A" not in alarm.counts_for
    # B's and E's fire alarms would be in view: tested there, and not found
    assert not alarm.matched and alarm.counts_for == {"B", "E"}
    # the fiducial is A's and C's alike, C's door is not there: no evidence of A's own
    assert r.place is None


@pytest.mark.parametrize("shift", [0.3, 0.45])
def test_a_match_landing_away_from_its_place_is_refused(lib, guided, shift):
    """D's door hung `shift` m along the wall from where the layout has it (where a
    neighbouring door would be): the plain matcher counts it for D; guided, it lands off its
    predicted place and counts for nobody. At 0.45 m D's region, centred where D predicts its
    door, may hold too little of it to match at all (the camera's photo of the door has about
    280 keypoints; 3 of 8 renderer seeds): then nothing was refused, and it counts for nobody
    either."""
    door = world_object("D", "door")
    moved = dataclasses.replace(door, id="moved_door", x=door.x - shift)
    world = dataclasses.replace(WORLD, objects=[o for o in WORLD.objects if o.id != door.id]
                                + [moved])
    image = Renderer(world).render(facing(lib, "D", 4.5, 0.3, turn=0.0))
    plain = Recognizer(lib, matcher=guided.matcher, detector=guided.detector).recognize(image)
    found = {x.object: x for x in plain.vote.reports + plain.confirmations}
    assert found["door"].matched  # the plain matcher takes it for D's
    r = guided.recognize(image)
    door_report = next(x for x in r.vote.reports + r.confirmations if x.object == "door")
    assert not door_report.matched and door_report.counts_for == frozenset({"B", "C", "D", "F"}) \
        - {pid for pid, v in door_report.details["views"].items() if v["predicted"] != "in_view"}
    refused = door_report.details["views"]["D"]["refused"]
    if shift < 0.4 or refused is not None:
        assert refused.startswith("landed"), door_report.details


def test_a_match_of_the_wrong_size_on_the_wall_is_refused(lib, guided):
    """An outline where predicted but half the size (a look-alike on a wall twice as far, seen
    through the same pixels) is not the object."""
    renderer = Renderer(WORLD, effects=CLEAN)
    pose = facing(lib, "D", 5.0, 0.0)
    trigger = guided.detector.detect(to_gray(renderer.render_clean(pose)))[0]
    view = guided.predictor.predict(trigger, [lib.places["D"]])[("D", "door")]
    from kidnap_recovery.matching import ViewRegion
    image = to_gray(renderer.render_clean(pose))
    region = ViewRegion(image, view, (0.9, 2.0), 300.0, 0.2)
    w, h = 0.9 * region.px_per_m, 2.0 * region.px_per_m
    cx, cy = region.centre
    quad = np.array([[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2],
                     [cx - w / 2, cy + h / 2]])
    assert region.landing(quad, (0.9, 2.0), 0.15) is None
    half = (quad - [cx, cy]) / 2 + [cx, cy]
    assert "times its size" in region.landing(half, (0.9, 2.0), 0.15)
    assert region.landing(quad + [0.3 * region.px_per_m, 0], (0.9, 2.0), 0.15).startswith("landed")


def test_a_view_under_a_dimmer_light_is_exposed_as_its_photo(lib, guided):
    """A poster under 0.4 of the light loses the keypoints of low contrast and its match; the
    region given the photo's mean grey level gets them back (matching.exposed_as)."""
    from kidnap_recovery.matching import ViewRegion
    renderer = Renderer(WORLD, effects=CLEAN)
    pose = facing(lib, "D", 5.0, 0.0)
    image = to_gray(renderer.render_clean(pose))
    trigger = guided.detector.detect(image)[0]
    view = guided.predictor.predict(trigger, [lib.places["D"]])[("D", "poster_1")]
    obj, pattern = guided.matcher.objects["poster_1"], lib.objects["poster_1"]
    size_m, ppm = (pattern.width, pattern.height), obj.size_px[0] / pattern.width
    dim = np.round(image * 0.4).astype(np.uint8)

    def region(gray, mean=None):
        return ViewRegion(gray, view, size_m, ppm, 0.2, photo_mean=mean)

    bright, dark, mended = region(image), region(dim), region(dim, obj.mean)
    assert dark.n < 0.3 * bright.n and mended.n > 0.8 * bright.n, (bright.n, dark.n, mended.n)
    inliers = [guided.matcher.match(r, "poster_1").details["n_inliers"]
               for r in (bright, dark, mended)]
    assert inliers[1] < 0.3 * inliers[0] and inliers[2] > 0.8 * inliers[0], inliers


def test_the_matcher_leaves_opencvs_random_stream_alone(lib, guided):
    image = Renderer(WORLD).render(facing(lib, "B", 5.0, 0.0))

    def draws(between):
        cv2.setRNGSeed(1234)
        between()
        out = np.zeros(5, np.float64)
        cv2.randu(out, 0.0, 1.0)
        return out

    plain = Recognizer(lib, matcher=guided.matcher, detector=guided.detector)
    assert np.array_equal(draws(lambda: None), draws(lambda: plain.recognize(image)))
    # and a frame's matches do not depend on what ran before
    first = plain.recognize(image)
    cv2.setRNGSeed(99)
    cv2.randu(np.zeros(100), 0.0, 1.0)
    again = plain.recognize(image)
    assert [(x.object, x.details["n_good"]) for x in first.vote.reports] == \
        [(x.object, x.details["n_good"]) for x in again.vote.reports]


def test_the_recoverer_predicts_views_and_reports_them(lib):
    from kidnap_recovery.recovery import Recoverer
    renderer = Renderer(WORLD)
    rec = Recoverer(lib, renderer.camera, renderer.mount, GRID)
    assert rec.recognizer.predictor is not None and rec.recognizer.detectability is not None
    out = rec.recover(renderer.render(facing(lib, "A", 2.5, 0.6, turn=0.25))).to_dict()
    assert out["status"] == "not_recognised"
    alarm = next(r for r in out["reports"] if r["object"] == "fire_alarm")
    assert alarm["predicted"]["A"] == OUT_OF_VIEW and alarm["predicted"]["B"] == "in_view"
    # without a map or camera nothing is predicted: the thesis's recognition
    assert Recoverer(lib, None, None).recognizer.predictor is None


def _hidden_ray_by_ray(grid, cameras, o, pattern):
    """prediction.ViewPredictor's occlusion test as it was written before it cast every ray at once:
    one np.linspace per (camera, target), the reference the vectorised rays must equal."""
    from kidnap_recovery.gridmap import OCCUPIED
    from kidnap_recovery.library import WALL_CLEARANCE_CELLS
    from kidnap_recovery.prediction import CAMERA_CLEARANCE
    normal = np.array([math.cos(o.yaw), math.sin(o.yaw)])
    along = np.array([-normal[1], normal[0]])
    front = (WALL_CLEARANCE_CELLS + 1) * grid.resolution
    targets = [np.array([o.x, o.y]) + normal * front + along * k * pattern.width
               for k in (-0.4, 0.0, 0.4)]
    for cam in cameras:
        hidden = 0
        for target in targets:
            span = float(np.linalg.norm(target - cam[:2]))
            if span <= CAMERA_CLEARANCE:
                continue
            t = np.linspace(CAMERA_CLEARANCE / span, 1.0, max(2, int(span / (grid.resolution / 2))))
            xs = cam[0] + t * (target[0] - cam[0])
            ys = cam[1] + t * (target[1] - cam[1])
            hidden += bool((grid.value_at(xs, ys) == OCCUPIED).any())
        if hidden < 2:
            return False
    return True


def test_occlusion_cast_at_once_equals_ray_by_ray(lib):
    """Every laid-out object of Broun Hall seen from 300 random camera spreads on the floor
    (some within CAMERA_CLEARANCE of a target), all judged in one pass: the same verdict as
    one ray at a time, and as each judged alone."""
    renderer = Renderer(WORLD, effects=CLEAN)
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, GRID)
    rng = np.random.default_rng(3)
    slots = [(lib.objects[oid], o) for p in lib.places.values() for oid, o in p.layout.items()]
    free = np.argwhere(GRID.data == 0)
    verdicts, items = [], []
    for _ in range(300):
        pattern, o = slots[int(rng.integers(len(slots)))]
        if rng.random() < 0.1:  # right in front of it: some rays too short to look at
            centre = np.array([o.x + 0.3 * math.cos(o.yaw), o.y + 0.3 * math.sin(o.yaw)])
        else:
            row, col = free[int(rng.integers(len(free)))]
            centre = np.array(GRID.cell_to_world(row, col), float)
        cameras = [np.array([*(centre + rng.normal(0, 0.3, 2)), 0.4]) for _ in range(9)]
        verdicts.append(_hidden_ray_by_ray(GRID, cameras, o, pattern))
        items.append((cameras, o, pattern))
    assert predictor._hidden_all(items) == verdicts
    assert [predictor._hidden_all([item])[0] for item in items[:50]] == verdicts[:50]
    assert 10 < sum(verdicts) < 290  # both verdicts were tried


def test_rays_skipping_clear_floor_equal_every_sample():
    """_blocked skips the samples a ray's clearance from the walls proves wall-free: on 3000
    random rays across Broun Hall (some ending off the map, some shorter than
    CAMERA_CLEARANCE), the same verdict as looking at every sample of one np.linspace per ray."""
    from kidnap_recovery.prediction import CAMERA_CLEARANCE, _blocked, _Walls
    walls = _Walls.of(GRID)
    rng = np.random.default_rng(5)
    free = np.argwhere(GRID.free)
    ends = [np.stack(GRID.cell_to_world(*free[rng.integers(len(free), size=3000)].T), axis=1)
            + rng.normal(0, 0.02, (3000, 2)) for _ in range(2)]
    start, end = ends
    end[:100] += 40.0  # off the map
    end[100:200] = start[100:200] + rng.normal(0, 0.2, (100, 2))  # too short to look at
    expected = []
    for a, b in zip(start, end):
        span = float(np.linalg.norm(b - a))
        if span <= CAMERA_CLEARANCE:
            expected.append(False)
            continue
        t = np.linspace(CAMERA_CLEARANCE / span, 1.0, max(2, int(span / (GRID.resolution / 2))))
        row, col = GRID.world_to_cell(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        inside = GRID.inside(row, col)
        expected.append(bool(walls.mask[row[inside], col[inside]].any()))
    assert _blocked(GRID, walls, start, end).tolist() == expected
    assert 300 < sum(expected) < 2700  # both verdicts were tried


def _laid_out_like_d(lib):
    """Broun Hall and a place G at D's marker, poster_2 (poster_1's size) in poster_1's slot."""
    from kidnap_recovery.library import Library
    data = lib.to_dict()
    d = data["places"]["D"]
    data["places"]["G"] = {**d, "objects": ["door", "poster_2"],
                           "layout": {"door": d["layout"]["door"],
                                      "poster_2": d["layout"]["poster_1"]}}
    return Library.from_dict(data, source="<D twice>",
                             base_dir=os.path.join(REPO, "config", "broun_hall"))


def test_places_laid_out_alike_share_one_predicted_view(lib):
    """G's poster_2 hangs where D's poster_1 does and is as large: one prediction for both,
    the same in every field but the place's and the object's names."""
    twin = _laid_out_like_d(lib)
    renderer = Renderer(WORLD, effects=CLEAN)
    found = TriggerDetector(list(lib.triggers.values())).detect(
        to_gray(renderer.render_clean(facing(lib, "D", 5.0, 0.2))))[0]
    predictor = ViewPredictor(twin, renderer.camera, renderer.mount, GRID)
    sighting = predictor.sighting(found, twin.branch("trigger"))
    shared = predictor.view(sighting, twin.places["G"], "poster_2")
    own = predictor.view(sighting, twin.places["D"], "poster_1")
    assert (shared.place, shared.object, own.place, own.object) == ("G", "poster_2", "D",
                                                                    "poster_1")
    for f in dataclasses.fields(own):
        if f.name not in ("place", "object"):
            assert np.array_equal(getattr(shared, f.name), getattr(own, f.name)), f.name
    door = predictor.view(sighting, twin.places["D"], "door")
    n = len(sighting.views)
    assert np.array_equal(predictor.view(sighting, twin.places["G"], "door").corners,
                          door.corners)
    assert len(sighting.views) == n  # D's door: already predicted
    # and the shared view is the one a predictor that never saw D's would make
    alone = ViewPredictor(twin, renderer.camera, renderer.mount, GRID)
    fresh = alone.view(alone.sighting(found, twin.branch("trigger")), twin.places["G"],
                       "poster_2")
    assert np.array_equal(fresh.corners, shared.corners) and fresh.status == shared.status


def test_regions_warped_alike_are_described_once_and_match_the_same(lib, guided, monkeypatch):
    """In front of D with G (laid out like D) in the library: every object's report is the same
    as when each region is described anew, never described more often, and one warp met twice
    in a frame is described once."""
    from kidnap_recovery import matching, recognition
    twin = _laid_out_like_d(lib)
    renderer = Renderer(WORLD, effects=CLEAN)
    gray = to_gray(renderer.render_clean(facing(lib, "D", 5.0, 0.2)))
    rec = Recognizer(twin, camera=renderer.camera, mount=renderer.mount, gridmap=GRID,
                     detector=guided.detector, detectability=guided.detectability)
    trigger = rec.detector.detect(gray)[0]
    described = []
    keypoints = matching._keypoints
    monkeypatch.setattr(matching, "_keypoints", lambda *a: described.append(1) or keypoints(*a))
    view_region = matching.ViewRegion
    # regions lying in others are another test's (below): warped alike only, here
    monkeypatch.setattr(recognition, "ViewRegion",
                        lambda *a, hosts=None, companions=(), **k: view_region(*a, **k))

    def reports():
        places = twin.branch(trigger.id)
        frame = recognition._Frame(rec, gray, trigger, places,
                                   rec.predictor.sighting(trigger, places))
        return [(x.object, x.matched, x.confidence, x.counts_for, x.weights, x.details)
                for x in map(frame.test, ("poster_1", "poster_2", "door", "fire_alarm"))]

    shared, n_shared = reports(), len(described)
    regions = []

    def anew(*a, described=None, hosts=None, companions=(), **k):  # each described for itself
        regions.append(1)
        return view_region(*a, **k)

    monkeypatch.setattr(recognition, "ViewRegion", anew)
    described.clear()
    assert reports() == shared
    assert len(described) == len(regions) >= n_shared
    # one warp twice over a frame's shared dict: described once, the same keypoints
    view = rec.predictor.view(rec.predictor.sighting(trigger, twin.branch(trigger.id)),
                              twin.places["D"], "poster_1")
    described.clear()
    frame_regions = {}
    first, second = (view_region(gray, view, (0.6, 0.85), 400, 0.2, described=frame_regions)
                     for _ in range(2))
    assert len(described) == 1 and first.points is second.points


def test_a_region_lying_in_one_described_takes_its_keypoints(lib, guided):
    """A view 4 cm along the wall from one already described (places laid out alike but
    surveyed apart) is not described again: it takes that region's keypoints, mapped into its
    own pixels, and finds the poster there where predicted. One on a wall 10 % nearer, or asked
    for at half the scale, is described for itself; a region described with an overlapping
    companion grows over it, and the companion then lies in it."""
    from kidnap_recovery import matching
    renderer = Renderer(WORLD, effects=CLEAN)
    gray = to_gray(renderer.render_clean(facing(lib, "D", 5.0, 0.2)))
    trigger = guided.detector.detect(gray)[0]
    view = guided.predictor.predict(trigger, [lib.places["D"]])[("D", "poster_1")]

    def along(dx_m, depth=1.0):
        shift = np.array([[depth, 0.0, dx_m], [0.0, depth, 0.0], [0.0, 0.0, 1.0]])
        return dataclasses.replace(view, wall_to_px=view.wall_to_px @ shift)

    obj = guided.matcher.objects["poster_1"]
    photo_ppm = obj.size_px[0] / 0.6
    hosts = []
    first = matching.ViewRegion(gray, view, (0.6, 0.85), photo_ppm, 0.2, hosts=hosts)
    beside = matching.ViewRegion(gray, along(0.04), (0.6, 0.85), photo_ppm, 0.2, hosts=hosts)
    assert hosts == [first] and 0 < beside.n <= first.n
    to_beside = np.linalg.inv(beside.to_frame) @ first.to_frame
    assert np.allclose(beside.points, matching.project(to_beside, first.points)[
        matching._within(matching.project(to_beside, first.points), beside.size, each=True)],
        atol=1e-3)
    report = guided.matcher.match(beside, "poster_1", refuse=lambda c, n: beside.landing(
        c, (0.6, 0.85), 0.15))
    assert report.matched, report.details
    nearer = matching.ViewRegion(gray, along(0.0, 1.1), (0.6, 0.85), photo_ppm, 0.2, hosts=hosts)
    coarse = matching.ViewRegion(gray, view, (0.6, 0.85), first.px_per_m / 2, 0.2, hosts=hosts)
    assert hosts == [first, nearer, coarse]
    grown_hosts = []
    grown = matching.ViewRegion(gray, view, (0.6, 0.85), photo_ppm, 0.2, hosts=grown_hosts,
                                companions=[(along(0.25), (0.6, 0.85), photo_ppm, 0.2)])
    assert grown.size[0] > first.size[0] and grown.size[1] == first.size[1]
    assert np.allclose(grown.centre, first.centre)
    matching.ViewRegion(gray, along(0.25), (0.6, 0.85), photo_ppm, 0.2, hosts=grown_hosts)
    assert grown_hosts == [grown]


def test_the_landing_tolerance_holds_the_layouts_survey(lib):
    """F's chair hangs 1.9 m from F's marker, each surveyed by tape measure (3 cm, 2°): where it
    lands relative to the marker is uncertain by 7-8 cm whatever the pose, and the tolerance is
    3 σ of it (the realistic profile's survey put a shared object 0.17 m from its true place's
    prediction, beyond the pose's 0.15 m). A survey that knows better narrows it."""
    from kidnap_recovery.library import PoseSigma
    from kidnap_recovery.prediction import MIN_TOLERANCE_M, layout_sigma

    f = lib.places["F"]
    chair, door = f.layout["chair_2"], f.layout["door"]
    sigma = layout_sigma(f.marker, chair)
    assert sigma == pytest.approx(math.sqrt(2 * 0.03 ** 2 + (1.9 * math.radians(2)) ** 2))
    assert layout_sigma(f.marker, door) < sigma  # 1.7 m: a shorter lever for the facing's error
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    found = detector.detect(to_gray(renderer.render_clean(facing(lib, "F", 6.0, 1.0, 0.0))))[0]
    view = ViewPredictor(lib, renderer.camera, renderer.mount, GRID).predict(
        found, [f])[("F", "chair_2")]
    assert view.testable and view.tolerance_m >= 3 * sigma > MIN_TOLERANCE_M + 0.05
    exact = PoseSigma(0.005, 0.005, math.radians(0.2))
    surveyed = dataclasses.replace(f, marker=dataclasses.replace(f.marker, sigma=exact),
                                   layout={o: dataclasses.replace(p, sigma=exact)
                                           for o, p in f.layout.items()})
    narrow = dataclasses.replace(lib, places={"F": surveyed})
    assert ViewPredictor(narrow, renderer.camera, renderer.mount, GRID).predict(
        found, [surveyed])[("F", "chair_2")].tolerance_m < view.tolerance_m - 0.05


def test_an_object_found_is_not_searched_again_in_its_other_holders_views(lib, guided,
                                                                          monkeypatch):
    """Facing D, its door is found in D's view: F's view of the door (elsewhere on the wall) is
    not searched, and the match, landing where D predicts it and not where F does, counts for D
    alone, as it did when F's view was searched and missed."""
    searched = []
    match_region = recognition._Frame._match_region
    monkeypatch.setattr(recognition._Frame, "_match_region", lambda self, oid, view: (
        searched.append((view.place, oid)), match_region(self, oid, view))[1])
    r = guided.recognize(Renderer(WORLD).render(facing(lib, "D", 4.5, 0.3, turn=0.0)))
    door = next(x for x in r.vote.reports + r.confirmations if x.object == "door")
    views = door.details["views"]
    assert door.matched and views["D"]["matched"] and not views["D"].get("shared")
    assert views["F"]["predicted"] == "in_view" and views["F"]["searched"] is False
    assert ("F", "door") not in searched and searched.count(("D", "door")) == 1
    assert "D" in door.counts_for and "F" not in door.counts_for
    assert r.place is not None and r.place.id == "D"


def _legs_between(lib, pose, place, oid, share, renderer):
    """A person's legs (laser segments) `share` of the way from the camera at `pose` to
    `place`'s laid-out object `oid`."""
    from kidnap_recovery.evaluation.realistic import legs
    (cx, cy, _), _ = renderer.camera_pose(pose)
    o = lib.places[place].layout[oid]
    at = np.array([cx, cy]) + share * (np.array([o.x, o.y]) - [cx, cy])
    return legs(tuple(at))


def _scan(world, pose, clutter=()):
    from kidnap_recovery.recovery import Scan
    laser = world.laser
    ranges = laser.scan(np.vstack([world.segments, *clutter]), pose, np.random.default_rng(0))
    return Scan(ranges, laser.angles, laser.range_min, laser.range_max,
                (laser.x, laser.y, laser.yaw))


def test_a_person_the_laser_sees_in_front_of_an_object_covers_it(lib):
    """B seen from 5 m: a person halfway to its fire extinguisher covers it in the scan's eyes,
    not the door beside it; a box against the wall under it (0.3 m out) does not, nor does
    anything without a scan."""
    renderer = Renderer(WORLD, effects=CLEAN)
    detector = TriggerDetector(list(lib.triggers.values()))
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, GRID)
    pose = facing(lib, "B", 5.0, 0.3, turn=0.0)
    found = detector.detect(to_gray(renderer.render_clean(pose)))[0]

    def covered(clutter, scan=True):
        sighting = predictor.sighting(found, lib.branch("trigger"),
                                      _scan(WORLD, pose, clutter) if scan else None)
        views = predictor.views(sighting, [(lib.places["B"], o) for o in
                                           ("fire_extinguisher", "door")])
        assert all(v.testable for v in views)
        return [v.covered for v in views]

    person = _legs_between(lib, pose, "B", "fire_extinguisher", 0.5, renderer)
    extinguisher, door = covered(person)
    assert extinguisher > 0.9 and door == 0.0
    assert covered(person, scan=False) == [0.0, 0.0]
    assert covered([]) == [0.0, 0.0]
    o = lib.places["B"].layout["fire_extinguisher"]
    n = np.array([math.cos(o.yaw), math.sin(o.yaw)])
    box = (np.array([o.x, o.y]) + 0.3 * n)
    from kidnap_recovery.evaluation.realistic import _rectangle
    assert covered([_rectangle(*box, 0.4, 0.4, o.yaw)]) == [0.0, 0.0]


def test_a_miss_behind_a_person_the_laser_sees_weighs_little(lib):
    """B's fire extinguisher taken off its wall: missed, it votes against B with how findable it
    was; with a person's legs in the scan between the camera and it, with almost nothing."""
    bare = dataclasses.replace(WORLD, objects=[o for o in WORLD.objects if not (
        o.place == "B" and o.label == "fire_extinguisher")])
    renderer = Renderer(bare, effects=CLEAN)
    rec = Recognizer(lib, camera=renderer.camera, mount=renderer.mount, gridmap=GRID)
    pose = facing(lib, "B", 5.0, 0.3, turn=0.0)
    frame = renderer.render_clean(pose)
    person = _legs_between(lib, pose, "B", "fire_extinguisher", 0.5, renderer)

    def weight(scan):
        out = rec.recognize(frame, scan)
        report = next(r for r in list(out.vote.reports) + out.confirmations
                      if r.object == "fire_extinguisher")
        assert not report.matched
        return report.weights["B"]

    assert weight(None) > 0.9 and weight(_scan(bare, pose)) == weight(None)
    assert weight(_scan(bare, pose, person)) < 0.1


@pytest.mark.parametrize("place", "ABF")
def test_the_head_on_view_shows_every_object_of_the_markers_places(lib, guided, place):
    """The standoff, taken from a far oblique frame and driven to by the robot's own frame,
    is on the marker's normal, and the camera turned to the marker there sees every object
    of the places the marker can be, most of each inside the frame."""
    renderer = Renderer(WORLD, effects=CLEAN)
    pose = facing(lib, place, 6.0, 1.5)
    rec = guided.recognize(renderer.render_clean(pose))
    standoff = rec.standoff
    assert standoff is not None
    m = lib.places[place].marker
    c, s = math.cos(pose[2]), math.sin(pose[2])
    at = (pose[0] + c * standoff.position[0] - s * standoff.position[1],
          pose[1] + s * standoff.position[0] + c * standoff.position[1])
    marker = (pose[0] + c * standoff.marker[0] - s * standoff.marker[1],
              pose[1] + s * standoff.marker[0] + c * standoff.marker[1])
    assert math.hypot(marker[0] - m.x, marker[1] - m.y) < 0.3  # the frame's marker, by PnP
    along = (at[0] - m.x) * math.cos(m.yaw) + (at[1] - m.y) * math.sin(m.yaw)
    across = -(at[0] - m.x) * math.sin(m.yaw) + (at[1] - m.y) * math.cos(m.yaw)
    assert abs(across) < 0.3 and along == pytest.approx(standoff.distance + 0.1, abs=0.3)
    there = (*at, math.atan2(m.y - at[1], m.x - at[0]))
    size = (renderer.camera.width, renderer.camera.height)
    for p in lib.branch("trigger"):  # each place's objects beside this marker, were it its
        c, s = math.cos(m.yaw - p.marker.yaw), math.sin(m.yaw - p.marker.yaw)
        for oid in p.objects:
            corners = world_object(p.id, oid).corners() - (p.marker.x, p.marker.y, 0.0)
            corners = corners @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]) + (m.x, m.y, 0.0)
            px = renderer.project(there, corners)
            lo, hi = px.min(axis=0), px.max(axis=0)
            inside = np.prod(np.clip(np.minimum(hi, size) - np.maximum(lo, 0), 0, None)
                             / (hi - lo))
            assert inside > 0.75, (p.id, oid, inside)


def test_a_layout_without_heights_hangs_its_objects_at_the_markers_for_the_standoff(lib):
    """A layout may leave an object's z out (its marker's, else the fitted marker's, as for
    its predicted view): the standoff is then the one of objects hung at that height."""
    from kidnap_recovery.library import Library
    renderer = Renderer(WORLD, effects=CLEAN)
    found = TriggerDetector(list(lib.triggers.values())).detect(
        to_gray(renderer.render_clean(facing(lib, "B", 5.0, 0.2))))[0]

    def standoff(drop_z):
        data = lib.to_dict()
        for place in data["places"].values():
            for pose in place["layout"].values():
                if drop_z:
                    del pose["z"]
                else:
                    pose["z"] = place["marker"]["z"]
        laid = Library.from_dict(data, source="<no heights>", base_dir=lib.base_dir)
        predictor = ViewPredictor(laid, renderer.camera, renderer.mount, GRID)
        places = laid.branch("trigger")
        return predictor.standoff(predictor.sighting(found, places), places)

    unset, at_marker = standoff(True), standoff(False)
    assert unset is not None and unset.distance == at_marker.distance
