"""The survey core (survey.py) on frames rendered by the simulator at known poses: marker and
object poses on the map from the robot's sightings, the robust fit, the gates, new markers,
too few sightings, photos, and the surveyed library's σ keys."""
import math
import os
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery.library import Library, LibraryError, MarkerPose
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.sim.simulation import Simulation
from kidnap_recovery.sim.world import World
from kidnap_recovery.survey import Sighting, SurveyConfig, Surveyor, perturbed_library, report, \
    robust_fit, surveyed_library, world_truth, write_photos

CONFIG = os.path.join(REPO, "config", "broun_hall")
LIB = Library.load(os.path.join(CONFIG, "library.yaml"))
WORLD = World.load(os.path.join(CONFIG, "world.yaml"))


TRUTH = world_truth(WORLD, LIB)


def frame(sim, pose, stamp=0.0, robot_pose=None, covariance=None):
    return SimpleNamespace(stamp=stamp, image=sim.image(pose=pose, yaw_rate=0.0),
                           camera=sim.camera, mount=sim.renderer.mount,
                           robot_pose=pose if robot_pose is None else robot_pose,
                           robot_covariance=covariance, truth_pose=pose, scan=None)


def frames_at_a(sim):
    """Frames looking west at place A from 2-5 m, across the south hallway."""
    return [frame(sim, (x, 1.5 + dy, math.pi + 0.08 * dy), stamp=k)
            for k, (x, dy) in enumerate((x, dy) for x in (2.0, 3.0, 4.0, 5.0)
                                        for dy in (-0.5, 0.0, 0.5))]


@pytest.fixture(scope="module")
def sim():
    return Simulation(WORLD, seed=3)


@pytest.fixture(scope="module")
def at_a(sim):
    return frames_at_a(sim)


def error(pose, truth):
    return math.hypot(pose[0] - truth[0], pose[1] - truth[1]), abs(wrap(pose[3] - truth[3]))


def test_a_perturbed_library_is_surveyed_back_to_the_truth_with_its_objects(at_a):
    lib = perturbed_library(LIB)
    sv = Surveyor(lib)
    for f in at_a:
        sv.add(f)
    result = sv.result()
    marker = result.estimates[("A", "marker")]
    assert marker.surveyed and len(marker.sightings) >= 9
    d, a = error(marker.pose, TRUTH[("A", "marker")])
    assert d < 0.02 and a < math.radians(1), (d, math.degrees(a))
    assert abs(marker.pose[2] - TRUTH[("A", "marker")][2]) < 0.02
    for oid in ("fiducial_1", "fire_alarm"):
        e = result.estimates[("A", oid)]
        d, a = error(e.pose, TRUTH[("A", oid)])
        assert d < 0.04 and a < math.radians(2), (oid, d, math.degrees(a))
    # the report: the correction undoes the perturbation, σ is small, B was never seen
    rep = report(result, sv.config, truth=TRUTH)
    a_entry = next(e for e in rep["surveyed"] if e["place"] == "A" and e["what"] == "marker")
    assert a_entry["correction"]["distance"] == pytest.approx(0.3, abs=0.03)
    assert a_entry["error"]["distance"] < 0.02
    assert 0 < a_entry["sigma"]["x"] < 0.02
    assert any(w.startswith("places.B.marker: 0 sightings") for w in rep["warnings"])
    # the written library: A moved back with its σ, B kept as it was
    out = surveyed_library(lib, result)
    assert out.places["A"].marker.sigma is not None
    assert out.places["B"].marker == lib.places["B"].marker
    assert out.places["A"].layout["fire_alarm"].sigma is not None


def test_too_few_sightings_keep_the_library_pose_and_say_which(at_a):
    sv = Surveyor(LIB, SurveyConfig(min_sightings=50))
    for f in at_a[:4]:
        sv.add(f)
    result = sv.result()
    assert not result.estimates[("A", "marker")].surveyed
    warnings = result.warnings(50)
    assert any(w.startswith("places.A.marker: ") and "at least 50" in w
               and "kept the library's pose" in w for w in warnings)
    assert surveyed_library(LIB, result).places["A"].marker == LIB.places["A"].marker


def test_a_marker_the_library_lacks_is_a_new_candidate(at_a):
    """Without place A, its trigger seen at (0, 1.5) is reported as a new place."""
    lib = replace(LIB, places={k: p for k, p in LIB.places.items() if k != "A"})
    sv = Surveyor(lib)
    for f in at_a:
        sv.add(f)
    result = sv.result()
    assert len(result.candidates) == 1
    c = result.candidates[0]
    d, a = error(c.pose, TRUTH[("A", "marker")])
    assert d < 0.02 and a < math.radians(1)
    assert report(result, sv.config)["new_candidates"][0]["place"] == "new_1"


def test_frames_not_localized_or_badly_localized_are_skipped(sim, at_a):
    """A frame without a pose, or whose localizer σ is over the gates, is not used, however
    wrong the pose it carries."""
    sv = Surveyor(LIB)
    wrong = (3.0, 2.0, math.pi)
    sv.add(replace_frame(at_a[4], robot_pose=None))
    sv.add(replace_frame(at_a[4], robot_pose=wrong, robot_covariance=np.diag([0.09, 0.01, 1e-4])))
    sv.add(replace_frame(at_a[4], robot_pose=wrong,
                         robot_covariance=np.diag([1e-4, 1e-4, math.radians(12) ** 2])))
    assert sv.result().skipped == {"not localized": 1, "localizer uncertain": 2}
    assert not sv.result().estimates[("A", "marker")].sightings


def replace_frame(f, **changes):
    return SimpleNamespace(**{**vars(f), **changes})


def test_the_localizer_covariance_widens_a_sighting():
    """The same image with a localizer σ: the sighting's covariance grows by about it."""
    sim = Simulation(WORLD, seed=4)
    f = frame(sim, (3.0, 1.5, math.pi))
    sv = Surveyor(LIB)
    sv.add(f)
    sv.add(replace_frame(f, robot_covariance=np.diag([0.05 ** 2, 0.05 ** 2, 0.02 ** 2])))
    a, b = sv.estimates[("A", "marker")].sightings
    assert np.allclose(a.pose, b.pose)
    assert math.sqrt(b.covariance[1, 1]) > 0.05 > math.sqrt(a.covariance[1, 1])
    # the yaw's σ moves the marker 3 m away by 3 m x 0.02 rad across the hallway
    assert math.sqrt(b.covariance[1, 1]) == pytest.approx(math.hypot(0.05, 3.1 * 0.02), rel=0.2)


def _sightings(rng, n, truth, sigma):
    cov = np.diag(np.square(sigma))
    return [Sighting(k, np.array(truth) + rng.normal(0, sigma), cov, 3.0, 0.1)
            for k in range(n)]


def test_the_robust_fit_ignores_gross_outliers_and_scales_its_sigma():
    rng = np.random.default_rng(0)
    truth = [1.0, 2.0, 1.2, math.pi - 0.01]  # near the wrap: the yaw is averaged on the circle
    sigma = np.array([0.01, 0.01, 0.01, 0.005])
    good = _sightings(rng, 40, truth, sigma)
    bad = [Sighting(0, np.array([1.5, 2.4, 1.0, -math.pi + 0.3]), np.diag(np.square(sigma)),
                    3.0, 0.1) for _ in range(8)]
    pose, cov, w = robust_fit(good + bad)
    assert np.abs(pose[:3] - truth[:3]).max() < 0.006
    assert abs(wrap(pose[3] - truth[3])) < 0.003
    assert np.all(w[40:] < 0.05) and np.median(w[:40]) == 1
    # honest covariances: σ is the mean's, σ/√n
    pose, cov, _ = robust_fit(good)
    assert np.sqrt(np.diag(cov)) == pytest.approx(sigma / math.sqrt(40), rel=0.3)
    # covariances claiming ten times too little: σ still follows the scatter
    liars = [Sighting(s.stamp, s.pose, s.covariance / 100, 3.0, 0.1) for s in good]
    _, cov, _ = robust_fit(liars)
    assert np.sqrt(np.diag(cov)) == pytest.approx(sigma / math.sqrt(40), rel=0.4)


def test_photos_are_the_best_sightings_rectified(tmp_path, at_a):
    sv = Surveyor(LIB, photos=True)
    for f in at_a:
        sv.add(f)
    result = sv.result()
    paths = write_photos(result, str(tmp_path / "photos"))
    names = sorted(os.path.basename(p) for p in paths.values())
    assert names == ["A_fiducial_1.png", "A_fire_alarm.png", "A_marker.png"]
    import cv2
    photo = cv2.imread(str(tmp_path / "photos" / "A_marker.png"))
    assert photo.shape[0] == pytest.approx(2 * photo.shape[1], rel=0.05)  # 0.3 x 0.6 m
    # the nearest row of frames (2 m) shows it largest: the best is from there
    assert photo.shape[0] > 120
    # and it is the trigger: it matches the library's picture by ORB
    from kidnap_recovery.matching import TriggerDetector
    big = cv2.copyMakeBorder(photo, 60, 60, 60, 60, cv2.BORDER_CONSTANT, value=(200, 200, 200))
    assert TriggerDetector(list(LIB.triggers.values())).detect(big)


def test_a_surveyed_library_keeps_its_sigma_through_save_and_load(tmp_path, at_a):
    sv = Surveyor(LIB)
    for f in at_a[:6]:
        sv.add(f)
    out = surveyed_library(LIB, sv.result())
    path = tmp_path / "surveyed.yaml"
    out.save(str(path))
    back = Library.load(str(path), check_images=False)
    assert back.places["A"].marker == out.places["A"].marker
    assert back.places["A"].marker.sigma.z is not None


@pytest.mark.parametrize("sigma, message", [
    ({"x": 0.01, "y": 0.01}, "sigma.yaw: missing"),
    ({"x": -0.01, "y": 0.01, "yaw": 0.01}, "sigma.x: expected a standard deviation >= 0"),
    ({"x": 0.01, "y": 0.01, "yaw": "small"}, "sigma.yaw: expected a number"),
    ("0.01", "sigma: expected a mapping"),
])
def test_a_bad_sigma_is_one_line_naming_its_key(sigma, message):
    data = LIB.to_dict()
    data["places"]["A"]["marker"]["sigma"] = sigma
    with pytest.raises(LibraryError) as e:
        Library.from_dict(data, source="lib.yaml", base_dir=CONFIG)
    assert str(e.value).startswith("lib.yaml: places.A.marker.sigma")
    assert message.split(": ", 1)[1] in str(e.value)

