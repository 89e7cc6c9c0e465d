"""Pose from the trigger marker: exact synthetic projections with known answers."""
import dataclasses
import math
import os

import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery.calibration import ThesisCalibration
from kidnap_recovery.camera import CameraModel, CameraMount
from kidnap_recovery.geometry import (PoseError, SecondSighting, covariance_6x6, estimate_pose,
                                      select_pair, synthetic_detection, wrap)
from kidnap_recovery.library import MarkerPose, Pattern, Place, PoseSigma

CAM = CameraModel.from_sensor_geometry()
MOUNT = CameraMount()
TRIGGER = Pattern("trigger", 0.30, 0.60)
ROOM_MARKER = Pattern("room_marker", 0.30, 0.30)
SIZE = (300, 600)  # pattern image, px
HALL = Place("B", "trigger", "hallway", MarkerPose(29.95, 1.2, math.pi, 1.2), ())
ROOM = Place("F", "trigger", "room", MarkerPose(24.0, 15.0, -math.pi / 2, 1.2), (),
             MarkerPose(20.5, 12.0, 0.0, 1.2))
POINTS = np.random.default_rng(7).uniform([10, 10], [290, 590], (60, 2))
CAL = ThesisCalibration.load(os.path.join(REPO, "config", "broun_hall", "calibration.yaml"))


def facing(marker, dist, off=0.0, rot=0.0):
    """Robot pose `dist` from the marker along its normal, `off` to the side of it (left of the
    marker's face as seen from the room), heading at the marker turned by `rot`."""
    c, s = math.cos(marker.yaw), math.sin(marker.yaw)
    x, y = marker.x + dist * c - off * s, marker.y + dist * s + off * c
    return x, y, wrap(math.atan2(marker.y - y, marker.x - x) + rot)


def see(marker, pose, pattern=TRIGGER, size=SIZE, points=POINTS, noise=0.0, seed=0):
    return synthetic_detection(marker, pattern, pose, CAM, MOUNT, points, size, noise,
                               np.random.default_rng(seed))


def camera_sighting(marker, pose):
    """(distance, bearing) of the marker centre from the camera."""
    cx = pose[0] + MOUNT.x * math.cos(pose[2])
    cy = pose[1] + MOUNT.x * math.sin(pose[2])
    return (math.hypot(marker.x - cx, marker.y - cy),
            wrap(math.atan2(marker.y - cy, marker.x - cx) - pose[2]))


def errors(est, pose):
    return math.hypot(est.x - pose[0], est.y - pose[1]), abs(wrap(est.yaw - pose[2]))


@pytest.mark.parametrize("model", ["thesis", "pnp"])
def test_distance_within_one_percent_from_2_to_14_m(model):
    for dist in range(2, 15):
        for rot in (0.0, math.radians(4), math.radians(-4)):
            pose = facing(HALL.marker, dist, rot=rot)
            est = estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, model, CAL)
            truth = camera_sighting(HALL.marker, pose)[0]
            assert abs(est.distance - truth) / truth < 0.01, (dist, rot, est.distance, truth)


def test_thesis_hallway_on_the_centre_line():
    pose = facing(HALL.marker, 6.0, rot=math.radians(10))
    est = estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, "thesis", CAL)
    pos, head = errors(est, pose)
    assert pos < 0.06 and head < math.radians(0.2)
    assert est.model == "thesis"
    assert est.bearing == pytest.approx(camera_sighting(HALL.marker, pose)[1], abs=5e-4)


def test_thesis_default_calibration_comes_from_the_camera():
    pose = facing(HALL.marker, 5.0)
    est = estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, "thesis")
    assert errors(est, pose)[0] < 0.02


@pytest.mark.parametrize("off, rot", [(0.0, 0.0), (0.2, 5.8), (0.5, -7.0), (1.0, 5.7),
                                      (-1.0, 0.0)])
def test_off_centre_line_table_13_pnp_exact_thesis_not(off, rot):
    pose = facing(HALL.marker, 8.0, off, math.radians(rot))
    det = see(HALL.marker, pose)
    pnp = estimate_pose(HALL, det, TRIGGER, CAM, MOUNT, "pnp")
    pos, head = errors(pnp, pose)
    assert pos < 0.005 and head < math.radians(0.05)
    thesis_pos, _ = errors(estimate_pose(HALL, det, TRIGGER, CAM, MOUNT, "thesis", CAL), pose)
    # the arc centre ignores the offset: the error is at least most of it
    assert thesis_pos > 0.9 * abs(off)


def test_pnp_far_off_axis_picks_the_physical_solution_not_its_mirror():
    for ang in (15, 30, -30):
        a = math.radians(ang)
        pose = facing(HALL.marker, 10 * math.cos(a), 10 * math.sin(a), math.radians(3))
        est = estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, "pnp")
        pos, head = errors(est, pose)
        assert pos < 0.01 and head < math.radians(0.1), ang


def test_pnp_without_the_marker_height_estimates_it():
    place = Place("B", "trigger", "hallway", MarkerPose(29.95, 1.2, math.pi), ())
    pose = facing(HALL.marker, 7.0, 0.6, math.radians(-5))
    est = estimate_pose(place, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, "pnp")
    assert errors(est, pose)[0] < 0.01
    assert est.details["marker_z"] == pytest.approx(1.2, abs=0.005)


def test_pnp_room_from_the_trigger_alone():
    pose = (22.5, 11.0, math.radians(80))
    est = estimate_pose(ROOM, see(ROOM.marker, pose), TRIGGER, CAM, MOUNT, "pnp")
    pos, head = errors(est, pose)
    assert pos < 0.005 and head < math.radians(0.05)


def room_sightings(pose2, rotation):
    """The trigger seen at pose2's position before turning by `rotation` to the second marker."""
    pose1 = (pose2[0], pose2[1], pose2[2] - rotation)
    det1 = see(ROOM.marker, pose1)
    det2 = see(ROOM.second_marker, pose2, ROOM_MARKER, (300, 300), POINTS / [1, 2])
    return det1, det2


def test_thesis_room_two_markers_keep_the_intersection_the_rotation_agrees_with():
    pose2 = facing(ROOM.second_marker, 2.8, 0.6, math.radians(-6))
    rotation = wrap(pose2[2] - math.atan2(ROOM.marker.y - pose2[1], ROOM.marker.x - pose2[0]))
    det1, det2 = room_sightings(pose2, rotation)
    second = SecondSighting(det2, ROOM_MARKER, rotation)
    est = estimate_pose(ROOM, det1, TRIGGER, CAM, MOUNT, "thesis", CAL, second=second)
    pos, head = errors(est, pose2)
    assert pos < 0.05 and head < math.radians(0.5)
    # the other intersection has to turn the other way: told so, the model picks it
    other = SecondSighting(det2, ROOM_MARKER, -rotation)
    wrong = estimate_pose(ROOM, det1, TRIGGER, CAM, MOUNT, "thesis", CAL, second=other)
    assert errors(wrong, pose2)[0] > 0.5


def test_thesis_room_needs_the_second_marker():
    pose = (22.5, 11.0, math.radians(80))
    with pytest.raises(PoseError, match="second marker"):
        estimate_pose(ROOM, see(ROOM.marker, pose), TRIGGER, CAM, MOUNT, "thesis", CAL)


def test_covariance_layout_is_what_amcl_reads():
    pose = facing(HALL.marker, 6.0, 0.3)
    for model in ("pnp", "thesis"):
        est = estimate_pose(HALL, see(HALL.marker, pose, noise=0.5), TRIGGER, CAM, MOUNT, model,
                            CAL)
        cov = np.array(est.covariance).reshape(6, 6)
        assert len(est.covariance) == 36 and np.allclose(cov, cov.T)
        assert cov[0, 0] > 0 and cov[1, 1] > 0 and cov[5, 5] > 0
        assert np.all(cov[2:5, :] == 0) and np.all(np.linalg.eigvalsh(cov[np.ix_([0, 1, 5],
                                                                                [0, 1, 5])]) > 0)
    assert covariance_6x6(np.diag([1.0, 2.0, 3.0]))[0::7] == [1.0, 2.0, 0, 0, 0, 3.0]


def test_thesis_covariance_uses_the_thesis_sigma():
    est = estimate_pose(HALL, see(HALL.marker, facing(HALL.marker, 6.0)), TRIGGER, CAM, MOUNT,
                        "thesis", ThesisCalibration.from_camera(CAM))
    assert math.sqrt(est.covariance[0]) == pytest.approx(0.043376, rel=0.01)


def test_pnp_covariance_is_consistent_with_its_errors():
    """Over seeded noisy views, the 3-DOF Mahalanobis error is inside the 95 % bound (7.81)
    about as often as it should be."""
    inside, n = 0, 40
    for k in range(n):
        pose = facing(HALL.marker, 4.0 + k % 5, 0.4 * (k % 3 - 1), math.radians(k % 7 - 3))
        est = estimate_pose(HALL, see(HALL.marker, pose, noise=0.5, seed=k), TRIGGER, CAM,
                            MOUNT, "pnp")
        e = np.array([est.x - pose[0], est.y - pose[1], wrap(est.yaw - pose[2])])
        cov = np.array(est.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        inside += float(e @ np.linalg.solve(cov, e)) < 7.81
    assert inside >= 0.8 * n


def test_a_surveyed_marker_s_sigma_is_the_pose_s_survey_term():
    """A marker surveyed to 5 mm / 0.2° (kidnap_recovery survey's sigma) publishes a tighter
    pose than one taken as tape-measured (3 cm / 2°), and one surveyed loosely a wider one."""
    pose = facing(HALL.marker, 5.0, 0.3)
    det = see(HALL.marker, pose, noise=0.5)

    def sigma_xy(marker):
        place = Place("B", "trigger", "hallway", marker, ())
        cov = np.array(estimate_pose(place, det, TRIGGER, CAM, MOUNT, "pnp").covariance)
        return np.sqrt(np.diag(cov.reshape(6, 6))[[0, 1, 5]])

    tape = sigma_xy(HALL.marker)
    tight = sigma_xy(dataclasses.replace(HALL.marker, sigma=PoseSigma(0.005, 0.005,
                                                                      math.radians(0.2))))
    loose = sigma_xy(dataclasses.replace(HALL.marker, sigma=PoseSigma(0.1, 0.1,
                                                                      math.radians(5))))
    assert (tight < tape).all() and (tape < loose).all()


def test_pnp_far_mirror_ambiguity_is_covered_not_hidden():
    """At 14 m a 0.3 m wide marker barely tells a pose from its mirror across the normal line:
    both modes are kept, and the published Gaussian covers the truth either way."""
    a = math.radians(10)
    pose = facing(HALL.marker, 14 * math.cos(a), 14 * math.sin(a), math.radians(2))
    bimodal = 0
    for seed in range(12):
        est = estimate_pose(HALL, see(HALL.marker, pose, noise=0.5, seed=seed), TRIGGER, CAM,
                            MOUNT, "pnp")
        e = np.array([est.x - pose[0], est.y - pose[1], wrap(est.yaw - pose[2])])
        cov = np.array(est.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        assert float(e @ np.linalg.solve(cov, e)) < 7.81, seed
        weights = sorted(m["weight"] for m in est.details["modes"])
        bimodal += len(weights) > 1 and weights[-2] > 0.2
    assert bimodal >= 3


def test_select_pair_drops_the_stray_match_and_prefers_small_dx_long_pairs():
    pattern = np.array([[0, 0], [2, 100], [40, 100], [20, 50], [0, 100]], float)  # pattern px
    scene = np.array([[100, 100], [101, 150], [120, 150], [110, 125], [900, 900]], float)
    i, j = select_pair(pattern, scene, outlier_ratio=2.0)
    assert {i, j} == {0, 1}  # (0, 4) has Δx = 0 and is longest, but 4 is the stray
    # keypoints at one pattern position (several scales): Δx = 0 ties go to the longer pair
    pattern = np.array([[10, 0], [10, 10], [10, 200], [60, 100]], float)
    scene = np.array([[100, 100], [100, 105], [100, 200], [125, 150]], float)
    assert set(select_pair(pattern, scene)) == {0, 2}


@pytest.mark.parametrize("model", ["thesis", "pnp"])
def test_too_few_points_fail(model):
    pose = facing(HALL.marker, 5.0)
    with pytest.raises(PoseError, match="at least 4"):
        estimate_pose(HALL, see(HALL.marker, pose, points=POINTS[:3]), TRIGGER, CAM, MOUNT,
                      model, CAL)


@pytest.mark.parametrize("model", ["thesis", "pnp"])
def test_collinear_points_fail(model):
    line = np.column_stack([np.full(10, 150.0), np.linspace(20, 580, 10)])
    with pytest.raises(PoseError, match="collinear"):
        estimate_pose(HALL, see(HALL.marker, facing(HALL.marker, 5.0), points=line), TRIGGER,
                      CAM, MOUNT, model, CAL)


@pytest.mark.parametrize("model", ["thesis", "pnp"])
def test_marker_seen_edge_on_fails(model):
    a = math.radians(85)
    pose = facing(HALL.marker, 3 * math.cos(a), 3 * math.sin(a))
    with pytest.raises(PoseError, match="edge-on"):
        estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, model, CAL)


@pytest.mark.parametrize("model", ["thesis", "pnp"])
def test_pose_behind_the_wall_fails(model):
    pose = facing(HALL.marker, -5.0)  # behind the wall, looking at the marker's back
    with pytest.raises(PoseError, match="behind the wall"):
        estimate_pose(HALL, see(HALL.marker, pose), TRIGGER, CAM, MOUNT, model, CAL)


def test_unknown_model_is_refused():
    with pytest.raises(ValueError, match="unknown pose model"):
        estimate_pose(HALL, see(HALL.marker, facing(HALL.marker, 5.0)), TRIGGER, CAM, MOUNT,
                      "magic")


def test_pnp_with_a_pitched_camera_and_the_thesis_refusing_one():
    mount = CameraMount(x=0.05, y=0.02, z=0.9, yaw=0.1, pitch=math.radians(-8))  # looking up
    pose = facing(HALL.marker, 5.0, 0.7, math.radians(-3))
    det = synthetic_detection(HALL.marker, TRIGGER, pose, CAM, mount, POINTS, SIZE)
    est = estimate_pose(HALL, det, TRIGGER, CAM, mount, "pnp")
    pos, head = errors(est, pose)
    assert pos < 0.005 and head < math.radians(0.05)
    with pytest.raises(ValueError, match="level camera"):
        estimate_pose(HALL, det, TRIGGER, CAM, mount, "thesis", CAL)


@pytest.mark.parametrize("distortion", [None, (0.1, -0.05, 0.001, 0.002, 0.01)])
def test_the_refinements_jacobian_is_the_residuals_derivative(distortion):
    """The PnP refinement's analytic Jacobian (geometry._jacobian) against central differences
    of its residuals, with a lens distortion and a camera turned and pitched on its mount."""
    from kidnap_recovery import geometry
    camera = CAM if distortion is None else dataclasses.replace(CAM, distortion=np.array(distortion))
    mount = CameraMount(y=0.05, yaw=0.3, pitch=0.1)
    marker = HALL.marker
    pts_m = np.column_stack([POINTS / 1000.0 - 0.15, np.zeros(len(POINTS))])
    x, y, yaw = facing(marker, 3.0, off=0.4, rot=0.1)
    q = np.array([x, y, yaw, 1.3, 0.01])
    scene = geometry._residual(q, pts_m, np.zeros((len(POINTS), 2)), marker, camera, mount,
                               0.5)[:-1].reshape(-1, 2)
    numeric = np.zeros((2 * len(POINTS) + 1, 5))
    for k in range(5):
        step = np.eye(5)[k] * 1e-6
        numeric[:, k] = (geometry._residual(q + step, pts_m, scene, marker, camera, mount, 0.5)
                         - geometry._residual(q - step, pts_m, scene, marker, camera, mount,
                                              0.5)) / 2e-6
    analytic = geometry._jacobian(q, pts_m, marker, camera, mount, 0.5)
    assert np.abs(numeric).max() > 100  # pixels move, this is a real check
    assert np.abs(analytic - numeric).max() < 1e-5


def test_a_solution_that_tilts_the_robot_is_refined_not_dropped(lib):
    """F's trigger half behind a person from 6.3 m (recorded in the simulation): the homography
    is skewed and both PnP solutions tilt the robot, the right one by 30.3°. Dropped for its
    tilt, it left only the other, which stood the robot 6 m off, mirrored about the marker's
    axis, with a covariance that did not reach the truth. Refined, it is a mode 0.16 m from
    the truth, and the published covariance reaches both."""
    import json
    from kidnap_recovery.matching import TriggerDetection
    with open(os.path.join(REPO, "test", "data", "half_covered_trigger.json")) as f:
        data = json.load(f)
    d = data["detection"]
    detection = TriggerDetection(d["id"], np.array(d["homography"]), np.array(d["corners"]),
                                 np.array(d["pattern_points"]), np.array(d["scene_points"]),
                                 d["n_matches"], d["n_inliers"])
    camera, mount = CameraModel(**data["camera"]), CameraMount(**data["mount"])
    m = data["marker"]
    marker = MarkerPose(m["x"], m["y"], m["yaw"], m["z"], PoseSigma(**m["sigma"]))
    place = dataclasses.replace(lib.places["F"], marker=marker)
    est = estimate_pose(place, detection, lib.triggers[d["id"]], camera, mount)
    truth = np.array(data["truth"])
    assert min(math.hypot(m["x"] - truth[0], m["y"] - truth[1])
               for m in est.details["modes"]) < 0.3
    # the truth inside the gate the scan's refinement searches (it was 6 m out of it)
    from kidnap_recovery.recovery import ScanMatcher
    cov = np.asarray(est.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
    off = truth - [est.x, est.y, est.yaw]
    assert off @ np.linalg.solve(cov, off) < ScanMatcher.GATE_CHI2
