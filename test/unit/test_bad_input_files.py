"""Bad files get one clear line, never a traceback: hundreds of seeded corruptions of every
shipped file a user gives the CLI (fuzz.py), and the cases a fuzzer is unlikely to hit."""
import atexit
import math
import os
import re
import shutil
import tempfile

import cv2
import numpy as np
import pytest
import yaml

from conftest import REPO
from fuzz import check_loader, parsed
from kidnap_recovery import yamlfile
from kidnap_recovery.calibration import ThesisCalibration
from kidnap_recovery.camera import CameraModel
from kidnap_recovery.cli import build_parser
from kidnap_recovery.commands.vote import load_reports
from kidnap_recovery.evaluation.demo import demo_kidnaps
from kidnap_recovery.errors import InputError
from kidnap_recovery.evaluation.realistic import PROFILES_FILE, load_profiles
from kidnap_recovery.gridmap import FREE, OCCUPIED, GridMap
from kidnap_recovery.library import Library, LibraryError, MarkerPose, check_marker
from kidnap_recovery.marking import Candidates
from kidnap_recovery.policy.params import RECOVERY_PARAMS, RecoveryParams
from kidnap_recovery.sim.world import World

CONFIG = os.path.join(REPO, "config", "broun_hall")
LIB = os.path.join(CONFIG, "library.yaml")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A folder the variants are written to: small valid copies of the library's pictures (the
    real ones would make each load slow), the broken pictures ODD_VALUES names, the textures
    and the map image."""
    d = tmp_path_factory.mktemp("fuzz")
    (d / "images").mkdir()
    rng = np.random.default_rng(0)
    for name in os.listdir(os.path.join(CONFIG, "images")):
        cv2.imwrite(str(d / "images" / name), rng.integers(0, 255, (24, 24), np.uint8))
    (d / "images" / "empty.png").write_bytes(b"")
    with open(os.path.join(CONFIG, "images", "door.png"), "rb") as f:
        (d / "images" / "corrupt.png").write_bytes(f.read()[:200])
    cv2.imwrite(str(d / "images" / "tiny.png"), np.zeros((1, 1), np.uint8))
    os.symlink(os.path.join(CONFIG, "textures"), d / "textures")
    shutil.copy(os.path.join(CONFIG, "map.pgm"), d)
    return d


def _world(path):
    World.load(path).to_gridmap(0.5)  # the rooms' seeds and the walls' span are checked here


_REPORTS_LIB = Library.load(LIB, check_images=False)
_MAP = GridMap.load(os.path.join(CONFIG, "map.yaml"))


def _library_on_map(path):
    Library.load(path).check_against(_MAP)


def _calibrate(path):
    """The samples CSV through `kidnap_recovery calibrate` (the CLI is its only reader)."""
    args = build_parser().parse_args(["calibrate", path, "--json"])
    args.func(args)

_WORLD_OUT = tempfile.mkdtemp(prefix="kr_fuzz_world_")
atexit.register(shutil.rmtree, _WORLD_OUT, True)


def _world_command(map_path, library_path=None):
    """`kidnap_recovery world` on a map (and a library), writing to a scratch folder."""
    out = os.path.join(_WORLD_OUT, "world.yaml")
    argv = ["world", "--map", map_path, "-o", out] + (
        ["--library", library_path] if library_path else [])
    args = build_parser().parse_args(argv)
    args.func(args)


def _library_hung(path):
    _world_command(os.path.join(CONFIG, "map.yaml"), path)


def _surveyed_library():
    """The shipped library as `kidnap_recovery survey` writes it: every pose with its σ."""
    d = tempfile.mkdtemp(prefix="kr_fuzz_surveyed_")
    atexit.register(shutil.rmtree, d, True)
    os.symlink(os.path.join(CONFIG, "images"), os.path.join(d, "images"))
    data = Library.load(LIB).to_dict(base_dir=CONFIG)
    sigma = {"x": 0.004, "y": 0.003, "z": 0.002, "yaw": 0.005}
    for place in data["places"].values():
        for pose in [place["marker"], place.get("second_marker")] + list(
                place.get("layout", {}).values()):
            if pose is not None:
                pose["sigma"] = dict(sigma)
    path = os.path.join(d, "library.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(data, f, sort_keys=False)
    return path


_BROUN_HALL = []  # loaded by the first route variant: the world file is slow to parse


def _route(path):
    """A route as `record` checks it before driving: its fields, then each waypoint on the
    floor of the world it is driven in."""
    from kidnap_recovery.sim.drive import Route, check_route
    from kidnap_recovery.sim.simulation import ROBOT_RADIUS

    if not _BROUN_HALL:
        _BROUN_HALL.append(World.load(os.path.join(CONFIG, "world.yaml")))
    check_route(Route.load(path), _BROUN_HALL[0], ROBOT_RADIUS)


# file, the shipped original, how its users load it, variants (the world file is slow to parse)
FILES = [
    ("library.yaml", LIB, _library_on_map, 400),
    ("surveyed_library.yaml", _surveyed_library(), _library_on_map, 200),
    ("world.yaml", os.path.join(CONFIG, "world.yaml"), _world, 200),
    ("map.yaml", os.path.join(CONFIG, "map.yaml"), GridMap.load, 400),
    ("world_map.yaml", os.path.join(CONFIG, "map.yaml"), _world_command, 80),
    ("world_library.yaml", LIB, _library_hung, 80),
    ("camera.yaml", os.path.join(CONFIG, "camera.yaml"), CameraModel.load_yaml, 400),
    ("calibration.yaml", os.path.join(CONFIG, "calibration.yaml"), ThesisCalibration.load, 400),
    ("candidates.yaml", os.path.join(CONFIG, "candidates.yaml"), Candidates.load, 300),
    ("reports.yaml", os.path.join(REPO, "test", "data", "reports_place_b.yaml"),
     lambda p: load_reports(p, _REPORTS_LIB), 400),
    ("samples.csv", os.path.join(CONFIG, "calibration_samples.csv"), _calibrate, 200),
    ("recovery.yaml", RECOVERY_PARAMS, RecoveryParams.load, 300),
    ("evaluation_profiles.yaml", PROFILES_FILE, load_profiles, 300),
    ("route.yaml", os.path.join(CONFIG, "route.yaml"), _route, 300),
]


@pytest.mark.filterwarnings("error")  # a warning would be a second line on stderr
@pytest.mark.parametrize("name, original, load, n", FILES, ids=[f[0] for f in FILES])
def test_fuzzed_files_load_or_give_one_line(workdir, capfd, name, original, load, n):
    load(original)  # the original is valid: the variants start from a good file
    with open(original) as f:
        text = f.read()
    refused = check_loader(load, str(workdir / name), text, n, seed=len(name))
    # Most corruptions must be caught; some (a changed comment, a reordered key) are harmless.
    assert n // 3 < refused < n, refused
    assert capfd.readouterr().err == ""  # nor did OpenCV's C++ write to stderr


def test_the_fuzz_check_fails_on_a_traceback_or_a_vague_message(tmp_path):
    def crash(_path):
        raise KeyError("x")

    def vague(_path):
        raise InputError("something is wrong\nsomewhere")

    text = "a: 1\nb: [1, 2]\n"
    for loader in (crash, vague):
        with pytest.raises(AssertionError, match="variant 0"):
            check_loader(loader, str(tmp_path / "f.yaml"), text, 1, seed=0)


YAML = [f for f in FILES if f[0].endswith(".yaml")]


@pytest.mark.parametrize("load", [f[2] for f in YAML], ids=[f[0] for f in YAML])
@pytest.mark.parametrize("text", [
    "!!python/object/apply:os.system ['touch PWNED']\n",
    "a: !!python/object/apply:os.system ['touch PWNED']\n",
    "- !!python/object/new:os.system ['touch PWNED']\n",
], ids=["root", "value", "item"])
def test_no_file_runs_code(tmp_path, monkeypatch, load, text):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.yaml").write_text(text)
    with pytest.raises(InputError, match="f.yaml: .*not valid YAML"):
        load(str(tmp_path / "f.yaml"))
    assert not (tmp_path / "PWNED").exists()


def test_yaml_is_read_safely_everywhere():
    """Every YAML read goes through yamlfile.read (a safe loader); nothing unpickles or evals."""
    unsafe = re.compile(r"yaml\.(load|load_all|unsafe_load|full_load)\(|FullLoader|UnsafeLoader"
                        r"|yaml\.Loader\b|pickle|\beval\(|\bexec\(|allow_pickle=True")
    hits = []
    for root, _, names in os.walk(os.path.join(REPO, "src")):
        for name in names:
            if name.endswith(".py"):
                path = os.path.join(root, name)
                with open(path) as f:
                    hits += [f"{path}:{i}: {line.strip()}" for i, line in enumerate(f, 1)
                             if unsafe.search(line)]
    allowed = [h for h in hits if h.endswith("yaml.load(f, Loader=UniqueKeyLoader)")
               and "yamlfile.py" in h]
    assert len(allowed) == 1 and hits == allowed, hits


@pytest.mark.parametrize("load", [f[2] for f in YAML], ids=[f[0] for f in YAML])
@pytest.mark.parametrize("content, message", [
    (b"", "expected a mapping|expected a list|expected a camera|missing"),
    (b"a: \xc3\x28 garbage", "not valid YAML"),  # no UTF-8
    (b"[" * 5000, "not valid YAML"),  # deeper than the parser's recursion
    (b"a: 1\na: 2\n", "duplicate key 'a' at line 2"),
    (b"? [1, 2]\n: x\n", "not valid YAML"),  # an unhashable key
    (b"a: !!int foo\n", "not valid YAML"),
    (b"a: 2001-13-45\n", "not valid YAML"),
], ids=["empty", "bytes", "deep", "duplicate", "unhashable", "bad-int", "bad-date"])
def test_unreadable_documents(tmp_path, load, content, message):
    path = tmp_path / "f.yaml"
    path.write_bytes(content)
    with pytest.raises(InputError, match=message) as e:
        load(str(path))
    assert "\n" not in str(e.value) and str(path) in str(e.value)


def test_merge_keys_still_work(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text("base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  y: 3\n")
    assert yamlfile.read(str(path), InputError)["other"] == {"x": 1, "y": 3}


@pytest.mark.parametrize("load", [f[2] for f in FILES], ids=[f[0] for f in FILES])
def test_missing_file_and_directory(tmp_path, load):
    for path in (tmp_path / "absent.yaml", tmp_path):
        with pytest.raises(InputError, match="cannot read"):
            load(str(path))


def test_alias_bomb_is_refused_quickly(tmp_path):
    """A list of nine aliases of a list of nine aliases ... (a billion leaves when printed) as a
    place's objects: the error must not print them (it would never end)."""
    bomb = "&a0 [x, x, x, x, x, x, x, x, x]"
    for i in range(1, 9):
        bomb = f"&a{i} [{bomb}, {', '.join([f'*a{i - 1}'] * 8)}]"
    data = parsed(LIB)
    data["places"]["A"]["objects"] = "BOMB"
    path = tmp_path / "bomb.yaml"
    path.write_text(yaml.safe_dump(data).replace("BOMB", bomb))
    with pytest.raises(LibraryError, match=r"places.A.objects\[0\]: unknown object \[\[") as e:
        Library.load(str(path), check_images=False)
    assert len(str(e.value)) < len(str(path)) + 200


def _library(tmp_path, edit, images=None):
    """The shipped library edited by `edit(data)`, written next to `images` (default: the
    shipped pictures)."""
    data = parsed(LIB)
    edit(data)
    os.symlink(images or os.path.join(CONFIG, "images"), tmp_path / "images")
    path = tmp_path / "lib.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.mark.parametrize("name, write, message", [
    ("missing.png", None, "image not found"),
    ("empty.png", lambda p: p.write_bytes(b""), "image unreadable"),
    ("corrupt.png", lambda p: p.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 50), "image unreadable"),
    ("text.png", lambda p: p.write_text("not a picture"), "image unreadable"),
    ("tiny.png", lambda p: cv2.imwrite(str(p), np.zeros((5, 5), np.uint8)), "image too small"),
    ("dir.png", lambda p: p.mkdir(), "image not found"),
])
def test_bad_library_images(tmp_path, name, write, message):
    images = tmp_path / "pics"
    shutil.copytree(os.path.join(CONFIG, "images"), images)
    if write:
        write(images / name)

    def edit(data):
        data["objects"]["door"]["image"] = f"images/{name}"

    path = _library(tmp_path, edit, str(images))
    with pytest.raises(LibraryError, match=f"objects.door.image: {message}"):
        Library.load(path)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["objects"]["door"].update(width=1e6), "objects.door.width: .*over 100 m"),
    (lambda d: d["objects"]["door"].update(height=-1), "objects.door.height: expected a positive"),
    (lambda d: d["places"]["A"]["marker"].update(x=float("nan")), "places.A.marker.x"),
    (lambda d: d["places"]["B"].update(objects=["door", "door"]), r"places.B.objects\[1\]: dup"),
    (lambda d: d["places"]["C"].update(trigger="nope"), "places.C.trigger: unknown trigger"),
    (lambda d: d["objects"].update(trigger={"width": 1, "height": 1}), "objects.trigger: id"),
], ids=["huge", "negative", "nan", "duplicate-object", "unknown-trigger", "id-clash"])
def test_bad_library_values(tmp_path, edit, message):
    with pytest.raises(LibraryError, match=message):
        Library.load(_library(tmp_path, edit), check_images=False)


def test_every_marker_of_the_shipped_library_is_checked_against_its_map():
    """The shipped library fits its map (the fuzz test starts from that), and the check looks
    at every marker: each one turned to face its wall is refused, naming it."""
    data = parsed(LIB)
    Library.from_dict(data, source="lib.yaml", check_images=False).check_against(_MAP)
    markers = [(pid, key) for pid, place in data["places"].items()
               for key in ("marker", "second_marker") if key in place]
    assert len(markers) == len(data["places"]) + 1  # room F has a second marker
    for pid, key in markers:
        flipped = parsed(LIB)
        flipped["places"][pid][key]["yaw"] += math.pi
        lib = Library.from_dict(flipped, source="lib.yaml", check_images=False)
        with pytest.raises(LibraryError, match=f"^lib.yaml: places.{pid}.{key}: faces no free"):
            lib.check_against(_MAP)


@pytest.mark.parametrize("place, key, change, message", [
    ("A", "marker", {"x": 500.0}, "places.A.marker: .500, 1.5. is off the map"),
    ("F", "second_marker", {"y": -40.0}, "places.F.second_marker: .* off the map"),
    ("A", "marker", {"yaw": 3.14159265}, "places.A.marker: faces no free space"),  # flipped
    ("B", "marker", {"yaw": 1.5708}, "places.B.marker: faces no free space"),  # along its wall
    # 0.3 m in front of the office block's wall
    ("A", "marker", {"x": 2.7, "y": 10.0}, "places.A.marker: faces no free space"),
], ids=["off-map", "second-off-map", "flipped", "along-wall", "facing-wall"])
def test_markers_checked_against_the_map(tmp_path, place, key, change, message):
    def edit(data):
        data["places"][place][key].update(change)

    lib = Library.load(_library(tmp_path, edit), check_images=False)
    with pytest.raises(LibraryError, match=message) as e:
        lib.check_against(_MAP)
    assert str(e.value).startswith(f"{lib.source}: ") and "\n" not in str(e.value)


def test_marker_check_on_a_coarse_map():
    """With 1 m cells the wall clearance alone is longer than FRONT_CLEARANCE: still checked."""
    data = np.full((20, 40), FREE, np.int8)
    data[:, 0] = OCCUPIED  # the west wall; the marker on it faces east
    grid = GridMap(data, 1.0, (0.0, 0.0, 0.0), "coarse")
    pose = MarkerPose(0.5, 10.0, 0.0)
    check_marker(grid, pose, "lib.yaml", "places.A.marker")
    with pytest.raises(LibraryError, match="faces no free space"):
        check_marker(grid, MarkerPose(0.5, 10.0, math.pi), "lib.yaml", "places.A.marker")


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["walls"][0]["points"].append([1e300, 1e300]), "walls: span .* too many"),
    (lambda d: d["walls"][0]["points"].append([40000, 0]), "walls: span .* too many"),
    (lambda d: d["laser"].update(angle_increment=1e-300), "laser.angle_increment: .* beams"),
    (lambda d: d["camera"].update(width=10 ** 9), "camera.width: expected a positive integer"),
], ids=["inf-span", "km-span", "beams", "camera"])
def test_absurd_world_sizes(tmp_path, edit, message):
    with pytest.raises(InputError, match=message):
        World.load(_edited_world(tmp_path, edit)).to_gridmap()


def _edited_world(folder, edit):
    """The shipped world file edited by edit(data), written in folder (beside its textures)."""
    data = parsed(os.path.join(CONFIG, "world.yaml"))
    edit(data)
    os.symlink(os.path.join(CONFIG, "textures"), folder / "textures")
    path = folder / "world.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["doors"][0].update(closed="yes"), r"doors\[0\].closed: expected true or false"),
    (lambda d: d["doors"][0].update(points=[[27, 11.55]]), r"doors\[0\].points: expected the two"),
    (lambda d: d["doors"][0].update(points=[[27, 12], [27, 12]]), r"doors\[0\].points: the leaf"),
    (lambda d: d["doors"][0].update(points=[[27, "x"], [27, 12]]), r"doors\[0\].points\[0\]\[1\]"),
    (lambda d: d["doors"][0].pop("closed"), r"doors\[0\].closed: missing"),
    (lambda d: d["doors"][0].update(hinge=1), r"doors\[0\].hinge: unknown key"),
    (lambda d: d.update(doors={"a": 1}), r"doors: expected a list"),
], ids=["closed", "one-end", "same-ends", "coordinate", "no-state", "unknown", "not-a-list"])
def test_bad_doors(tmp_path, edit, message):
    """The fuzzer rarely lands on the one door of the shipped world: each mistake once here."""
    with pytest.raises(InputError, match=message):
        World.load(_edited_world(tmp_path, edit))


def test_a_closed_door_is_a_wall(tmp_path):
    path = _edited_world(tmp_path, lambda d: d["doors"][0].update(closed=True))
    closed, open_ = World.load(path), World.load(os.path.join(CONFIG, "world.yaml"))
    assert len(closed.segments) == len(open_.segments) + 1
    assert tuple(closed.segments[-1]) == closed.doors[0].leaf
    r, c = closed.to_gridmap().world_to_cell(27.0, 12.0)
    assert closed.to_gridmap().data[r, c] == OCCUPIED != open_.to_gridmap().data[r, c]


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["robot"].update(kidnaps={"x": 1}), r"robot.kidnaps: expected a list of poses"),
    (lambda d: d["robot"]["kidnaps"][0].pop("yaw"), r"robot.kidnaps\[0\].yaw: missing"),
    (lambda d: d["robot"]["kidnaps"][1].update(x="east"), r"robot.kidnaps\[1\].x: expected a "),
    (lambda d: d["robot"]["kidnaps"][0].update(label=3), r"robot.kidnaps\[0\].label: expected a "),
    (lambda d: d["robot"]["kidnaps"][0].update(z=1), r"robot.kidnaps\[0\].z: unknown key"),
], ids=["not-a-list", "no-yaw", "coordinate", "label", "unknown"])
def test_bad_demo_kidnaps(tmp_path, edit, message):
    """The demo's kidnaps (robot.kidnaps), each mistake once."""
    with pytest.raises(InputError, match=message):
        World.load(_edited_world(tmp_path, edit))


def test_a_demo_kidnap_off_the_floor_names_it(tmp_path):
    world = World.load(_edited_world(
        tmp_path, lambda d: d["robot"]["kidnaps"][1].update(x=0.1, y=1.5)))  # against A's wall
    with pytest.raises(InputError) as e:
        demo_kidnaps(world)
    assert str(e.value).startswith(f"{world.source}: robot.kidnaps[1]: (0.1, 1.5) is not free floor")
    assert "\n" not in str(e.value)
