"""The scan and the recovery: scans_alike (what lets the recovery node skip taking camera frames
while nothing moves), and the refinement that stays inside what the marker allows."""
import dataclasses
import math
import os

from types import SimpleNamespace

import numpy as np
import pytest

from kidnap_recovery.geometry import PoseEstimate, covariance_6x6, marker_sighting
from kidnap_recovery.gridmap import OCCUPIED
from kidnap_recovery.recognition import Recognition
from kidnap_recovery.recovery import (Recoverer, RecoveryResult, Scan, ScanMatcher,
                                      information_to_covariance, mahalanobis2, scans_alike)
from kidnap_recovery.sim.world import World
from kidnap_recovery.voting import VoteResult

from conftest import REPO
from sim_helpers import atrium_world, write_world

WORLD = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))


def scan_at(pose, seed):
    return WORLD.laser.scan(WORLD.segments, pose, np.random.default_rng(seed))


def test_two_noisy_scans_from_one_pose_are_alike():
    pose = (5.0, 1.5, math.pi)
    assert scans_alike(scan_at(pose, 1), scan_at(pose, 2))


def test_a_passer_by_is_no_change():
    a = scan_at((5.0, 1.5, math.pi), 1)
    b = a.copy()
    b[100:130] = 0.6  # someone walking past, 30 of the beams
    assert scans_alike(a, b)


def test_a_robot_carried_a_metre_or_turned_is_a_change():
    a = scan_at((5.0, 1.5, math.pi), 1)
    assert not scans_alike(a, scan_at((6.0, 1.5, math.pi), 2))
    assert not scans_alike(a, scan_at((5.0, 1.5, math.pi - math.radians(20)), 2))


def test_beams_going_out_of_range_count_as_moved():
    a = np.full(100, 3.0)
    b = a.copy()
    b[:20] = np.inf
    assert not scans_alike(a, b)
    assert scans_alike(b, b.copy())


def test_scans_of_different_lasers_are_not_alike():
    assert not scans_alike(np.ones(10), np.ones(11))
    assert not scans_alike([], [])


# -- the refinement inside the marker's uncertainty ----------------------------------------------
# Synthetic buildings where the scan cannot decide everything: a long featureless corridor (it
# constrains across, not along) and an open atrium with four pillars (a 5.6 m laser sees two).
CORRIDOR = [[-25.0, -1.0], [25.0, -1.0], [25.0, 1.0], [-25.0, 1.0], [-25.0, -1.0]]
HALL = [[-15.0, -15.0], [15.0, -15.0], [15.0, 15.0], [-15.0, 15.0], [-15.0, -15.0]]


def pillar(x, y, half=0.2):
    return [[x - half, y - half], [x + half, y - half], [x + half, y + half],
            [x - half, y + half], [x - half, y - half]]


PILLARS = [pillar(x, y) for x in (-2.0, 2.0) for y in (-2.0, 2.0)]


@pytest.fixture(scope="module")
def corridor(tmp_path_factory):
    return World.load(write_world(tmp_path_factory.mktemp("corridor"), [CORRIDOR]))


@pytest.fixture(scope="module")
def atrium(tmp_path_factory):
    return World.load(write_world(tmp_path_factory.mktemp("atrium"), [HALL] + PILLARS))


def laser_scan(world, pose, seed=1):
    laser = world.laser
    return Scan(laser.scan(world.segments, pose, np.random.default_rng(seed)), laser.angles,
                laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))


def sigma(cov):
    return np.sqrt(np.diag(cov))


MARKER_COV = np.diag([0.3, 0.3, math.radians(3)]) ** 2


def test_a_corridor_recovery_is_long_along_the_corridor(corridor):
    truth = (0.0, 0.0, 0.0)
    matcher = ScanMatcher(corridor.to_gridmap())
    fit = matcher.refine((0.2, 0.15, math.radians(2)), MARKER_COV, laser_scan(corridor, truth))
    assert abs(fit.pose[1]) < 0.03 and abs(fit.pose[2]) < math.radians(1)  # across: pinned
    sx, sy, syaw = sigma(fit.covariance)
    assert sx > 0.25 and sy < 0.1 and sx > 3 * sy  # along: the marker's own uncertainty
    # across: never surer than the map's own walls, however many beams agree
    assert sy >= 0.9 * matcher.map_sigma > 0.9 * fit.scan_sigma()[1]
    assert syaw < math.radians(2)
    scan_sx, scan_sy, _ = fit.scan_sigma()
    # the scan alone says next to nothing along the corridor: under a quarter of the marker's
    assert (scan_sx is None or scan_sx > 2 * 0.3) and scan_sy < 0.05
    assert fit.alias is None and fit.beams > 400


def test_a_stated_map_error_replaces_the_default_cell(corridor):
    grid = corridor.to_gridmap()
    truth, start = (0.0, 0.0, 0.0), (0.2, 0.15, math.radians(2))
    assert ScanMatcher(grid).map_sigma == ScanMatcher.MAP_SIGMA_CELLS * grid.resolution
    scan = laser_scan(corridor, truth)
    default = ScanMatcher(grid).refine(start, MARKER_COV, scan)
    exact = ScanMatcher(grid, map_sigma=0.0).refine(start, MARKER_COV, scan)
    # the world's own map: across the corridor only the scan's own spread is left
    assert sigma(exact.covariance)[1] < 0.8 * sigma(default.covariance)[1]
    assert abs(exact.pose[1]) < 0.03
    # a σ per cell: the one where the beams end counts, not the one elsewhere
    walls = grid.data == OCCUPIED
    field = np.where(walls, 0.05, np.nan)
    far = np.where(walls, 0.0, np.nan)
    far[:, : far.shape[1] // 10] = 0.05  # only the corridor's far end, out of the laser's reach
    per_cell = ScanMatcher(grid, map_sigma=field).refine(start, MARKER_COV, scan)
    elsewhere = ScanMatcher(grid, map_sigma=far).refine(start, MARKER_COV, scan)
    assert sigma(per_cell.covariance)[1] == pytest.approx(sigma(default.covariance)[1], rel=0.1)
    assert sigma(elsewhere.covariance)[1] == pytest.approx(sigma(exact.covariance)[1], rel=0.1)


def test_pillars_in_range_pin_the_pose_far_beyond_the_marker(atrium):
    truth = (0.0, -3.0, math.pi / 2)  # looking north between the pillars: all four in range
    fit = ScanMatcher(atrium.to_gridmap()).refine((0.15, -2.9, math.radians(91)), MARKER_COV,
                                                  laser_scan(atrium, truth))
    assert np.hypot(fit.pose[0] - truth[0], fit.pose[1] - truth[1]) < 0.08
    assert (sigma(fit.covariance)[:2] < 0.1).all() and fit.alias is None


def test_a_better_fit_outside_the_marker_uncertainty_is_reported_not_taken(atrium):
    """The marker's estimate is 0.8 m off with σ 0.1 m (the issue's atrium): the truth, which
    the scan fits best, lies outside the gate. The refinement stays inside and names the alias."""
    truth = (0.0, -3.0, math.pi / 2)
    marker = np.array([0.8, -3.0, math.pi / 2])
    cov = np.diag([0.1, 0.1, math.radians(1)]) ** 2
    matcher = ScanMatcher(atrium.to_gridmap())
    fit = matcher.refine(marker, cov, laser_scan(atrium, truth))
    prior = cov + np.diag(matcher.MIN_SIGMA ** 2)
    assert mahalanobis2(fit.pose - marker, np.linalg.inv(prior)) <= matcher.GATE_CHI2  # no jump
    alias = fit.alias
    assert alias is not None and math.hypot(alias["x"] - truth[0], alias["y"] - truth[1]) < 0.1
    assert alias["mahalanobis2"] > matcher.GATE_CHI2 and alias["log_likelihood_gain"] > 0
    # two pillars pin the alias: the two disagree beyond both uncertainties
    assert alias["mahalanobis2_both"] > matcher.GATE_CHI2


def test_a_corridor_alias_across_is_found_and_none_along(corridor):
    matcher = ScanMatcher(corridor.to_gridmap())
    cov = np.diag([0.05, 0.05, math.radians(1)]) ** 2
    scan = laser_scan(corridor, (0.0, 0.0, 0.0))
    along = matcher.refine((1.0, 0.0, 0.0), cov, scan)  # 1 m off along: the scan cannot tell
    assert along.alias is None and abs(along.pose[0] - 1.0) < 0.2
    across = matcher.refine((0.0, 0.45, 0.0), cov, scan)  # 0.45 m off across: it can
    assert across.alias is not None and abs(across.alias["y"]) < 0.05
    assert abs(across.pose[1] - 0.45) < 0.25  # stayed inside the gate


# A row of identical pillars every 1.5 m, the hall's walls out of the laser's reach: the scan
# fits every 1.5 m along the row equally well (Atrium Hall, seed 1, random trial 29: two poses
# 0.8 m apart inside the marker's gate, and the right place published 0.79 m off, d² 1087).
ROW = [pillar(1.5 * k, 2.0, 0.15) for k in range(-8, 9)]


@pytest.fixture(scope="module")
def pillar_row(tmp_path_factory):
    return World.load(write_world(tmp_path_factory.mktemp("row"), [HALL] + ROW))


def test_two_fits_inside_the_marker_uncertainty_are_a_rival_not_a_confident_pose(pillar_row):
    truth = (0.0, 0.0, math.pi / 2)
    cov = np.diag([0.6, 0.1, math.radians(2)]) ** 2  # a far marker: vague along the row
    matcher = ScanMatcher(pillar_row.to_gridmap())
    fit = matcher.refine((0.3, 0.0, math.pi / 2), cov, laser_scan(pillar_row, truth))
    # the fit itself is sharp (the map's cell and the scan's σ): only the rival says it may be
    # 1.5 m off
    assert (sigma(fit.covariance)[:2] < 0.08).all()
    rival = fit.alias
    assert rival is not None and rival["inside_gate"] and rival["mahalanobis2"] <= 14.16
    assert min(abs(rival["x"] - 1.5), abs(rival["x"] + 1.5)) < 0.1


def test_a_rival_inside_the_gate_publishes_nothing(pillar_row):
    place = SimpleNamespace(id="P", marker=SimpleNamespace(x=0.0, y=14.9, yaw=-math.pi / 2))
    est = estimate_at(0.3, 0.0, math.pi / 2, np.diag([0.6, 0.1, math.radians(2)]) ** 2,
                      place.marker)
    pose, _, fit, rejected = recoverer(pillar_row).scan_check(
        place, est, laser_scan(pillar_row, (0.0, 0.0, math.pi / 2)))
    assert rejected is not None and "about as well" in rejected and fit.alias["inside_gate"]


def test_a_rival_only_a_few_beams_lose_is_still_a_rival(pillar_row, tmp_path):
    """A small box the map has 1.5 m from where it stands (furniture moved since the mapping
    run): on the row, six beams on it favour the pose 1.5 m off by 2 each, the other 84 tie. The
    gap is far beyond ALIAS_MARGIN, yet it rests on one small thing: the truth stays a rival."""
    box = pillar(1.0, 3.0, 0.08)
    building = World.load(write_world(tmp_path, [HALL] + ROW + [box], name="building"))
    moved = [[x + 1.5, y] for x, y in box]
    mapped = World.load(write_world(tmp_path, [HALL] + ROW + [moved], name="map")).to_gridmap()
    truth = (0.0, 0.0, math.pi / 2)
    scan, cov = laser_scan(building, truth), np.diag([0.6, 0.1, math.radians(2)]) ** 2
    # draws whose search inside the gate lands on the pose the box favours, as about five in
    # six do (the others land on the truth and report the pose 1.5 m off as the likelier rival)
    margin_only = ScanMatcher(mapped, seed=1)
    margin_only.TOLD_APART_Z = 0.0
    fit = margin_only.refine((0.3, 0.0, math.pi / 2), cov, scan)
    assert fit.alias is None and abs(fit.pose[0] - 1.5) < 0.05  # 1.5 m off, as certain
    fit = ScanMatcher(mapped, seed=1).refine((0.3, 0.0, math.pi / 2), cov, scan)
    rival = fit.alias
    assert rival is not None and rival["inside_gate"] and abs(rival["x"] - truth[0]) < 0.1
    assert rival["log_likelihood_gain"] < -ScanMatcher.ALIAS_MARGIN
    assert rival["told_apart_z"] < ScanMatcher.TOLD_APART_Z


def test_beams_that_all_agree_tell_two_poses_apart():
    matcher = ScanMatcher.__new__(ScanMatcher)
    rng = np.random.default_rng(3)
    spread_out = 0.1 + 0.05 * rng.standard_normal(90)  # every beam a little better at the best
    few = np.where(np.arange(90) < 6, 2.0, 0.0) + 0.05 * rng.standard_normal(90)

    def log_lik_of(diff):
        return lambda poses, per_beam=True: np.vstack([diff, np.zeros(90)])
    z = ScanMatcher.TOLD_APART_Z
    assert matcher.told_apart(log_lik_of(spread_out), None, None, float(spread_out.sum())) > z
    assert matcher.told_apart(log_lik_of(few), None, None, float(few.sum())) < z


# -- what the recovery publishes -----------------------------------------------------------------
def estimate_at(x, y, yaw, cov3, marker):
    return PoseEstimate(x, y, yaw, covariance_6x6(cov3), 0.0, 0.0, "pnp", {})


@pytest.fixture(scope="module")
def place():
    # a marker on the corridor's east end wall, facing west
    return SimpleNamespace(id="P", marker=SimpleNamespace(x=25.0, y=0.0, yaw=math.pi))


def recoverer(world):
    return Recoverer(None, world.camera, world.camera_mount, world.to_gridmap(),
                     recognizer=object())


def test_a_refined_pose_has_its_own_distance_and_bearing(corridor, place):
    rec = recoverer(corridor)
    est = estimate_at(0.2, 0.2, math.radians(3), MARKER_COV, place.marker)
    pose, agreement, fit, rejected = rec.scan_check(place, est, laser_scan(corridor, (0, 0, 0)))
    assert rejected is None and agreement > 0.9 and pose.model == "pnp+scan"
    distance, bearing = marker_sighting((pose.x, pose.y, pose.yaw), place.marker,
                                        corridor.camera_mount)
    assert (pose.distance, pose.bearing) == (distance, bearing)
    cam_x = pose.x + corridor.camera_mount.x * math.cos(pose.yaw)
    assert distance == pytest.approx(math.hypot(25.0 - cam_x, pose.y), abs=1e-3)
    assert bearing == pytest.approx(-pose.yaw, abs=0.01)  # the marker ahead, the robot turned
    assert pose.details["marker_pose"]["x"] == 0.2


def test_an_alias_beyond_both_uncertainties_publishes_nothing(corridor, place):
    rec = recoverer(corridor)
    cov = np.diag([0.05, 0.05, math.radians(1)]) ** 2
    est = estimate_at(0.0, 0.45, 0.0, cov, place.marker)
    pose, _, fit, rejected = rec.scan_check(place, est, laser_scan(corridor, (0, 0, 0)))
    assert fit.alias is not None and "beyond both" in rejected
    assert (pose.x, pose.y, pose.model) == (0.0, 0.45, "pnp")  # never the alias


def test_an_alias_within_both_uncertainties_publishes_the_marker_pose(corridor, place,
                                                                     monkeypatch):
    """The scan prefers a pose outside the marker's gate but is itself too unsure along the gap
    to contradict it: the marker's own pose and covariance go out, unrefined."""
    rec = recoverer(corridor)
    est = estimate_at(0.0, 0.0, 0.0, MARKER_COV, place.marker)
    refine = rec.scan_matcher.refine

    def loose_alias(pose, cov3, scan):
        fit = refine(pose, cov3, scan)
        fit.alias = {"x": 1.5, "y": 0.0, "yaw": 0.0, "inside_gate": False,
                     "log_likelihood_gain": 5.0, "mahalanobis2": 25.0, "mahalanobis2_both": 2.0,
                     "told_apart_z": None}
        return fit
    monkeypatch.setattr(rec.scan_matcher, "refine", loose_alias)
    pose, agreement, fit, rejected = rec.scan_check(place, est, laser_scan(corridor, (0, 0, 0)))
    assert rejected is None and pose is est and agreement > 0.9
    result = RecoveryResult("recovered", "test", None, pose, agreement, scan=fit)
    assert result.to_dict()["scan_alias"]["x"] == 1.5


def test_an_unconfirmed_winner_is_a_candidate_not_a_place():
    vote = VoteResult("C", 1.0, 0.5, True, 2, [], [])
    result = RecoveryResult("not_recognised", "test", Recognition(None, vote, None))
    assert result.place is None and result.candidate == "C"
    d = result.to_dict()
    assert d["place"] is None and d["candidate"] == "C" and d["scan_alias"] is None


def test_an_open_atrium_end_to_end_is_never_confidently_wrong(tmp_path):
    """Broun Hall's places in an open atrium with four pillars (sim_helpers.atrium_world): the
    laser sees little, and no recovered pose may be a gross error."""
    from kidnap_recovery.evaluation import evaluate
    summary = evaluate(atrium_world(tmp_path), os.path.join(REPO, "config", "broun_hall",
                                                            "library.yaml"),
                       6, 1, str(tmp_path / "out"))
    assert summary["recovery_rate"] > 0.5 and summary["confidently_wrong"] == 0
    assert summary["covariance_coverage"]["trials"] >= 3


def test_information_pinned_along_one_turned_axis_still_inverts():
    """A fit pinned to a fraction of a millimetre along one axis, turned off the map's axes: a
    plain inverse with the floor added raised "Singular matrix" (Atrium Hall, a scan tie-break's
    check, seed 2 of the 5 x 200 run) because the floor was rounded away."""
    c, s = math.cos(0.7), math.sin(0.7)
    turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    info = turn @ np.diag([1e22, 0, 0]) @ turn.T
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.inv(info + np.eye(3) * 1e-6)
    cov = information_to_covariance(info, 1e-6)
    assert np.allclose(turn.T @ cov @ turn, np.diag([1e-22, 1e6, 1e6]), rtol=1e-6, atol=1e-9)
    plain = np.array([[4.0, 1.0, 0.0], [1.0, 3.0, 0.0], [0.0, 0.0, 2.0]])
    assert np.allclose(information_to_covariance(plain, 1e-6),
                       np.linalg.inv(plain + 1e-6 * np.eye(3)))


ROOM = [[-3.0, -2.0], [3.0, -2.0], [3.0, 2.0], [-3.0, 2.0], [-3.0, -2.0]]


@pytest.mark.parametrize("noise, low, high", [(0.01, 0.0, 0.05), (0.08, 0.2, 3.0)])
def test_the_beams_own_spread_is_measured_not_assumed(tmp_path, noise, low, high):
    """ScanMatcher.beam_spread: a 1 cm laser ends far closer to the walls than the field's
    SIGMA_HIT assumes (the covariance published shrinks accordingly), one as noisy as the field
    about as wide."""
    room = World.load(write_world(tmp_path, [ROOM]))
    laser = dataclasses.replace(room.laser, noise_sigma=noise)
    truth = (0.3, -0.2, 0.4)
    scan = Scan(laser.scan(room.segments, truth, np.random.default_rng(3)), laser.angles,
                laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))
    matcher = ScanMatcher(room.to_gridmap(), map_sigma=0.0)
    beams, _ = matcher._beams(scan)
    log_lik, _ = matcher._log_likelihood(scan, beams)
    tau, seen = matcher.beam_spread(log_lik, truth, float(np.median(beams[0])))
    assert low < tau < high and np.linalg.matrix_rank(seen) >= 1
    fit = matcher.refine(truth, MARKER_COV, scan)
    error = math.hypot(fit.pose[0] - truth[0], fit.pose[1] - truth[1])
    # the truth inside the published 2-σ, and the ellipse no wider than the field's width allows
    assert error < 2 * math.sqrt(np.linalg.eigvalsh(fit.covariance[:2, :2])[-1])
    assert math.sqrt(np.linalg.eigvalsh(fit.covariance[:2, :2])[-1]) < (
        0.02 if noise == 0.01 else 0.1)
