"""The objects' layout in the library: loading, validation against the file and the map, the
marking planner passing it through, and `library show --map` reporting it."""
import json
import math
import os

import pytest
import yaml

from conftest import REPO
from kidnap_recovery import cli
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.library import Library, LibraryError
from kidnap_recovery.marking import Candidates, FieldOfView, plan

BASE = os.path.join(REPO, "config", "broun_hall")
SHIPPED = os.path.join(BASE, "library.yaml")
MAP = GridMap.load(os.path.join(BASE, "map.yaml"))


def shipped(edit=None):
    with open(SHIPPED) as f:
        d = yaml.safe_load(f)
    if edit:
        edit(d)
    return d


def write(tmp_path, data):
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.mark.parametrize("building", ["broun_hall", "atrium_hall"])
def test_shipped_layout_is_the_worlds(building):
    base = os.path.join(REPO, "config", building)
    lib = Library.load(os.path.join(base, "library.yaml"), check_images=False)
    world = yaml.safe_load(open(os.path.join(base, "world.yaml")))
    for p in lib.places.values():
        assert set(p.layout) == set(p.objects)
        for oid, pose in p.layout.items():
            w = next(o for o in world["objects"] if o.get("place") == p.id
                     and o.get("label") == oid)
            assert (pose.x, pose.y, pose.z, pose.yaw) == (w["x"], w["y"], w["z"], w["yaw"])
    lib.check_against(GridMap.load(os.path.join(base, "map.yaml")))


def test_without_layout_nothing_changes(tmp_path):
    def drop(d):
        for p in d["places"].values():
            p.pop("layout")
    lib = Library.load(write(tmp_path, shipped(drop)), check_images=False)
    assert not lib.has_layout and all(p.layout is None for p in lib.places.values())
    assert "layout" not in yaml.safe_load(open(write(tmp_path, lib.to_dict())))["places"]["A"]


def test_layout_round_trips_and_may_leave_objects_out(tmp_path):
    lib = Library.load(write(tmp_path, shipped(
        lambda d: d["places"]["B"]["layout"].pop("door"))), check_images=False)
    assert set(lib.places["B"].layout) == {"fire_alarm", "fire_extinguisher"}
    out = tmp_path / "again.yaml"
    lib.save(str(out))
    assert Library.load(str(out), check_images=False).places == lib.places


@pytest.mark.parametrize("key, edit, message", [
    ("places.A.layout.piano", lambda d: d["places"]["A"]["layout"].__setitem__(
        "piano", {"x": 0, "y": 1, "yaw": 0}), "unknown object 'piano'"),
    ("places.A.layout.door", lambda d: d["places"]["A"]["layout"].__setitem__(
        "door", {"x": 0, "y": 1, "yaw": 0}), "not one of the place's objects"),
    ("places.A.layout.fire_alarm.yaw", lambda d: d["places"]["A"]["layout"]["fire_alarm"].pop(
        "yaw"), "missing"),
    ("places.A.layout.fire_alarm.z", lambda d: d["places"]["A"]["layout"]["fire_alarm"].__setitem__(
        "z", "high"), "expected a number"),
    ("places.A.layout", lambda d: d["places"]["A"].__setitem__("layout", [1]), "a mapping"),
], ids=["unknown", "not-the-places", "no-yaw", "bad-z", "not-a-mapping"])
def test_bad_layout_names_file_and_key(tmp_path, key, edit, message):
    path = write(tmp_path, shipped(edit))
    with pytest.raises(LibraryError, match=message) as e:
        Library.load(path, check_images=False)
    assert str(e.value).startswith(f"{path}: {key}: ") and "\n" not in str(e.value)


@pytest.mark.parametrize("change, message", [
    ({"x": -50.0}, "is off the map"),
    ({"yaw": 3.14159265}, "faces no free space"),  # flipped: it faces its own wall
    # on the office block's north face, facing the north hallway: the block hides it from A
    ({"x": 8.0, "y": 17.0, "yaw": 1.57079633}, "a wall on the map .* stands between it and"),
], ids=["off-map", "flipped", "behind-a-wall"])
def test_layout_checked_against_the_map(tmp_path, change, message):
    lib = Library.load(write(tmp_path, shipped(
        lambda d: d["places"]["A"]["layout"]["fire_alarm"].update(change))), check_images=False)
    with pytest.raises(LibraryError, match=message) as e:
        lib.check_against(MAP)
    assert "places.A.layout.fire_alarm: " in str(e.value) and "\n" not in str(e.value)


def test_show_reports_each_objects_distance_to_its_marker(capsys):
    assert cli.main(["library", "show", SHIPPED, "--map", os.path.join(BASE, "map.yaml")]) == 0
    out = capsys.readouterr().out
    assert "A: fiducial_1 0.80, fire_alarm 0.84" in out
    assert cli.main(["library", "show", SHIPPED, "--json"]) == 0
    layout = json.loads(capsys.readouterr().out)["layout"]
    assert layout["F"]["chair_2"] == pytest.approx(((25.9 - 24) ** 2 + 0.75 ** 2) ** 0.5, abs=1e-3)


def test_marking_writes_the_layout_of_the_candidates_file():
    c = Candidates.load(os.path.join(BASE, "candidates.yaml"))
    m = plan(MAP, c, FieldOfView(2.0, 14.0, math.radians(60)), 0.6, (2.2, 1.5))
    a = m.library.places["A"]
    assert a.layout == c.candidates["A"].layout and set(a.layout) == set(a.objects)
    assert all(p.layout is None for pid, p in m.library.places.items() if pid != "A")
