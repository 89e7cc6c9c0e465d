"""Library loading and validation: every bad input is one line naming the file and key path."""
import os

import pytest
import yaml

from kidnap_recovery.library import Library, LibraryError, set_distance

from conftest import REPO

SHIPPED = os.path.join(REPO, "config/broun_hall/library.yaml")


def shipped_dict(images=True):
    with open(SHIPPED) as f:
        d = yaml.safe_load(f)
    if not images:
        for p in list(d["triggers"].values()) + list(d["objects"].values()) + [d["room_marker"]]:
            p.pop("image")
    return d


def test_shipped_library_loads_with_table10_sets():
    lib = Library.load(SHIPPED, check_images=False)
    assert list(lib.places) == list("ABCDEF")
    assert lib.places["A"].objects == ("fiducial_1", "fire_alarm")
    assert lib.places["F"].kind == "room" and lib.places["F"].second_marker is not None
    assert list(lib.objects)[0] == "fiducial_1"  # voting order = file order
    assert lib.quality()["min"] >= 0.6  # the thesis's distance threshold


def test_set_distance_formula():
    assert set_distance({"a", "b"}, {"a", "b"}) == 0
    assert set_distance({"a"}, {"b"}) == 1
    assert set_distance({"a", "b"}, {"b", "c"}) == pytest.approx(1 - 1 / 3)


def test_round_trip(tmp_path):
    lib = Library.load(SHIPPED, check_images=False)
    out = tmp_path / "lib.yaml"
    lib.save(str(out))
    again = Library.load(str(out), check_images=False)
    assert again.places == lib.places and again.objects.keys() == lib.objects.keys()
    assert again.room_marker.width == lib.room_marker.width


def mutate(fn):
    d = shipped_dict(images=False)
    fn(d)
    return d


BAD = [
    ("places.A.objects[1]", lambda d: d["places"]["A"]["objects"].__setitem__(1, "piano")),
    ("places.A.trigger", lambda d: d["places"]["A"].__setitem__("trigger", "nope")),
    ("places.B.kind", lambda d: d["places"]["B"].__setitem__("kind", "corridor")),
    ("places.C.marker.x", lambda d: d["places"]["C"]["marker"].__setitem__("x", "left")),
    ("places.C.marker.yaw", lambda d: d["places"]["C"]["marker"].pop("yaw")),
    ("objects.door.width", lambda d: d["objects"]["door"].__setitem__("width", -1)),
    ("objects.door.height", lambda d: d["objects"]["door"].__setitem__("height", 0)),
    ("objects.door.height", lambda d: d["objects"]["door"].__setitem__("height", 1e6)),
    ("triggers.trigger.width", lambda d: d["triggers"]["trigger"].__setitem__("width", True)),
    ("places.F.second_marker", lambda d: d["places"]["F"].pop("second_marker")),
    ("places.A.second_marker", lambda d: d["places"]["A"].__setitem__(
        "second_marker", {"x": 0, "y": 0, "yaw": 0})),
    ("places.D.objects[1]", lambda d: d["places"]["D"]["objects"].__setitem__(1, "door")),
    ("places.E.objects", lambda d: d["places"]["E"].__setitem__("objects", [])),
    ("places.E.colour", lambda d: d["places"]["E"].__setitem__("colour", "red")),
    ("objects.door.image", lambda d: d["objects"]["door"].__setitem__("image", "images/x.png")),
    ("places", lambda d: d.pop("places")),
    ("objects.trigger", lambda d: d["objects"].__setitem__("trigger", {"width": 1, "height": 1})),
    ("room_marker", lambda d: d.pop("room_marker")),
]


@pytest.mark.parametrize("key,fn", BAD, ids=[b[0] + str(i) for i, b in enumerate(BAD)])
def test_bad_field_names_file_and_key(tmp_path, key, fn):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(mutate(fn)))
    with pytest.raises(LibraryError) as e:
        Library.load(str(path), check_images=key.endswith("image"))
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(path)) and key in msg


def test_duplicate_ids_are_refused(tmp_path):
    text = open(SHIPPED).read().replace("  poster_2:", "  poster_1:", 1)
    path = tmp_path / "dup.yaml"
    path.write_text(text)
    with pytest.raises(LibraryError, match="duplicate key 'poster_1'"):
        Library.load(str(path), check_images=False)


def test_malformed_yaml_and_missing_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("places: [unclosed\n")
    with pytest.raises(LibraryError, match="not valid YAML at line"):
        Library.load(str(path))
    with pytest.raises(LibraryError, match="cannot read"):
        Library.load(str(tmp_path / "absent.yaml"))


def test_yaml_is_read_safely(tmp_path):
    path = tmp_path / "evil.yaml"
    path.write_text("!!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(LibraryError):
        Library.load(str(path))


def test_unreadable_and_empty_images(tmp_path):
    d = shipped_dict(images=False)
    (tmp_path / "images").mkdir()
    (tmp_path / "images" / "empty.png").write_bytes(b"")
    (tmp_path / "images" / "junk.png").write_bytes(b"not a png at all")
    for name in ("empty.png", "junk.png"):
        d["objects"]["door"]["image"] = f"images/{name}"
        path = tmp_path / "lib.yaml"
        path.write_text(yaml.safe_dump(d))
        with pytest.raises(LibraryError, match=r"objects\.door\.image: image unreadable"):
            Library.load(str(path))


def test_from_dict_parameter_server_form():
    d = shipped_dict(images=False)
    lib = Library.from_dict(d, source="/kidnap_recovery/library")
    assert lib.objects["door"].image is None
    d["places"]["A"]["kind"] = 3
    with pytest.raises(LibraryError, match=r"^/kidnap_recovery/library: places\.A\.kind"):
        Library.from_dict(d, source="/kidnap_recovery/library")
