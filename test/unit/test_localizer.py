"""The Monte Carlo localizer's pieces: motion and sensor models, beam selection, resampling, KLD
sizes, the estimate, update gating, bad scans and degenerate maps."""
import math
import os

import numpy as np
import pytest
import yaml

from kidnap_recovery.errors import InputError
from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from kidnap_recovery.localizer import (
    AMCL_PARAMS, LikelihoodField, Localizer, LocalizerConfig, cluster_labels, estimate,
    kld_resample_size, kld_sample_count, low_variance_resample, sample_motion_diff, select_beams)
from kidnap_recovery.pose2d import compose, inverse, wrap
from kidnap_recovery.sim.laser import Laser

from conftest import REPO

RES = 0.05


def room(width=4.0, height=3.0, res=RES, inner=None):
    """A free rectangle with a one-cell occupied border; origin at (0, 0). inner: extra occupied
    boxes (x0, y0, x1, y1)."""
    rows, cols = int(round(height / res)), int(round(width / res))
    data = np.full((rows, cols), FREE, dtype=np.int8)
    data[[0, -1], :] = OCCUPIED
    data[:, [0, -1]] = OCCUPIED
    m = GridMap(data, res, (0.0, 0.0, 0.0), "room")
    for x0, y0, x1, y1 in inner or []:
        r0, c0 = m.world_to_cell(x0, y0)
        r1, c1 = m.world_to_cell(x1, y1)
        data[r0:r1 + 1, c0:c1 + 1] = OCCUPIED
    return m


def segments_of(width, height, inner=()):
    """Wall segments on the inner faces of room()'s border cells (and around inner boxes)."""
    a, bx, by = RES, width - RES, height - RES
    segs = [(a, a, bx, a), (bx, a, bx, by), (bx, by, a, by), (a, by, a, a)]
    for x0, y0, x1, y1 in inner:
        segs += [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]
    return np.array(segs, dtype=float)


def quiet(**kw):
    return LocalizerConfig(**{"alpha1": 0, "alpha2": 0, "alpha3": 0, "alpha4": 0, **kw})


def test_compose_and_inverse_are_planar_transforms():
    a = (1.0, 2.0, math.pi / 2)
    assert compose(a, (1.0, 0.0, 0.5)) == pytest.approx((1.0, 3.0, math.pi / 2 + 0.5))
    assert compose(a, inverse(a)) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    assert compose(inverse(a), a) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


# -- motion model -------------------------------------------------------------------------------
def test_noise_free_motion_moves_each_particle_by_the_odometry_change_in_its_own_frame():
    rng = np.random.default_rng(0)
    p = np.array([[1.0, 2.0, math.pi / 2], [0.0, 0.0, 0.0]])
    out = sample_motion_diff(p, (0, 0, 0), (1.0, 0.0, 0.3), (0, 0, 0, 0), rng)
    assert out[0] == pytest.approx([1.0, 3.0, math.pi / 2 + 0.3])
    assert out[1] == pytest.approx([1.0, 0.0, 0.3])
    # odometry frame rotated: the change is taken relative to the old odometry heading
    out = sample_motion_diff(p[1:], (5, 5, math.pi / 2), (5, 6, math.pi / 2), (0, 0, 0, 0), rng)
    assert out[0] == pytest.approx([1.0, 0.0, 0.0])


def test_reversing_is_a_backward_translation_not_a_half_turn():
    rng = np.random.default_rng(1)
    p = np.zeros((4000, 3))
    out = sample_motion_diff(p, (0, 0, 0), (-1.0, 0.0, 0.0), (0.05, 0.0, 0.0, 0.0), rng)
    assert out[:, 0].mean() == pytest.approx(-1.0, abs=0.01)
    # rotation noise comes only from alpha1 * rot^2, and rot reads ~0 backwards, not pi
    assert np.abs(wrap(out[:, 2])).max() < 1e-9


def test_motion_noise_spread_follows_the_alphas():
    rng = np.random.default_rng(2)
    p = np.zeros((20000, 3))
    out = sample_motion_diff(p, (0, 0, 0), (2.0, 0.0, 0.0), (0.0, 0.0, 0.01, 0.0), rng)
    # pure translation: sd of distance = sqrt(alpha3) * 2 m = 0.2 m, heading untouched
    assert out[:, 0].std() == pytest.approx(0.2, rel=0.05)
    assert np.abs(out[:, 2]).max() == 0
    out = sample_motion_diff(p, (0, 0, 0), (0.0, 0.0, 1.0), (0.04, 0.0, 0.0, 0.0), rng)
    # pure rotation of 1 rad (as rot1 = 0, rot2 = 1): sd of heading = sqrt(alpha1) * 1 = 0.2
    assert out[:, 2].std() == pytest.approx(0.2, rel=0.05)
    assert np.abs(out[:, :2]).max() == 0


def test_original_diff_model_reads_alphas_as_standard_deviations():
    rng = np.random.default_rng(16)
    p = np.zeros((20000, 3))
    out = sample_motion_diff(p, (0, 0, 0), (2.0, 0.0, 0.0), (0.0, 0.0, 0.01, 0.0), rng,
                             corrected=False)
    assert out[:, 0].std() == pytest.approx(0.01 * 2.0 ** 2, rel=0.05)


# -- sensor model -------------------------------------------------------------------------------
def test_likelihood_of_one_beam_is_hand_computed_from_the_distance_to_the_wall():
    m = room()
    field = LikelihoodField(m, 2.0, 0.2, 0.95, 0.05)
    # a beam ending at x = 3.45 lands in the cell centred at 3.475; the right wall's cells are
    # centred at 3.975 (distances run between cell centres)
    p = np.array([[1.0, 1.5, 0.0]])
    got = field.likelihood(p, np.array([2.45]), np.array([0.0]), (0, 0, 0), 5.0)
    d = 3.975 - 3.475
    pz = 0.95 * math.exp(-d * d / (2 * 0.2 ** 2)) + 0.05 / 5.0
    assert got[0] == pytest.approx(1 + pz ** 3, rel=1e-5)
    # on the wall: distance 0
    got = field.likelihood(p, np.array([2.96]), np.array([0.0]), (0, 0, 0), 5.0)
    assert got[0] == pytest.approx(1 + (0.95 + 0.01) ** 3, rel=1e-5)
    # endpoint off the map reads likelihood_max_dist
    got = field.likelihood(p, np.array([30.0]), np.array([0.0]), (0, 0, 0), 5.0)
    pz = 0.95 * math.exp(-4.0 / (2 * 0.2 ** 2)) + 0.01
    assert got[0] == pytest.approx(1 + pz ** 3, rel=1e-5)


def test_laser_offset_and_heading_place_the_endpoint():
    field = LikelihoodField(room(), 2.0, 0.2, 0.95, 0.05)
    # robot at (2, 1.5) facing +y, laser 0.5 m ahead of it, beam pointing right of the laser
    # (angle -pi/2) -> the beam runs along +x from (2, 2.0) and hits the wall at x = 3.95
    p = np.array([[2.0, 1.5, math.pi / 2]])
    hit = field.likelihood(p, np.array([1.96]), np.array([-math.pi / 2]), (0.5, 0, 0), 5.0)
    miss = field.likelihood(p, np.array([1.0]), np.array([-math.pi / 2]), (0.5, 0, 0), 5.0)
    assert hit[0] == pytest.approx(1 + 0.96 ** 3, rel=1e-5)
    assert miss[0] < 1.01


def test_true_pose_scores_higher_than_shifted_poses_on_a_simulated_scan():
    m = room(inner=[(1.0, 1.0, 1.5, 1.4)])
    laser = Laser(angle_min=-math.pi, angle_max=math.pi - 0.05, angle_increment=0.1)
    truth = (2.8, 2.0, 0.4)
    r = laser.scan(segments_of(4.0, 3.0, [(1.0, 1.0, 1.55, 1.45)]), truth)
    r, a = select_beams(r, laser.angles, laser.range_min, laser.range_max, 60)
    field = LikelihoodField(m, 2.0, 0.2, 0.95, 0.05)
    poses = np.array([truth, (2.9, 2.0, 0.4), (2.8, 1.9, 0.4), (2.8, 2.0, 0.5)])
    w = field.likelihood(poses, r, a, (0, 0, 0), laser.range_max)
    assert np.argmax(w) == 0


# -- beams --------------------------------------------------------------------------------------
def test_select_beams_drops_nan_inf_negative_short_and_max_range_readings():
    r = np.array([1.0, np.nan, np.inf, -np.inf, -1.0, 0.01, 5.6, 7.0, 2.0])
    a = np.arange(9) * 0.1
    got_r, got_a = select_beams(r, a, 0.02, 5.6, 30)
    assert got_r.tolist() == [1.0, 2.0]
    assert got_a == pytest.approx([0.0, 0.8])


def test_select_beams_spreads_max_beams_evenly_and_keeps_fewer_when_fewer():
    r = np.ones(101)
    a = np.linspace(-1, 1, 101)
    _, got = select_beams(r, a, 0, 5, 5)
    assert got == pytest.approx([-1, -0.5, 0, 0.5, 1])
    assert len(select_beams(r[:3], a[:3], 0, 5, 30)[0]) == 3
    assert len(select_beams(np.full(50, np.inf), a[:50], 0, 5, 30)[0]) == 0
    with pytest.raises(InputError, match="ranges but"):
        select_beams(r, a[:10], 0, 5, 30)


# -- resampling and KLD -------------------------------------------------------------------------
def test_low_variance_resample_copies_each_particle_within_one_of_its_share():
    rng = np.random.default_rng(3)
    w = np.array([0.0, 0.5, 0.1, 0.4, 0.0])
    for n in (10, 37, 1000):
        counts = np.bincount(low_variance_resample(w, n, rng), minlength=5)
        assert counts.sum() == n
        assert np.all(np.abs(counts - w * n) < 1.0 + 1e-9)
        assert counts[0] == counts[4] == 0
    assert set(low_variance_resample(np.array([0, 0, 1.0]), 50, rng)) == {2}


def test_kld_sample_count_matches_the_formula_and_limits():
    # k = 2, err 0.01, z 0.99: b = 2/9; n = ceil(1/0.02 * (1 - b + sqrt(b) * 0.99)^3)
    b = 2 / 9
    expected = math.ceil(50 * (1 - b + math.sqrt(b) * 0.99) ** 3)
    assert kld_sample_count(2, 0.01, 0.99, 1, 10 ** 6) == expected
    assert kld_sample_count(1, 0.01, 0.99, 100, 5000) == 5000  # one bin: no bound yet
    assert kld_sample_count(2, 0.01, 0.99, 100, 5000) == 100
    assert kld_sample_count(10 ** 4, 0.01, 0.99, 100, 5000) == 5000
    n = kld_sample_count(np.arange(2, 200), 0.01, 0.99, 1, 10 ** 6)
    assert np.all(np.diff(n) > 0)


def test_kld_resample_size_shrinks_with_concentration_and_fixed_size_stays():
    rng = np.random.default_rng(4)
    cfg = LocalizerConfig(min_particles=100, max_particles=5000)
    tight = rng.normal([1, 1, 0], [0.1, 0.1, 0.05], (5000, 3))
    wide = np.column_stack([rng.uniform(0, 40, 5000), rng.uniform(0, 30, 5000),
                            rng.uniform(-np.pi, np.pi, 5000)])
    w = np.full(5000, 1 / 5000)
    n_tight = kld_resample_size(tight, w, cfg, rng)
    assert 100 <= n_tight < 1000
    assert kld_resample_size(wide, w, cfg, rng) == 5000
    fixed = LocalizerConfig(min_particles=700, max_particles=700)
    assert kld_resample_size(tight, w, fixed, rng) == 700


# -- estimate -----------------------------------------------------------------------------------
def test_estimate_is_the_heaviest_cluster_mean_with_the_whole_set_covariance():
    rng = np.random.default_rng(5)
    a = rng.normal([1, 1, 3.1], [0.1, 0.1, 0.05], (3000, 3))
    a[:, 2] = wrap(a[:, 2])  # straddles +-pi: the mean must not fall near 0
    b = rng.normal([8, 8, 0], [0.1, 0.1, 0.05], (1000, 3))
    p = np.concatenate([a, b])
    w = np.full(4000, 1 / 4000)
    labels = cluster_labels(p)
    assert len(set(labels[:3000])) == 1 and len(set(labels[3000:])) == 1
    assert labels[0] != labels[3000]
    e = estimate(p, w)
    assert e.pose[:2] == pytest.approx([1, 1], abs=0.01)
    assert abs(wrap(e.pose[2] - 3.1)) < 0.01
    assert e.n_clusters == 2 and e.cluster_weight == pytest.approx(0.75)
    assert e.covariance.shape == (6, 6)
    # whole set: x = 1 w.p. 3/4, 8 w.p. 1/4 -> var 49 * 3/16 + 0.01
    assert e.covariance[0, 0] == pytest.approx(49 * 3 / 16 + 0.01, rel=0.02)
    assert e.covariance[5, 5] > 1.0  # headings 3.1 and 0 mixed: large circular variance
    e = estimate(a, np.full(3000, 1 / 3000))
    assert e.covariance[5, 5] == pytest.approx(0.05 ** 2, rel=0.1)
    assert e.covariance[1, 1] == pytest.approx(0.01, rel=0.1)


# -- the filter ---------------------------------------------------------------------------------
def test_initial_pose_draws_from_the_covariance_including_a_6x6_message_one():
    loc = Localizer(room(), LocalizerConfig(max_particles=4000), np.random.default_rng(6))
    cov6 = np.zeros((6, 6))
    cov6[0, 0], cov6[1, 1], cov6[0, 1], cov6[1, 0], cov6[5, 5] = 0.04, 0.09, 0.03, 0.03, 0.01
    loc.set_pose((2.0, 1.5, 3.1), cov6)
    p = loc.particles
    assert len(p) == 4000
    assert np.cov(p[:, :2].T) == pytest.approx(np.array([[0.04, 0.03], [0.03, 0.09]]), abs=0.01)
    assert np.all(np.abs(p[:, 2]) <= np.pi)
    with pytest.raises(InputError):
        loc.set_pose((np.nan, 0, 0), np.eye(3))


def test_updates_are_gated_on_motion_and_forced_by_resets():
    cfg = quiet(update_min_d=0.2, update_min_a=0.5, max_particles=200, min_particles=200)
    loc = Localizer(room(), cfg, np.random.default_rng(7), pose=(2, 1.5, 0), cov=np.eye(3) * 1e-4)
    scan = (np.array([1.96]), np.array([0.0]))
    assert loc.update((0, 0, 0), *scan, range_max=5.6)  # first scan
    assert not loc.update((0.1, 0.1, 0.3), *scan, range_max=5.6)
    assert loc.update((0.25, 0.0, 0.0), *scan, range_max=5.6)
    assert loc.estimate().pose[:2] == pytest.approx([2.25, 1.5], abs=0.02)
    assert not loc.update((0.25, 0.0, 0.3), *scan, range_max=5.6)
    assert loc.update((0.25, 0.0, 0.6), *scan, range_max=5.6)
    loc.request_nomotion_update()
    assert loc.update((0.25, 0.0, 0.6), *scan, range_max=5.6)
    loc.set_pose((1, 1, 0), np.eye(3) * 1e-4)
    assert loc.update((0.25, 0.0, 0.6), *scan, range_max=5.6)


def test_resampling_follows_resample_interval():
    cfg = quiet(update_min_d=0.0, update_min_a=0.0, resample_interval=3, min_particles=50,
                max_particles=50)
    loc = Localizer(room(), cfg, np.random.default_rng(8), pose=(2, 1.5, 0))
    scan = (np.array([1.96, 1.0]), np.array([0.0, 1.0]))
    for i in range(1, 7):
        loc.request_nomotion_update()
        loc.update((0, 0, 0), *scan, range_max=5.6)
        uniform = np.allclose(loc.weights, 1 / 50)
        assert uniform == (i % 3 == 0), i


@pytest.mark.parametrize("ranges", [
    np.full(20, np.nan), np.full(20, np.inf), np.full(20, -np.inf), np.full(20, 5.6),
    np.full(20, -3.0), np.array([1.0, np.nan, np.inf, -1.0] * 5), np.array([2.0]), np.array([]),
])
def test_bad_scans_leave_a_valid_filter(ranges):
    loc = Localizer(room(), LocalizerConfig(max_particles=500), np.random.default_rng(9),
                    pose=(2, 1.5, 0))
    angles = np.linspace(-1, 1, len(ranges))
    for step in range(4):
        assert loc.update((0.3 * step, 0, 0), ranges, angles, range_min=0.02, range_max=5.6)
    assert np.isfinite(loc.particles).all() and np.isfinite(loc.weights).all()
    assert loc.weights.sum() == pytest.approx(1.0)
    assert np.isfinite(loc.estimate().pose).all()


def test_scan_without_finite_range_max_still_weighs():
    loc = Localizer(room(), LocalizerConfig(max_particles=300), np.random.default_rng(10))
    loc.update((0, 0, 0), np.array([1.0, 2.0]), np.array([0.0, 1.0]), range_max=float("inf"))
    assert np.isfinite(loc.weights).all() and loc.weights.sum() == pytest.approx(1.0)


def test_map_without_cells_is_refused():
    with pytest.raises(InputError, match="no cells"):
        Localizer(GridMap(np.zeros((0, 0), np.int8), 0.05))


@pytest.mark.parametrize("value", [OCCUPIED, UNKNOWN])
def test_map_without_free_cells_refuses_global_localization_but_tracks(value):
    m = GridMap(np.full((40, 40), value, np.int8), 0.05, (0, 0, 0), "blocked")
    loc = Localizer(m, LocalizerConfig(max_particles=300), np.random.default_rng(11),
                    pose=(1, 1, 0))
    with pytest.raises(InputError, match="no free cells"):
        loc.global_localization()
    for step in range(3):
        assert loc.update((0.3 * step, 0, 0), np.ones(10), np.linspace(-1, 1, 10),
                          range_max=5.6)
    assert np.isfinite(loc.estimate().pose).all()


def test_map_without_obstacles_gives_equal_weights():
    m = GridMap(np.zeros((40, 40), np.int8), 0.05, (0, 0, 0), "open")
    cfg = LocalizerConfig(max_particles=300, min_particles=300, resample_interval=100)
    loc = Localizer(m, cfg, np.random.default_rng(12), pose=(1, 1, 0))
    loc.update((0, 0, 0), np.ones(10), np.linspace(-1, 1, 10), range_max=5.6)
    assert np.allclose(loc.weights, 1 / 300)


def test_global_localization_spreads_over_free_cells_only():
    m = room(inner=[(1.0, 1.0, 2.0, 2.0)])
    loc = Localizer(m, LocalizerConfig(max_particles=3000), np.random.default_rng(13))
    loc.global_localization()
    assert len(loc.particles) == 3000
    assert np.all(m.value_at(loc.particles[:, 0], loc.particles[:, 1]) == FREE)
    assert loc.particles[:, 2].std() > 1.5  # headings spread over the circle


def test_global_localization_finds_the_pose_in_an_asymmetric_room():
    width, height, box = 4.0, 3.0, (0.8, 0.6, 1.6, 1.0)
    m = room(width, height, inner=[box])
    segs = segments_of(width, height, [(0.8, 0.6, 1.65, 1.05)])
    laser = Laser(angle_min=-math.pi, angle_max=math.pi - 0.05, angle_increment=0.05)
    rng = np.random.default_rng(14)
    # odometry noise as small as the simulated odometry's, not amcl's cautious 0.2 defaults
    cfg = LocalizerConfig(max_particles=4000, update_min_d=0.1, alpha1=0.02, alpha2=0.02,
                          alpha3=0.02, alpha4=0.02, odom_model_type="diff-corrected")
    loc = Localizer(m, cfg, rng)
    loc.global_localization()
    truth = np.array([2.8, 2.0, 2.0])
    for _ in range(20):  # 20 updates of 0.15 m, turning to keep inside the room
        r = laser.scan(segs, truth, rng)
        # odometry = truth (map and odom coincide): the filter starts without any pose
        loc.update(truth, r, laser.angles, range_min=laser.range_min, range_max=laser.range_max)
        truth = truth + [0.15 * math.cos(truth[2]), 0.15 * math.sin(truth[2]), 0.4]
        truth[2] = wrap(truth[2])
    r = laser.scan(segs, truth, rng)
    loc.request_nomotion_update()
    loc.update(truth, r, laser.angles, range_min=laser.range_min, range_max=laser.range_max)
    e = loc.estimate()
    assert np.hypot(*(e.pose[:2] - truth[:2])) < 0.15
    assert abs(wrap(e.pose[2] - truth[2])) < 0.1


def test_recovery_injects_random_particles_when_the_fit_drops():
    cfg = LocalizerConfig(max_particles=1000, min_particles=1000, update_min_d=0.0,
                          update_min_a=0.0, resample_interval=1, recovery_alpha_slow=0.1,
                          recovery_alpha_fast=0.9)
    loc = Localizer(room(), cfg, np.random.default_rng(15), pose=(2, 1.5, 0),
                    cov=np.eye(3) * 1e-4)
    good = (np.array([1.96]), np.array([0.0]))
    bad = (np.array([0.5]), np.array([0.0]))  # nothing 0.5 m ahead: the fit collapses
    for _ in range(40):  # long enough for the slow average to catch up with the fast one
        loc.request_nomotion_update()
        loc.update((0, 0, 0), *good, range_max=5.6)
    assert np.hypot(loc.particles[:, 0] - 2, loc.particles[:, 1] - 1.5).max() < 0.1
    loc.request_nomotion_update()
    loc.update((0, 0, 0), *bad, range_max=5.6)
    far = np.hypot(loc.particles[:, 0] - 2, loc.particles[:, 1] - 1.5) > 0.5
    assert far.sum() > 10


@pytest.mark.parametrize("bad", [{"min_particles": 0}, {"max_particles": 5, "min_particles": 10},
                                 {"kld_err": 0}, {"sigma_hit": -1}, {"resample_interval": 0},
                                 {"max_beams": 0}, {"alpha1": float("nan")},
                                 {"recovery_alpha_fast": 2}, {"z_hit": "x"},
                                 {"odom_model_type": "omni"}, {"laser_model_type": "beam"}])
def test_bad_config_is_refused(bad):
    with pytest.raises(InputError, match=next(iter(bad))):
        LocalizerConfig(**bad)


def test_shipped_configs_agree_with_each_other_and_load():
    with open(os.path.join(REPO, "config", "localizer.yaml")) as f:
        ours = yaml.safe_load(f)
    with open(os.path.join(REPO, "config", "amcl.yaml")) as f:
        amcl = yaml.safe_load(f)
    assert set(ours) <= set(amcl)
    assert {k: amcl[k] for k in ours} == ours
    cfg = LocalizerConfig.from_amcl_params(ours)
    assert cfg.odom_model_type == "diff-corrected" and cfg.sigma_hit == ours["laser_sigma_hit"]
    assert set(AMCL_PARAMS) <= set(ours)  # every filter parameter is set explicitly


# -- the node's message helpers (message classes only, no master) -------------------------------
def test_beam_headings_follow_the_laser_mounting_upside_down_included():
    ros = pytest.importorskip("kidnap_recovery.ros.localizer")
    from geometry_msgs.msg import Transform

    t = Transform()
    t.translation.x, t.translation.y = 0.2, -0.1
    t.rotation.x, t.rotation.w = 1.0, 0.0  # rolled by pi: the scan runs clockwise
    origin, headings = ros.beam_directions(t, np.array([-0.5, 0.0, 0.5]))
    assert origin == pytest.approx((0.2, -0.1))
    assert headings == pytest.approx([0.5, 0.0, -0.5])
    t.rotation.x, t.rotation.z, t.rotation.w = 0.0, math.sin(0.25), math.cos(0.25)  # yaw 0.5
    _, headings = ros.beam_directions(t, np.array([-0.5, 0.0, 0.5]))
    assert headings == pytest.approx([0.0, 0.5, 1.0])


def test_occupancy_grid_message_becomes_a_gridmap_or_is_refused():
    ros = pytest.importorskip("kidnap_recovery.ros.localizer")
    from nav_msgs.msg import OccupancyGrid

    msg = OccupancyGrid()
    msg.info.width, msg.info.height, msg.info.resolution = 3, 2, 0.1
    msg.info.origin.position.x, msg.info.origin.orientation.w = -1.0, 1.0
    msg.data = [0, 100, -1, 0, 0, 0]
    m = ros.gridmap_from_msg(msg)
    assert m.data.tolist() == [[0, 100, -1], [0, 0, 0]]
    assert m.origin == pytest.approx((-1.0, 0.0, 0.0)) and m.resolution == pytest.approx(0.1)
    msg.data = [0] * 5
    with pytest.raises(InputError, match="5 cells"):
        ros.gridmap_from_msg(msg)
    msg.data, msg.info.resolution = [0] * 6, 0.0
    with pytest.raises(InputError, match="resolution"):
        ros.gridmap_from_msg(msg)
    msg.info.width = msg.info.height = 0
    msg.data, msg.info.resolution = [], 0.05
    with pytest.raises(InputError, match="no cells"):
        Localizer(ros.gridmap_from_msg(msg))


def test_resampling_restarts_its_count_at_a_reset_as_amcl():
    # amcl's resample_count_ starts over with each initial pose: the first resample after one
    # comes resample_interval updates later, whatever came before (the node publishes
    # amcl_pose on resamples and on the first update after a reset, as amcl does)
    cfg = quiet(update_min_d=0.0, update_min_a=0.0, resample_interval=2, min_particles=50,
                max_particles=50)
    loc = Localizer(room(), cfg, np.random.default_rng(9), pose=(2, 1.5, 0))
    scan = (np.array([1.96, 1.0]), np.array([0.0, 1.0]))
    seen = []
    for reset_after in (3, None):
        for i in range(4):
            loc.request_nomotion_update()
            loc.update((0, 0, 0), *scan, range_max=5.6)
            seen.append((loc.resample_count, loc.resampled))
            if i + 1 == reset_after:
                loc.set_pose((2, 1.5, 0), np.eye(3) * 1e-3)
    assert seen[:3] == [(1, False), (2, True), (3, False)]
    assert seen[3:5] == [(1, False), (2, True)]
    assert loc.updates == 8
