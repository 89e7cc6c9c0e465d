"""KidnapWatch on recorded sequences: each input's signs of a kidnap, and what it says."""
import math

import numpy as np
import pytest

from kidnap_recovery.policy.kidnap import KidnapWatch, view_signature
from kidnap_recovery.policy.params import KidnapParams
from kidnap_recovery.recovery import NO_TRIGGER, RECOVERED

from policy_helpers import result

P = KidnapParams()
SCAN = np.full(90, 3.0)
HERE = (5.0, 2.0, 0.3)


def watch(**params):
    p = KidnapParams(**params) if params else P
    return KidnapWatch(p, frame_timeout=3.0, max_image_lag=1.0)


def test_covariance_growth():
    w = watch()
    seq = [(0.0, 0.05), (1.0, 0.3), (2.0, 0.9), (3.0, 1.4)]  # amcl spreading out while carried
    said = [w.on_localizer(t, t, var) for t, var in seq]
    assert said[:3] == [None, None, None]
    assert "covariance grew to 1.40" in said[3]


def test_quiet_after_recovery():
    w = watch()
    w.recovered(10.0)
    # amcl's covariance right after /initialpose is the recovery's own, large: not a kidnap
    assert w.on_localizer(12.0, 12.0, 3.0) is None
    assert w.on_localizer(15.5, 15.5, 3.0) is not None
    assert w.on_scan(14.9, 0.0) is None  # quiet: not counted
    assert w.bad_scans == 0


def test_scan_that_stops_agreeing():
    w = watch()
    agreements = [0.95, 0.9, 0.2, 0.1, 0.3, 0.6, 0.1, 0.1, 0.1, 0.1, 0.1]
    said = [w.on_scan(i * 0.1, a) for i, a in enumerate(agreements)]
    # three bad, one good (a passer-by), then kidnap_scans (5) bad in a row
    assert [i for i, s in enumerate(said) if s] == [10]
    assert "agrees 10 %" in said[10]
    assert w.bad_scans == 0  # counting starts over


def test_scan_agreement_reused_while_nothing_moves():
    w = watch()
    w.on_localizer(0.0, 0.0, 0.1)
    assert w.scan_agreement(1.0, SCAN, map_id="m") is None  # nothing checked yet
    w.scan_checked_now(1.0, SCAN, "m", 0.8)
    noisy = SCAN + np.random.default_rng(0).normal(0, 0.02, SCAN.size)
    assert w.scan_agreement(1.1, noisy, "m") == 0.8
    assert w.scan_agreement(1.1, SCAN + 1.0, "m") is None  # the scan moved
    assert w.scan_agreement(1.1, SCAN, "another map") is None
    w.on_localizer(1.2, 1.2, 0.1)  # the localizer moved
    assert w.scan_agreement(1.3, SCAN, "m") is None


def test_camera_check_that_disagrees():
    w = watch()
    view = np.zeros((36, 64), np.float32)
    assert w.camera_check(0.0, HERE, SCAN)  # take a frame
    assert not w.camera_check(0.5, HERE, SCAN)  # one check at a time
    assert w.take_frame(0.1, None) == "wait"
    assert w.take_frame(0.2, -0.5) == "wait"  # taken before the check began
    assert w.take_frame(0.3, 0.25) == "check"
    assert not w.view_unchanged(0.3, HERE, SCAN, view)  # nothing verified yet: recognise
    agreeing = result(RECOVERED, pose=(5.3, 2.1, 0.35))
    assert w.judge(0.4, HERE, SCAN, view, agreeing) is None
    # the next check: the localizer still says HERE but the camera sees place B 4 m away
    assert not w.camera_check(1.0, HERE, SCAN)  # not before verify_period
    assert not w.camera_check(2.5, HERE, SCAN)  # settled: same pose and scan, under idle period
    assert w.camera_check(10.5, HERE, SCAN)  # idle period over: look again
    assert w.take_frame(10.6, 10.55) == "check"
    changed = view + 50.0
    assert not w.view_unchanged(10.6, HERE, SCAN, changed)
    said = w.judge(10.7, HERE, SCAN, changed, result(RECOVERED, pose=(9.0, 2.0, 0.3)))
    assert said == "kidnapped? the camera sees place B 4.0 m / 0° from the localizer's pose"
    turned = result(RECOVERED, pose=(5.0, 2.0, 0.3 + math.radians(20)))
    assert "20°" in w.judge(10.8, HERE, SCAN, changed, turned)


def test_camera_check_skipped_while_the_view_is_unchanged():
    w = watch()
    view = np.zeros((36, 64), np.float32)
    w.judge(0.0, HERE, SCAN, view, result(NO_TRIGGER))  # nothing to tell: agrees
    assert w.view_unchanged(3.0, HERE, SCAN, view + 2.0)  # exposure noise
    assert not w.view_unchanged(4.0, (6.0, 2.0, 0.3), SCAN, view)  # moved: recognise again


def test_camera_that_dies_and_comes_back():
    w = watch()
    assert w.camera_check(0.0, HERE, SCAN)
    assert w.take_frame(2.0, None) == "wait"
    assert w.take_frame(3.5, None) == "drop"  # frame_timeout: the health check says why
    assert not w.checking
    assert not w.camera_check(1.9, HERE, SCAN)
    assert w.camera_check(2.0, HERE, SCAN)  # the next period tries again
    assert w.take_frame(2.1, 0.5) == "wait"  # an old frame from before it died
    assert w.take_frame(4.0, 3.9) == "check"  # back


def test_late_frame_is_not_checked():
    w = watch()
    assert w.camera_check(0.0, HERE, SCAN)
    assert w.take_frame(2.0, 0.5) == "drop"  # 1.5 s old, over max_image_lag


def test_camera_check_off():
    assert not watch(verify_period=0.0).camera_check(100.0, HERE, SCAN)


def test_time_jumping_back():
    w = watch()
    for t in (100.0, 101.0, 102.0):
        assert w.clock(t) is None
    w.recovered(102.0)
    w.on_scan(102.0, 0.1)
    assert w.camera_check(110.0, HERE, SCAN) and w.checking
    said = w.clock(72.0)  # a bag restarted 30 s back
    assert "time moved backwards" in said
    # the old timeline's quiet window, schedule and counts are gone
    assert not w.quiet(72.5) and w.bad_scans == 0 and not w.checking
    assert w.on_localizer(72.5, 72.5, 2.0) is not None
    assert w.camera_check(73.0, HERE, SCAN)
    assert w.clock(73.0) is None


@pytest.mark.parametrize("shape", [(720, 1280, 3), (480, 640)])
def test_view_signature_is_blind_to_exposure(shape):
    img = np.random.default_rng(1).integers(0, 200, shape).astype(np.uint8)
    a, b = view_signature(img), view_signature((img + 30).astype(np.uint8))
    assert a.shape == (36, 64)
    assert float(np.abs(a - b).mean()) < 1.0
