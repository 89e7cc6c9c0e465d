"""Images and scans the core may be given: each handled (the right place, or none) or refused
with one clear line; scans with NaN, inf, negative and all-max ranges give sane results."""
import os

import cv2
import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery import scenes
from kidnap_recovery.cli import main
from kidnap_recovery.localizer import Localizer
from kidnap_recovery.matching import ImageError, read_gray
from kidnap_recovery.recovery import Scan, ScanMatcher
from kidnap_recovery.sim.world import World

CONFIG = os.path.join(REPO, "config", "broun_hall")
LIB = os.path.join(CONFIG, "library.yaml")


@pytest.fixture(scope="module")
def frame_b(lib):
    """A BGR frame of place B."""
    return scenes.place_scene(lib, "B", size=(640, 480), seed=1).image


@pytest.mark.parametrize("image, message", [
    (np.zeros((0, 0), np.uint8), "too small .0x0"),
    (np.zeros((0, 0, 3), np.uint8), "too small .0x0"),
    (np.zeros((1, 1), np.uint8), "too small .1x1"),
    (np.zeros((5, 5, 3), np.uint8), "too small .5x5"),
    (np.zeros((200, 15), np.uint8), "too small .15x200"),
    (np.zeros((48, 64), np.float32), "8- or 16-bit image, got float32"),
    (np.full((48, 64, 3), np.nan), "8- or 16-bit image, got float64"),
    (np.zeros((48, 64), bool), "got bool"),
    (np.zeros((48, 64), np.int8), "got int8"),
    (np.zeros((48, 64, 2), np.uint8), r"got shape \(48, 64, 2\)"),
    (np.zeros((48, 64, 5), np.uint8), r"got shape \(48, 64, 5\)"),
    (np.zeros(64, np.uint8), r"got shape \(64,\)"),
    (np.zeros((2, 48, 64, 3), np.uint8), "got shape"),
    (None, r"got shape \(\)"),
], ids=["empty", "empty-bgr", "1x1", "5x5", "narrow", "float32", "nan", "bool", "int8",
        "2-channel", "5-channel", "1-d", "4-d", "none"])
def test_unusable_images_are_refused_in_one_line(rec, image, message):
    with pytest.raises(ImageError, match=message) as e:
        rec.recognize(image)
    assert "\n" not in str(e.value)


def _bgra(bgr):
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2BGRA)


def _gray(bgr):
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)


@pytest.mark.parametrize("convert", [
    lambda im: im,
    _gray,
    lambda im: _gray(im)[:, :, None],  # one channel, three axes
    _bgra,
    lambda im: im.astype(np.uint16) * 257,  # 16 bits
    lambda im: _gray(im).astype(np.uint16) * 16,  # a 12-bit camera in 16-bit words
    lambda im: _bgra(im).astype(np.uint16) * 257,
], ids=["bgr8", "mono8", "mono8-3d", "bgra8", "bgr16", "mono12", "bgra16"])
def test_usable_encodings_are_recognised(rec, frame_b, convert):
    r = rec.recognize(convert(frame_b))
    assert r.place is not None and r.place.id == "B", r.vote


def test_huge_frame_is_handled(rec, frame_b):
    """8000x6000: slow, but a result (the right place or none), no error and no wrong place."""
    r = rec.recognize(cv2.resize(frame_b, (8000, 6000), interpolation=cv2.INTER_LINEAR))
    assert r.place is None or r.place.id == "B"


@pytest.fixture(scope="module")
def image_files(tmp_path_factory, frame_b):
    d = tmp_path_factory.mktemp("images")
    cv2.imwrite(str(d / "b16.png"), frame_b.astype(np.uint16) * 257)
    cv2.imwrite(str(d / "b_bgra.png"), _bgra(frame_b))
    cv2.imwrite(str(d / "b_gray.png"), _gray(frame_b))
    jpeg = cv2.imencode(".jpg", frame_b)[1]
    (d / "truncated.jpg").write_bytes(jpeg.tobytes()[:len(jpeg) // 3])
    (d / "truncated.png").write_bytes(cv2.imencode(".png", frame_b)[1].tobytes()[:2000])
    (d / "empty.png").write_bytes(b"")
    (d / "header_only.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    cv2.imwrite(str(d / "one.png"), np.zeros((1, 1), np.uint8))
    return d


@pytest.mark.parametrize("name", ["b16.png", "b_bgra.png", "b_gray.png"])
def test_recognize_cli_reads_other_png_formats(image_files, capsys, name):
    assert main(["recognize", str(image_files / name), "--library", LIB, "--json"]) == 0
    assert '"place": "B"' in capsys.readouterr().out


@pytest.mark.parametrize("name, message", [
    ("empty.png", "cannot read image"),
    ("header_only.png", "cannot read image"),
    ("truncated.png", "cannot read image"),
    ("one.png", "too small"),
    ("absent.png", "cannot read image"),
])
def test_read_gray_refuses_bad_files(image_files, name, message):
    with pytest.raises(ImageError, match=message):
        read_gray(str(image_files / name))


def test_truncated_jpeg_is_read_or_refused(image_files, capsys):
    """libjpeg decodes what it has and greys the rest: a picture, never a crash."""
    code = main(["recognize", str(image_files / "truncated.jpg"), "--library", LIB])
    assert code in (0, 1, 2)
    err = capsys.readouterr().err
    assert code != 2 or err.count("\n") == 1


# -- scans ---------------------------------------------------------------------------------------
POSE = (5.0, 1.5, 0.0)  # the south hallway, facing east
COV = np.diag([0.1, 0.1, 0.05]) ** 2


@pytest.fixture(scope="module")
def world():
    return World.load(os.path.join(CONFIG, "world.yaml"))


@pytest.fixture(scope="module")
def matcher(world):
    return ScanMatcher(world.to_gridmap())


@pytest.fixture(scope="module")
def clean(world):
    """A noise-free scan at POSE (float32, as the simulator and LaserScan give) and its angles."""
    laser = world.laser
    ranges = laser.scan(world.segments, POSE)
    return ranges, laser.angle_min + np.arange(len(ranges)) * laser.angle_increment


def _scan(world, ranges, angles, **kw):
    laser = world.laser
    return Scan(ranges, angles, kw.get("range_min", laser.range_min),
                kw.get("range_max", laser.range_max), kw.get("mount", (0.0, 0.0, 0.0)))


NOTHING_MEASURED = {
    "nan": lambda r, rmax: np.full_like(r, np.nan),
    "inf": lambda r, rmax: np.full_like(r, np.inf),
    "-inf": lambda r, rmax: np.full_like(r, -np.inf),
    "negative": lambda r, rmax: np.full_like(r, -1.0),
    "zeros": lambda r, rmax: np.zeros_like(r),
    "all-max": lambda r, rmax: np.full_like(r, rmax),  # float32 5.6 < float64 5.6
    "all-max-f64": lambda r, rmax: np.full(len(r), rmax),
    "empty": lambda r, rmax: r[:0],
}


@pytest.mark.filterwarnings("error")  # a NaN or inf in the arithmetic would warn
@pytest.mark.parametrize("kind", NOTHING_MEASURED)
def test_scan_that_measures_nothing_neither_confirms_nor_moves(world, matcher, clean, kind):
    ranges = NOTHING_MEASURED[kind](clean[0], world.laser.range_max)
    scan = _scan(world, ranges, clean[1][:len(ranges)])
    assert matcher.agreement(POSE, scan) is None
    start = (5.1, 1.45, 0.02)
    fit = matcher.refine(start, COV, scan)
    pose, cov = fit.pose, fit.covariance
    assert tuple(pose) == start and np.array_equal(cov, COV)


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("change", ["mixed", "range_max-inf", "mount-nan"])
def test_scan_with_bad_values_gives_a_sane_result(world, matcher, clean, change):
    ranges, angles = clean[0].copy(), clean[1]
    kw = {}
    if change == "mixed":  # two beams in three broken: the rest still pins the pose
        ranges[::3], ranges[1::3] = np.nan, -2.0
    elif change == "range_max-inf":
        kw["range_max"] = np.inf
    else:
        kw["mount"] = (np.nan, 0.0, 0.0)
    scan = _scan(world, ranges, angles, **kw)
    agreement = matcher.agreement(POSE, scan)
    fit = matcher.refine((5.1, 1.45, 0.02), COV, scan)
    pose, cov = fit.pose, fit.covariance
    assert np.isfinite(pose).all() and np.isfinite(cov).all()
    if change == "mount-nan":  # no laser pose: nothing measured
        assert agreement is None and tuple(pose) == (5.1, 1.45, 0.02)
    else:
        assert agreement > 0.9 and abs(pose[1] - POSE[1]) < 0.05 and abs(pose[2]) < 0.02


@pytest.mark.parametrize("kind", ["nan", "inf", "negative", "all-max", "empty"])
def test_localizer_survives_scans_that_measure_nothing(world, clean, kind):
    grid = world.to_gridmap()
    loc = Localizer(grid, rng=np.random.default_rng(0), pose=POSE, cov=COV)
    ranges = NOTHING_MEASURED[kind](clean[0], world.laser.range_max)
    for step in range(3):
        loc.update((0.1 * step, 0.0, 0.0), ranges, clean[1][:len(ranges)],
                   range_min=world.laser.range_min, range_max=world.laser.range_max)
    mean = np.asarray(loc.estimate().pose, dtype=float)
    assert np.isfinite(loc.weights).all() and np.isfinite(mean).all()
    assert np.hypot(mean[0] - POSE[0] - 0.2, mean[1] - POSE[1]) < 0.5  # odometry alone
