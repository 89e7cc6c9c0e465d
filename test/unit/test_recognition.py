"""Place recognition on synthetic frames of the Broun Hall library (Table 10): the right place
for each of A-F, no recognition without a trigger or without the place's objects, never a
wrong place."""
import json
import math
import os

import cv2
import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery import artwork, cli, scenes
from kidnap_recovery.recognition import Recognition, Recognizer, annotate

LIB = os.path.join(REPO, "config", "broun_hall", "library.yaml")
PLACES = "ABCDEF"


@pytest.mark.parametrize("place", PLACES)
@pytest.mark.parametrize("size", [(1280, 720), (640, 480)])
def test_right_place(lib, rec, place, size):
    scene = scenes.place_scene(lib, place, size=size, seed=PLACES.index(place))
    r = rec.recognize(scene.image)
    assert r.trigger is not None
    assert r.place is not None and r.place.id == place, r.vote
    assert r.vote.confidence >= 0.6


def test_vote_stops_early_and_confirms_the_rest(lib, rec):
    # B's last object (door) is redundant: the vote stops after the extinguisher (§4.3.2)
    r = rec.recognize(scenes.place_scene(lib, "B", seed=1).image)
    assert r.place.id == "B" and r.vote.stopped_early
    assert [x.object for x in r.vote.reports] == ["fiducial_1", "fire_alarm",
                                                  "fire_extinguisher"]
    assert [(x.object, x.matched) for x in r.confirmations] == [("door", True)]


def test_a_frame_with_two_triggers_goes_by_the_other_when_the_first_names_no_place(
        lib, rec, monkeypatch):
    """The trigger most seen is tried first; where it names no place (its objects cut off or
    hidden), the next one in the frame, and its recognition is the answer. Where neither
    names one, the first's is reported (the scan's tie-break goes by it)."""
    seen, named = [], {}
    first, second = object(), object()
    monkeypatch.setattr(rec.detector, "detect", lambda gray, copies=False: [first, second])

    def at(gray, trig, found, timings, scan):
        seen.append(trig)
        return Recognition(trig, None, named.get(trig), timings)
    monkeypatch.setattr(rec, "_recognize_at", at)
    frame = np.zeros((48, 64, 3), np.uint8)
    named[second] = lib.places["B"]
    r = rec.recognize(frame)
    assert seen == [first, second] and r.trigger is second and r.place.id == "B"
    assert r.timings["total"] >= r.timings["trigger"]
    seen.clear()
    named[first] = lib.places["A"]
    assert rec.recognize(frame).place.id == "A" and seen == [first]  # the first names one
    seen.clear()
    named.clear()
    r = rec.recognize(frame)
    assert seen == [first, second] and r.trigger is first and not r.recognised


def test_no_trigger_no_recognition(lib, rec):
    r = rec.recognize(scenes.place_scene(lib, "F", trigger=False, seed=2).image)
    assert r.trigger is None and r.vote is None and r.place is None
    assert not r.recognised


def test_unrelated_objects_give_a_failure(lib, rec):
    posters = [artwork.poster(300, 420, 900 + i) for i in range(3)]
    for seed in range(3):
        scene = scenes.compose(lib, [], seed=seed, distractors=3, extra_pictures=posters)
        r = rec.recognize(scene.image)
        assert r.trigger is not None
        assert r.place is None
        assert not any(x.matched for x in r.vote.reports)


def test_a_missed_object_does_not_crown_a_wrong_place(lib):
    # A's frame without its fire alarm: fiducial matched, fire alarm failed -> C leads alone
    # at weight 1 without its door being tested. Voting on the door takes C back to zero.
    scene = scenes.compose(lib, ["fiducial_1"], seed=4)
    trusting = Recognizer(lib, confirm=False).recognize(scene.image)
    assert trusting.place is not None and trusting.place.id == "C"
    careful = Recognizer(lib, second_look=False).recognize(scene.image)
    assert careful.vote.winner == "C" and careful.place is None
    assert [(x.object, x.matched) for x in careful.confirmations] == [("door", False)]
    # the second look tests every other object too: none singles out a place (fiducial 1 is
    # A's and C's), so there is still no answer
    second = Recognizer(lib).recognize(scene.image)
    assert second.place is None and second.second_look is None
    assert second.confirmations[0].object == "door" and len(second.confirmations) == 7
    assert [x.object for x in second.confirmations if x.matched] == []


def test_one_hidden_object_among_many_still_recognises(lib, rec):
    # F without its turtlebot: the vote stops before it; its failure in the confirmation
    # leaves F leading
    scene = scenes.compose(lib, ["door", "road_block", "chair_2"], seed=8)
    r = rec.recognize(scene.image)
    assert r.place is not None and r.place.id == "F"
    assert ("turtlebot", False) in [(x.object, x.matched) for x in r.confirmations]


def test_min_confidence_refuses_an_unsure_winner(lib):
    scene = scenes.place_scene(lib, "A", seed=0)
    r = Recognizer(lib, min_confidence=1.01).recognize(scene.image)
    assert r.vote.winner == "A" and r.place is None


def test_gray_input_and_annotation(lib, rec):
    scene = scenes.place_scene(lib, "D", seed=3)
    g = cv2.cvtColor(scene.image, cv2.COLOR_BGR2GRAY)
    r = rec.recognize(g)
    assert r.place.id == "D"
    out = annotate(scene.image, r)
    assert out.shape == scene.image.shape
    # the trigger box is drawn in yellow on its outline
    x, y = np.round(r.trigger.corners.mean(axis=0) * [1, 0] + r.trigger.corners[0] * [0, 1])
    patch = out[int(y) - 2:int(y) + 3, int(x) - 2:int(x) + 3].reshape(-1, 3)
    assert any((p[1] > 200) and (p[2] > 200) and (p[0] < 80) for p in patch)


def test_cli_recognize(lib, tmp_path, capsys):
    img = tmp_path / "e.png"
    cv2.imwrite(str(img), scenes.place_scene(lib, "E", seed=6).image)
    ann = tmp_path / "ann.png"
    assert cli.main(["recognize", str(img), "--library", LIB, "--json",
                     "--annotate", str(ann)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["place"] == "E" and out["confidence"] > 0.6
    assert [r["object"] for r in out["reports"]][-1] == "poster_2"
    assert cv2.imread(str(ann)) is not None

    none = tmp_path / "none.png"
    cv2.imwrite(str(none), scenes.place_scene(lib, "E", trigger=False, seed=6).image)
    assert cli.main(["recognize", str(none), "--library", LIB]) == 1
    assert "no trigger" in capsys.readouterr().out

    assert cli.main(["recognize", str(tmp_path / "missing.png"), "--library", LIB]) == 2
    assert "missing.png" in capsys.readouterr().err


def test_a_winner_must_hold_more_of_the_objects_found_than_any_other_place(lib):
    """E's poster covered: fiducial 1 fails, the fire alarm (A's, B's and E's) is found, the rest
    fail. The floored vote leaves A leading alone; the recognizer must not name it."""
    from kidnap_recovery.voting import Report, match_then_vote

    places = lib.branch("trigger")
    seen = {"fire_alarm"}
    vote = match_then_vote(places, lib.voting_order(places),
                           lambda o: Report(o, o in seen, 0.95))
    assert vote.winner == "A"  # the thesis's vote alone is fooled
    assert not Recognizer._best_supported(places, vote.winner, vote, [])
    seen = {"fiducial_1", "fire_alarm"}  # A itself
    vote = match_then_vote(places, lib.voting_order(places),
                           lambda o: Report(o, o in seen, 0.95))
    assert vote.winner == "A" and Recognizer._best_supported(places, vote.winner, vote, [])


def test_twins_laid_out_alike_are_not_told_apart_by_one_places_miss():
    """Atrium Hall: south_wall_west {astronaut, coins} and its half-turn twin north_wall_east
    {astronaut, moon}. SW's coins covered: the astronaut lands for both, the coins and the moon
    (rarely found, its miss weighs nothing) are missed, and the vote crowns NE. Nothing found
    singles NE out: refused. The moon found where NE has it does."""
    from kidnap_recovery.library import Library
    from kidnap_recovery.voting import Report, match_then_vote

    twins = Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {o: {"width": 0.5, "height": 0.5} for o in ("astronaut", "coins", "moon")},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": objs} for p, objs in
                   {"SW": ["astronaut", "coins"], "NE": ["astronaut", "moon"]}.items()}},
        check_images=False).branch("t")
    reports = {"astronaut": Report("astronaut", True, 0.86, counts_for=frozenset({"SW", "NE"})),
               "coins": Report("coins", False, 1.0, counts_for=frozenset({"SW"}),
                               weights={"SW": 1.0})}
    vote = match_then_vote(twins, ["astronaut", "coins"], reports.get)
    assert vote.winner == "NE" and vote.confidence == 1.0  # the vote alone is fooled
    moon_missed = Report("moon", False, 0.99, counts_for=frozenset({"NE"}), weights={"NE": 0.0})
    assert not Recognizer._best_supported(twins, "NE", vote, [moon_missed])
    moon_found = Report("moon", True, 0.85, counts_for=frozenset({"NE"}))
    assert Recognizer._best_supported(twins, "NE", vote, [moon_found])


def test_a_shared_object_found_where_the_others_could_not_test_it_singles_out_no_one(lib):
    """Adversarial seed 1, trial 60: a stray trigger at D's twin with a door beside it; from the
    pose PnP gave, D's poster was predicted hidden and B's, C's and F's doors too, so the door
    landed "for D only" and D was named at confidence 1. A place the door could not be tested
    in cannot be ruled out."""
    from types import SimpleNamespace
    from kidnap_recovery.voting import Report
    places = [lib.places[p] for p in "ABCDEF"]
    door = Report("door", True, 0.86, {"predicted": {"B": "occluded", "C": "occluded",
                                                     "D": "in_view", "F": "occluded"}},
                  counts_for=frozenset({"D"}))
    vote = SimpleNamespace(reports=[door])
    assert not Recognizer._best_supported(places, "D", vote, [])
    # tested in every holder's view, it landed only where D's door hangs: D is singled out
    door_b = Report("door", True, 0.86, {"predicted": {"B": "in_view", "C": "in_view",
                                                       "D": "in_view", "F": "in_view"}},
                    counts_for=frozenset({"D"}))
    assert Recognizer._best_supported(places, "D", SimpleNamespace(reports=[door_b]), [])


def _places_holding(objects_by_place, size=(0.5, 0.5), objects=None):
    """A library, no layout, of one trigger and places holding objects of `size` (m), listed
    in the order `objects` gives (the voting order's tie-break), else as the places name them."""
    from kidnap_recovery.library import Library
    objects = objects or dict.fromkeys(o for objs in objects_by_place.values() for o in objs)
    return Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {o: {"width": size[0], "height": size[1]} for o in objects},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": objs} for p, objs in objects_by_place.items()}},
        check_images=False)


def _three_places():
    """Atrium Hall's north_wall_east {astronaut, coffee, moon}, west_corridor_end {chelsea,
    coffee} and south_wall_west {astronaut, coins}, no layout."""
    return _places_holding({"NE": ["astronaut", "coffee", "moon"], "WC": ["chelsea", "coffee"],
                            "SW": ["astronaut", "coins"]},
                           objects=("chelsea", "astronaut", "coffee", "moon", "coins"))


def test_a_place_that_failed_first_does_not_forget_it_in_the_confirmation():
    """Realistic profile, Atrium Hall: WC's chelsea fails first (its vote floored at zero, the
    failure forgotten), the astronaut and the coffee are found and NE leads alone; its moon
    missed in the confirmation took NE below WC's floored vote, and the frame was refused. WC
    failed its own chelsea: summed, WC is far below NE."""
    from kidnap_recovery.voting import Report, match_then_vote

    lib = _three_places()
    places = lib.branch("t")
    seen = {"astronaut", "coffee"}
    vote = match_then_vote(places, lib.voting_order(places),
                           lambda o: Report(o, o in seen, 0.85 if o in seen else 1.0))
    assert vote.winner == "NE" and [r.object for r in vote.reports] == [
        "chelsea", "astronaut", "coffee"]
    moon = Report("moon", False, 0.95)
    floored = Recognizer._votes_after(places, vote, [moon])
    assert floored["WC"] > floored["NE"]  # the floored vote would hand the lead to WC
    assert Recognizer.confirmed(places, vote, [moon])


def test_the_second_look_judges_its_leader_as_the_confirmation_does():
    """Realistic profile, Broun Hall (seed 3, trial 7), a frame of B: C's fiducial fails first,
    the fire alarm is found (B's and E's), B's extinguisher is missed behind a person (its miss
    weighs 0.12) and E leads; E's poster missed, E is not confirmed. The second look finds the
    door (B's and C's): B leads alone and holds the most objects found, but C, its vote floored,
    forgot its fiducial and kept all of its door: B's share was 0.65, under the confidence
    asked. Judged as the confirmation judges (C summed: below zero), B is the answer."""
    from types import SimpleNamespace
    from kidnap_recovery.voting import Report, match_then_vote

    lib = _places_holding({"B": ["fire_alarm", "extinguisher", "door"],
                           "C": ["fiducial", "door"], "E": ["fire_alarm", "poster"]})
    places = lib.branch("t")
    order = ["fiducial", "fire_alarm", "extinguisher", "poster", "door"]
    reports = {"fiducial": Report("fiducial", False, 1.0),
               "fire_alarm": Report("fire_alarm", True, 0.9),
               "extinguisher": Report("extinguisher", False, 1.0, weights={"B": 0.12}),
               "poster": Report("poster", False, 1.0), "door": Report("door", True, 0.9)}
    vote = match_then_vote(places, order, reports.get)
    assert vote.winner == "E" and [r.object for r in vote.reports] == order[:3]
    confirmations = [reports["poster"]]
    assert not Recognizer.confirmed(places, vote, confirmations)
    rec = Recognizer.__new__(Recognizer)
    rec.threshold, rec.min_confidence = None, 0.9
    second = rec._second_look(places, order, vote, confirmations,
                              SimpleNamespace(test=reports.get, sighting=None))
    assert second is not None and second["place"] == "B" and second["confidence"] == 1.0
    floored = Recognizer._votes_after(places, vote, confirmations)
    assert floored["B"] / sum(floored.values()) < 0.7  # the share the floor left B


def test_the_winner_keeps_the_floor_a_stray_trigger_is_not_named_by_the_others_failures():
    """Adversarial campaign: a stray trigger with E's fire alarm beside it and no poster. The fire
    alarm lands where E has it; E's poster missed in the confirmation takes E's vote back to
    zero. Summed, E is still the highest (-0.13: every other place failed or lost more), but a
    winner with as much against it as for it is not named: the winner's vote stays floored,
    only the others may not forget their failures."""
    from kidnap_recovery.library import Library
    from kidnap_recovery.voting import Report, match_then_vote

    lib = Library.load(LIB)
    places = lib.branch("trigger")
    reports = {o: Report(o, o == "fire_alarm", 0.87 if o == "fire_alarm" else 1.0,
                         counts_for=frozenset({"E"}) if o == "fire_alarm" else None)
               for o in lib.objects}
    vote = match_then_vote(places, lib.voting_order(places), reports.get)
    assert vote.winner == "E"
    rest = [reports["poster_2"]]
    summed = Recognizer._evidence(places, vote, rest)
    assert max(summed, key=summed.get) == "E" and summed["E"] < 0
    assert not Recognizer.confirmed(places, vote, rest)


def test_the_winners_miss_counts_whether_it_came_before_or_after_its_find():
    """Adversarial campaign, Broun Hall with its objects listed posters first: a stray trigger at
    D's twin with a door beside it and no poster 1. Poster 1 is tested first and missed, then the
    door lands where D has it: D leads alone and its confirmation tests nothing (both tested).
    Floored in the order tested D forgot its miss and was named; with the door first, as in
    the shipped order, the miss takes D back to zero. Either way now: not confirmed."""
    from kidnap_recovery.voting import Report, match_then_vote

    lib = _places_holding({"B": ["fire_alarm", "door"], "C": ["fiducial", "door"],
                           "D": ["door", "poster_1"], "E": ["fire_alarm", "poster_2"]})
    places = lib.branch("t")
    reports = {"poster_1": Report("poster_1", False, 1.0),
               "poster_2": Report("poster_2", False, 1.0),
               "fiducial": Report("fiducial", False, 1.0),
               "fire_alarm": Report("fire_alarm", False, 1.0),
               "door": Report("door", True, 0.9, counts_for=frozenset({"D"}))}
    for order in (["poster_1", "door", "poster_2", "fiducial", "fire_alarm"],
                  ["door", "poster_1", "poster_2", "fiducial", "fire_alarm"]):
        vote = match_then_vote(places, order, reports.get)
        assert vote.winner == "D"
        tested = {r.object for r in vote.reports}
        rest = [reports[o] for o in lib.places["D"].objects if o not in tested]
        assert not Recognizer.confirmed(places, vote, rest), order


def test_a_match_found_in_one_holders_view_counts_where_it_lands_for_another():
    """Realistic profile, Broun Hall, a frame of A: the fiducial (A's and C's, laid out alike)
    was found in C's rectified region only (6 inliers), 0.05 m from where A predicts it: it is
    A's as much, within A's tolerance; 0.5 m away it is not."""
    from types import SimpleNamespace
    from kidnap_recovery.library import Library
    from kidnap_recovery.recognition import _Frame

    lib = Library.load(LIB)
    pattern = lib.objects["fiducial_1"]
    w, h = pattern.width, pattern.height
    ppm = 100.0  # the predicted view: 100 px per metre on the wall, the object centred at 640,360
    wall_to_px = np.array([[ppm, 0, 640], [0, ppm, 360], [0, 0, 1.0]])
    view = SimpleNamespace(wall_to_px=wall_to_px, px_to_wall=np.linalg.inv(wall_to_px),
                           tolerance_m=0.2, size_px=ppm * math.sqrt(w * h), angle=0.0, visible=1.0)
    frame = SimpleNamespace(rec=SimpleNamespace(library=lib, detectability=None))
    frame._too_few = lambda *a: _Frame._too_few(frame, *a)

    def found_at(dx):
        corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
        px = (corners + [dx, 0.0]) * ppm + [640, 360]
        return SimpleNamespace(details={"corners": px.tolist(), "n_inliers": 6})
    assert _Frame._lands_found(frame, found_at(0.05), "fiducial_1", view)
    assert not _Frame._lands_found(frame, found_at(0.5), "fiducial_1", view)


def _predicted(place, ppm, centre_m, tolerance_m, size_m):
    """A PredictedView of a size_m object facing the camera at ppm px per metre, its centre
    centre_m (metres along the wall) from the frame's centre (640, 360)."""
    from kidnap_recovery.prediction import PredictedView
    w, h = size_m
    wall_to_px = np.array([[ppm, 0, 640 + ppm * centre_m], [0, ppm, 360], [0, 0, 1.0]])
    corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    quad = corners * ppm + [640 + ppm * centre_m, 360]
    return PredictedView(place, "water_fountain", quad, wall_to_px, ppm,
                         ppm * math.sqrt(w * h), 0.0, 3.3, tolerance_m)


def test_a_match_is_shared_by_holders_laid_out_alike_whatever_their_landing_checks_say():
    """Realistic profile, marked Broun Hall, seed 3 (trials 66 and 115): L1 and L4 both hang
    their water fountain 0.5 m beside their marker. Seen at L4, the fountain landed 0.21 m from
    L4's prediction (tolerance 0.17 m: both surveyed 0.09 m apart) and 0.16 m from L1's, 0.08 m
    away: it counted for L1 alone and L1 was named, 28 m from the truth. Where two holders'
    predictions lie within both tolerances of each other, where a match landed cannot tell
    them apart: it counts for both. A holder predicting it 0.6 m away does not get it."""
    from types import SimpleNamespace
    from kidnap_recovery.recognition import _Frame
    from kidnap_recovery.voting import Report

    size = (0.4, 0.5)
    lib = _places_holding({p: ["water_fountain"] for p in ("L1", "L4", "X")}, size)
    ppm = 100.0
    views = {"L1": _predicted("L1", ppm, 0.0, 0.164, size),
             "L4": _predicted("L4", ppm, 0.08, 0.17, size),
             "X": _predicted("X", ppm, 0.6, 0.17, size)}
    found_at = -0.13  # 0.13 m from L1's prediction, 0.21 m from L4's
    corners = (np.array(views["L1"].corners) + [ppm * found_at, 0]).tolist()
    results = {"L1": Report("water_fountain", True, 0.86, {"corners": corners, "n_inliers": 71}),
               "L4": Report("water_fountain", False, 0.99, {"n_inliers": 0,
                                                            "refused": "landed 0.21 m"}),
               "X": Report("water_fountain", False, 0.99, {"n_inliers": 0})}
    frame = _Frame.__new__(_Frame)
    frame.rec = SimpleNamespace(library=lib, detectability=None)
    frame.places = list(lib.places.values())
    frame._views = lambda oid: views
    frame._match_view = lambda oid, view: results[view.place]
    frame._asked = set()  # the views matched so far (found in L1's: L4's and X's are not)
    frame._holding = {}
    assert not _Frame._lands_found(frame, results["L1"], "water_fountain", views["L4"])
    report = frame.test("water_fountain")
    assert report.matched and report.counts_for == {"L1", "L4"}


def test_the_ideal_reports_share_a_match_with_holders_laid_out_alike_as_a_real_one():
    """V_binary's certain, true reports (_Frame.ideal) share a match by the same rule as a real
    one: L4's fountain, predicted 0.2 m from L1's (beyond L1's tolerance, within both), counts
    for L1 too; a holder predicting it 0.6 m away does not get it."""
    from types import SimpleNamespace
    from kidnap_recovery.recognition import _Frame

    size = (0.4, 0.5)
    lib = _places_holding({p: ["water_fountain"] for p in ("L1", "L4", "X")}, size)
    views = {"L1": _predicted("L1", 100.0, 0.2, 0.164, size),
             "L4": _predicted("L4", 100.0, 0.0, 0.17, size),
             "X": _predicted("X", 100.0, 0.6, 0.17, size)}
    frame = _Frame.__new__(_Frame)
    frame.rec = SimpleNamespace(library=lib, detectability=None)
    frame.places = list(lib.places.values())
    frame._views = lambda oid: views
    frame._holding = {}
    report = frame.ideal("L4")("water_fountain")
    assert report.matched and report.counts_for == {"L1", "L4"}
