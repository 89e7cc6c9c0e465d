"""The robot's pose in the map from a trigger marker seen in the image (thesis §3.3, §3.4.2).

Two models behind one entry point, estimate_pose():
  'thesis'  distance d = r·P_fid/(P_cam·cos θ) from one pair of matches and a calibrated bearing
            series; hallway: the robot on the marker's normal line at distance d ("arc centre");
            room: two circles (trigger and second marker), the intersection that agrees with the
            rotation between the sightings.
  'pnp'     the marker's corners (from the matches' homography) → planar PnP (IPPE) → both
            two-fold solutions (far away: the pose and its mirror across the marker's normal
            line) refined over the robot's planar pose (x, y, yaw; upright, camera at the mount
            height) on all inlier points → the likelihood-weighted mean and covariance of the
            distinct minima.

Frames: map and base_footprint REP 103; a marker's frame has its origin at the marker's centre,
X right and Y down as a viewer facing it sees them, Z into the wall (so OpenCV's object frame).
Bearings are measured from the camera's forward axis, positive to the left.
Degenerate input raises PoseError (a failure to recover, not a number).
"""
import dataclasses
import math
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Optional

import numpy as np

from .calibration import ThesisCalibration
from .pose2d import wrap

MODELS = ("pnp", "thesis")
DEFAULT_MODEL = "pnp"  # bench/pose_accuracy.py: see docs/pose_estimation.md
MIN_POINTS = 4  # a homography, and so the marker's corners, needs four
MAX_INCIDENCE = math.radians(75)  # beyond this the marker is edge-on: width collapses
MIN_AREA_PX = 16.0
# What the pixel noise leaves out of the PnP covariance (it claims a millimetre and a thousandth
# of a degree near the marker): errors that move every pixel alike, so that many points do not
# average them away. Each is what a tape measure and a calibration leave (docs/pose_estimation.md):
# along the range, the focal length and the printed size (m, and per metre of range: 1 %);
RANGE_SIGMA_MODEL = (0.005, 0.01)
# the lens's distortion and the aspect ratio, which foreshorten the marker as if it were turned:
# the robot turns about the marker, along its arc (rad);
INCIDENCE_SIGMA_MODEL = math.radians(2.0)
# the marker's pose as surveyed: its position, which moves the robot with it (m), and its facing,
# which turns the robot about it (rad) — a tape measure's, unless the library gives the survey's
# own `sigma:` (kidnap_recovery survey writes it);
SURVEY_SIGMA = (0.03, math.radians(2.0))
# the camera's yaw on its mount and the principal point's column, which turn every bearing alike
# (rad). The last two do not change where the marker's neighbours appear in the image (they are
# surveyed alike, and the camera sees them all turned alike), only the robot's pose in the map.
# Without these the scan refinement, gated by this covariance, could not correct the pose where
# the scan clearly sees it.
BEARING_SIGMA_MODEL = math.radians(1.0)
# How far the camera's pitch may be from the mount's (a prior on the PnP fit's pitch): a mount
# measured by hand, the robot's plate not quite level, and a principal point's row off by a few
# pixels (which reads as pitch) together.
MOUNT_PITCH_SIGMA = math.radians(1.0)


class PoseError(ValueError):
    """The detection does not determine a pose; str() says why."""


@dataclass
class PoseEstimate:
    x: float
    y: float
    yaw: float
    covariance: list  # 36 floats, row-major 6×6, REP 103 order x y z roll pitch yaw
    distance: float  # horizontal distance camera → marker centre (m)
    bearing: float  # of the marker centre from the camera's forward axis, left positive (rad)
    model: str
    details: dict = field(default_factory=dict)


@dataclass
class SecondSighting:
    """The room's second marker, seen after the robot turned by `rotation` (rad, CCW > 0)."""

    detection: object
    pattern: object
    rotation: Optional[float] = None


def covariance_6x6(cov3):
    """A 3×3 (x, y, yaw) covariance placed in the row-major 6×6 amcl reads from /initialpose."""
    out = np.zeros((6, 6))
    idx = [0, 1, 5]
    out[np.ix_(idx, idx)] = cov3
    return [float(v) for v in out.ravel()]


def marker_axes(marker):
    """R_map_marker: the marker frame's X (right), Y (down), Z (into the wall) in the map."""
    c, s = math.cos(marker.yaw), math.sin(marker.yaw)
    return np.array([[-s, 0.0, -c], [c, 0.0, -s], [0.0, -1.0, 0.0]])


def _rz(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def project_marker(points_marker, marker, marker_z, pose, camera, mount):
    """Pixels of marker-frame points (Nx3) seen by a robot at pose (x, y, yaw)."""
    origin = np.array([marker.x, marker.y, marker_z])
    world = origin + np.asarray(points_marker, float) @ marker_axes(marker).T
    base = (world - np.array([pose[0], pose[1], 0.0])) @ _rz(pose[2])
    return camera.project(mount.to_camera(base))


# -- the detection ----------------------------------------------------------------------------

def _pattern_box(detection):
    """The pattern image's TL corner and size in its own pixels, from the homography and the
    scene corners it made (so no image file is read, whatever the pixel-centre convention)."""
    h = np.asarray(detection.homography, float)
    c = np.asarray(detection.corners, float)
    try:
        p = np.linalg.solve(h, np.column_stack([c[[0, 2]], np.ones(2)]).T).T
    except np.linalg.LinAlgError:
        raise PoseError("the detection's homography is singular") from None
    p = p[:, :2] / p[:, 2:]
    size = p[1] - p[0]
    if not np.all(size > 0):
        raise PoseError("the homography does not map the pattern's corners to the detection's")
    return p[0], size


def marker_points(detection, pattern):
    """The detection's inlier pattern points as marker-frame points (Nx3, metres)."""
    tl, size = _pattern_box(detection)
    uv = (np.asarray(detection.pattern_points, float).reshape(-1, 2) - tl) / size - 0.5
    return np.column_stack([uv * [pattern.width, pattern.height], np.zeros(len(uv))])


def marker_corners(pattern):
    w, h = pattern.width / 2.0, pattern.height / 2.0
    return np.array([[-w, -h, 0.0], [w, -h, 0.0], [w, h, 0.0], [-w, h, 0.0]])


def check_detection(detection, pattern):
    """Raise PoseError unless the detection can determine a pose."""
    pp = np.asarray(detection.pattern_points, float).reshape(-1, 2)
    sp = np.asarray(detection.scene_points, float).reshape(-1, 2)
    if len(pp) != len(sp):
        raise PoseError(f"{len(pp)} pattern points but {len(sp)} scene points")
    if len(pp) < MIN_POINTS:
        raise PoseError(f"{len(pp)} matched points; at least {MIN_POINTS} are needed")
    if not (np.all(np.isfinite(pp)) and np.all(np.isfinite(sp))):
        raise PoseError("matched points are not finite")
    for pts, where in ((pp, "pattern"), (sp, "scene")):
        sv = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
        if sv[0] == 0 or sv[1] / sv[0] < 1e-2:
            raise PoseError(f"the matched points are collinear in the {where} image")
    c = np.asarray(detection.corners, float).reshape(4, 2)
    if not np.all(np.isfinite(c)):
        raise PoseError("the marker's corners are not finite")
    edges = np.roll(c, -1, axis=0) - c
    after = np.roll(edges, -1, axis=0)
    turns = edges[:, 0] * after[:, 1] - edges[:, 1] * after[:, 0]
    area = 0.5 * float(np.sum(c[:, 0] * np.roll(c[:, 1], -1) - np.roll(c[:, 0], -1) * c[:, 1]))
    if area < 0 and np.all(turns < 0):
        raise PoseError("the marker is seen mirrored: the camera would be behind the wall")
    if not np.all(turns > 0) or area < MIN_AREA_PX:
        raise PoseError("the marker's corners do not form a convex quadrilateral of any size")
    # widths across, heights down the image: a marker above or below the camera slants the
    # top and bottom edges without making the marker any wider
    aspect = (abs(edges[0, 0]) + abs(edges[2, 0])) / (abs(edges[1, 1]) + abs(edges[3, 1]))
    if aspect / (pattern.width / pattern.height) < math.cos(MAX_INCIDENCE):
        raise PoseError("the marker is seen edge-on")


# -- the thesis's model -----------------------------------------------------------------------

def select_pair(pattern_points, scene_points, outlier_ratio=2.0):
    """The two matches that measure the marker's height (§3.3.1): drop matches farther from the
    centroid than outlier_ratio × the mean distance, then take the pair with the smallest
    C = (Δx + 1) / l_i² (Δx across the marker in pattern px, l_i the pair's vertical extent in
    the image). The thesis's C = Δx / l_i² is 0 for any pair with Δx = 0 however short, and
    keypoints found at several scales share positions; one pattern pixel more sends such ties
    to the longer pair, which the thesis's first error source asks for."""
    pp = np.asarray(pattern_points, float).reshape(-1, 2)
    sp = np.asarray(scene_points, float).reshape(-1, 2)
    r = np.linalg.norm(sp - sp.mean(axis=0), axis=1)
    keep = np.flatnonzero(r <= outlier_ratio * r.mean()) if r.mean() > 0 else np.arange(len(sp))
    i, j = np.triu_indices(len(keep), k=1)
    i, j = keep[i], keep[j]
    li = np.abs(sp[i, 1] - sp[j, 1])
    ok = li >= 1.0  # a pair less than a pixel apart measures nothing
    if not np.any(ok):
        raise PoseError("no pair of matches spans the marker vertically")
    crit = (np.abs(pp[i, 0] - pp[j, 0])[ok] + 1.0) / li[ok] ** 2
    k = int(np.argmin(crit))
    return int(i[ok][k]), int(j[ok][k])


def thesis_measure(detection, pattern, outlier_ratio=2.0):
    """The thesis's image measurements: the marker centre's column (x_centre_px), the chosen
    pair's vertical extent in the image (p_cam_px) and on the marker (p_fid_m), the pair."""
    pts = marker_points(detection, pattern)
    sp = np.asarray(detection.scene_points, float).reshape(-1, 2)
    i, j = select_pair(detection.pattern_points, sp, outlier_ratio)
    tl, size = _pattern_box(detection)
    centre = np.asarray(detection.homography, float) @ np.append(tl + size / 2.0, 1.0)
    return {"x_centre_px": float(centre[0] / centre[2]),
            "p_cam_px": float(abs(sp[i, 1] - sp[j, 1])),
            "p_fid_m": float(abs(pts[i, 1] - pts[j, 1])), "pair": [i, j]}


def thesis_sighting(detection, pattern, calibration):
    """(distance, bearing, measurements) of the marker centre by the thesis's model."""
    m = thesis_measure(detection, pattern, calibration.outlier_ratio)
    theta = calibration.bearing(m["x_centre_px"])
    return calibration.distance(m["p_fid_m"], m["p_cam_px"], theta), theta, m


def _from_camera(d, theta, mount):
    """The marker centre as (range, bearing) from base_footprint, given them from the camera."""
    v = np.array([mount.x, mount.y]) + d * np.array([math.cos(mount.yaw + theta),
                                                     math.sin(mount.yaw + theta)])
    return float(np.hypot(*v)), math.atan2(v[1], v[0])


def hallway_pose(marker, d, theta, mount):
    """(x, y, yaw): on the marker's normal line at the measured range, heading from the bearing."""
    rng, phi = _from_camera(d, theta, mount)
    return (marker.x + rng * math.cos(marker.yaw), marker.y + rng * math.sin(marker.yaw),
            wrap(marker.yaw + math.pi - phi))


def _in_front(marker, x, y):
    return (x - marker.x) * math.cos(marker.yaw) + (y - marker.y) * math.sin(marker.yaw) > 0


def room_candidates(m1, d1, th1, m2, d2, th2, mount, slack=0.0):
    """Both circle intersections as (x, y, yaw at the second sighting, yaw at the first)."""
    r1, phi1 = _from_camera(d1, th1, mount)
    r2, phi2 = _from_camera(d2, th2, mount)
    c1, c2 = np.array([m1.x, m1.y]), np.array([m2.x, m2.y])
    sep = float(np.linalg.norm(c2 - c1))
    if sep == 0:
        raise PoseError("the room's two markers are at the same place")
    e = (c2 - c1) / sep
    a = (r1 ** 2 - r2 ** 2 + sep ** 2) / (2 * sep)
    h2 = r1 ** 2 - a ** 2
    if h2 < 0:
        # noise can part circles that should touch; beyond slack the distances contradict
        if min(abs(sep - r1 - r2), abs(sep - abs(r1 - r2))) > slack:
            raise PoseError("the distances to the two markers are inconsistent (no intersection)")
        h2 = 0.0
    out = []
    for sgn in (1.0, -1.0):
        p = c1 + a * e + sgn * math.sqrt(h2) * np.array([-e[1], e[0]])
        yaw1 = math.atan2(c1[1] - p[1], c1[0] - p[0]) - phi1
        yaw2 = math.atan2(c2[1] - p[1], c2[0] - p[0]) - phi2
        out.append((float(p[0]), float(p[1]), wrap(yaw2), wrap(yaw1)))
    return out


def room_pose(m1, d1, th1, m2, d2, th2, rotation, mount, slack=0.0):
    """The circle intersection in front of both walls whose heading change between the two
    sightings agrees with the robot's rotation; heading from the second marker's bearing."""
    cands = [(k, c) for k, c in enumerate(room_candidates(m1, d1, th1, m2, d2, th2, mount, slack))
             if _in_front(m1, c[0], c[1]) and _in_front(m2, c[0], c[1])]
    if not cands:
        raise PoseError("neither circle intersection is in front of both markers")
    if rotation is None:
        if len(cands) > 1:
            raise PoseError("two positions fit; the rotation between the sightings is needed")
        return cands[0]
    return min(cands, key=lambda kc: abs(wrap(kc[1][2] - kc[1][3] - rotation)))


def room_turn(place, detection, pattern, camera, mount, calibration=None):
    """The turn (rad, CCW > 0) that brings the room's second marker into view after its first
    sighting: from where the robot would stand on the first marker's normal line at the measured
    range. A hint (the robot may be off that line), so the caller searches on if it misses."""
    cal = calibration if calibration is not None else ThesisCalibration.from_camera(camera)
    d, theta, _ = thesis_sighting(detection, pattern, cal)
    x, y, yaw = hallway_pose(place.marker, d, theta, mount)
    m2 = place.second_marker
    return wrap(math.atan2(m2.y - y, m2.x - x) - yaw - mount.yaw)


def _propagate(f, params, sigmas):
    """Covariance of f(params) = (x, y, yaw) from independent parameter σ (central differences)."""
    params = np.asarray(params, float)
    jac = np.zeros((3, len(params)))
    for k, s in enumerate(sigmas):
        step = np.zeros(len(params))
        step[k] = 1e-6
        diff = np.array(f(params + step)) - np.array(f(params - step))
        diff[2] = wrap(diff[2])
        jac[:, k] = diff / 2e-6
    return jac @ np.diag(np.square(sigmas)) @ jac.T


def _thesis_pose(place, detection, pattern, mount, cal, second):
    check_detection(detection, pattern)
    d1, th1, det1 = thesis_sighting(detection, pattern, cal)
    sd, sb = cal.sigma_distance, cal.sigma_bearing
    details = {"trigger": det1}
    if place.kind == "hallway":
        x, y, yaw = hallway_pose(place.marker, d1, th1, mount)
        cov = _propagate(lambda p: hallway_pose(place.marker, p[0], p[1], mount), [d1, th1],
                         [sd, sb])
        # The arc-centre assumption hides where on the arc the robot is; the thesis's shared-σ
        # bivariate normal (§3.4.2) gives the across-normal direction the same σ.
        t = np.array([-math.sin(place.marker.yaw), math.cos(place.marker.yaw)])
        cov[:2, :2] += sd ** 2 * np.outer(t, t)
    else:
        if second is None or place.second_marker is None:
            raise PoseError("the thesis's room model needs the second marker's sighting")
        check_detection(second.detection, second.pattern)
        d2, th2, det2 = thesis_sighting(second.detection, second.pattern, cal)
        details["second"] = det2
        m1, m2 = place.marker, place.second_marker
        k, (x, y, yaw, _) = room_pose(m1, d1, th1, m2, d2, th2, second.rotation, mount,
                                      slack=3 * math.sqrt(2) * sd)

        def pose(p):
            return room_candidates(m1, p[0], p[1], m2, p[2], p[3], mount, slack=math.inf)[k][:3]
        cov = _propagate(pose, [d1, th1, d2, th2], [sd, sb, sd, sb])
        details["second_distance"], details["second_bearing"] = d2, th2
    return PoseEstimate(x, y, yaw, covariance_6x6(cov), d1, th1, "thesis", details)


# -- PnP --------------------------------------------------------------------------------------

def _robot_from_solution(rvec, tvec, marker, mount):
    """(q = [x, y, yaw, marker z, pitch offset 0], camera position in the marker frame) of a
    PnP solution: its heading and position, its tilt dropped (the refinement fits an upright
    robot)."""
    import cv2
    r_cm, _ = cv2.Rodrigues(rvec)
    cam_m = -r_cm.T @ np.asarray(tvec, float).ravel()
    r_wm = marker_axes(marker)
    r_wb = r_wm @ r_cm.T @ mount.rotation.T  # base orientation in the map
    yaw = math.atan2(r_wb[1, 0], r_wb[0, 0])
    cam_w = r_wm @ cam_m  # relative to the marker centre
    base = cam_w - _rz(yaw) @ mount.translation
    # with the marker's height unknown, the camera's (the mount's) fixes it
    mz = marker.z if marker.z is not None else mount.z - cam_w[2]
    return np.array([marker.x + base[0], marker.y + base[1], yaw, mz, 0.0]), cam_m


def _tilted(mount, offset):
    """The mount pitched `offset` (rad) more than it is told."""
    return dataclasses.replace(mount, pitch=mount.pitch + offset) if offset else mount


def _residual(q, pts_m, scene, marker, camera, mount, sigma_px):
    """The reprojection residuals (px) of pose q, and the pitch prior's (in pixel units)."""
    px = project_marker(pts_m, marker, q[3], q[:3], camera, _tilted(mount, q[4])) - scene
    return np.append(px.ravel(), sigma_px / MOUNT_PITCH_SIGMA * q[4])


# _refine stops when an iteration lowers the cost by less than this share of it (the pose then
# moves by a few µm a step: 3e-6 m and 1e-6 rad in the fits measured)
SETTLED_COST = 1e-11


# the generator of a turn about the robot's y axis (the mount's pitch): d R_y(p) / dp = R_y(p) G
_PITCH_GENERATOR = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])


def _jacobian(q, pts_m, marker, camera, mount, sigma_px):
    """d _residual / d q (all five columns), from the projection's own derivatives (OpenCV's,
    by each point's camera coordinates) and the pose's: one projection instead of the ten a
    numeric Jacobian takes."""
    import cv2
    tilted = _tilted(mount, q[4])
    rot, rz = tilted.rotation, _rz(q[2])
    world = np.array([marker.x, marker.y, q[3]]) + np.asarray(pts_m, float) @ marker_axes(
        marker).T
    offset = world - np.array([q[0], q[1], 0.0])
    base = offset @ rz
    cam = (base - tilted.translation) @ rot
    _, dpx = cv2.projectPoints(cam, np.zeros(3), np.zeros(3), camera.K, camera.distortion)
    by_point = dpx[:, 3:6].reshape(-1, 2, 3)  # d pixel / d camera coordinates (the tvec's)
    drz = np.array([[-rz[1, 0], -rz[0, 0], 0.0], [rz[0, 0], -rz[1, 0], 0.0], [0.0, 0.0, 0.0]])
    optical = dataclasses.replace(mount, yaw=0.0, pitch=0.0).rotation
    d_rot = rot @ optical.T @ _PITCH_GENERATOR @ optical
    n = len(cam)
    d_cam = np.empty((n, 3, 5))
    d_cam[:, :, 0] = np.broadcast_to(-rz[0] @ rot, (n, 3))
    d_cam[:, :, 1] = np.broadcast_to(-rz[1] @ rot, (n, 3))
    d_cam[:, :, 2] = offset @ drz @ rot
    d_cam[:, :, 3] = np.broadcast_to(rz[2] @ rot, (n, 3))
    d_cam[:, :, 4] = (base - tilted.translation) @ d_rot
    jac = np.zeros((2 * n + 1, 5))
    jac[:-1] = (by_point @ d_cam).reshape(2 * n, 5)
    jac[-1, 4] = sigma_px / MOUNT_PITCH_SIGMA
    return jac


def _refine(q0, pts_m, scene, marker, camera, mount, free_z, sigma_px, iterations=20):
    """Gauss-Newton on the reprojection of all inlier points over q = (x, y, yaw, marker z,
    the camera's pitch beyond the mount's): marker z only when the library leaves it unknown,
    the pitch always, held near the mount's by a prior of MOUNT_PITCH_SIGMA. Without the pitch
    a mount tilted by a fraction of a degree moves the marker up the image, which an upright
    robot can only explain by a range the marker's size contradicts; the fit then settles
    that by turning along the arc round the marker, where foreshortening is flat (0.3° of
    pitch: 10-20° of heading from 6 m). Returns q, the residuals and their Jacobian (the
    prior's row last)."""
    free = [0, 1, 2] + ([3] if free_z else []) + [4]

    def residual(q):
        return _residual(q, pts_m, scene, marker, camera, mount, sigma_px)

    q = np.array(q0, float)
    res = residual(q)
    for _ in range(iterations):
        jac = _jacobian(q, pts_m, marker, camera, mount, sigma_px)[:, free]
        delta, *_ = np.linalg.lstsq(jac, -res, rcond=None)
        while True:  # halve steps that do not lower the cost
            trial = q.copy()
            trial[free] += delta
            r_new = residual(trial)
            if r_new @ r_new <= res @ res or np.max(np.abs(delta)) < 1e-12:
                break
            delta /= 2
        settled = r_new @ r_new >= (1 - SETTLED_COST) * (res @ res)
        q, res = trial, r_new
        # 1e-7 m / rad is far below any error that counts: a finer stop only spends iterations
        # to the cap. Far from the points (a residual that is not zero) Gauss-Newton closes in
        # only about 4 times per step: once the cost no longer falls by SETTLED_COST, the step
        # is microns
        if np.max(np.abs(delta)) < 1e-7 or settled:
            break
    return q, res, jac


def _arc_rotate(q, marker, delta):
    """The pose q = (x, y, yaw, marker z, pitch offset) turned by delta about the marker's
    centre: the marker keeps its range and bearing."""
    c, s = math.cos(delta), math.sin(delta)
    p = np.array([marker.x, marker.y]) + np.array([[c, -s], [s, c]]) @ (q[:2] - [marker.x,
                                                                                 marker.y])
    return np.array([p[0], p[1], q[2] + delta, *q[3:]])


def _arc_covariance(cov, q, cost, sigma, pts_m, scene, marker, camera, mount, sigma_px):
    """Widen the linearised covariance where a small marker leaves it wrong.

    Range and bearing are well fixed, the position along the arc around the marker (and with it
    the heading) poorly, and the cost along that arc is far from quadratic. So: walk the arc
    both ways (rotating the robot about the marker keeps range and bearing) to where the cost
    has risen by σ² (Δχ² = 1) and take the wider side as the along-arc σ if it beats the linear
    one; then add the arc's sagitta s²/2ρ (variance 3σ_s⁴/4ρ² for s ~ N(0, σ_s²)) along the
    radius, which the straight ellipse misses.
    """
    radial = np.array([q[0] - marker.x, q[1] - marker.y])
    rho = float(np.hypot(*radial))
    radial /= rho
    tangent = np.array([-radial[1], radial[0]])
    var_s = float(tangent @ cov[:2, :2] @ tangent)
    step = math.sqrt(var_s) / rho / 2

    def residual(t):
        return _residual(t, pts_m, scene, marker, camera, mount, sigma_px)

    def rise(delta):
        # the cost on the arc with the camera's pitch fitted anew (one Gauss-Newton step: the
        # residuals are nearly linear in it), as the fit would: the pitch's freedom widens the
        # arc, and holding it would understate that
        t = _arc_rotate(q, marker, delta)
        r = residual(t)
        step = np.array([0, 0, 0, 0, 1e-6])
        j = (residual(t + step) - residual(t - step)) / 2e-6
        t[4] -= (j @ r) / (j @ j)
        r = residual(t)
        return float(r @ r) - cost

    width = 0.0
    for sign in (1.0, -1.0):
        prev, k = 0.0, 1
        for k in range(1, 25):  # out to 12 linear σ
            now = rise(sign * k * step)
            if now >= sigma ** 2:
                break
            prev = now
        frac = min(1.0, (sigma ** 2 - prev) / max(now - prev, 1e-300))
        width = max(width, (k - 1 + frac) * step * rho)
    arc = np.array([tangent[0], tangent[1], 1.0 / rho])  # (x, y, yaw) per metre of arc
    cov = cov + max(0.0, width ** 2 - var_s) * np.outer(arc, arc)
    var_s = max(var_s, width ** 2)
    cov[:2, :2] += 0.75 * var_s ** 2 / rho ** 2 * np.outer(radial, radial)
    return cov


def survey_sigma(marker):
    """(σx, σy, σyaw) of a library marker's pose: its `sigma:` when surveyed, else
    SURVEY_SIGMA's."""
    s = marker.sigma
    if s is None:
        return SURVEY_SIGMA[0], SURVEY_SIGMA[0], SURVEY_SIGMA[1]
    return s.x, s.y, s.yaw


def _model_covariance(radial, rho, in_map, survey=None):
    """The (x, y, yaw) covariance of what the pixels leave out, for a robot `rho` from the
    marker in the unit direction `radial` (from the marker): of its pose relative to what the
    camera sees, or (in_map) of its pose in the map, the marker surveyed to `survey`
    (survey_sigma)."""
    tangent = np.array([-radial[1], radial[0]])
    arc = np.array([*(rho * tangent), 1.0])  # turning about the marker by one radian
    range_sigma = RANGE_SIGMA_MODEL[0] + RANGE_SIGMA_MODEL[1] * rho
    cov = range_sigma ** 2 * np.outer([*radial, 0.0], [*radial, 0.0])
    turn = INCIDENCE_SIGMA_MODEL ** 2
    if in_map:
        sx, sy, syaw = survey
        cov += np.diag([sx ** 2, sy ** 2, BEARING_SIGMA_MODEL ** 2])
        turn += syaw ** 2
    return cov + turn * np.outer(arc, arc)


def marker_sighting(pose, marker, mount):
    """(distance, bearing) of the marker's centre seen from a robot at pose (x, y, yaw): the
    horizontal distance from the camera, the bearing from its forward axis (left positive)."""
    cam = np.asarray(pose[:2], float) + (_rz(pose[2]) @ mount.translation)[:2]
    to_marker = np.array([marker.x, marker.y]) - cam
    return (float(np.hypot(*to_marker)),
            wrap(math.atan2(to_marker[1], to_marker[0]) - pose[2] - mount.yaw))


def picture_in_map(corners, size_m, pose, camera, mount):
    """(x, y, range) of a flat picture's centre in the map, seen at `corners` (frame pixels,
    TL TR BR BL) from a robot at `pose`: planar PnP on its four corners at its physical size
    (w, h), the camera placed by the pose and the mount; range from the camera (m)."""
    import cv2
    w, h = size_m
    ok, _, tvec = cv2.solvePnP(marker_corners(SimpleNamespace(width=w, height=h)),
                               np.asarray(corners, float).reshape(4, 2), camera.K,
                               camera.distortion, flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        return None
    base = mount.to_base(np.asarray(tvec, float).reshape(1, 3))[0]
    x, y = np.asarray(pose[:2], float) + (_rz(pose[2]) @ base)[:2]
    return float(x), float(y), float(np.linalg.norm(tvec))


def _same_pose(a, b):
    return np.hypot(a[0] - b[0], a[1] - b[1]) < 0.01 and abs(wrap(a[2] - b[2])) < 1e-3


def _pnp_pose(place, detection, pattern, camera, mount, sigma_px):
    import cv2
    check_detection(detection, pattern)
    marker = place.marker
    corners = np.asarray(detection.corners, float).reshape(4, 2)
    _, rvecs, tvecs, _ = cv2.solvePnPGeneric(marker_corners(pattern), corners, camera.K,
                                             camera.distortion, flags=cv2.SOLVEPNP_IPPE)
    pts_m = marker_points(detection, pattern)
    scene = np.asarray(detection.scene_points, float).reshape(-1, 2)
    free_z = marker.z is None
    modes = []  # distinct refined minima: (cost, q, residuals, Jacobian)
    for rvec, tvec in zip(rvecs, tvecs):
        q0, cam_m = _robot_from_solution(rvec, tvec, marker, mount)
        # only a camera behind the marker's plane is ruled out: a solution that tilts the robot
        # is refined all the same (the refinement stands it upright), for the right one may be
        # it (a half-hidden trigger; docs/pose_estimation.md, step 2)
        if cam_m[2] >= 0:
            continue
        q, res, jac = _refine(q0, pts_m, scene, marker, camera, mount, free_z, sigma_px)
        if _in_front(marker, q[0], q[1]) and not any(_same_pose(q, m[1]) for m in modes):
            modes.append((float(res @ res), q, res, jac))
    if not modes:
        raise PoseError("no PnP solution puts an upright robot in front of the marker")
    modes.sort(key=lambda m: m[0])
    cost, best, res, jac = modes[0]
    dof = max(1, len(res) - jac.shape[1])
    sigma = max(sigma_px, math.sqrt(cost / dof))  # measured scatter, never below the nominal

    # Several poses may explain the image about equally well: publish their likelihood-weighted
    # mean and the covariance covering them all (moment matching), so amcl spreads its
    # particles over every one and the scan chooses.
    weights = np.exp(-(np.array([m[0] for m in modes]) - cost) / (2 * sigma ** 2))
    weights /= weights.sum()
    offsets = np.array([[m[1][0] - best[0], m[1][1] - best[1], wrap(m[1][2] - best[2])]
                        for m in modes])
    mean = best[:3] + weights @ offsets
    cov = np.zeros((3, 3))
    for w, (c, q, _, j), off in zip(weights, modes, offsets):
        ci = sigma ** 2 * np.linalg.pinv(j.T @ j)[:3, :3]
        d = off - (mean - best[:3])
        cov += w * (_arc_covariance(ci, q, c, sigma, pts_m, scene, marker, camera, mount,
                                    sigma_px) + np.outer(d, d))
    x, y, yaw = float(mean[0]), float(mean[1]), wrap(float(mean[2]))
    radial = np.array([x - marker.x, y - marker.y])
    rho = float(np.hypot(*radial))
    view_cov = cov + _model_covariance(radial / rho, rho, in_map=False)
    cov += _model_covariance(radial / rho, rho, in_map=True, survey=survey_sigma(marker))

    distance, bearing = marker_sighting(best, marker, mount)
    incidence = abs(wrap(best[2] + mount.yaw + bearing + math.pi - marker.yaw))
    if incidence > MAX_INCIDENCE:
        raise PoseError("the marker is seen edge-on")
    # the marker's height is free only without a library z: its σ is then the best mode's
    z_sigma = sigma * math.sqrt(np.linalg.pinv(jac.T @ jac)[3, 3]) if free_z else 0.0
    details = {"rms_px": math.sqrt(2 * cost / len(res)), "sigma_px": sigma,
               "marker_z": float(best[3]), "marker_z_sigma": float(z_sigma),
               "camera_pitch": float(mount.pitch + best[4]), "incidence": incidence,
               "view_covariance": covariance_6x6(view_cov),
               "modes": [{"x": float(q[0]), "y": float(q[1]), "yaw": float(q[2]),
                          "weight": float(w)} for w, (_, q, _, _) in zip(weights, modes)]}
    return PoseEstimate(x, y, yaw, covariance_6x6(cov), distance, bearing, "pnp", details)


def estimate_pose(place, detection, pattern, camera, mount, model=DEFAULT_MODEL, calibration=None,
                  second=None, sigma_px=0.5):
    """The robot's pose in the map from the trigger `detection` of `place`'s marker.

    pattern: the trigger's library Pattern (its physical size); camera: CameraModel (PnP, and
    the thesis model's default calibration); mount: CameraMount; calibration: a
    ThesisCalibration for model='thesis' (default: the one the camera implies); second: a
    SecondSighting of the room marker (the thesis's room model needs it; PnP does not);
    sigma_px: nominal pixel noise of the matched points (PnP covariance floor).
    """
    if model == "pnp":
        fits = getattr(detection, "pnp_fits", None)  # a TriggerDetection's, fitted once
        if fits is None:
            return _pnp_pose(place, detection, pattern, camera, mount, sigma_px)
        key = (place.marker, camera.fx, camera.fy, camera.cx, camera.cy,
               tuple(camera.distortion), dataclasses.astuple(mount), sigma_px)
        if key not in fits:
            try:
                fits[key] = _pnp_pose(place, detection, pattern, camera, mount, sigma_px)
            except PoseError as e:
                fits[key] = e
        if isinstance(fits[key], PoseError):
            raise fits[key]
        return fits[key]
    if model == "thesis":
        if mount.pitch:
            raise ValueError("the thesis's model needs a level camera (mount pitch 0)")
        cal = calibration if calibration is not None else ThesisCalibration.from_camera(camera)
        return _thesis_pose(place, detection, pattern, mount, cal, second)
    raise ValueError(f"unknown pose model {model!r}; expected one of {', '.join(MODELS)}")


def synthetic_detection(marker, pattern, pose, camera, mount, points_px, size_px, noise_px=0.0,
                        rng=None, visible_only=True):
    """A TriggerDetection-like object of `pattern` (image size_px = (W, H)) seen from `pose`:
    points_px (Nx2, pattern px) projected exactly, plus Gaussian noise; the homography is fitted
    to the (noisy) points as the matcher would. For tests, benchmarks and calibration samples."""
    import cv2
    pp = np.asarray(points_px, float).reshape(-1, 2)
    w, h = size_px
    box = np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])
    scale = np.array([pattern.width / w, pattern.height / h])

    def to_marker(p):
        return np.column_stack([(p - [w / 2.0, h / 2.0]) * scale, np.zeros(len(p))])
    sp = project_marker(to_marker(pp), marker, marker.z, pose, camera, mount)
    if noise_px:
        sp = sp + (rng if rng is not None else np.random.default_rng(0)).normal(0, noise_px,
                                                                              sp.shape)
    if visible_only:
        inside = ((sp[:, 0] >= 0) & (sp[:, 0] < camera.width) & (sp[:, 1] >= 0)
                  & (sp[:, 1] < camera.height))
        pp, sp = pp[inside], sp[inside]
    if len(pp) >= 4:
        hom, _ = cv2.findHomography(pp, sp, 0)
    else:
        hom = None
    if hom is None:  # too few or degenerate points: keep the exact geometry so checks can say why
        hom, _ = cv2.findHomography(box, project_marker(to_marker(box), marker, marker.z, pose,
                                                        camera, mount), 0)
    corners = cv2.perspectiveTransform(box.reshape(-1, 1, 2), hom).reshape(4, 2)
    return SimpleNamespace(id=pattern.id, homography=hom, corners=corners, pattern_points=pp,
                           scene_points=sp, n_matches=len(pp), n_inliers=len(pp))
