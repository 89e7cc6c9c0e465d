"""Trigger detection (ORB) and library object matching (SIFT + FLANN), with the thesis's match
confidence (§3.1).

Pixel coordinates follow OpenCV: (0, 0) is the centre of the top-left pixel, so a pattern image
of w x h pixels spans [-0.5, w - 0.5] x [-0.5, h - 0.5]; its corners (TriggerDetection.corners)
are the printed marker's physical corners.

Match confidence (§3.1, r = 0.8)::

    success:  R = r + (1 - r) * S          failure:  R = r + (1 - r) * (1 - S)
    S = min(1, sum(Dr_match) / N_q)

The thesis leaves Dr_match and N_q vague; we read them as follows.

* Dr_match = 1 - d1/d2 for a pair whose nearest / second-nearest descriptor distances are d1, d2.
  The thesis "dumps a pair if its distance ratio is less than a threshold", so its ratio grows
  with distinctiveness; 1 - d1/d2 does, and is in (0.3, 1] for pairs passing Lowe's 0.7.
  For a success the sum runs over the geometric inliers only (chance pairs are not "well
  matched"); for a failure over every pair passing the ratio test, so a scene with many chance
  pairs makes a failure less certain.
* N_q = the query image's keypoints that the scene could show: those whose size, at the scale
  the object appears, is at least the smallest keypoint SIFT found in the scene. Counting every
  keypoint of a 480 px library photo against an object 60 px tall in the frame would make S
  tiny for any true match. The scale comes from the homography for a success and, for a
  failure, from the trigger's pixels per metre and the object's size in metres (objects stand
  near their trigger); without either, every keypoint counts.

The geometric check: the good pairs must fit a homography (USAC MAGSAC) with at least
`min_inliers` inliers whose projected outline is a sane quadrilateral (convex, not mirrored,
a plausible size and aspect). Without it, any textured scene yields a dozen ratio-test survivors
and "matched" would mean little; with it a detection also says where the object is.
"""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Dict, Iterable, List

import cv2
import numpy as np

from .errors import InputError
from .voting import Report

CONFIDENCE_R = 0.8  # the thesis's r
LOWE_RATIO = 0.7
# How obliquely TriggerDetector still finds a trigger, measured (docs/marking.md): at 2-3 m, in
# 90-100 % of views up to 50 deg off the marker's normal, 73-92 % at 55, 57-73 % at 60, few at
# 65. The marking planner counts a cell as seeing a marker, and the evaluation a trigger as in
# view, only within it: one limit for the plan and for what the robot can detect.
TRIGGER_MAX_OFF_AXIS_DEG = 50.0


class ImageError(InputError):
    """An image that cannot be read or used."""


MIN_IMAGE_SIDE = 16  # px: nothing a trigger could be recognised in is smaller
# px: the side of the thumbnails a predicted view and its object's photo are compared at
# (likeness: the order objects are tested in, never whether one is found)
THUMB_PX = 24


def read_gray(path):
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE) if os.path.isfile(path) else None
    if img is None or img.size == 0:
        raise ImageError(f"cannot read image: {path}")
    return to_gray(img)


def to_gray(image):
    """8-bit gray from a gray, BGR or BGRA image of 8 or 16 bits; ImageError for others."""
    image = np.asarray(image)
    if image.ndim == 3 and image.shape[2] == 1:
        image = image[:, :, 0]
    if image.ndim not in (2, 3) or (image.ndim == 3 and image.shape[2] not in (3, 4)):
        raise ImageError(f"expected a gray or BGR image, got shape {image.shape}")
    if min(image.shape[:2]) < MIN_IMAGE_SIDE:
        raise ImageError(f"image too small ({image.shape[1]}x{image.shape[0]}, under "
                         f"{MIN_IMAGE_SIDE} px a side)")
    if image.dtype == np.uint16:  # stretched, not shifted: 10- and 12-bit cameras fill 16 bits
        image = cv2.normalize(image, None, 0, 255, cv2.NORM_MINMAX, dtype=cv2.CV_8U)
    elif image.dtype != np.uint8:
        raise ImageError(f"expected an 8- or 16-bit image, got {image.dtype}")
    if image.ndim == 2:
        return image
    return cv2.cvtColor(image, cv2.COLOR_BGR2GRAY if image.shape[2] == 3 else cv2.COLOR_BGRA2GRAY)


def pattern_outline(width, height):
    """TL, TR, BR, BL corners of a w x h pixel image (pixel-centre convention)."""
    return np.array([[-0.5, -0.5], [width - 0.5, -0.5], [width - 0.5, height - 0.5],
                     [-0.5, height - 0.5]], np.float64)


def project(H, points):
    pts = np.asarray(points, np.float64).reshape(-1, 1, 2)
    return cv2.perspectiveTransform(pts, H).reshape(-1, 2)


def rectify(image, corners, aspect):
    """The planar picture whose TL, TR, BR, BL corners (4x2 px) are in `image`, warped to a
    rectangle of width/height `aspect`, keeping the pixels it had there: no upsampling past its
    longest side."""
    corners = np.asarray(corners, float).reshape(4, 2)
    sides = np.hypot(*(np.roll(corners, -1, axis=0) - corners).T)
    w_px = max(sides[0], sides[2])
    h_px = max(sides[1], sides[3])
    if aspect >= w_px / h_px:
        size = (int(round(w_px)), int(round(w_px / aspect)))
    else:
        size = (int(round(h_px * aspect)), int(round(h_px)))
    w, h = size
    hom = cv2.getPerspectiveTransform(np.float32(corners),
                                      np.float32([[0, 0], [w, 0], [w, h], [0, h]]))
    return cv2.warpPerspective(image, hom, size, flags=cv2.INTER_LINEAR,
                               borderMode=cv2.BORDER_REPLICATE)


def signed_area(quad):
    x, y = quad[:, 0], quad[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def quad_is_sane(quad, pattern_aspect, min_area, max_area, max_aspect_change=3.0):
    """A plausible view of a planar rectangle: convex, same winding, sized, not squashed.

    pattern_aspect = width / height of the pattern; the quad's mean side lengths may change it
    by at most `max_aspect_change` (strong foreshortening), and opposite sides may differ by at
    most that factor too.
    """
    if not np.all(np.isfinite(quad)):
        return False
    area = signed_area(quad)  # TL,TR,BR,BL is positive with y down, as in the pattern
    if not min_area <= area <= max_area:
        return False
    edges = np.roll(quad, -1, axis=0) - quad
    cross = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1,
                                                                                   axis=0)[:, 0]
    if np.any(cross <= 0):
        return False
    lengths = np.linalg.norm(edges, axis=1)  # top, right, bottom, left
    if lengths.min() <= 0:
        return False
    top, right, bottom, left = lengths
    for a, b in ((top, bottom), (left, right)):
        if max(a, b) / min(a, b) > max_aspect_change:
            return False
    aspect = ((top + bottom) / 2) / ((left + right) / 2)
    change = aspect / pattern_aspect
    return bool(1.0 / max_aspect_change <= change <= max_aspect_change)


def homography_inliers(src, dst, reproj_px):
    """Homography src -> dst by USAC MAGSAC; (H, inlier mask) or (None, None)."""
    if len(src) < 4:
        return None, None
    H, mask = cv2.findHomography(src, dst, cv2.USAC_MAGSAC, reproj_px, confidence=0.999,
                                 maxIters=2000)
    if H is None:
        return None, None
    return H, mask.ravel().astype(bool)


def local_scale(H, point):
    """Linear magnification of homography H at `point` (sqrt of its Jacobian's determinant)."""
    x, y = point
    w = H[2, 0] * x + H[2, 1] * y + H[2, 2]
    det = np.linalg.det(H) / w ** 3
    return float(np.sqrt(abs(det)))


@dataclass
class TriggerDetection:
    id: str
    homography: np.ndarray  # 3x3, pattern-image px -> scene px
    corners: np.ndarray  # 4x2, scene px, the pattern's TL, TR, BR, BL
    pattern_points: np.ndarray  # Nx2 inliers, pattern-image px
    scene_points: np.ndarray  # Nx2 inliers, scene px
    n_matches: int  # pairs passing the ratio test
    n_inliers: int
    # geometry.estimate_pose's PnP fits of this sighting, by marker: the copies check, the
    # views' prediction, the pose and the scan's tiebreak of one frame fit each marker once
    pnp_fits: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def centre(self):
        return self.corners.mean(axis=0)

    @property
    def area(self):
        return signed_area(self.corners)


class _OrbPattern:
    def __init__(self, pattern, orb, scales, pad):
        if pattern.image is None:
            raise ImageError(f"pattern '{pattern.id}' has no image")
        gray = read_gray(pattern.image)
        self.id, self.size = pattern.id, (gray.shape[1], gray.shape[0])
        # ORB's own pyramid spans only a few octaves: describing smaller copies too lets a
        # 480 px print be found 80 px tall in the frame. The light margin stands for the wall:
        # without it ORB drops the marker's outer corners, its strongest features.
        pts, descs = [], []
        for s in scales:
            img = gray if s == 1 else cv2.resize(gray, None, fx=s, fy=s,
                                                 interpolation=cv2.INTER_AREA)
            img = cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=200)
            kps, d = orb.detectAndCompute(img, None)
            if d is None:
                continue
            pts.append((np.float32([k.pt for k in kps]) - pad + 0.5) / s - 0.5)
            descs.append(d)
        if not descs:
            raise ImageError(f"pattern '{pattern.id}' has no ORB features: {pattern.image}")
        self.points, self.descriptors = np.vstack(pts), np.vstack(descs)


# TriggerDetector.detect(copies=True): at most this many copies of one pattern per frame, each
# setting aside the keypoints within its outline grown by this share (its border's features)
MAX_TRIGGER_COPIES = 4
COPY_MARGIN = 0.25
# ... and each pattern keypoint's this many nearest scene keypoints found once, the two
# nearest of those not set aside read from them for the next copy (_two_nearest_kept)
COPY_NEIGHBOURS = 8


class TriggerDetector:
    """Finds planar markers (the triggers, the room marker) in a frame with ORB.

    Patterns are described once here; `detect` describes the frame once and tries each pattern:
    Hamming brute-force kNN, ratio test, one pair per scene keypoint, a USAC homography and the
    quad sanity checks.
    """

    def __init__(self, patterns: Iterable, n_features=2000, ratio=0.8, min_inliers=15,
                 reproj_px=4.0, pattern_scales=(1.0, 0.5, 0.25, 0.125), min_area_px=300.0,
                 patch_px=19):
        self.ratio, self.min_inliers, self.reproj_px = ratio, min_inliers, reproj_px
        self.min_area_px, self.n_features = min_area_px, n_features
        # A small patch keeps far, small markers describable; both sides must use the same.
        self._orb = dict(scaleFactor=1.2, nlevels=8, edgeThreshold=patch_px, patchSize=patch_px)
        self._scene_orbs = {}
        pattern_orb = cv2.ORB_create(nfeatures=800, firstLevel=2, **self._orb)
        self.patterns = {p.id: _OrbPattern(p, pattern_orb, pattern_scales, patch_px + 1)
                         for p in patterns}
        if not self.patterns:
            raise InputError("no patterns to detect")

    def detect(self, gray, ids=None, copies=False) -> List[TriggerDetection]:
        """Every pattern found in `gray` (ids: restrict to these), most inliers first.

        copies: every copy of a pattern, not only its best (places sharing a trigger can show
        two in one frame): after each copy found, the frame's keypoints in and around it are set
        aside and the pattern is looked for again among the rest (the ratio test cannot tell
        two copies' keypoints apart while both are there), up to MAX_TRIGGER_COPIES."""
        gray = to_gray(gray)
        kps, desc = self._scene_orb(gray.shape).detectAndCompute(gray, None)
        if desc is None or len(kps) < self.min_inliers:
            return []
        scene_pts = cv2.KeyPoint_convert(kps)  # float32, as k.pt: ~1 ms less per frame
        max_area = float(gray.shape[0] * gray.shape[1])
        found = []
        for pid in (ids if ids is not None else self.patterns):
            pat = self.patterns[pid]
            nearest = _hamming_knn(pat.descriptors, desc, COPY_NEIGHBOURS if copies else 2)
            keep = np.ones(len(scene_pts), bool)
            for _ in range(MAX_TRIGGER_COPIES if copies else 1):
                if keep.sum() < self.min_inliers:
                    break
                det = self._detect_one(pat, _two_nearest_kept(nearest, keep, pat, desc),
                                       scene_pts, max_area)
                if det is None:
                    break
                found.append(det)
                keep &= ~_near_quad(scene_pts, det.corners, COPY_MARGIN)
        return sorted(found, key=lambda d: -d.n_inliers)

    def _scene_orb(self, shape):
        """ORB for a frame size. At 640x480 two upscaled pyramid levels (firstLevel=2) find a
        trigger 80 px tall; a larger frame shows the same trigger bigger and needs fewer, which
        saves most of the scan's cost at 1280x720 (no upscaled level there)."""
        octaves = np.log(np.sqrt(shape[0] * shape[1] / (640 * 480))) / np.log(1.2)
        first = int(np.clip(np.round(2 - octaves), 0, 2))
        if first not in self._scene_orbs:
            self._scene_orbs[first] = cv2.ORB_create(nfeatures=self.n_features,
                                                     firstLevel=first, **self._orb)
        return self._scene_orbs[first]

    def _detect_one(self, pat, nearest, scene_pts, max_area):
        """The pattern's best copy among the scene keypoints, from each pattern keypoint's two
        nearest (_two_nearest_kept), or None."""
        qi, ti, _ = nearest_pairs(np.arange(len(nearest[0])), nearest[1][:, 0], *nearest[0].T,
                                  self.ratio)
        if len(qi) < self.min_inliers:
            return None
        src, dst = pat.points[qi], scene_pts[ti]
        H, inl = homography_inliers(src, dst, self.reproj_px)
        if H is None or inl.sum() < self.min_inliers:
            return None
        corners = project(H, pattern_outline(*pat.size))
        if not quad_is_sane(corners, pat.size[0] / pat.size[1], self.min_area_px, max_area):
            return None
        return TriggerDetection(pat.id, H, corners, src[inl].astype(np.float64),
                                dst[inl].astype(np.float64), len(qi), int(inl.sum()))


def _hamming_knn(query, train, k):
    """(distances, train indices), each len(query) × k: every query descriptor's k nearest
    train descriptors by Hamming distance, nearest first, ties in train order (what
    BFMatcher.knnMatch returns, as arrays: no DMatch objects to read one by one)."""
    return cv2.batchDistance(query, train, cv2.CV_32S, normType=cv2.NORM_HAMMING,
                             K=min(k, len(train)))


def _two_nearest_kept(nearest, keep, pat, desc):
    """(distances, train indices) of each pattern keypoint's two nearest scene keypoints among
    those `keep`s: the first two kept of its nearest found (_hamming_knn); searched again
    among the kept for the few whose nearest were nearly all set aside. The same as a search
    among the kept alone, whose ties also fall in train order."""
    dist, idx = nearest
    kept = keep[idx]
    if kept.all():
        return dist[:, :2], idx[:, :2]
    col = np.argsort(~kept, axis=1, kind="stable")[:, :2]  # the first two kept columns
    rows = np.arange(len(idx))[:, None]
    dist, idx = dist[rows, col].copy(), idx[rows, col].copy()
    short = np.flatnonzero(kept.sum(axis=1) < 2)
    if len(short):
        kept_idx = np.flatnonzero(keep)
        d, i = _hamming_knn(pat.descriptors[short], desc[kept_idx], 2)
        dist[short], idx[short] = d, kept_idx[i]
    return dist, idx


def _near_quad(points, corners, margin):
    """Which of `points` (Nx2) lie in the quad `corners` grown about its centre by `margin`."""
    centre = corners.mean(axis=0)
    grown = centre + (corners - centre) * (1.0 + margin)
    edges = np.roll(grown, -1, axis=0) - grown
    rel = np.asarray(points, float)[:, None, :] - grown[None]
    cross = edges[None, :, 0] * rel[:, :, 1] - edges[None, :, 1] * rel[:, :, 0]
    return (cross >= 0).all(axis=1) | (cross <= 0).all(axis=1)  # a sane quad is convex


def ratio_pairs(knn, ratio):
    """Lowe's ratio test, then one pair per train (scene) keypoint, the most distinctive kept.

    Returns (query indices, train indices, d1/d2 ratios) as arrays.
    """
    pairs = [(m[0].queryIdx, m[0].trainIdx, m[0].distance, m[1].distance)
             for m in knn if len(m) >= 2]
    if not pairs:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    query, train, d1, d2 = (np.array(c) for c in zip(*pairs))
    return nearest_pairs(query, train, d1, d2, ratio)


def nearest_pairs(query, train, d1, d2, ratio):
    """ratio_pairs on arrays: each query's nearest train index and the distances to its two
    nearest, in query order. Of the pairs that pass, one per train keypoint, the lowest ratio
    (the first query on a tie), in the order the train keypoints are first met."""
    d1, d2 = np.asarray(d1, float), np.asarray(d2, float)
    ok = (d2 > 0) & (d1 < ratio * d2)
    query, train = np.asarray(query, int)[ok], np.asarray(train, int)[ok]
    r = d1[ok] / d2[ok]
    if not len(query):
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    _, first_met = np.unique(train, return_index=True)
    best = np.lexsort((query, r, train))  # by train keypoint, then ratio, then query
    ranked = train[best]
    best = best[np.r_[True, ranked[1:] != ranked[:-1]]]  # each train keypoint's best pair
    best = best[np.argsort(first_met, kind="stable")]
    return query[best], train[best], r[best]


def roi_around(detection, size_m, frame_shape, half_size_m):
    """The frame region where a trigger's place objects stand: +-half_size_m = (across, up and
    down) metres around the trigger centre, converted to pixels with the trigger's own pixels
    per metre (size_m = the trigger's (width, height) in metres). Objects away from the
    trigger's depth scale differently; the half sizes should carry that margin.
    Returns (x0, y0, x1, y1, px_per_m).
    """
    px_per_m = np.sqrt(max(detection.area, 1.0) / (size_m[0] * size_m[1]))
    cx, cy = detection.centre
    hx, hy = half_size_m[0] * px_per_m, half_size_m[1] * px_per_m
    h, w = frame_shape[:2]
    x0, y0 = int(max(0, np.floor(cx - hx))), int(max(0, np.floor(cy - hy)))
    x1, y1 = int(min(w, np.ceil(cx + hx))), int(min(h, np.ceil(cy + hy)))
    return x0, y0, x1, y1, float(px_per_m)


MAX_UPSAMPLE = 2.0
# inliers a match needs in a ViewRegion (ObjectMatcher's min_inliers elsewhere): its outline must
# also land where predicted and be the predicted size, which chance pairs do not; a plain photo
# (the moon, ~70 SIFT keypoints) seldom keeps 8 at a few dozen pixels. Over seeds 1-2 of Atrium
# Hall and seed 1 of Broun Hall, ~3700 views of an object where it was not: one matched with 4
# inliers, none with 5 or more; 6 keeps a margin.
GUIDED_MIN_INLIERS = 6
# FLANN's randomised KD-trees draw on OpenCV's RNG, which is one per thread: trained in a thread
# of their own and seeded there, a frame's index is the same whatever ran before (else a
# borderline object flips between runs), and nobody else's random stream is reset.
_INDEX_THREAD = ThreadPoolExecutor(max_workers=1, thread_name_prefix="flann-index")


def side_by_side(work, items):
    """[work(item) for item in items], one thread per core this process may run on: OpenCV
    lets go of the GIL while it works, so describing or measuring a large building's hundreds
    of photos takes a fraction of the time. For work that draws on no shared random stream
    (SIFT, brute-force matching and USAC, seeded per call, draw on none): the results are the
    same on any number of threads."""
    items = list(items)
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        cores = os.cpu_count() or 1
    if len(items) < 2 or cores < 2:
        return [work(item) for item in items]
    with ThreadPoolExecutor(min(len(items), cores)) as pool:
        return list(pool.map(work, items))


# ViewRegion's sharing: a region served by another lies in it but for this much of its margin
# (the margin beyond the landing tolerance, recognition.VIEW_MARGIN_M), on a plane the other's
# maps to within this many px of a similarity of the same scale (to this share: the same
# depth), at a scale within these factors of its own; a region described anew grows over
# others to at most this many times its area.
VIEW_SHARE_SLACK_M = 0.05
SHARE_FIT_PX = 2.0
SHARE_DEPTH = 0.02
SHARE_SCALES = (1 / 1.15, 1.5)
SHARE_GROWTH = 1.6


def _within(points, size, each=False):
    """Whether points (Nx2 px) lie in an image of `size` (w, h), all of them or each."""
    w, h = size
    inside = ((points[:, 0] >= -0.5) & (points[:, 0] <= w - 0.5) & (points[:, 1] >= -0.5)
              & (points[:, 1] <= h - 0.5))
    return inside if each else bool(inside.all())


def _region_scale(view, size_m, photo_px_per_m, margin_m, max_pixels):
    """ViewRegion's pixels per metre (class docstring)."""
    w_m, h_m = size_m[0] + 2 * margin_m, size_m[1] + 2 * margin_m
    return min(photo_px_per_m, MAX_UPSAMPLE * view.px_per_m, np.sqrt(max_pixels / (w_m * h_m)))


def _train_seeded(matcher):
    cv2.setRNGSeed(0)
    matcher.train()


def _keypoints(crop, sift, scale, offset):
    """SIFT on `crop` (the frame resized by `scale` from `offset`): frame-pixel points, the
    smallest keypoint's size in frame pixels, the descriptors."""
    kps, desc = sift.detectAndCompute(crop, None)
    if not kps:
        return np.zeros((0, 2), np.float32), 0.0, None
    pts = cv2.KeyPoint_convert(kps)  # float32, as k.pt, without a Python loop per keypoint
    return ((pts + 0.5) / scale - 0.5 + np.float32(offset),
            float(min(k.size for k in kps)) / scale, desc)


# shrunk_for_warp: the warp reads its source within this many pixels of its outline there
# (cubic: 1 before, 2 after, and the fixed-point rounding of where it samples)
WARP_READ_MARGIN_PX = 4


def shrunk_for_warp(gray, factor, to_src, size):
    """cv2.resize(gray, fx=factor, fy=factor, INTER_AREA) as far as a warp by `to_src` (output
    px -> shrunk px, as WARP_INVERSE_MAP) to `size` (w, h) reads it, the same bytes: the frame's
    top-left part that holds what it reads, shrunk (OpenCV's area weights of a shrunk pixel
    depend on the frame's size only where the frame ends). Shrinking a whole 1280x720 frame
    cost 2-4 ms, for each of up to 20 regions a frame."""
    h, w = gray.shape
    scale = 1.0 / factor
    outline = np.array([[0, 0, 1], [size[0] - 1, 0, 1], [size[0] - 1, size[1] - 1, 1],
                        [0, size[1] - 1, 1]], float) @ to_src.T
    if (abs(scale - round(scale)) < np.finfo(float).eps or not np.all(np.isfinite(outline))
            or np.any(outline[:, 2] <= 0)):  # OpenCV's integer shrink; a warp over the horizon
        return cv2.resize(gray, None, fx=factor, fy=factor, interpolation=cv2.INTER_AREA)
    # the shrunk pixels it reads lie before `reach` (beyond the frame's top or left: its first)
    reach = (np.maximum(np.ceil((outline[:, :2] / outline[:, 2:]).max(axis=0)), 0)
             + WARP_READ_MARGIN_PX + 1)
    # ... and the frame pixels they cover, and one more, before cols, rows
    cols, rows = (int(min(n, np.floor(r * scale) + 2)) for n, r in zip((w, h), reach))
    return cv2.resize(gray[:rows, :cols], None, fx=factor, fy=factor,
                      interpolation=cv2.INTER_AREA)


class SceneFeatures:
    """SIFT keypoints of one frame's region of interest, with a FLANN KD-tree index built once;
    every object of the vote is matched against it.

    A region larger than `max_pixels` is downscaled first: objects that fill that many pixels
    keep plenty of features, and SIFT's cost grows with the area (it doubles the image). A
    smaller one is upsampled toward `upsample_pixels` (at most MAX_UPSAMPLE times): far away,
    A's fire alarm is 24 px wide. In the goal campaign (bench/campaign.py) this took recognition
    from 93.5 % to 97.0 %.
    """

    def __init__(self, gray, roi=None, px_per_m=None, max_pixels=300_000, sift=None,
                 flann_trees=4, flann_checks=32, upsample_pixels=500_000):
        gray = to_gray(gray)
        x0, y0, x1, y1 = roi if roi is not None else (0, 0, gray.shape[1], gray.shape[0])
        crop = gray[y0:y1, x0:x1]
        self.roi, self.px_per_m = (x0, y0, x1, y1), px_per_m
        n = max(1, crop.size)
        # a small region (a trigger far away) is upsampled instead: its objects are a few dozen
        # pixels wide, and SIFT finds too few keypoints on them at their own size
        self.scale = (np.sqrt(max_pixels / n) if n > max_pixels
                      else min(MAX_UPSAMPLE, max(1.0, np.sqrt(upsample_pixels / n))))
        if self.scale < 1.0:
            crop = cv2.resize(crop, None, fx=self.scale, fy=self.scale,
                              interpolation=cv2.INTER_AREA)
        elif self.scale > 1.0:
            crop = cv2.resize(crop, None, fx=self.scale, fy=self.scale,
                              interpolation=cv2.INTER_CUBIC)
        self.points, self.min_size, desc = _keypoints(crop, sift or cv2.SIFT_create(), self.scale,
                                                      (x0, y0))
        self.n = len(self.points)
        self.matcher = None
        if self.n >= 2:
            self.matcher = cv2.FlannBasedMatcher(dict(algorithm=1, trees=flann_trees),
                                                 dict(checks=flann_checks))
            self.matcher.add([desc])
            _INDEX_THREAD.submit(_train_seeded, self.matcher).result()

    def knn(self, descriptors):
        if self.matcher is None:
            return []
        return self.matcher.knnMatch(descriptors, k=2)


class ViewRegion:
    """SIFT keypoints of one object's predicted view (prediction.PredictedView), rectified: the
    frame warped onto the object's wall plane around where the object should hang, `margin_m`
    metres beyond its edges, at a scale where its photo's features survive: the photo's own, but
    at most MAX_UPSAMPLE times the frame's (beyond it there is nothing to find) and `max_pixels`
    in all. Points are in
    the rectified image, whose pixels are `px_per_m` per metre on the wall, the object's centre
    at `centre`; `to_frame` maps them back to the frame. Matched exactly (brute force): a few
    hundred keypoints need no index.

    described: a dict kept over one frame's regions (key: the warp, value: its keypoints), so
    that a region warped exactly as one before it (objects of the same size in the same slot
    of places laid out alike) is not described again: the same pixels give the same keypoints.

    hosts: a list kept over one frame's regions, for regions that overlap rather than coincide
    (places laid out alike but surveyed apart, objects of a size in one slot): a region that
    lies, but for its outer VIEW_SHARE_SLACK_M, inside one already described on its wall plane
    at nearly its scale (SHARE_SCALES) takes that one's keypoints, mapped into its own pixels,
    instead of being described again. companions: (view, size_m, photo_px_per_m, margin_m) of
    other regions this frame may ask for; a region described anew grows over those that overlap
    it on its plane at its scale, to at most SHARE_GROWTH times its area, so that they find it.
    """

    def __init__(self, gray, view, size_m, photo_px_per_m, margin_m, max_pixels=25_000,
                 sift=None, described=None, hosts=None, companions=(), photo_mean=None):
        w_m, h_m = size_m[0] + 2 * margin_m, size_m[1] + 2 * margin_m
        ppm = _region_scale(view, size_m, photo_px_per_m, margin_m, max_pixels)
        self.px_per_m = float(ppm)
        # left, top, right, bottom on the wall (metres, object centre at 0)
        self._place(view.wall_to_px, (-w_m / 2, -h_m / 2, w_m / 2, h_m / 2))
        self._bf = cv2.BFMatcher(cv2.NORM_L2)
        # rectified px per photo px, for the object this region was made for
        self.photo_scale = {view.object: ppm / photo_px_per_m}
        self.min_inliers = GUIDED_MIN_INLIERS
        # exposed as its photo (exposed_as): only regions exposed alike share keypoints
        self.exposure = photo_mean and round(photo_mean)
        if hosts is not None and any(self._share(host) for host in hosts):
            return
        if hosts is not None:
            self._grow(companions, max_pixels)
        shrink, to_src = 2 * ppm / view.px_per_m, self.to_frame
        if shrink < 1:  # a warp samples without smoothing: shrink the frame first (no aliasing)
            to_src = np.diag([shrink, shrink, 1.0]) @ self.to_frame
        else:
            shrink = None
        described = {} if described is None else described
        key = (self.size, shrink, to_src.tobytes(), self.exposure)
        if key not in described:
            src = gray if shrink is None else shrunk_for_warp(gray, shrink, to_src, self.size)
            rect = cv2.warpPerspective(src, to_src, self.size, flags=cv2.INTER_CUBIC
                                       | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REPLICATE)
            if photo_mean is not None:
                half = np.array(size_m) / 2 * ppm
                x0, y0 = np.maximum(np.round(self.centre - half).astype(int), 0)
                x1, y1 = np.round(self.centre + half).astype(int) + 1
                rect = exposed_as(rect, (x0, y0, x1, y1), photo_mean)
            described[key] = _keypoints(rect, sift or cv2.SIFT_create(), 1.0, (0, 0))
        self.points, self.min_size, self._desc = described[key]
        self.n = len(self.points)
        if hosts is not None:
            hosts.append(self)

    def _place(self, wall_to_px, extent):
        """Rectified px -> metres on the wall (object centre at 0) -> frame px, for the wall
        `extent` (left, top, right, bottom) at px_per_m."""
        ppm, (left, top, right, bottom) = self.px_per_m, extent
        self.extent, self._wall_to_px = extent, wall_to_px
        self.size = (max(16, int(round((right - left) * ppm))),
                     max(16, int(round((bottom - top) * ppm))))
        to_wall = np.array([[1 / ppm, 0, 0.5 / ppm + left], [0, 1 / ppm, 0.5 / ppm + top],
                            [0, 0, 1]])
        self.to_frame = wall_to_px @ to_wall
        # frame px -> ours, inverted once: every companion and host is mapped through it
        self._from_frame = cv2.invert(self.to_frame)[1]
        self.centre = np.array([-left * ppm - 0.5, -top * ppm - 0.5])
        self.roi = (0, 0, self.size[0], self.size[1])
        outline = project(self.to_frame, pattern_outline(*self.size))
        self.frame_box = (*outline.min(axis=0), *outline.max(axis=0))  # x0, y0, x1, y1 in px

    def _on_plane(self, wall_to_px, extent, slack_m):
        """`extent` (metres on the wall of `wall_to_px`, less slack_m each side) in this
        region's pixels, or None when that wall is not this region's plane: its metres must map
        here as ours do, to SHARE_FIT_PX (no tilt, turn or other depth)."""
        left, top, right, bottom = extent
        box = np.array([[left + slack_m, top + slack_m], [right - slack_m, top + slack_m],
                        [right - slack_m, bottom - slack_m], [left + slack_m, bottom - slack_m]])
        if box[1, 0] <= box[0, 0] or box[2, 1] <= box[1, 1]:
            return None
        to_here = self._from_frame @ wall_to_px  # their metres -> our px
        px = project(to_here, box)
        centre_m, centre_px = box.mean(axis=0), px.mean(axis=0)
        scale = (np.linalg.norm(px - centre_px, axis=1).sum()
                 / np.linalg.norm(box - centre_m, axis=1).sum())
        misfit = np.abs(px - centre_px - scale * (box - centre_m)).max()
        if misfit > SHARE_FIT_PX or abs(scale / self.px_per_m - 1) > SHARE_DEPTH:
            return None
        return px

    def _share(self, host):
        """Take `host`'s keypoints if this region lies in it (class docstring)."""
        (x0, y0, x1, y1), (u0, v0, u1, v1) = host.frame_box, self.frame_box
        if (host.exposure != self.exposure
                or not SHARE_SCALES[0] <= host.px_per_m / self.px_per_m <= SHARE_SCALES[1]
                or u0 > x1 or u1 < x0 or v0 > y1 or v1 < y0):  # a glance at the frame first
            return False
        inside = host._on_plane(self._wall_to_px, self.extent, VIEW_SHARE_SLACK_M)
        if inside is None or not _within(inside, host.size):
            return False
        self.points, self._desc = np.zeros((0, 2), np.float32), None
        if host.n:
            to_here = self._from_frame @ host.to_frame  # host px -> our px
            pts = project(to_here, host.points).astype(np.float32)
            keep = _within(pts, self.size, each=True)
            self.points, self._desc = pts[keep], host._desc[keep]
        self.min_size = host.min_size * self.px_per_m / host.px_per_m
        self.n = len(self.points)
        return True

    def _grow(self, companions, max_pixels):
        """Widen the extent over the companions on this plane at this scale that overlap it,
        while it stays within SHARE_GROWTH times its area (class docstring)."""
        left, top, right, bottom = self.extent
        area = (right - left) * (bottom - top)
        boxes = {}  # companions laid out alike (one view's warp): their box is found once
        for view, size_m, photo_px_per_m, margin_m in companions:
            key = (id(view.wall_to_px), size_m, photo_px_per_m, margin_m)
            if key not in boxes:
                boxes[key] = self._box_of(view, size_m, photo_px_per_m, margin_m, max_pixels)
            m = boxes[key]
            if m is None:
                continue
            grown = (min(left, m[:, 0].min()), min(top, m[:, 1].min()),
                     max(right, m[:, 0].max()), max(bottom, m[:, 1].max()))
            overlap = (max(0.0, min(right, m[:, 0].max()) - max(left, m[:, 0].min()))
                       * max(0.0, min(bottom, m[:, 1].max()) - max(top, m[:, 1].min())))
            if overlap <= 0 or (grown[2] - grown[0]) * (grown[3] - grown[1]) > SHARE_GROWTH * area:
                continue
            left, top, right, bottom = grown
        if (left, top, right, bottom) != self.extent:
            self._place(self._wall_to_px, (left, top, right, bottom))

    def _box_of(self, view, size_m, photo_px_per_m, margin_m, max_pixels):
        """A companion's region in our wall metres (corners), or None when it is not near,
        not on our plane or not at our scale (_grow)."""
        ppm = self.px_per_m
        x0, y0, x1, y1 = self.frame_box
        reach = margin_m * view.px_per_m  # first a glance at the frame: near enough?
        u0, v0, u1, v1 = view.frame_box
        if (view.wall_to_px is self._wall_to_px or u0 - reach > x1 or u1 + reach < x0
                or v0 - reach > y1 or v1 + reach < y0):
            return None
        theirs = _region_scale(view, size_m, photo_px_per_m, margin_m, max_pixels)
        if not SHARE_SCALES[0] <= ppm / theirs <= SHARE_SCALES[1]:
            return None
        w_m, h_m = size_m[0] + 2 * margin_m, size_m[1] + 2 * margin_m
        px = self._on_plane(view.wall_to_px, (-w_m / 2, -h_m / 2, w_m / 2, h_m / 2), 0.0)
        if px is None:
            return None
        return (px + 0.5) / ppm + [self.extent[0], self.extent[1]]

    def knn(self, descriptors):
        if self.n < 2:
            return []
        return self._bf.knnMatch(descriptors, self._desc, k=2)

    def landing(self, corners, size_m, tolerance_m):
        """Why an outline (rectified px) is not the object where predicted, or None
        (landing_error)."""
        quad = (np.asarray(corners, float) - self.centre) / self.px_per_m
        return landing_error(quad, size_m, tolerance_m)


# the gain exposed_as may give a region: past it the region is too dark or too bright to mend
EXPOSURE_GAINS = (0.5, 3.0)


def exposed_as(rect, box, mean, gains=EXPOSURE_GAINS):
    """`rect` under the gain that gives its part `box` (x0, y0, x1, y1) the grey-level mean
    `mean` (the photo's): SIFT drops keypoints of low absolute contrast, so a picture under a
    dimmer light than its photo's loses the keypoints its photo has (docs/thesis_deviations.md,
    "Exposure of the predicted view")."""
    x0, y0, x1, y1 = box
    seen = float(rect[y0:y1, x0:x1].mean()) if x1 > x0 and y1 > y0 else 0.0
    gain = float(np.clip(mean / max(seen, 1.0), *gains))
    return cv2.convertScaleAbs(rect, alpha=gain)


MAX_SIZE_CHANGE = 1.6  # on the wall, between a match's outline and the object's size


def landing_error(quad_m, size_m, tolerance_m):
    """Why an outline (metres on the predicted object's wall plane, its centre at 0) is not the
    object where predicted, or None: its centre more than tolerance_m from the predicted one, or
    its size on the wall off by more than MAX_SIZE_CHANGE (a look-alike on another wall, nearer
    or farther)."""
    quad = np.asarray(quad_m, float)
    off = float(np.linalg.norm(quad.mean(axis=0)))
    if off > tolerance_m:
        return f"landed {off:.2f} m from its predicted place (tolerance {tolerance_m:.2f} m)"
    change = np.sqrt(abs(signed_area(quad)) / (size_m[0] * size_m[1]))
    if not 1 / MAX_SIZE_CHANGE <= change <= MAX_SIZE_CHANGE:
        return f"{change:.2f} times its size on the wall"
    return None


class _SiftObject:
    def __init__(self, pattern, sift):
        if pattern.image is None:
            raise ImageError(f"object '{pattern.id}' has no image")
        gray = read_gray(pattern.image)
        kps, desc = sift.detectAndCompute(gray, None)
        if desc is None or len(kps) < 4:
            raise ImageError(f"object '{pattern.id}' has too few SIFT features: {pattern.image}")
        self.id, self.size_px = pattern.id, (gray.shape[1], gray.shape[0])
        self.mean = float(gray.mean())  # grey level (ViewRegion's exposure)
        self.thumb = thumbnail(gray)
        self.size_m = (pattern.width, pattern.height)
        self.points = np.float32([k.pt for k in kps])
        self.sizes = np.float32([k.size for k in kps])
        self.descriptors = desc


def thumbnail(gray):
    """`gray` shrunk to THUMB_PX x THUMB_PX, at zero mean and unit σ (zeros where it is flat)."""
    t = cv2.resize(gray, (THUMB_PX, THUMB_PX), interpolation=cv2.INTER_AREA).astype(np.float32)
    t -= t.mean()
    sd = float(t.std())
    return t / sd if sd > 1.0 else np.zeros_like(t)  # under a grey level: a bare wall


def pyramid(gray):
    """`gray` and its halvings (cv2.pyrDown) down to about a thumbnail's size."""
    levels = [gray]
    while min(levels[-1].shape[:2]) >= 4 * THUMB_PX:
        levels.append(cv2.pyrDown(levels[-1]))
    return levels


def seen_thumbnail(levels, corners):
    """The frame's quadrilateral `corners` (TL, TR, BR, BL px), rectified to a thumbnail
    (thumbnail()), read from the level of `levels` (pyramid) where it is at least a thumbnail
    wide."""
    quad = np.asarray(corners, dtype=np.float32)
    side = math.sqrt(max(abs(cv2.contourArea(quad)), 1.0))
    level = int(min(len(levels) - 1, max(0, math.floor(math.log2(side / THUMB_PX)))))
    edge = THUMB_PX - 1
    H = cv2.getPerspectiveTransform(quad / (2 ** level), np.float32(
        [[0, 0], [edge, 0], [edge, edge], [0, edge]]))
    patch = cv2.warpPerspective(levels[level], H, (THUMB_PX, THUMB_PX), flags=cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_REPLICATE)
    return thumbnail(patch)


def likeness(seen, thumb):
    """How much the quadrilaterals of the frame whose seen_thumbnails are `seen` (one, or a
    stack of them) look like the photo whose thumbnail is `thumb`: their normalised
    correlations, -1 to 1."""
    return np.mean(np.asarray(seen) * thumb, axis=(-2, -1))


def match_confidence(matched, dr_sum, n_query, r=CONFIDENCE_R):
    """The thesis's R for a success or a failure (§3.1); see the module docstring."""
    s = min(1.0, dr_sum / n_query) if n_query > 0 else 0.0
    return r + (1 - r) * (s if matched else 1 - s)


class ObjectMatcher:
    """Matches library objects against SceneFeatures with SIFT + FLANN + a homography check.

    Every object image is described once, here.
    """

    def __init__(self, library, ratio=LOWE_RATIO, min_inliers=8, reproj_px=5.0, r=CONFIDENCE_R,
                 max_features=1000, min_area_px=150.0):
        self.ratio, self.min_inliers, self.reproj_px, self.r = ratio, min_inliers, reproj_px, r
        self.min_area_px = min_area_px
        # a SIFT each (side_by_side): OpenCV does not promise that one can be shared
        self.objects: Dict[str, _SiftObject] = dict(zip(library.objects, side_by_side(
            lambda p: _SiftObject(p, cv2.SIFT_create(nfeatures=max_features)),
            library.objects.values())))

    def match(self, scene, object_id, refuse=None) -> Report:
        """Report on `object_id` in `scene` (SceneFeatures or ViewRegion). refuse(corners,
        inliers): why a sane outline with that many inliers still is not the object (a string),
        or None; a refused match is a failure, with the reason in details["refused"]."""
        obj = self.objects[object_id]
        # where the scale is known, the photo's keypoints too fine to appear are not looked for
        # (the same that N_q leaves out): fewer queries, and no chance pairs of them
        known = getattr(scene, "photo_scale", {}).get(object_id)
        query = (np.arange(len(obj.sizes)) if known is None
                 else np.flatnonzero(obj.sizes * known >= scene.min_size))
        qi, ti, ratios = ratio_pairs(scene.knn(obj.descriptors[query]), self.ratio)
        qi = query[qi]
        details = {"n_good": int(len(qi)), "n_inliers": 0, "corners": None}
        H, inl = homography_inliers(obj.points[qi], scene.points[ti], self.reproj_px)
        matched = False
        if H is not None and inl.sum() >= getattr(scene, "min_inliers", self.min_inliers):
            corners = project(H, pattern_outline(*obj.size_px))
            x0, y0, x1, y1 = scene.roi
            matched = quad_is_sane(corners, obj.size_px[0] / obj.size_px[1], self.min_area_px,
                                   4.0 * (x1 - x0) * (y1 - y0))
            why = refuse(corners, int(inl.sum())) if matched and refuse is not None else None
            if why is not None:
                matched = False
                details["refused"] = why
            if matched:
                details.update(n_inliers=int(inl.sum()), corners=corners.tolist())
        if matched:
            scale = local_scale(H, (obj.size_px[0] / 2, obj.size_px[1] / 2))
            dr_sum = float(np.sum(1.0 - ratios[inl]))
        else:
            scale = (scene.px_per_m * obj.size_m[0] / obj.size_px[0]
                     if scene.px_per_m else None)
            dr_sum = float(np.sum(1.0 - ratios))
        n_query = (len(obj.sizes) if scale is None
                   else int(np.count_nonzero(obj.sizes * scale >= scene.min_size)))
        n_query = max(n_query, details["n_inliers"], 1)
        details.update(n_query=n_query, scale=scale)
        conf = match_confidence(matched, dr_sum, n_query, self.r)
        return Report(object_id, matched, float(min(1.0, max(0.0, conf))), details)
