"""Survey a building from a localized drive (issue 20; the thesis's future work, §5.2): each
marker's and object's pose on the map from the robot's own sightings, and their photos.

Per frame (any object with stamp, image, camera, mount, robot_pose and robot_covariance, as a
bag's frames):
    not localized (no robot_pose), or the localizer's σ above the gates: skipped
    every trigger and the room marker found (matching.TriggerDetector, ORB)
    each: PnP against a marker at the origin (geometry.estimate_pose: the robot in the marker's
        frame, upright, the marker's height free), inverted and composed with the localizer's
        pose at the frame's stamp: the marker's x, y, z, yaw on the map, with the PnP's and the
        localizer's covariance propagated; too far or too oblique: dropped
    assigned to the nearest library marker of its kind (ASSIGN gates); none near: a new
        candidate place
    the assigned place's objects matched around it (matching.ObjectMatcher, SIFT), each one
        found posed the same way from its outline, kept within object_radius of its marker

Per marker and object, a Huber IRLS on (x, y, z, yaw) with each sighting's information matrix:
far, oblique and badly localized sightings weigh less through their covariances, and outliers
(a wrong match, a localizer jump) through the Huber weights. The σ is the fit's, scaled up when
the sightings scatter more than their covariances claim. Consecutive frames share the
localizer's error, so σ is a lower bound (bench/survey.py measures the truth error).
With fewer than min_sightings the library's pose is kept and the report says which.
"""
import math
import os
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Dict, List, Optional

import cv2
import numpy as np
import yaml

from .errors import InputError
from .geometry import PoseError, estimate_pose, marker_corners, project_marker
from .library import Library, MarkerPose, PoseSigma
from .matching import ObjectMatcher, SceneFeatures, TriggerDetector, pattern_outline, project, \
    rectify, roi_around, signed_area, to_gray
from .pose2d import wrap
from .recovery import ScanMatcher

ROOM_MARKER = "room_marker"
# The median of a chi variable with 4 degrees of freedom: a sighting's Mahalanobis distance
# from the truth when its covariance is right. The residuals' median over it scales σ.
CHI4_MEDIAN = 1.8324
# Floors of a sighting's covariance (x, y, z m; yaw rad): PnP alone claims a millimetre near the
# marker, and the printed size and the camera's calibration are not that good.
SIGHTING_FLOOR = np.array([0.003, 0.003, 0.003, math.radians(0.2)])
# A picture whose outline is within this share of its size (rms over its corners) of where it
# would show on its marker's wall hangs there (on_wall). A picture on another wall, or a metre
# off the plane, is off by a third or more.
ON_WALL_PX = 0.08
PHOTO_SHARPNESS_PX = 96  # sharpness is compared at this width, whatever the crop's size
_AT_ORIGIN = SimpleNamespace(marker=MarkerPose(0.0, 0.0, 0.0), kind="hallway")


@dataclass
class SurveyConfig:
    """The gates and the fit. Defaults: a TurtleBot's 720p camera in a building like Broun Hall."""
    max_distance: float = 6.0  # m from the camera: a far marker's PnP range is metres wide
    max_incidence: float = math.radians(60)  # off the marker's normal
    # the localizer's largest position σ and its yaw σ: amcl's are its particles' spread,
    # about 0.1 m and 2.5° while well localized in Broun Hall (its error is 1-3 cm), metres
    # when lost
    max_robot_sigma: float = 0.25  # m
    max_robot_yaw_sigma: float = math.radians(10.0)
    assign_radius: float = 1.0  # m: a sighting this far from every library pose is a new one
    assign_yaw: float = math.radians(45.0)  # and one facing another way is another marker
    object_radius: float = 3.0  # m: an object this far from its marker is not its place's
    min_sightings: int = 3
    huber_k: float = 3.08  # on the Mahalanobis distance: the 95 % point of chi with 4 dof
    roi_half_size_m: tuple = (2.5, 1.5)  # where objects are looked for around a marker


@dataclass
class Sighting:
    stamp: float
    pose: np.ndarray  # x, y, z, yaw of the thing on the map
    covariance: np.ndarray  # 4x4, same order
    distance: float  # m, camera to its centre
    incidence: float  # rad off its normal


@dataclass
class Estimate:
    """One marker or object: its sightings, the fit, and the library's pose before."""
    place: str
    key: str  # "marker", "second_marker" or an object id
    previous: Optional[MarkerPose]
    sightings: List[Sighting] = field(default_factory=list)
    pose: Optional[np.ndarray] = None  # x, y, z, yaw; None: not surveyed
    covariance: Optional[np.ndarray] = None
    weights: Optional[np.ndarray] = None  # the Huber weights of the sightings
    photo: Optional[np.ndarray] = None  # the best sighting's rectified crop (BGR)
    photo_score: float = -1.0

    @property
    def sigma(self):
        return None if self.covariance is None else np.sqrt(np.diag(self.covariance))

    @property
    def surveyed(self):
        return self.pose is not None

    def marker_pose(self):
        """The surveyed pose as the library's, with its σ."""
        x, y, z, yaw = (float(v) for v in self.pose)
        sx, sy, sz, syaw = (float(v) for v in self.sigma)
        return MarkerPose(x, y, float(wrap(yaw)), z, PoseSigma(sx, sy, syaw, sz))


@dataclass
class SurveyResult:
    estimates: Dict[tuple, Estimate]  # (place, key) -> Estimate, the library's
    candidates: List[Estimate]  # markers the library lacks, place "new_<n>"
    frames: int
    skipped: Dict[str, int]  # reason -> frames
    path: List[tuple]  # (x, y) of the localized frames used

    def warnings(self, min_sightings):
        """One line per library marker or object the survey could not place."""
        out = []
        for e in self.estimates.values():
            if not e.surveyed and (e.key in ("marker", "second_marker") or e.previous):
                out.append(f"places.{e.place}.{_key_path(e.key)}: {len(e.sightings)} sightings "
                           f"(at least {min_sightings} needed): kept the library's pose")
        return out


def _key_path(key):
    return key if key in ("marker", "second_marker") else f"layout.{key}"


def sight(detection, pattern, frame, robot_pose=None, robot_covariance=None):
    """The Sighting of a detected planar `pattern` (a library Pattern) in `frame`, the robot at
    `robot_pose` with `robot_covariance` (default: the frame's); PoseError when PnP cannot pose
    it."""
    if robot_pose is None:
        robot_pose, robot_covariance = frame.robot_pose, frame.robot_covariance
    est = estimate_pose(_AT_ORIGIN, detection, pattern, frame.camera, frame.mount)
    p = np.array([est.x, est.y])  # the robot in the marker's frame
    # relative to what the camera sees: the library's survey error is what is being measured
    view = est.details["view_covariance"]
    cov_pnp = np.asarray(view, float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
    x, y, yaw = robot_pose
    theta = float(wrap(yaw - est.yaw))
    c, s = math.cos(theta), math.sin(theta)
    rot, d_rot = np.array([[c, -s], [s, c]]), np.array([[-s, -c], [c, -s]])
    xy = np.array([x, y]) - rot @ p  # marker = robot (+) inverse(robot in the marker's frame)
    j_robot = np.eye(3)
    j_robot[:2, 2] = -d_rot @ p
    j_pnp = np.zeros((3, 3))
    j_pnp[:2, :2], j_pnp[:2, 2], j_pnp[2, 2] = -rot, d_rot @ p, -1.0
    cov_robot = (np.zeros((3, 3)) if robot_covariance is None
                 else np.asarray(robot_covariance, float).reshape(3, 3))
    cov3 = j_robot @ cov_robot @ j_robot.T + j_pnp @ cov_pnp @ j_pnp.T
    cov = np.zeros((4, 4))
    cov[np.ix_([0, 1, 3], [0, 1, 3])] = cov3
    cov[2, 2] = est.details["marker_z_sigma"] ** 2
    cov += np.diag(SIGHTING_FLOOR ** 2)
    return Sighting(float(frame.stamp), np.array([xy[0], xy[1], est.details["marker_z"], theta]),
                    cov, float(est.distance), float(est.details["incidence"]))


def on_wall(marker, pattern, corners, frame, robot_pose):
    """The Sighting of a picture on its marker's wall, or None when it does not hang there: where
    the ray through its centre pixel meets the plane of the marker sighted in the same frame
    (`robot_pose` the one that sighting was made with), facing as the marker. A picture's range
    from its own outline is only as good as its SIFT homography's scale, a percent or so (4 cm at
    4 m, always short); the marker's plane and a pixel's bearing do better. It hangs there when
    its outline (4x2 px) is where the picture would show at that pose, to ON_WALL_PX of its
    size."""
    corners = np.asarray(corners, float).reshape(4, 2)
    centre_px = project(cv2.getPerspectiveTransform(np.float32(pattern_outline(1, 1)),
                                                    np.float32(corners)), [[0.0, 0.0]])
    cam = frame.camera
    ray_cam = np.append((cam.undistort(centre_px)[0] - [cam.cx, cam.cy]) / [cam.fx, cam.fy], 1.0)
    x, y, yaw = robot_pose
    c, s = math.cos(yaw), math.sin(yaw)
    to_map = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    origin = np.array([x, y, 0.0]) + to_map @ frame.mount.translation
    ray = to_map @ frame.mount.rotation @ ray_cam
    normal = np.array([math.cos(marker.pose[3]), math.sin(marker.pose[3]), 0.0])
    along = normal @ ray
    if along >= 0:  # the ray runs parallel to the wall or away from its face
        return None
    point = origin + ray * (normal @ (marker.pose[:3] - origin)) / along
    pose = MarkerPose(point[0], point[1], marker.pose[3], point[2])
    predicted = project_marker(marker_corners(pattern), pose, point[2], robot_pose, cam,
                               frame.mount)
    size = math.sqrt(abs(signed_area(corners)))
    if np.sqrt(np.mean(np.sum((predicted - corners) ** 2, axis=1))) > ON_WALL_PX * size:
        return None
    # the marker's uncertainty, and a pixel's bearing over the range
    cov = marker.covariance.copy()
    distance = float(np.linalg.norm(point - origin))
    cov[:3, :3] += (distance / cam.fx) ** 2 * (np.eye(3) - np.outer(normal, normal))
    incidence = math.acos(min(1.0, -along / np.hypot(*ray[:2])))  # across, as PnP's
    return Sighting(marker.stamp, np.array([*point, marker.pose[3]]), cov,
                    float(np.hypot(*(point - origin)[:2])), incidence)


def outline_detection(oid, corners, size_px):
    """A detection of a picture of size_px = (w, h) pixels from its outline (4x2 frame px) alone,
    as geometry's PnP takes it."""
    outline = pattern_outline(*size_px)
    corners = np.asarray(corners, float).reshape(4, 2)
    hom = cv2.getPerspectiveTransform(np.float32(outline), np.float32(corners))
    return SimpleNamespace(id=oid, homography=hom, corners=corners, pattern_points=outline,
                           scene_points=corners, n_matches=4, n_inliers=4)


def robust_fit(sightings, k=SurveyConfig.huber_k, iterations=50):
    """(pose, covariance, Huber weights) of sightings of one thing (module docstring)."""
    x = np.array([s.pose for s in sightings])
    info = np.array([np.linalg.inv(s.covariance) for s in sightings])
    mu = np.median(x, axis=0)
    mu[3] = math.atan2(np.median(np.sin(x[:, 3])), np.median(np.cos(x[:, 3])))
    for _ in range(iterations):
        r = x - mu
        r[:, 3] = wrap(r[:, 3])
        m = np.sqrt(np.einsum("ni,nij,nj->n", r, info, r))
        scale = max(1.0, float(np.median(m)) / CHI4_MEDIAN)
        w = np.minimum(1.0, k * scale / np.maximum(m, 1e-12))
        a = np.einsum("n,nij->ij", w, info)
        new = mu + np.linalg.solve(a, np.einsum("n,nij,nj->i", w, info, r))
        step = np.abs(new - mu).max()
        mu = new
        if step < 1e-8:
            break
    mu[3] = wrap(mu[3])
    return mu, scale ** 2 * np.linalg.inv(a), w


def sharpness(crop):
    """The variance of the Laplacian of a crop brought to PHOTO_SHARPNESS_PX wide: blur and a
    crop upsampled from few pixels both lower it."""
    gray = cv2.cvtColor(crop, cv2.COLOR_BGR2GRAY) if crop.ndim == 3 else crop
    h = max(1, int(round(gray.shape[0] * PHOTO_SHARPNESS_PX / gray.shape[1])))
    interp = cv2.INTER_AREA if gray.shape[1] > PHOTO_SHARPNESS_PX else cv2.INTER_CUBIC
    return float(cv2.Laplacian(cv2.resize(gray, (PHOTO_SHARPNESS_PX, h),
                                          interpolation=interp), cv2.CV_64F).var())


class Surveyor:
    """Feed it frames (`add`), then `result()`; `photos`: keep each thing's best crop."""

    def __init__(self, library: Library, config: Optional[SurveyConfig] = None, photos=False,
                 gridmap=None):
        self.library, self.config, self.photos = library, config or SurveyConfig(), photos
        self.scan_matcher = None
        if gridmap is not None:
            self.set_map(gridmap)
        patterns = list(library.triggers.values())
        self.patterns = dict(library.triggers)
        if library.room_marker is not None:
            patterns.append(replace(library.room_marker, id=ROOM_MARKER))
            self.patterns[ROOM_MARKER] = patterns[-1]
        self.detector = TriggerDetector(patterns)
        self.matcher = ObjectMatcher(library)
        self._sift = cv2.SIFT_create()
        self.estimates: Dict[tuple, Estimate] = {}
        for p in library.places.values():
            self.estimates[(p.id, "marker")] = Estimate(p.id, "marker", p.marker)
            if p.second_marker is not None:
                self.estimates[(p.id, "second_marker")] = Estimate(p.id, "second_marker",
                                                                   p.second_marker)
            for oid in p.objects:
                self.estimates[(p.id, oid)] = Estimate(p.id, oid, (p.layout or {}).get(oid))
        self.candidates: List[Estimate] = []
        self.frames, self.skipped, self.path = 0, {}, []

    def set_map(self, gridmap):
        """The map the robot is localized on: each frame's pose is refined by its scan there."""
        self.scan_matcher = ScanMatcher(gridmap)

    def _skip(self, reason):
        self.skipped[reason] = self.skipped.get(reason, 0) + 1

    def add(self, frame):
        """Survey one frame; returns the (place, key) of each thing sighted in it."""
        self.frames += 1
        cfg = self.config
        if frame.robot_pose is None:
            self._skip("not localized")
            return []
        if frame.robot_covariance is not None:
            cov = np.asarray(frame.robot_covariance, float).reshape(3, 3)
            if (np.sqrt(np.linalg.eigvalsh(cov[:2, :2]).max()) > cfg.max_robot_sigma
                    or math.sqrt(cov[2, 2]) > cfg.max_robot_yaw_sigma):
                self._skip("localizer uncertain")
                return []
        gray = to_gray(frame.image)
        found = self.detector.detect(gray)
        robot = self._robot(frame) if found else (frame.robot_pose, frame.robot_covariance)
        if robot is None:
            self._skip("scan disagrees with the localizer")
            return []
        self.path.append(tuple(robot[0][:2]))
        seen = []
        for det in found:
            pattern = self.patterns[det.id]
            s = self._sighting(det, pattern, frame, robot)
            if s is None:
                continue
            est = self._assign_marker(det.id, s)
            self._keep(est, s, frame, det.corners, pattern)
            seen.append((est.place, est.key))
            if est in self.candidates:
                continue
            roi = roi_around(det, (pattern.width, pattern.height), gray.shape,
                             cfg.roi_half_size_m)
            scene = SceneFeatures(gray, roi[:4], roi[4], sift=self._sift)
            for oid in self.library.places[est.place].objects:
                seen += self._object(scene, oid, est, s, frame, robot)
        return seen

    def _robot(self, frame):
        """(pose, covariance) of the robot at the frame: the localizer's, refined with the
        frame's scan on the map where there are both (recovery.ScanMatcher: amcl's pose is
        a particle cloud's mean, 1-3 cm and half a degree off, the scan's fit a few
        millimetres and a tenth); None when the scan fits clearly better elsewhere."""
        pose, cov = frame.robot_pose, frame.robot_covariance
        if self.scan_matcher is None or frame.scan is None or cov is None:
            return pose, cov
        fit = self.scan_matcher.refine(pose, np.asarray(cov, float).reshape(3, 3), frame.scan)
        if fit.alias is not None:
            return None
        return tuple(float(v) for v in fit.pose), fit.covariance

    def _sighting(self, det, pattern, frame, robot):
        try:
            s = sight(det, pattern, frame, *robot)
        except PoseError:
            return None
        if s.distance > self.config.max_distance or s.incidence > self.config.max_incidence:
            return None
        return s

    def _object(self, scene, oid, marker, marker_sighting, frame, robot):
        report = self.matcher.match(scene, oid)
        if not report.matched:
            return []
        obj = self.matcher.objects[oid]
        pattern = self.library.objects[oid]
        corners = np.asarray(report.details["corners"], float)
        s = on_wall(marker_sighting, pattern, corners, frame, robot[0])
        if s is None:  # not on the marker's wall: posed by its own outline
            s = self._sighting(outline_detection(oid, corners, obj.size_px), pattern, frame,
                               robot)
            if s is None:
                return []
        if np.hypot(*(s.pose[:2] - marker_sighting.pose[:2])) > self.config.object_radius:
            return []
        est = self._nearest([self.estimates[(p.id, oid)] for p in self.library.places.values()
                             if oid in p.objects and p.layout and oid in p.layout], s)
        if est is None:  # no layout to tell the copies apart: the marker's place
            est = self.estimates[(marker.place, oid)]
            if est.previous is not None:  # laid out elsewhere: a copy the layout lacks
                return []
        self._keep(est, s, frame, corners, pattern)
        return [(est.place, est.key)]

    def _nearest(self, estimates, s):
        """The estimate whose library pose is nearest to the sighting within the gates."""
        best, best_d = None, self.config.assign_radius
        for e in estimates:
            ref = e.previous if e.previous is not None else None
            if ref is None:
                continue
            d = math.hypot(ref.x - s.pose[0], ref.y - s.pose[1])
            if d <= best_d and abs(wrap(ref.yaw - s.pose[3])) <= self.config.assign_yaw:
                best, best_d = e, d
        return best

    def _assign_marker(self, pattern_id, s):
        if pattern_id == ROOM_MARKER:
            mine = [e for e in self.estimates.values() if e.key == "second_marker"]
        else:
            mine = [self.estimates[(p.id, "marker")] for p in self.library.branch(pattern_id)]
        est = self._nearest(mine, s)
        if est is not None:
            return est
        # a marker the library lacks: gathered by where it was first seen
        for c in self.candidates:
            if c.key == pattern_id and self._nearest([c], s) is c:
                return c
        c = Estimate(f"new_{len(self.candidates) + 1}", pattern_id,
                     MarkerPose(*(float(v) for v in s.pose[[0, 1, 3]]), float(s.pose[2])))
        self.candidates.append(c)
        return c

    def _keep(self, est, s, frame, corners, pattern):
        est.sightings.append(s)
        if not self.photos:
            return
        h, w = frame.image.shape[:2]
        corners = np.asarray(corners, float)
        if not (np.all(corners >= 1) and np.all(corners[:, 0] <= w - 2)
                and np.all(corners[:, 1] <= h - 2)):
            return  # cut by the frame's edge
        crop = rectify(frame.image, corners, pattern.width / pattern.height)
        if min(crop.shape[:2]) < 2:
            return
        # closest (pixels per metre), most frontal, sharpest
        ppm = math.sqrt(abs(signed_area(corners)) / (pattern.width * pattern.height))
        score = ppm * math.cos(s.incidence) * sharpness(crop)
        if score > est.photo_score:
            est.photo, est.photo_score = crop, score

    def result(self) -> SurveyResult:
        for e in list(self.estimates.values()) + self.candidates:
            if len(e.sightings) >= self.config.min_sightings:
                e.pose, e.covariance, e.weights = robust_fit(e.sightings, self.config.huber_k)
            else:
                e.pose = e.covariance = e.weights = None
        return SurveyResult(self.estimates, self.candidates, self.frames, dict(self.skipped),
                            list(self.path))


def surveyed_library(library: Library, result: SurveyResult) -> Library:
    """The library with every surveyed pose (and its σ) in place of its own; objects surveyed
    join their place's layout."""
    places = {}
    for p in library.places.values():
        def pose(key, old):
            e = result.estimates.get((p.id, key))
            return e.marker_pose() if e is not None and e.surveyed else old
        layout = {oid: pose(oid, (p.layout or {}).get(oid)) for oid in p.objects}
        layout = {oid: v for oid, v in layout.items() if v is not None} or None
        places[p.id] = replace(p, marker=pose("marker", p.marker),
                               second_marker=(None if p.second_marker is None
                                              else pose("second_marker", p.second_marker)),
                               layout=layout)
    return replace(library, places=places)


def perturbed_library(library: Library, dxy=0.3, dyaw=math.radians(5.0), seed=0) -> Library:
    """The library with every marker and laid-out object moved `dxy` metres in a random
    direction and turned by ±`dyaw`: a careless tape-measure survey, for tests and benchmarks."""
    rng = np.random.default_rng(seed)

    def move(m):
        a = rng.uniform(0, 2 * math.pi)
        return replace(m, x=m.x + dxy * math.cos(a), y=m.y + dxy * math.sin(a),
                       yaw=float(wrap(m.yaw + dyaw * rng.choice((-1.0, 1.0)))))
    places = {p.id: replace(p, marker=move(p.marker),
                            second_marker=p.second_marker and move(p.second_marker),
                            layout=p.layout and {o: move(m) for o, m in p.layout.items()})
              for p in library.places.values()}
    return replace(library, places=places)


def report(result: SurveyResult, config: SurveyConfig, truth=None):
    """The survey report (a dict for YAML): per marker and object its sightings, the Huber
    weights' share, σ, and the correction against the library's previous pose; with `truth`
    ((place, key) -> (x, y, z, yaw)), the error against it too."""
    def entry(e):
        d = {"place": e.place, "what": e.key, "sightings": len(e.sightings)}
        if e.surveyed:
            d["used"] = round(float(e.weights.sum()), 1)
            d["downweighted"] = int(np.count_nonzero(e.weights < 1))
            d["pose"] = _pose_dict(e.pose)
            d["sigma"] = _pose_dict(e.sigma, yaw_deg=True)
            if e.previous is not None:
                d["correction"] = _difference(e.pose, e.previous)
        else:
            d["kept"] = "library pose" if e.previous is not None else "not laid out"
        if truth is not None and (e.place, e.key) in truth:
            d["error"] = _difference(e.pose if e.surveyed else _as_array(e.previous),
                                     _as_pose(truth[(e.place, e.key)]))
        return d

    return {"frames": result.frames, "frames_used": len(result.path),
            "skipped": dict(result.skipped),
            "gates": {"max_distance_m": config.max_distance,
                      "max_incidence_deg": round(math.degrees(config.max_incidence), 1),
                      "max_robot_sigma_m": config.max_robot_sigma,
                      "max_robot_yaw_sigma_deg": round(math.degrees(config.max_robot_yaw_sigma),
                                                       1),
                      "min_sightings": config.min_sightings},
            "warnings": result.warnings(config.min_sightings),
            "surveyed": [entry(e) for e in result.estimates.values()
                         if e.sightings or e.previous is not None],
            "new_candidates": [entry(c) for c in result.candidates if c.surveyed]}


def _as_array(m):
    return None if m is None else np.array([m.x, m.y, m.z if m.z is not None else np.nan, m.yaw])


def _as_pose(t):
    return MarkerPose(float(t[0]), float(t[1]), float(t[3]), float(t[2]))


def _pose_dict(v, yaw_deg=False):
    d = {"x": round(float(v[0]), 4), "y": round(float(v[1]), 4), "z": round(float(v[2]), 4)}
    if yaw_deg:
        d["yaw_deg"] = round(math.degrees(float(v[3])), 3)
    else:
        d["yaw"] = round(float(v[3]), 5)
    return d


def _difference(pose, ref):
    """pose (x, y, z, yaw array) minus ref (a MarkerPose): metres and degrees."""
    if pose is None or ref is None:
        return None
    d = {"dx": round(float(pose[0] - ref.x), 4), "dy": round(float(pose[1] - ref.y), 4),
         "dyaw_deg": round(math.degrees(wrap(float(pose[3]) - ref.yaw)), 3),
         "distance": round(math.hypot(pose[0] - ref.x, pose[1] - ref.y), 4)}
    if ref.z is not None and np.isfinite(pose[2]):
        d["dz"] = round(float(pose[2] - ref.z), 4)
    return d


def write_photos(result: SurveyResult, directory):
    """Each marker's and object's best crop as DIR/<place>_<what>.png; returns {(place, what):
    path}."""
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as e:
        raise InputError(f"cannot create {directory}: {e.strerror}") from None
    out = {}
    for e in list(result.estimates.values()) + result.candidates:
        if e.photo is None:
            continue
        path = os.path.abspath(os.path.join(directory, f"{e.place}_{e.key}.png"))
        if not cv2.imwrite(path, e.photo):
            raise InputError(f"cannot write image: {path}")
        out[(e.place, e.key)] = path
    return out


def with_photos(library: Library, result: SurveyResult, paths) -> Library:
    """The library whose pictures are the robot's: each trigger's, the room marker's and each
    object's best crop (`paths` from write_photos) over every place it was seen in, where it
    was; the user's picture elsewhere."""
    best = {}  # ("trigger", id) | ("room_marker", None) | ("object", id) -> (score, path)
    for (place, key), path in paths.items():
        if place not in library.places:
            continue  # a new candidate: no picture of the library's
        kind = {"marker": ("trigger", library.places[place].trigger),
                "second_marker": (ROOM_MARKER, None)}.get(key, ("object", key))
        score = result.estimates[(place, key)].photo_score
        if kind not in best or score > best[kind][0]:
            best[kind] = (score, path)

    def photo(kind, pattern):
        return replace(pattern, image=best[kind][1]) if kind in best else pattern
    return replace(
        library, triggers={k: photo(("trigger", k), t) for k, t in library.triggers.items()},
        objects={k: photo(("object", k), o) for k, o in library.objects.items()},
        room_marker=library.room_marker and photo((ROOM_MARKER, None), library.room_marker))


def report_path(output):
    """Where the report of a survey written to `output` goes by default."""
    return os.path.splitext(output)[0] + ".report.yaml"


def write(library, result, config, output, report_file=None, photos=None, truth=None,
          extra=None, use_photos=False):
    """The surveyed library to `output`, its report (plus `extra` keys) to `report_file`
    (default: report_path(output)) and, with `photos`, the photos there (and, `use_photos`, as
    the library's pictures); returns the report."""
    rep = report(result, config, truth)
    rep.update(extra or {})
    surveyed = surveyed_library(library, result)
    if photos:
        paths = write_photos(result, photos)
        if use_photos:
            surveyed = with_photos(surveyed, result, paths)
    try:
        surveyed.save(output)
        with open(report_file or report_path(output), "w") as f:
            yaml.safe_dump(rep, f, sort_keys=False)
    except OSError as e:
        raise InputError(f"cannot write {e.filename}: {e.strerror}") from None
    return rep


def world_truth(world, library):
    """(place, key) -> (x, y, z, yaw) of each thing of the library's places that a simulator
    world (sim/world.py) hangs: its trigger, room marker and objects, by their labels."""
    out = {}
    for o in world.objects:
        place = library.places.get(o.place)
        if place is None or o.label is None:
            continue
        key = ("marker" if o.label == place.trigger
               else "second_marker" if o.label == ROOM_MARKER else o.label)
        out[(o.place, key)] = (o.x, o.y, o.z, o.yaw)
    return out


def plot(result: SurveyResult, gridmap, scale=2):
    """The survey on the map: the localized path (light), each library pose before (grey) and
    surveyed (blue, joined to it), new candidate markers (magenta), marker places labelled."""
    from .evaluation.report import map_canvas

    img, px, arrow = map_canvas(gridmap, scale)
    for a, b in zip(result.path, result.path[1:]):
        cv2.line(img, px(*a), px(*b), (200, 200, 150), 1, cv2.LINE_AA)
    font = cv2.FONT_HERSHEY_SIMPLEX
    for e in result.estimates.values():
        if e.previous is not None:
            arrow(e.previous.x, e.previous.y, e.previous.yaw, (150, 150, 150))
        if e.surveyed:
            if e.previous is not None:
                cv2.line(img, px(e.previous.x, e.previous.y), px(*e.pose[:2]), (200, 60, 0), 1)
            arrow(e.pose[0], e.pose[1], e.pose[3], (200, 60, 0))
        if e.key == "marker":
            x, y = (e.pose[:2] if e.surveyed else (e.previous.x, e.previous.y))
            cv2.putText(img, e.place, px(x + 0.3, y + 0.3), font, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    for c in result.candidates:
        if c.surveyed:
            arrow(c.pose[0], c.pose[1], c.pose[3], (255, 0, 255))
            cv2.putText(img, c.place, px(c.pose[0] + 0.3, c.pose[1] + 0.3), font, 0.5,
                        (255, 0, 255), 1, cv2.LINE_AA)
    img = cv2.copyMakeBorder(img, 30, 0, 0, 0, cv2.BORDER_CONSTANT, value=(255, 255, 255))
    for k, (text, color) in enumerate((("library before", (150, 150, 150)),
                                       ("surveyed", (200, 60, 0)),
                                       ("new marker", (255, 0, 255)),
                                       ("localized path", (200, 200, 150)))):
        cv2.putText(img, text, (10 + 150 * k, 20), font, 0.5, color, 1, cv2.LINE_AA)
    return img
