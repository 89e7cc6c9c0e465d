"""Trigger detection (ORB), object matching (SIFT + FLANN + homography) and the thesis's match
confidence (§3.1), on synthetic scenes made from the Broun Hall library."""
import os

import cv2
import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery import artwork, scenes
from kidnap_recovery.library import Library
from kidnap_recovery.quality import MIN_KEYPOINTS
from kidnap_recovery.matching import (ObjectMatcher, SceneFeatures, TriggerDetector,
                                      _hamming_knn, _two_nearest_kept, homography_inliers,
                                      likeness, match_confidence, pyramid, quad_is_sane,
                                      ratio_pairs, seen_thumbnail, shrunk_for_warp,
                                      thumbnail)

LIB = os.path.join(REPO, "config", "broun_hall", "library.yaml")


@pytest.fixture(scope="module")
def lib():
    return Library.load(LIB)


@pytest.fixture(scope="module")
def detector(lib):
    return TriggerDetector(list(lib.triggers.values()))


@pytest.fixture(scope="module")
def matcher(lib):
    return ObjectMatcher(lib)


def gray(scene):
    return cv2.cvtColor(scene.image, cv2.COLOR_BGR2GRAY)


# -- the thesis's confidence ---------------------------------------------------------------------

def test_confidence_formula_success_and_failure():
    # S = sum(Dr) / N_q = 30 / 100 = 0.3, r = 0.8
    assert match_confidence(True, 30.0, 100) == pytest.approx(0.8 + 0.2 * 0.3)  # 0.86
    assert match_confidence(False, 30.0, 100) == pytest.approx(0.8 + 0.2 * 0.7)  # 0.94
    assert match_confidence(True, 0.0, 50) == pytest.approx(0.8)
    assert match_confidence(False, 0.0, 50) == pytest.approx(1.0)
    # S saturates at 1
    assert match_confidence(True, 500.0, 100) == pytest.approx(1.0)
    assert match_confidence(False, 500.0, 100) == pytest.approx(0.8)
    assert match_confidence(True, 30.0, 100, r=0.5) == pytest.approx(0.5 + 0.5 * 0.3)


def test_ratio_test_and_one_pair_per_scene_keypoint():
    knn = [
        [cv2.DMatch(0, 5, 10.0), cv2.DMatch(0, 6, 100.0)],  # ratio 0.1: kept
        [cv2.DMatch(1, 7, 80.0), cv2.DMatch(1, 8, 100.0)],  # ratio 0.8: dropped by Lowe 0.7
        [cv2.DMatch(2, 5, 30.0), cv2.DMatch(2, 9, 100.0)],  # same scene point 5, less distinct
        [cv2.DMatch(3, 4, 60.0), cv2.DMatch(3, 1, 100.0)],  # ratio 0.6: kept
        [cv2.DMatch(4, 2, 1.0)],  # no second neighbour: no ratio, dropped
    ]
    q, t, r = ratio_pairs(knn, 0.7)
    got = sorted(zip(q.tolist(), t.tolist(), r.round(3).tolist()))
    assert got == [(0, 5, 0.1), (3, 4, 0.6)]


def test_pairs_come_in_the_order_their_scene_keypoints_are_first_met():
    # the homography's sampling sees the pairs in this order: it must not depend on the ratios
    knn = [[cv2.DMatch(0, 9, 50.0), cv2.DMatch(0, 1, 100.0)],
           [cv2.DMatch(1, 3, 20.0), cv2.DMatch(1, 1, 100.0)],
           [cv2.DMatch(2, 9, 10.0), cv2.DMatch(2, 1, 100.0)],  # scene point 9 again, kept
           [cv2.DMatch(3, 3, 20.0), cv2.DMatch(3, 1, 100.0)]]  # a tie: the first query kept
    q, t, r = ratio_pairs(knn, 0.7)
    assert q.tolist() == [2, 1] and t.tolist() == [9, 3] and r.tolist() == [0.1, 0.2]


def test_two_nearest_kept_are_those_of_a_search_among_the_kept_alone():
    # what the copies check reads for a pattern's next copy, ties (coarse descriptors) included
    rng = np.random.default_rng(3)
    query = (rng.integers(0, 256, (300, 32)) // 64).astype(np.uint8)
    train = (rng.integers(0, 256, (200, 32)) // 64).astype(np.uint8)
    train[:40] = query[:40]  # a copy's keypoints: their nearest are the ones set aside
    keep = np.ones(len(train), bool)
    keep[:40] = keep[100:110] = False
    pat = type("Pattern", (), {"descriptors": query})
    dist, idx = _two_nearest_kept(_hamming_knn(query, train, 8), keep, pat, train)
    kept = np.flatnonzero(keep)
    knn = cv2.BFMatcher(cv2.NORM_HAMMING).knnMatch(query, train[kept], k=2)
    assert np.array_equal(idx, [[kept[m.trainIdx] for m in row] for row in knn])
    assert np.array_equal(dist, [[m.distance for m in row] for row in knn])


def test_a_warp_reads_the_same_of_the_frame_shrunk_where_it_reads_as_shrunk_whole():
    """shrunk_for_warp shrinks only the part of the frame a warp reads: the warp is byte for
    byte the one of the frame shrunk whole, for regions inside the frame, across its edges and
    beyond it, and shrinks by whole factors."""
    rng = np.random.default_rng(3)
    frame = cv2.GaussianBlur((rng.random((720, 1280)) * 255).astype(np.uint8), (3, 3), 1.0)
    flags = cv2.INTER_CUBIC | cv2.WARP_INVERSE_MAP
    partial = 0
    for k in range(60):
        factor = (0.5, 1 / 3)[k % 2] if k % 10 == 0 else rng.uniform(0.25, 0.99)
        size = (int(rng.integers(16, 170)), int(rng.integers(16, 170)))
        out = np.float32([[0, 0], [size[0], 0], [size[0], size[1]], [0, size[1]]])
        centre = rng.uniform(-0.2, 1.2, 2) * np.array([1280, 720]) * factor
        quad = centre + (out - out.mean(axis=0)) * rng.uniform(0.3, 2.0) * (
            1 + rng.uniform(-0.3, 0.3, (4, 2)))
        to_src = cv2.getPerspectiveTransform(out, np.float32(quad)).astype(np.float64)
        whole = cv2.resize(frame, None, fx=factor, fy=factor, interpolation=cv2.INTER_AREA)
        part = shrunk_for_warp(frame, factor, to_src, size)
        partial += part.shape != whole.shape
        assert np.array_equal(
            cv2.warpPerspective(part, to_src, size, flags=flags, borderMode=cv2.BORDER_REPLICATE),
            cv2.warpPerspective(whole, to_src, size, flags=flags, borderMode=cv2.BORDER_REPLICATE))
    assert partial > 20  # many shrunk in part


def test_quad_sanity():
    square = np.array([[0, 0], [100, 0], [100, 100], [0, 100]], float)
    assert quad_is_sane(square, 1.0, 100, 1e6)
    assert not quad_is_sane(square[::-1], 1.0, 100, 1e6)  # mirrored
    assert not quad_is_sane(square * 0.05, 1.0, 100, 1e6)  # too small
    bowtie = square[[0, 2, 1, 3]]
    assert not quad_is_sane(bowtie, 1.0, 100, 1e6)
    assert not quad_is_sane(square * [1, 0.1], 1.0, 100, 1e6)  # squashed 10:1
    assert quad_is_sane(square * [1, 0.5], 0.5 * 2, 100, 1e6)  # 2:1 of a 1:1 pattern is fine
    concave = np.array([[0, 0], [100, 0], [30, 30], [0, 100]], float)
    assert not quad_is_sane(concave, 1.0, 100, 1e6)


def test_chance_correspondences_fit_no_homography():
    rng = np.random.default_rng(3)
    src = rng.uniform(0, 400, (60, 2)).astype(np.float32)
    dst = rng.uniform(0, 600, (60, 2)).astype(np.float32)
    _, inl = homography_inliers(src, dst, 5.0)
    assert inl is None or inl.sum() < 10


# -- trigger detection -------------------------------------------------------------------------

@pytest.mark.parametrize("size,ppm", [((1280, 720), None), ((640, 480), None)])
def test_trigger_found_with_accurate_corners(lib, detector, size, ppm):
    scene = scenes.place_scene(lib, "B", size=size, px_per_m=ppm, seed=5)
    found = detector.detect(gray(scene))
    assert found and found[0].id == "trigger"
    det = found[0]
    # the library trigger image is the print file, so its corners are the physical ones
    assert np.abs(det.corners - scene.corners["trigger"]).max() < 3.0
    assert det.n_inliers >= 15 and len(det.pattern_points) == det.n_inliers
    reproj = cv2.perspectiveTransform(det.pattern_points.reshape(-1, 1, 2), det.homography)
    assert np.linalg.norm(reproj.reshape(-1, 2) - det.scene_points, axis=1).max() < 4.5


def test_no_trigger_no_detection(lib, detector):
    scene = scenes.place_scene(lib, "D", trigger=False, seed=2, distractors=3)
    assert detector.detect(gray(scene)) == []


def test_same_detector_finds_the_room_marker_and_tells_them_apart(lib, detector):
    marker = cv2.imread(scenes.texture_path(lib.room_marker))
    scene = scenes.compose(lib, ["door"], trigger=False, seed=4, extra_pictures=[marker])
    found = TriggerDetector([lib.room_marker]).detect(gray(scene))
    assert [d.id for d in found] == ["room_marker"]
    assert found[0].area > 1000
    assert detector.detect(gray(scene)) == []  # the room marker is no trigger
    both = TriggerDetector([lib.triggers["trigger"], lib.room_marker])
    scene = scenes.compose(lib, ["door"], seed=4, extra_pictures=[marker])
    assert sorted(d.id for d in both.detect(gray(scene))) == ["room_marker", "trigger"]


def test_detect_restricted_to_ids(lib, detector):
    scene = scenes.place_scene(lib, "A", seed=1)
    assert detector.detect(gray(scene), ids=[]) == []
    assert [d.id for d in detector.detect(gray(scene), ids=["trigger"])] == ["trigger"]


# -- object matching ---------------------------------------------------------------------------

def test_scene_features_live_in_frame_pixels_inside_the_roi(lib):
    scene = scenes.place_scene(lib, "C", seed=3)
    roi = (200, 100, 1100, 700)
    sf = SceneFeatures(gray(scene), roi, px_per_m=280.0, max_pixels=100_000)
    assert sf.scale < 1.0 and sf.n > 50
    assert np.all(sf.points[:, 0] >= 199) and np.all(sf.points[:, 0] <= 1100)
    assert np.all(sf.points[:, 1] >= 99) and np.all(sf.points[:, 1] <= 700)


def test_present_objects_match_where_they_are_absent_ones_fail(lib, matcher):
    scene = scenes.place_scene(lib, "F", seed=7)
    sf = SceneFeatures(gray(scene), px_per_m=1280 / 4.5)
    for oid in lib.objects:
        rep = matcher.match(sf, oid)
        present = oid in lib.places["F"].objects
        assert rep.matched == present, (oid, rep.details)
        if present:
            assert rep.details["n_inliers"] >= 10
            centre = np.mean(rep.details["corners"], axis=0)
            true_centre = scene.corners[oid].mean(axis=0)
            assert np.linalg.norm(centre - true_centre) < 15
            assert 0.8 < rep.confidence < 1.0
        else:
            assert rep.details["corners"] is None
            assert rep.confidence > 0.9  # a clear failure is a confident one


def test_geometric_check_rejects_chance_matches(lib, matcher):
    # unrelated posters and clutter: the ratio test lets chance pairs through, the
    # homography does not
    scene = scenes.compose(lib, [], seed=11, distractors=5)
    sf = SceneFeatures(gray(scene), px_per_m=1280 / 4.5)
    reports = [matcher.match(sf, oid) for oid in lib.objects]
    assert not any(r.matched for r in reports)
    assert max(r.details["n_good"] for r in reports) >= 4


def test_failure_scale_from_the_trigger_limits_n_q(lib, matcher):
    scene = scenes.compose(lib, [], seed=12)
    g = gray(scene)
    near = matcher.match(SceneFeatures(g, px_per_m=1000.0), "door").details["n_query"]
    far = matcher.match(SceneFeatures(g, px_per_m=60.0), "door").details["n_query"]
    unknown = matcher.match(SceneFeatures(g), "door").details["n_query"]
    assert far < near <= unknown == len(matcher.objects["door"].sizes)


def test_every_library_picture_is_feature_rich(lib, matcher, detector):
    # the objects' photos are the simulated camera's: as many keypoints as the library quality
    # report asks of a photo (the chair's, photographed, has about 160)
    for oid, obj in matcher.objects.items():
        assert len(obj.sizes) >= MIN_KEYPOINTS, oid
    for pid, pat in detector.patterns.items():
        assert len(pat.points) >= 300, pid


def test_photos_described_side_by_side_are_described_as_one_by_one(lib, monkeypatch):
    """ObjectMatcher describes its photos on one thread per core (a large building's hundreds
    took 44 s on one); the keypoints and descriptors are those of one thread."""
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0})
    alone = ObjectMatcher(lib).objects
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2})
    side_by_side = ObjectMatcher(lib).objects
    assert list(side_by_side) == list(alone) == list(lib.objects)
    for oid, one in alone.items():
        other = side_by_side[oid]
        assert (other.size_px, other.mean) == (one.size_px, one.mean)
        assert np.array_equal(other.points, one.points), oid
        assert np.array_equal(other.descriptors, one.descriptors), oid


def test_artwork_is_deterministic():
    a = artwork.poster(120, 160, 7)
    assert np.array_equal(a, artwork.poster(120, 160, 7))
    assert not np.array_equal(a, artwork.poster(120, 160, 8))


def test_a_view_looks_like_its_own_photo_more_than_a_bare_wall_or_another_photo():
    """matching.likeness orders the vote (recognition._Frame.most_alike_first): a photo seen
    small and obliquely in a frame is like itself, a bare wall like nothing, another photo
    hardly."""
    images = os.path.join(REPO, "config", "broun_hall", "images")
    poster, door = (cv2.imread(os.path.join(images, f), cv2.IMREAD_GRAYSCALE)
                    for f in ("poster_1.png", "door.png"))
    frame = np.full((720, 1280), 170, np.uint8)
    h, w = poster.shape
    seen = np.float32([[300, 200], [420, 215], [420, 385], [300, 400]])  # 120 px, turned
    H = cv2.getPerspectiveTransform(np.float32([[0, 0], [w - 1, 0], [w - 1, h - 1],
                                                [0, h - 1]]), seen)
    cv2.warpPerspective(poster, H, (1280, 720), frame, borderMode=cv2.BORDER_TRANSPARENT)
    levels = pyramid(frame)
    assert likeness(seen_thumbnail(levels, seen), thumbnail(poster)) > 0.8
    assert likeness(seen_thumbnail(levels, seen), thumbnail(door)) < 0.5
    assert likeness(seen_thumbnail(levels, seen + [500, 0]), thumbnail(poster)) == 0.0  # wall
