"""Places of the trigger's branch ruled out before their objects are looked for
(Recognition.refuted). Two places sharing a trigger on one wall: every copy of the trigger in
the frame is found, and a place that cannot explain the other copy is not a candidate. Broun
Hall with B moved onto A's wall, 3 m along it, its objects between the two triggers and A's own
objects taken down: seen from the hallway, A's trigger is the copy most seen while B's objects
are what the region around it shows. And a place that would stand the robot in a wall."""
import dataclasses
import math
import os

import pytest

from conftest import REPO
from kidnap_recovery.geometry import estimate_pose
from kidnap_recovery.matching import TriggerDetector, to_gray
from kidnap_recovery.prediction import ViewPredictor
from kidnap_recovery.recognition import Recognizer
from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World

# B's marker and objects on A's wall (x = 0, facing +x): y and z
MOVED = {"trigger": (4.5, 1.2), "door": (3.7, 1.0), "fire_extinguisher": (2.8, 0.6),
         "fire_alarm": (2.8, 1.45)}
CLEAN = {"exposure_sigma": 0, "blur_sigma": 0, "vignetting": 0, "noise_sigma": 0,
         "exposure_time": 0}
# in the west hallway, 2.8 m from the wall, looking at y = 2.5: both triggers in view
POSE = (2.8, 1.2, math.atan2(2.5 - 1.2, -2.8))


@pytest.fixture(scope="module")
def scene(lib):
    world = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
    objects = [dataclasses.replace(o, x=0.0, y=MOVED[o.label][0], z=MOVED[o.label][1], yaw=0.0)
               if o.place == "B" else o
               for o in world.objects if o.place != "A" or o.label == "trigger"]
    renderer = Renderer(dataclasses.replace(world, objects=objects), effects=CLEAN)
    places = {pid: dataclasses.replace(p, layout=None) for pid, p in lib.places.items()}
    places["B"] = dataclasses.replace(places["B"], marker=dataclasses.replace(
        places["B"].marker, x=0.0, y=MOVED["trigger"][0], yaw=0.0))
    no_layout = dataclasses.replace(lib, places=places)
    return no_layout, renderer, to_gray(renderer.render_clean(POSE))


def test_every_copy_of_the_trigger_is_found(scene):
    library, _, gray = scene
    detector = TriggerDetector(list(library.triggers.values()))
    assert len(detector.detect(gray)) == 1
    copies = detector.detect(gray, copies=True)
    assert [d.id for d in copies] == ["trigger", "trigger"]
    assert abs(copies[0].centre[0] - copies[1].centre[0]) > 300  # two, not one found twice


def test_a_place_that_cannot_explain_the_other_copy_is_not_named(scene):
    library, renderer, gray = scene
    plain = Recognizer(library)
    guided = Recognizer(library, camera=renderer.camera, mount=renderer.mount,
                        matcher=plain.matcher, detector=plain.detector)

    def error(rec):
        est = estimate_pose(rec.place, rec.trigger, library.triggers["trigger"],
                            renderer.camera, renderer.mount)
        return math.hypot(est.x - POSE[0], est.y - POSE[1])

    # without the check: B's objects crown B at A's trigger, published 3 m along the wall
    wrong = plain.recognize(gray)
    assert wrong.place.id == "B" and error(wrong) > 2.5
    # taken for B's, A's trigger puts B's real one on a bare wall: B is no candidate there; by
    # A's trigger A cannot be named either (its fiducial is gone: only B's fire alarm is A's
    # too), and B is named by its own trigger, where the robot is
    rec = guided.recognize(gray)
    copies = guided.detector.detect(gray, copies=True)  # A's, the copy most seen, first
    by_a = guided._recognize_at(gray, copies[0], copies, {}, None)
    assert "B" in by_a.refuted and "A" not in by_a.refuted and by_a.place is None
    assert rec.place is not None and rec.place.id == "B" and error(rec) < 0.3


@pytest.mark.parametrize("place,distance", [("A", 2.5), ("A", 8.0), ("C", 10.0), ("E", 8.0)])
def test_a_place_that_stands_the_robot_in_a_wall_is_not_a_candidate(lib, place, distance):
    world = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
    renderer = Renderer(world, effects=CLEAN)
    predictor = ViewPredictor(lib, renderer.camera, renderer.mount, world.to_gridmap())
    m = lib.places[place].marker
    pose = (m.x + distance * math.cos(m.yaw), m.y + distance * math.sin(m.yaw), m.yaw + math.pi)
    found = TriggerDetector(list(lib.triggers.values())).detect(
        to_gray(renderer.render_clean(pose)))
    branch = lib.branch("trigger")
    refuted = predictor.off_the_floor(predictor.sighting(found[0], branch), branch)
    assert place not in refuted
    # F's trigger on room 368's north wall: 8 m in front of it is the office block
    assert ("F" in refuted) == (distance >= 8.0), refuted


def test_a_stray_copy_no_place_explains_rules_nobody_out(scene):
    library, renderer, gray = scene
    detector = TriggerDetector(list(library.triggers.values()))
    found = detector.detect(gray, copies=True)
    # without B on that wall, the second copy is a stray where the library has no marker
    places = {pid: p for pid, p in library.places.items() if pid != "B"}
    stray = dataclasses.replace(library, places=places)
    predictor = ViewPredictor(stray, renderer.camera, renderer.mount)
    assert predictor.unexplained_copies(found[0], found[1:], stray.branch("trigger")) == {}
    full = ViewPredictor(library, renderer.camera, renderer.mount)
    refuted = full.unexplained_copies(found[0], found[1:], library.branch("trigger"))
    assert set(refuted) == set("BCDEF")
