"""How findable each library object is: its match rate and typical inliers by apparent size and
viewing angle, measured once per library by matching renderings of its photo.

For every object, size (the square root of its outline's area in the frame, px) and angle (a
turn about its vertical axis): TRIALS synthetic views of its print on a mottled wall, with the
blur, noise and a prediction error of a real frame, matched as recognition matches a predicted
view (matching.ViewRegion). The wall shows the print, not the library's photo of it, and only
the photo is known: each view shows the photo passed once more through what sets a photo apart
from its print (exposure and gamma, blur and noise: artwork.photograph; then JPEG), so the
rendering is as far from the photo as the print is. Checked against the views of the old Atrium
Hall's objects in 80 rendered frames: rendering the photo itself, the moon was given a match
rate of 0.33 where it was found in 0.18 of its views (retina 0.17, found in none); with the
print's pass 0.25 (found 0.12; retina 0.20, none). Plain photos are still overrated about 2 x:
the rest of the gap is the frame's own (exposure, the camera below the print). A miss where the object is rarely found says little (recognition.py
weighs it so); a match with far fewer inliers than the object gets at that size is a part of it
(a look-alike's shared title), not the object.

Cached next to the library (LIBRARY.detectability.json), each object keyed on the SHA-256 of its
photo and the measurement's parameters: a missing or stale entry is measured again, and says so.
About 1.5 s of CPU an object, so the objects missing are measured side by side
(matching.side_by_side): a building made from a large map has hundreds (AWS RoboMaker's
warehouse 64, a 99 x 77 m production plant's map 512). Each object draws from its own seeded
stream, so the figures are the same however many threads measure them.
"""
import glob
import hashlib
import json
import math
import os
import sys
from dataclasses import dataclass

import cv2
import numpy as np

from .artwork import photograph
from .matching import ViewRegion, read_gray, side_by_side

SIZES_PX = (16, 24, 32, 48, 64, 96, 128, 192, 256)
ANGLES_DEG = (0, 30, 50, 65, 75)
TRIALS = 3
FOCAL_PX = 1000.0
PREDICTION_ERROR_PX = 1.5  # the predicted outline's error at 2-10 m (test_prediction.py)
PRINT_JPEG_QUALITY = 88  # a camera's JPEG: the photo's second pass (module docstring)
TRIGGER_MAX_M = 40.0  # trigger_reach looks no further
CACHE_SUFFIX = ".detectability.json"
VERSION = 6  # bump when the measurement changes: every cache entry goes stale


@dataclass
class _FakeView:
    """What ViewRegion needs of a prediction.PredictedView."""

    object: str
    wall_to_px: np.ndarray
    px_per_m: float


def _key(pattern):
    h = hashlib.sha256()
    with open(pattern.image, "rb") as f:
        h.update(f.read())
    h.update(json.dumps([VERSION, pattern.width, pattern.height, SIZES_PX, ANGLES_DEG, TRIALS,
                         FOCAL_PX, PREDICTION_ERROR_PX, PRINT_JPEG_QUALITY]).encode())
    return h.hexdigest()


def _wall(rng, w, h):
    base = rng.normal(0, 1, (h // 8 + 2, w // 8 + 2)).astype(np.float32)
    base = cv2.resize(base, (w, h), interpolation=cv2.INTER_CUBIC)
    return np.clip(190 + 8 * base, 0, 255).astype(np.uint8)


def as_printed(photo, rng):
    """What the wall shows, from the library's gray photo of it (module docstring)."""
    shown = photograph(photo, rng, geometric=False)
    ok, jpeg = cv2.imencode(".jpg", shown, [cv2.IMWRITE_JPEG_QUALITY, PRINT_JPEG_QUALITY])
    return cv2.imdecode(jpeg, cv2.IMREAD_GRAYSCALE)


def _printed_on_wall(photo, quad, size, rng):
    """A frame `size` (w, h) px of a mottled wall with the print of `photo` at `quad` (its
    corners TL TR BR BL in the frame), blurred and noisy as a camera's."""
    frame = _wall(rng, *size)
    ph, pw = photo.shape
    src = np.float32([[-0.5, -0.5], [pw - 0.5, -0.5], [pw - 0.5, ph - 0.5], [-0.5, ph - 0.5]])
    warp = cv2.getPerspectiveTransform(src, np.asarray(quad, np.float32))
    shown = cv2.warpPerspective(as_printed(photo, rng), warp, size, flags=cv2.INTER_AREA)
    mask = cv2.warpPerspective(np.full_like(photo, 255), warp, size) > 127
    frame[mask] = shown[mask]
    frame = cv2.GaussianBlur(frame, (0, 0), 0.7)
    return np.clip(frame + rng.normal(0, 2.5, frame.shape), 0, 255).astype(np.uint8)


def trigger_reach(pattern, camera, seed=0):
    """How far (m, to half a metre) a trigger `pattern` is still found head-on by the trigger
    detector (matching.TriggerDetector) in at least half of TRIALS frames of `camera` (its size
    and focal length): its print on a mottled wall as the objects' views show theirs, near the
    frame's centre; from where it fills half the frame outwards, a metre at a time, then the half
    metre past the last distance found. Without the world's light, people or other pictures in
    the frame, so an upper bound: Broun Hall's trigger 8.5 / 13 / 20 m at 640x480 / 1280x720 /
    1920x1080 of the C920, and in the simulated marked Broun Hall at 1280x720 every trigger the
    ideal campaign missed (seeds 1-5 x 200) was 12.7-13.8 m away. 0: not found even there."""
    from .matching import TriggerDetector

    detector = TriggerDetector([pattern])
    photo = read_gray(pattern.image)
    rng = np.random.default_rng([seed, int(_key(pattern)[:8], 16)])

    def found_at(d):
        w, h = camera.fx * pattern.width / d, camera.fy * pattern.height / d
        found = 0
        for _ in range(TRIALS):
            cx = camera.width * (0.5 + rng.uniform(-0.15, 0.15))
            cy = camera.height * (0.5 + rng.uniform(-0.15, 0.15))
            quad = [[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2],
                    [cx + w / 2, cy + h / 2], [cx - w / 2, cy + h / 2]]
            frame = _printed_on_wall(photo, quad, (camera.width, camera.height), rng)
            found += any(t.id == pattern.id for t in detector.detect(frame))
        return found >= TRIALS / 2

    # nearer than where it fills half the frame the detector's largest pattern scale no longer
    # covers it, and the far limit is the question
    d = math.ceil(2 * max(camera.fx * pattern.width / camera.width,
                          camera.fy * pattern.height / camera.height))
    reach = 0.0
    while d <= TRIGGER_MAX_M and found_at(d):
        reach, d = float(d), d + 1
    if reach and found_at(reach + 0.5):
        reach += 0.5
    return reach


def _view(oid, photo, size_m, size_px, angle, rng):
    """A frame of the photo's print seen at `angle` (rad), size_px across, and the view
    predicted for it (with a small error)."""
    w_m, h_m = size_m
    distance = FOCAL_PX * math.sqrt(w_m * h_m) / size_px
    corners_m = np.array([[-w_m / 2, -h_m / 2], [w_m / 2, -h_m / 2], [w_m / 2, h_m / 2],
                          [-w_m / 2, h_m / 2]])
    c, s = math.cos(angle), math.sin(angle)
    pts = np.column_stack([corners_m[:, 0] * c, corners_m[:, 1], distance + corners_m[:, 0] * s])
    side = int(2.5 * size_px * max(w_m, h_m) / math.sqrt(w_m * h_m)) + 64
    quad = FOCAL_PX * pts[:, :2] / pts[:, 2:] + side / 2
    frame = _printed_on_wall(photo, quad, (side, side), rng)
    guess = quad + rng.normal(0, PREDICTION_ERROR_PX, quad.shape)
    wall_to_px = cv2.getPerspectiveTransform(corners_m.astype(np.float32),
                                             guess.astype(np.float32))
    return frame, _FakeView(oid, wall_to_px, size_px / math.sqrt(w_m * h_m))


def measure(pattern, matcher, sift, seed=0):
    """{"rate": [[...]], "inliers": [[...]]} over SIZES_PX x ANGLES_DEG for one object."""
    photo = read_gray(pattern.image)
    obj = matcher.objects[pattern.id]
    size_m = (pattern.width, pattern.height)
    rng = np.random.default_rng([seed, int(_key(pattern)[:8], 16)])
    rate, inliers = [], []
    for size_px in SIZES_PX:
        rate.append([])
        inliers.append([])
        for angle in ANGLES_DEG:
            found = []
            for _ in range(TRIALS):
                frame, view = _view(pattern.id, photo, size_m, size_px, math.radians(angle), rng)
                region = ViewRegion(frame, view, size_m, obj.size_px[0] / pattern.width, 0.2,
                                    sift=sift, photo_mean=obj.mean)
                r = matcher.match(region, pattern.id,
                                  refuse=lambda c, n: region.landing(c, size_m, 0.15))
                if r.matched:
                    found.append(r.details["n_inliers"])
            rate[-1].append(len(found) / TRIALS)
            inliers[-1].append(float(np.median(found)) if found else 0.0)
    return {"rate": rate, "inliers": inliers}


def _read_cache(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


class Detectability:
    """Match rate and typical inliers of each object, interpolated in (log size, angle)."""

    def __init__(self, table):
        self.table = table  # object id -> {"rate": [[...]], "inliers": [[...]]}

    @classmethod
    def for_library(cls, library, matcher, log=None):
        """The library's model: from the caches in its directory (LIBRARY.detectability.json
        beside its file; any cache there serves, each entry being keyed on its photo's
        content), measured where none holds an object's current photo, and then cached beside
        the library's file (a library from the parameter server keeps it in memory).
        log(message) reports measuring (default: a line on stderr)."""
        log = log or (lambda m: print(m, file=sys.stderr))
        is_file = os.path.isfile(library.source)
        path = os.path.splitext(library.source)[0] + CACHE_SUFFIX if is_file else None
        directory = os.path.dirname(os.path.abspath(library.source)) if is_file \
            else library.base_dir
        known = {}
        for name in sorted(glob.glob(os.path.join(glob.escape(directory), "*" + CACHE_SUFFIX))):
            for entry in _read_cache(name).values():
                if isinstance(entry, dict) and isinstance(entry.get("key"), str):
                    known[entry["key"]] = entry
        table, fresh = {}, {}
        for oid, pattern in library.objects.items():
            key = _key(pattern)
            if key in known:
                table[oid] = known[key]
            else:
                fresh[oid] = key
        if fresh:
            log(f"detectability of {', '.join(fresh)}: no current entry in {directory}, "
                f"measuring {len(fresh)} objects; kept in "
                f"{path or 'memory (the library has no file)'}")
            table.update(zip(fresh, side_by_side(lambda oid: dict(
                measure(library.objects[oid], matcher, cv2.SIFT_create()), key=fresh[oid]),
                fresh)))
            if path:
                try:
                    with open(path, "w") as f:
                        json.dump(table, f, indent=1, sort_keys=True)
                except OSError as e:
                    log(f"detectability: cannot write {path} ({e.strerror})")
        return cls(table)

    def _interp(self, oid, field, size_px, angle):
        grid = np.asarray(self.table[oid][field], float)
        ls = np.log(np.clip(size_px, SIZES_PX[0], SIZES_PX[-1]))
        i = float(np.interp(ls, np.log(SIZES_PX), np.arange(len(SIZES_PX))))
        j = float(np.interp(math.degrees(angle), ANGLES_DEG, np.arange(len(ANGLES_DEG))))
        i0, j0 = min(int(i), len(SIZES_PX) - 2), min(int(j), len(ANGLES_DEG) - 2)
        fi, fj = i - i0, j - j0
        return float((1 - fi) * (1 - fj) * grid[i0, j0] + fi * (1 - fj) * grid[i0 + 1, j0]
                     + (1 - fi) * fj * grid[i0, j0 + 1] + fi * fj * grid[i0 + 1, j0 + 1])

    def rate(self, oid, size_px, angle):
        """The fraction of views of `oid` at this size (px) and angle (rad) that match."""
        return self._interp(oid, "rate", size_px, angle)

    def inliers(self, oid, size_px, angle):
        """The typical inliers of a match of `oid` at this size and angle."""
        return self._interp(oid, "inliers", size_px, angle)

    def limits(self, oid, min_rate=0.5):
        """The smallest size (px) at which `oid` is found head-on in min_rate of the views, and
        the largest angle (deg) at which it still is at 128 px; None where it never is."""
        rate = np.asarray(self.table[oid]["rate"], float)
        sizes = [s for s, row in zip(SIZES_PX, rate) if row[0] >= min_rate]
        row = rate[SIZES_PX.index(128)]
        angles = [a for a, r in zip(ANGLES_DEG, row) if r >= min_rate]
        return (min(sizes) if sizes else None), (max(angles) if angles else None)
