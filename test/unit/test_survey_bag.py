"""`kidnap_recovery survey` on a bag the simulator records here (not committed): a drive up to
Broun Hall's place B and into room F recovers their markers to 3 cm / 1° of the world's truth
from a library whose poses were all moved by 0.3 m and turned by 5°, keeps (and names) the
markers it never saw, and writes the report, the plot and the photos."""
import math
import os

import cv2
import pytest
import yaml

from conftest import REPO

pytest.importorskip("rosbag")

from kidnap_recovery.cli import main  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402
from kidnap_recovery.pose2d import wrap  # noqa: E402
from kidnap_recovery.sim.world import World  # noqa: E402
from kidnap_recovery.survey import perturbed_library, world_truth  # noqa: E402

CONFIG = os.path.join(REPO, "config", "broun_hall")
WORLD = os.path.join(CONFIG, "world.yaml")
MAP = os.path.join(CONFIG, "map.yaml")
# 45 s: towards B along the south hallway, up the east one, into room F facing its trigger,
# then its room marker. The drive's length is what the test costs (rendering, then the survey).
ROUTE = """speed: 0.6
waypoints:
  - {x: 24.5, y: 1.6, yaw: 0.0, pause: 0.5}
  - {x: 27.5, y: 1.6, yaw: 0.0, pause: 0.5}
  - {x: 28.4, y: 3.0}
  - {x: 28.4, y: 12.0}
  - {x: 26.0, y: 12.0}
  - {x: 24.0, y: 10.0, yaw: 1.5708}
  - {x: 24.0, y: 12.5, yaw: 1.5708, pause: 0.5}
  - {x: 24.0, y: 12.5, yaw: 3.1416}
  - {x: 22.5, y: 12.0, yaw: 3.1416, pause: 0.5}
"""
SEEN = [("B", "marker"), ("F", "marker"), ("F", "second_marker")]


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    """The bag, and the perturbed library beside it."""
    from kidnap_recovery.evaluation.campaigns import mcl_params
    from kidnap_recovery.ros.bag import record
    from kidnap_recovery.sim.drive import Route

    d = tmp_path_factory.mktemp("survey")
    (d / "route.yaml").write_text(ROUTE)
    bag = str(d / "drive.bag")
    record(World.load(WORLD), Route.load(str(d / "route.yaml")), bag, camera_hz=2.0,
           compressed=True, seed=1, localizer_config=mcl_params()[0])
    lib = str(d / "perturbed.yaml")
    perturbed_library(Library.load(os.path.join(CONFIG, "library.yaml"))).save(lib)
    return d, bag, lib


@pytest.fixture(scope="module")
def surveyed(drive):
    d, bag, lib = drive
    out = str(d / "surveyed.yaml")
    code = main(["survey", "--bag", bag, "--library", lib, "-o", out, "--map", MAP,
                 "--world", WORLD, "--photos", str(d / "photos"), "--use-photos"])
    return code, out


def test_the_survey_recovers_the_markers_it_saw_within_3_cm_and_1_degree(drive, surveyed):
    code, out = surveyed
    assert code == 0
    lib = Library.load(out)
    truth = world_truth(World.load(WORLD), lib)
    for place, key in SEEN:
        m = getattr(lib.places[place], key)
        x, y, z, yaw = truth[(place, key)]
        assert math.hypot(m.x - x, m.y - y) < 0.03, (place, key)
        assert abs(wrap(m.yaw - yaw)) < math.radians(1.0), (place, key)
        assert abs(m.z - z) < 0.03, (place, key)
        assert 0 < m.sigma.x < 0.05 and 0 < m.sigma.yaw < math.radians(2)
    # the objects of B and F: on the wall of their marker, within 5 cm
    for place in ("B", "F"):
        for oid, m in lib.places[place].layout.items():
            x, y, z, yaw = truth[(place, oid)]
            assert math.hypot(m.x - x, m.y - y) < 0.05, (place, oid)
            assert m.sigma is not None, (place, oid)


def test_markers_never_seen_keep_their_pose_and_are_named(drive, surveyed, capfd):
    d, bag, lib = drive
    before = Library.load(lib)
    after = Library.load(surveyed[1])
    for place in "ACDE":
        assert after.places[place].marker == before.places[place].marker
    rep = yaml.safe_load(open(os.path.join(d, "surveyed.report.yaml")))
    assert "places.A.marker: 0 sightings (at least 3 needed): kept the library's pose" in \
        rep["warnings"]
    entry = next(e for e in rep["surveyed"] if (e["place"], e["what"]) == ("F", "marker"))
    assert entry["correction"]["distance"] == pytest.approx(0.3, abs=0.03)
    assert entry["error"]["distance"] < 0.03
    assert rep["bag"]["duration_s"] > 30 and rep["survey_time_s"] > 0


def test_the_plot_and_the_photos_are_written(drive, surveyed):
    d = drive[0]
    plot = cv2.imread(str(d / "surveyed.png"))
    assert plot is not None and plot.shape[0] > 300
    photos = set(os.listdir(d / "photos"))
    assert {"B_marker.png", "F_marker.png", "F_second_marker.png", "F_door.png"} <= photos
    room = cv2.imread(str(d / "photos" / "F_second_marker.png"))
    assert room.shape[0] == pytest.approx(room.shape[1], rel=0.1)  # 0.3 x 0.3 m



def test_with_use_photos_the_library_is_recognised_in_its_own_photos(drive, surveyed):
    """The written library's pictures are the robot's crops (of what it saw) or the user's (the
    rest), and a frame of room F is recognised with them: trigger, room marker and objects."""
    from kidnap_recovery.recognition import Recognizer
    from kidnap_recovery.sim.simulation import Simulation

    d = drive[0]
    lib = Library.load(surveyed[1])
    photos = str(d / "photos")
    assert os.path.dirname(lib.room_marker.image) == photos
    assert os.path.dirname(lib.objects["turtlebot"].image) == photos
    assert os.path.dirname(lib.objects["poster_1"].image) == os.path.join(CONFIG, "images")
    sim = Simulation(World.load(WORLD), seed=5)
    frame = sim.image(pose=(24.0, 12.3, math.pi / 2), yaw_rate=0.0)
    rec = Recognizer(lib).recognize(frame)
    assert rec.place is not None and rec.place.id == "F", rec.vote


def test_too_few_sightings_keep_the_library_pose_and_exit_1(drive, tmp_path, capfd):
    _, bag, lib = drive
    out = str(tmp_path / "s.yaml")
    code = main(["survey", "--bag", bag, "--library", lib, "-o", out, "--every", "30",
                 "--min-sightings", "5"])
    assert code == 1
    err = capfd.readouterr().err
    assert "places.F.second_marker: " in err and "kept the library's pose" in err
    assert Library.load(out).places["F"].second_marker == \
        Library.load(lib).places["F"].second_marker


@pytest.mark.parametrize("extra, message", [
    (["--plot", "x.png"], "--plot: needs --map"),
    (["--every", "0"], "--every: expected a positive integer"),
    (["--max-distance", "nan"], "--max-distance: expected a positive number"),
])
def test_bad_arguments_are_one_line(drive, tmp_path, capfd, extra, message):
    _, bag, lib = drive
    try:
        code = main(["survey", "--bag", bag, "--library", lib, "-o", str(tmp_path / "s.yaml")]
                    + extra)
    except SystemExit as e:  # argparse's usage errors
        code = e.code
    err = capfd.readouterr().err.strip()
    assert code == 2 and "\n" not in err and message in err, err
