"""The detectability model: measured from the photos, cached next to the library, measured
again (and said so) when the cache is missing or stale; and the second look."""
import json
import os
import shutil
from types import SimpleNamespace

import cv2
import pytest
import yaml

from conftest import REPO
from kidnap_recovery import detectability
from kidnap_recovery.camera import CameraModel
from kidnap_recovery.detectability import Detectability, trigger_reach
from kidnap_recovery.library import Library
from kidnap_recovery.matching import ObjectMatcher
from kidnap_recovery.recognition import Recognizer
from kidnap_recovery.voting import Report, match_then_vote

BASE = os.path.join(REPO, "config", "broun_hall")


def test_shipped_cache_is_current_and_says_what_is_findable(lib):
    said = []
    model = Detectability.for_library(lib, ObjectMatcher(lib), log=said.append)
    assert said == []  # config/broun_hall/library.detectability.json holds today's photos
    for oid in lib.objects:
        assert model.rate(oid, 256, 0.0) == 1.0 and model.rate(oid, 16, 0.0) < 0.5
        assert model.inliers(oid, 256, 0.0) > model.inliers(oid, 48, 0.0)
    # the door (a large, plain panel) needs far more pixels than the fiducial
    assert model.limits("door")[0] > model.limits("fiducial_1")[0]


@pytest.fixture
def small_grid(monkeypatch):
    monkeypatch.setattr(detectability, "SIZES_PX", (32, 128))
    monkeypatch.setattr(detectability, "ANGLES_DEG", (0, 60))
    monkeypatch.setattr(detectability, "TRIALS", 1)


def test_missing_or_stale_cache_is_measured_again_and_says_so(tmp_path, small_grid):
    data = yaml.safe_load(open(os.path.join(BASE, "library.yaml")))
    shutil.copytree(os.path.join(BASE, "images"), tmp_path / "images")
    data["objects"] = {"fiducial_1": data["objects"]["fiducial_1"]}
    data["places"] = {"A": dict(data["places"]["A"], objects=["fiducial_1"],
                                layout={"fiducial_1": data["places"]["A"]["layout"]["fiducial_1"]})}
    data.pop("room_marker")
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    lib = Library.load(str(path))
    matcher = ObjectMatcher(lib)
    said = []
    first = Detectability.for_library(lib, matcher, log=said.append)
    cache = tmp_path / "lib.detectability.json"
    assert cache.is_file() and len(said) == 1 and "fiducial_1" in said[0]
    said.clear()
    again = Detectability.for_library(lib, matcher, log=said.append)
    assert said == [] and again.table == first.table
    # another photo under the same name: stale, measured again
    shutil.copy(tmp_path / "images" / "door.png", tmp_path / "images" / "fiducial_1.png")
    lib = Library.load(str(path))
    Detectability.for_library(lib, ObjectMatcher(lib), log=said.append)
    assert len(said) == 1 and "no current entry" in said[0]
    assert json.load(open(cache))["fiducial_1"]["key"] != first.table["fiducial_1"]["key"]


def test_objects_measured_side_by_side_get_the_figures_measured_one_by_one(tmp_path, small_grid,
                                                                          monkeypatch):
    """Missing objects are measured on several threads (a large building's hundreds): each is
    seeded by its own photo, so the table is the one a measurement object by object gives."""
    shutil.copytree(os.path.join(BASE, "images"), tmp_path / "images")
    data = yaml.safe_load(open(os.path.join(BASE, "library.yaml")))
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    lib = Library.load(str(path))
    matcher = ObjectMatcher(lib)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2})  # three cores
    said = []
    model = Detectability.for_library(lib, matcher, log=said.append)
    assert len(said) == 1 and f"measuring {len(lib.objects)} objects" in said[0]
    for oid, pattern in lib.objects.items():
        alone = detectability.measure(pattern, matcher, cv2.SIFT_create())
        assert {k: v for k, v in model.table[oid].items() if k != "key"} == alone, oid


def test_a_library_from_the_parameter_server_uses_the_caches_in_its_directory(lib):
    data = yaml.safe_load(open(os.path.join(BASE, "library.yaml")))
    served = Library.from_dict(data, source="/kidnap_recovery/library", base_dir=BASE)
    said = []
    model = Detectability.for_library(served, ObjectMatcher(served), log=said.append)
    assert said == [] and set(model.table) == set(lib.objects)


def test_second_look_finds_the_place_whose_own_object_came_last():
    """P1 = {c, d, e} seen with d missed: the vote stops on P0 ({a, c}) before e is tested; P0's
    confirmation fails (c is P1's as much as P0's); the second look tests e and finds P1."""
    lib = Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {o: {"width": 0.2, "height": 0.2} for o in "abcde"},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": list(objs)} for p, objs in
                   {"P0": "ac", "P1": "cde", "P2": "b"}.items()}}, check_images=False)
    places, seen = lib.branch("t"), {"c", "e"}
    order = lib.voting_order(places)

    def test(o):
        return Report(o, o in seen, 0.9)
    vote = match_then_vote(places, order, test)
    assert vote.winner == "P0" and "e" not in [r.object for r in vote.reports]
    rec = SimpleNamespace(threshold=None, min_confidence=0.6,
                          _votes_after=Recognizer._votes_after, confirmed=Recognizer.confirmed,
                          _judged=Recognizer._judged)
    assert not Recognizer._best_supported(places, "P0", vote, [])
    reports = []
    second = Recognizer._second_look(rec, places, order, vote, reports,
                                     SimpleNamespace(test=test, sighting=None))
    assert second["place"] == "P1" and [r.object for r in reports] == ["e"]


def test_a_trigger_is_found_as_far_as_the_simulated_campaigns_find_it(lib):
    """Broun Hall's trigger at the C920's 1280x720: every trigger the marked building's ideal
    campaign missed (seeds 1-5 x 200) was 12.7-13.8 m away, every one nearer was found; at
    640x480, half the focal length, about half as far."""
    trigger = lib.triggers["trigger"]
    hd = trigger_reach(trigger, CameraModel.from_sensor_geometry(width=1280, height=720))
    vga = trigger_reach(trigger, CameraModel.from_sensor_geometry(width=640, height=480))
    assert 12.5 <= hd <= 14.0
    assert 0.5 * hd - 1.0 <= vga <= 0.5 * hd + 2.0
