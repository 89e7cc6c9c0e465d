"""The refinement policy after a recovery: when to call request_nomotion_update, when the
localizer has settled, when to give up, and the verdict against the recovered pose."""
import math

import pytest

from kidnap_recovery.errors import InputError
from kidnap_recovery.policy.convergence import (INTERRUPTED, NO_LOCALIZER, SETTLED, UNSETTLED,
                                                ConvergencePolicy)
from kidnap_recovery.policy.params import ConvergeParams as ConvergenceConfig, RecoveryParams

RECOVERED = (10.0, 5.0, 0.5)


def run(poses, config=None, scan_period=0.1, pose_every=2):
    """Scans every scan_period s from t=0; the localizer answers every pose_every-th call (amcl
    publishes when it resamples: resample_interval 2) with the next of `poses`."""
    policy = ConvergencePolicy(config or ConvergenceConfig(), RECOVERED, 0.0)
    t, answered = 0.0, 0
    poses = list(poses)
    while not policy.done(t):
        if policy.on_scan(t) and policy.calls % pose_every == 0 and answered < len(poses):
            policy.on_pose(poses[answered][:3], poses[answered][3], t + 0.02)
            answered += 1
        t += scan_period
    return policy.verdict(t)


def converging(n, start_off=0.1, rate=0.5):
    """Poses that close a start_off offset (in x) by `rate` of it each step, covariance too."""
    return [(RECOVERED[0] + start_off * (1 - rate) ** i + 0.05, RECOVERED[1],
             RECOVERED[2] + math.radians(1.0), 0.02 * (1 - rate) ** i + 0.005) for i in range(n)]


def test_settles_once_the_last_window_of_poses_stops_moving():
    r = run(converging(40))
    assert r.status == SETTLED and r.agrees
    # window 5 within 2 cm: offsets 0.1 * 0.5^i; i = 2..6 spans 0.025 - 0.0016 > 2 cm, 3..7 not
    assert r.poses == 8
    assert r.nomotion_updates == 16  # one call per scan; a pose every second call
    assert r.distance == pytest.approx(0.05 + 0.1 * 0.5 ** 7, abs=1e-9)
    assert math.degrees(r.angle) == pytest.approx(1.0)
    assert r.time == pytest.approx(1.52, abs=1e-6)


def test_no_call_after_settling_or_past_the_deadline():
    policy = ConvergencePolicy(ConvergenceConfig(window=2), RECOVERED, 0.0)
    assert policy.on_scan(0.1)
    policy.on_pose(RECOVERED, 0.01, 0.12)
    policy.on_pose(RECOVERED, 0.01, 0.2)
    assert policy.done(0.2) and not policy.on_scan(0.3)
    late = ConvergencePolicy(ConvergenceConfig(timeout=1.0), RECOVERED, 0.0)
    assert not late.on_scan(1.0) and late.calls == 0


def test_a_wide_covariance_is_not_settled_however_still_the_pose():
    still = [(*RECOVERED, 0.2)] * 30
    r = run(still, ConvergenceConfig(timeout=2.0))
    assert r.status == UNSETTLED and r.agrees and r.covariance_xy == 0.2
    assert r.time == pytest.approx(2.0, abs=0.1)


def test_a_pose_that_keeps_moving_is_unsettled_at_the_deadline():
    drifting = [(RECOVERED[0] + 0.03 * i, RECOVERED[1], RECOVERED[2], 0.01) for i in range(100)]
    r = run(drifting, ConvergenceConfig(timeout=3.0))
    assert r.status == UNSETTLED
    assert r.poses == 15 and r.nomotion_updates == 30


def test_disagreement_with_the_recovered_pose_is_reported():
    far = [(RECOVERED[0] + 0.5, RECOVERED[1], RECOVERED[2], 0.01)] * 10
    r = run(far)
    assert r.status == SETTLED and not r.agrees and r.distance == pytest.approx(0.5)
    turned = [(*RECOVERED[:2], RECOVERED[2] - math.radians(6.0), 0.01)] * 10
    assert not run(turned).agrees
    assert "DISAGREES" in run(turned).summary()


def test_no_localizer_gives_up_after_the_idle_timeout():
    r = run([], ConvergenceConfig(idle_timeout=0.5, timeout=5.0))
    assert r.status == NO_LOCALIZER and not r.agrees and r.x is None
    assert r.time == pytest.approx(0.5, abs=0.1) and r.nomotion_updates == 5
    assert "no pose" in r.summary()


def test_the_laser_stopping_ends_it_without_waiting_for_the_deadline():
    policy = ConvergencePolicy(ConvergenceConfig(idle_timeout=1.0, timeout=5.0), RECOVERED, 0.0)
    assert policy.on_scan(0.1)
    policy.on_pose(RECOVERED, 0.2, 0.15)
    assert not policy.done(1.0) and policy.done(1.1)  # the last scan came at 0.1 s
    r = policy.verdict(1.1)
    assert r.status == UNSETTLED and r.nomotion_updates == 1


def test_a_new_recovery_interrupts_it():
    policy = ConvergencePolicy(ConvergenceConfig(), RECOVERED, 0.0)
    policy.on_scan(0.1)
    policy.interrupt(0.3)
    assert policy.done(0.3) and not policy.on_scan(0.4)
    assert policy.verdict(0.5).status == INTERRUPTED and policy.verdict(0.5).time == 0.3
    policy.on_pose(RECOVERED, 0.01, 0.6)  # too late to count
    assert policy.verdict(0.7).poses == 0


def test_to_dict_is_json_ready():
    d = run(converging(40)).to_dict()
    assert d["status"] == SETTLED and isinstance(d["distance"], float)
    assert set(d) >= {"x", "y", "yaw", "nomotion_updates", "poses", "time", "agrees"}


def test_params_in_degrees_and_bad_values_named():
    c = RecoveryParams.from_mapping({"converge_settle_angle_deg": 1.0, "converge_window": 3,
                                     "converge_timeout": 0}, "node").converge
    assert c.settle_angle == pytest.approx(math.radians(1.0)) and c.window == 3
    assert c.timeout == 0.0
    for bad, what in [({"converge_window": 1}, "converge_window"),
                      ({"converge_window": 2.5}, "converge_window"),
                      ({"converge_timeout": -1.0}, "converge_timeout"),
                      ({"converge_timeout": "5"}, "converge_timeout"),
                      ({"converge_agree_distance": float("nan")}, "converge_agree_distance"),
                      ({"converge_typo": 1.0}, "converge_typo")]:
        with pytest.raises(InputError, match=f"node: {what}: "):
            RecoveryParams.from_mapping(bad, "node")
