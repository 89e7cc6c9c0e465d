"""config/broun_hall_marked: Broun Hall marked by the planner (issue 16). Its files are what
tools/make_broun_hall_marked.sh makes from the candidates (mark -> world), they agree with the
map, and kidnaps anywhere are run and scored there."""
import csv
import json
import math
import os

import numpy as np
import pytest
import yaml

from kidnap_recovery.cli import main
from kidnap_recovery.evaluation.views import free_pose, in_view
from kidnap_recovery.library import Library
from kidnap_recovery.matching import TRIGGER_MAX_OFF_AXIS_DEG, TriggerDetector
from kidnap_recovery.sim.simulation import Simulation
from kidnap_recovery.sim.world import World

from conftest import REPO

BASE = os.path.join(REPO, "config", "broun_hall_marked")
MAP, CANDIDATES, LIB, WORLD, WORLD_LIB = (os.path.join(BASE, f) for f in (
    "map.yaml", "candidates.yaml", "library.yaml", "world.yaml", "world_library.yaml"))
STALE = "config/broun_hall_marked is stale: run tools/make_broun_hall_marked.sh"


def _yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


def test_map_is_broun_halls():
    ours, thesis = _yaml(MAP), _yaml(os.path.join(REPO, "config", "broun_hall", "map.yaml"))
    assert os.path.samefile(os.path.join(BASE, ours.pop("image")),
                            os.path.join(REPO, "config", "broun_hall", thesis.pop("image")))
    assert ours == thesis


@pytest.fixture(scope="module")
def remade(tmp_path_factory):
    """The planner's library and the world, made again from the shipped candidates with the
    parameters the shipped library records."""
    out = tmp_path_factory.mktemp("remade")
    m = _yaml(LIB)["marking"]
    reach = ["--reach"] if m.get("reach") else []
    assert main(["mark", "--map", MAP, "--candidates", CANDIDATES,
                 "--fov", ",".join(map(str, m["fov"])), "--angle", str(m["angle_deg"]),
                 "--threshold", str(m["threshold"]), "--start", ",".join(map(str, m["start"])),
                 "-o", str(out / "library.yaml")] + reach) == 0
    assert main(["world", "--map", MAP, "--library", str(out / "library.yaml"),
                 "-o", str(out / "world.yaml")]) == 0
    return out


def test_library_is_the_planners(remade):
    ours, again = _yaml(LIB), _yaml(remade / "library.yaml")
    assert ours["places"] == again["places"], STALE
    assert ours["marking"]["coverage"] == again["marking"]["coverage"], STALE


def test_world_is_the_one_world_makes(remade):
    def hung(path):
        return [{k: v for k, v in o.items() if k != "texture"} for o in _yaml(path)["objects"]]
    assert hung(WORLD) == hung(remade / "world.yaml"), STALE
    assert _yaml(WORLD)["walls"] == _yaml(remade / "world.yaml")["walls"], STALE


def test_the_plan_covers_the_floor_with_the_planners_places():
    m = _yaml(LIB)["marking"]
    # counted where the trigger and every object of a place are in view, within their reach
    # (docs/marking.md); the corners, where only markers nearer than 1.8 m or seen beyond 50
    # deg are, stay uncovered
    assert m["coverage"] > 0.85 and len(m["places"]) >= 20 and m["reach"]
    assert not m.get("unfit_candidates")  # every candidate's objects fit on its wall


def test_library_validates_against_the_map(capsys):
    assert main(["library", "show", WORLD_LIB, "--map", MAP]) == 0
    assert f"{len(_yaml(LIB)['places'])} places" in capsys.readouterr().out


def test_world_hangs_each_place_as_the_library_says():
    world, library = World.load(WORLD), Library.load(WORLD_LIB)
    assert set(library.places) == set(Library.load(LIB, check_images=False).places)
    for pid, place in library.places.items():
        pics = [o for o in world.objects if o.place == pid]
        trig = next(o for o in pics if o.label == "trigger")
        # snapped onto the wall traced from the map: within the planner's 0.30 m
        assert math.hypot(trig.x - place.marker.x, trig.y - place.marker.y) < 0.3, pid
        labels = sorted(o.label for o in pics if o.label not in ("trigger", "room_marker"))
        assert labels == sorted(place.objects), pid


def test_kidnaps_anywhere_are_run_and_scored(tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["evaluate", "--world", WORLD, "--library", WORLD_LIB, "--map", MAP,
                 "--trials", "3", "--seed", "1", "--anywhere", "--out", str(out),
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["settings"]["anywhere"] and summary["trials"] == 3
    rows = list(csv.DictReader((out / "trials.csv").open()))
    assert len(rows) == 3 and all(1 <= int(r["views"]) <= 10 for r in rows)
    assert summary["wrong_places_published"] == 0 and summary["gross_errors"] == 0
    assert summary["recovery_rate"] >= 2 / 3
    assert "any free pose, turning" in (out / "report.md").read_text()


def test_planned_within_the_angle_the_trigger_detector_finds_a_trigger():
    """The plan counts a cell as covered only where the trigger is seen within the detector's
    limit; the limit is what the detector does: in the marked building, 3 m from each trigger,
    it finds nearly every trigger 5 deg inside the limit, most at it, and few 15 deg beyond."""
    assert _yaml(LIB)["marking"]["angle_deg"] == TRIGGER_MAX_OFF_AXIS_DEG
    world, library = World.load(WORLD), Library.load(WORLD_LIB)
    sim = Simulation(world, seed=1)
    floor = world.to_gridmap()
    detector = TriggerDetector(list(library.triggers.values()))

    def found_share(angle_deg, distance=3.0):
        found, views = 0, 0
        for t in (o for o in world.objects if o.label == "trigger"):
            for side in (-1, 1):
                a = math.atan2(t.normal[1], t.normal[0]) + side * math.radians(angle_deg)
                x, y = t.x + distance * math.cos(a), t.y + distance * math.sin(a)
                pose = (x, y, math.atan2(t.y - y, t.x - x))
                if not free_pose(sim, floor, x, y) or in_view(sim.renderer, world.segments,
                                                               pose, t) < 0.999:
                    continue
                seen = sim.renderer.camera.project(
                    sim.renderer.world_to_camera(pose, t.corners())).mean(axis=0)
                views += 1
                found += any(np.linalg.norm(d.corners.mean(axis=0) - seen) < 20
                             for d in detector.detect(sim.image(pose, yaw_rate=0.0)))
        assert views >= 20, angle_deg
        return found / views

    assert found_share(TRIGGER_MAX_OFF_AXIS_DEG - 5) >= 0.85
    assert found_share(TRIGGER_MAX_OFF_AXIS_DEG) >= 0.6
    assert found_share(TRIGGER_MAX_OFF_AXIS_DEG + 15) <= 0.3


def test_the_vote_tests_first_the_objects_the_frame_shows():
    """25 places share one trigger here: in the library's order a frame of K searched nine
    other places' absent objects before K's notice board. The objects whose predicted views look
    most like their photos go first (recognition._Frame.most_alike_first): K is named after
    its own objects."""
    from kidnap_recovery.recognition import Recognizer
    from kidnap_recovery.sim.renderer import Renderer
    world, library = World.load(WORLD), Library.load(WORLD_LIB)
    renderer = Renderer(world)
    rec = Recognizer(library, camera=renderer.camera, mount=renderer.mount,
                     gridmap=world.to_gridmap())
    m = library.places["K"].marker
    pose = (m.x + 4.0 * math.cos(m.yaw), m.y + 4.0 * math.sin(m.yaw), m.yaw + math.pi)
    r = rec.recognize(renderer.render(pose))
    assert r.place is not None and r.place.id == "K"
    assert [s.object for s in r.vote.steps][:1] in (["notice_board"], ["fire_extinguisher"])
    assert r.vote.tested <= 2


@pytest.mark.parametrize("far, brought_in", [(14, True), (12, False)])
def test_mark_ends_the_bands_where_the_trigger_is_still_found(tmp_path, capsys, far,
                                                              brought_in):
    """The shipped plan's --fov 1.8,14 would promise each place 14 m; the trigger is found
    head-on up to 13 m at 1280x720 (detectability.trigger_reach), and no band goes farther."""
    out_lib = tmp_path / "library.yaml"
    assert main(["mark", "--map", MAP, "--candidates", CANDIDATES, "--fov", f"1.8,{far}",
                 "--threshold", "0.6", "--start", "2.2,1.5", "--reach", "-o", str(out_lib)]) == 0
    out = capsys.readouterr().out
    assert ("the trigger 'trigger' is found head-on up to 13 m (fx 979 px), nearer than "
            f"--fov's far end {far} m" in out) == brought_in, out
    bands = {p["id"]: p["distance_m"] for p in _yaml(out_lib)["marking"]["places"]}
    assert max(b[1] for b in bands.values()) == 13.0  # F2's own 14 m brought in too
    assert bands["G"] == [1.8, min(far, 13.0)]  # its objects have no photo: no reach of theirs


def test_mark_warns_of_a_trigger_not_found_within_the_field_of_view(tmp_path, capsys):
    """Nearer than --fov's near end the trigger is lost (13 m at 1280x720, --fov 14,20): only
    candidates with a nearer field of view of their own (F and F2, 1-14 m) can cover a cell."""
    out_lib = tmp_path / "library.yaml"
    assert main(["mark", "--map", MAP, "--candidates", CANDIDATES, "--fov", "14,20",
                 "--threshold", "0.6", "--start", "2.2,1.5", "--reach", "-o", str(out_lib)]) == 0
    out = capsys.readouterr().out
    assert "warning: the trigger 'trigger' is not found head-on beyond 14 m" in out, out
    own = {k for k, c in _yaml(CANDIDATES)["candidates"].items() if "fov" in c}
    assert own and set(_yaml(out_lib)["places"]) == own
