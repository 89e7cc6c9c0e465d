"""Predicted views: where each laid-out object of each candidate place should appear in a frame.

    trigger detection ─► the robot's pose relative to the trigger's marker (PnP, geometry.py),
                         the same for every place of the trigger's branch
    for each place P with a layout, each of its objects o:
        the robot put at that relative pose in front of P's marker ─► o's corners in the frame
        (its outline), its size in px, the angle it is seen at, its distance, and a ray on the
        occupancy grid from the camera to it (the map, not the world, says what hides it)
        ─► testable, or not: out_of_view | occluded | too_small
        ─► the tolerance on the wall (metres) within which a match must land: 3 σ of how far
           the object's predicted place moves over the pose's 1-σ ellipse and of the survey of
           where it hangs relative to its marker, and a floor

The layout and the markers are surveyed on the map, each with its error (a library's `sigma:`,
else a tape measure's, geometry.SURVEY_SIGMA): the object's place relative to its marker is
off by both positions' errors and by the marker's facing turning the object's offset from it.
The pose relative to the marker is blind to these. In the realistic profile (markers surveyed
to 3 cm / 2°), a shared object 1.8 m from its marker landed 0.17 m from its true place's
prediction, beyond the pose's 0.15 m, and only the other holder kept it.

What hides an object is judged from every camera position the pose leaves open: the pose's
1-σ points, and the pose turned about the marker by ARC_PER_M × its distance either way. Far
from a small marker, its orientation, and so the robot's place on the arc about it, is the
least certain part of PnP (the marker keeps its range and bearing, so outlines barely move):
in Broun Hall at 9-10 m (seeds 1-5) it was off by 6-11° where its covariance claimed 2-4°,
put the camera in the hallway's wall and took every object, the place's own too, for hidden.

An object that cannot be tested from here neither confirms nor refutes its place (recognition.py).

What the map lacks may stand in front of an object too: a person, a trolley. Given the scan taken
with the frame, a testable view says how much of it is `covered`: the share of its width, seen
from the camera, behind laser returns at least IN_FRONT_M nearer than its wall, each return
widened by OBSTACLE_WIDEN_M to either side (the laser sees a person's legs, the camera their
body, a little wider). The laser cannot tell a person from a low box, so a return close to the
wall, where a box under a picture does not reach the camera's line to it, is not counted. A
miss of a covered object weighs that much less (recognition.py): the vote must not read a person
in front of B's fire extinguisher as its absence.
"""
import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Dict, NamedTuple, Optional, Tuple

import cv2
import numpy as np

from .geometry import PoseError, _arc_rotate, _rz, estimate_pose, marker_axes, marker_corners, \
    survey_sigma
from .library import WALL_CLEARANCE_CELLS
from .mapworld import wall_mask
from .policy.leg import endpoints

OUT_OF_VIEW, OCCLUDED, TOO_SMALL = "out_of_view", "occluded", "too_small"
MIN_IN_FRAME = 0.5  # fraction of the outline's area that must be in the frame...
MIN_SIDE_PX = 12.0  # shorter side of the outline below this: too small to match
MAX_ANGLE = math.radians(75)  # beyond it an object is edge-on: too small in effect
MIN_TOLERANCE_M = 0.15  # a match may land this far from its predicted centre whatever the pose
CAMERA_CLEARANCE = 0.5  # m: the rays for occlusion start this far from the camera
MIN_IN_FRAME_PX = 150.0 ** 2  # ... or this many pixels of it (a door close by)
ARC_PER_M = math.radians(1.2)  # the arc about the marker occlusion is judged over, per metre
# another copy of the trigger in the frame is explained by a marker predicted this close to it
# (on the wall, at the copy's scale): well under the spacing of markers sharing a pattern, and
# well over where a far PnP puts a neighbour
COPY_TOLERANCE_M = 1.0
COPY_DEPTH_RATIO = 2.0  # ... at a depth within this factor of the one its size says
# a place whose trigger, taken for the one seen, stands the robot farther than this from the
# map's floor over the whole spread of the pose is no candidate (its σ points and arc carry the
# pose's error; this, the robot's own size and a SLAM map's ragged edge)
FLOOR_TOLERANCE_M = 0.5
IN_FRONT_M = 0.75  # a laser return this much nearer than an object's wall may cover it
OBSTACLE_WIDEN_M = 0.1  # ... over its own width and this much to either side
COVER_BINS = 32  # the object's width seen from the camera, in this many bearings
# Standoff: the head-on view of a marker from which STANDOFF_IN_FRAME of each of its candidates'
# objects lies inside the frame, STANDOFF_EDGE of it left free at each edge (the pose's error
# moves them; a door needs not show its top to be found), searched from
# STANDOFF_RANGE_M[0] out to STANDOFF_RANGE_M[1] in STANDOFF_STEP_M steps; nearer than the first
# the objects beside a marker leave the frame, beyond the last they shrink
STANDOFF_EDGE = 0.08
STANDOFF_IN_FRAME = 0.8
STANDOFF_RANGE_M = (2.0, 6.0)
STANDOFF_STEP_M = 0.25


@dataclass(frozen=True)
class Standoff:
    """A head-on view of the marker seen (ViewPredictor.standoff): where the robot would stand,
    and the marker, in the robot's frame (base_footprint) when the frame was taken (m; x ahead,
    y left), the standoff's distance from the marker (m), and the camera's yaw on the robot
    (rad): the robot heads its camera, not itself, at the marker."""

    marker: Tuple[float, float]
    position: Tuple[float, float]
    distance: float
    camera_yaw: float

    @property
    def away(self):
        """How far the robot stands from the standoff (m)."""
        return math.hypot(*self.position)


@dataclass
class PredictedView:
    place: str
    object: str
    corners: np.ndarray  # 4x2 px: the object's TL, TR, BR, BL (as its photo's)
    wall_to_px: np.ndarray  # 3x3 homography: metres on the object's plane (centre 0, x right,
    #                         y down) -> frame px
    px_per_m: float  # the object's mean scale in the frame
    size_px: float  # sqrt of its outline's area
    angle: float  # between its normal and the ray to the camera (rad)
    distance: float  # camera -> object centre (m)
    tolerance_m: float  # on the wall, how far from its centre a match may land
    visible: float = 1.0  # the fraction of its outline inside the frame
    status: Optional[str] = None  # None: testable; else OUT_OF_VIEW, OCCLUDED or TOO_SMALL
    covered: float = 0.0  # the share of its width behind obstacles the laser sees (docstring)

    @property
    def testable(self):
        return self.status is None

    @functools.cached_property
    def frame_box(self):
        """Its outline's bounding box in the frame (x0, y0, x1, y1), found once: every region
        described in the frame glances at it (matching.ViewRegion's companions)."""
        (x0, y0), (x1, y1) = self.corners.min(axis=0), self.corners.max(axis=0)
        return x0, y0, x1, y1

    @functools.cached_property
    def px_to_wall(self):
        """wall_to_px's inverse, inverted once (V_binary checks many landings against it)."""
        return np.linalg.inv(self.wall_to_px)

    def to_dict(self):
        return {"predicted": self.status or "in_view", "size_px": round(self.size_px, 1),
                "angle_deg": round(math.degrees(self.angle), 1),
                "distance_m": round(self.distance, 2), "tolerance_m": round(self.tolerance_m, 3),
                "covered": round(self.covered, 2)}


@dataclass
class Sighting:
    """ViewPredictor.sighting(): the laid-out places, the robot relative to the reference
    marker (nominal, then its 1-σ points), the arc's ends, the marker's height, and the
    camera's mount as the fit found it (its pitch)."""

    places: list
    relative: list
    arc: list
    marker_z: Optional[float]
    mount: object
    # views already predicted, keyed by what they depend on (ViewPredictor.view): places laid
    # out alike (the same marker pose and slot, an object of the same size) share one
    views: dict = field(default_factory=dict)
    robots: dict = field(default_factory=dict)  # marker pose -> _Robot: once per marker
    obstacles: Optional[np.ndarray] = None  # the scan's returns in the robot's frame (N×2)


def _height(marker, pose, sighting):
    """A laid-out object's centre height: its own, else its marker's, else the marker's as the
    sighting's fit found it (a layout may leave z out)."""
    return (pose.z if pose.z is not None else
            marker.z if marker.z is not None else sighting.marker_z)


def _inside(lo, hi, span):
    """The share of each interval [lo, hi] inside `span` (lo, hi)."""
    return np.clip(np.minimum(hi, span[1]) - np.maximum(lo, span[0]), 0, None) / (hi - lo)


def _se2(x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def _se2_inverse(x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s, -c * x - s * y], [-s, c, s * x - c * y], [0.0, 0.0, 1.0]])


def _pose_of(m):
    return m[0, 2], m[1, 2], math.atan2(m[1, 0], m[0, 0])


def _in_frame(quad, width, height):
    """Pixels of the outline inside the frame."""
    frame = np.float32([[-0.5, -0.5], [width - 0.5, -0.5], [width - 0.5, height - 0.5],
                        [-0.5, height - 0.5]])
    inside, _ = cv2.intersectConvexConvex(quad.astype(np.float32), frame)
    return float(inside)


class ViewPredictor:
    """Predicts the views of a library's laid-out objects from a trigger detection.

    camera: CameraModel; mount: CameraMount; gridmap: GridMap for occlusion (None: nothing
    hides anything). pose_model: geometry's estimate_pose model for the relative pose.
    """

    def __init__(self, library, camera, mount, gridmap=None):
        self.library, self.camera, self.mount, self.gridmap = library, camera, mount, gridmap
        self._to_free_m = None
        # what hides an object: the map's walls as `world` makes them (dotted gaps closed,
        # specks left out), not every occupied cell: a SLAM map's chair leg, a 0.1 m speck on
        # the rays to Willow Garage's pictures, took them for hidden where they were in view
        self._walls = None if gridmap is None else _Walls.of(gridmap)

    def predict(self, detection, places) -> Optional[Dict[Tuple[str, str], PredictedView]]:
        """(place id, object id) -> PredictedView for every laid-out object of `places`; None
        when the detection gives no pose (then nothing can be predicted)."""
        sighting = self.sighting(detection, places)
        if sighting is None:
            return None
        return {(p.id, oid): self.view(sighting, p, oid) for p in sighting.places
                for oid in p.layout}

    def sighting(self, detection, places, scan=None) -> Optional["Sighting"]:
        """What every view of this detection shares: the robot's pose relative to the marker
        (PnP), its 1-σ points and the arc's ends, and the returns of `scan` (recovery.Scan, taken
        with the frame; None: nothing covers anything); None without a laid-out place or a pose.
        Views are then predicted one by one (view()), as recognition needs them."""
        laid = [p for p in places if p.layout]
        if not laid:
            return None
        pattern = self.library.triggers[detection.id]
        ref = laid[0]
        try:
            est = estimate_pose(ref, detection, pattern, self.camera, self.mount)
        except PoseError:
            return None
        # the camera as the fit found it (its pitch): the neighbours are seen by that camera
        seen_by = dataclasses.replace(self.mount, pitch=est.details.get("camera_pitch",
                                                                        self.mount.pitch))
        # where the neighbours appear depends on the pose relative to what the camera sees, not
        # on the marker's survey or the mount's yaw (geometry.estimate_pose)
        cov = np.asarray(est.details.get("view_covariance", est.covariance),
                         float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        # the robot relative to the reference marker, and its 1-σ spread (sigma points)
        vals, vecs = np.linalg.eigh(cov)
        offsets = [s * math.sqrt(max(v, 0.0)) * vecs[:, k] for k, v in enumerate(vals)
                   for s in (1.0, -1.0)]
        to_ref = _se2_inverse(ref.marker.x, ref.marker.y, ref.marker.yaw)
        rel = [to_ref @ _se2(est.x, est.y, est.yaw)]
        rel += [to_ref @ _se2(est.x + d[0], est.y + d[1], est.yaw + d[2]) for d in offsets]
        q = np.array([est.x, est.y, est.yaw, 0.0])
        arc = [to_ref @ _se2(*_arc_rotate(q, ref.marker, s * ARC_PER_M * est.distance)[:3])
               for s in (1.0, -1.0)]
        return Sighting(laid, rel, arc, est.details.get("marker_z", ref.marker.z), seen_by,
                        obstacles=None if scan is None else endpoints(scan)[0])

    def standoff(self, sighting: "Sighting", places) -> Optional[Standoff]:
        """The nearest head-on view of the marker (on its normal, STANDOFF_RANGE_M) from which
        every laid-out object of `places` is in the frame (STANDOFF_IN_FRAME of it, with
        STANDOFF_EDGE to spare), by the camera as the fit found it (its height and pitch); the
        farthest when none is. From far off or obliquely an object is small or foreshortened
        where a view like this one finds it (docs/thesis_deviations.md, "A trigger seen without
        a pose is approached head-on"). None without a laid-out place."""
        laid = [p for p in places if p.layout]
        if not laid:
            return None
        cam, mount = self.camera, sighting.mount
        # each object in its marker's frame: along the normal, its edges along the wall and up
        edges = []
        for p in laid:
            to_marker = _se2_inverse(p.marker.x, p.marker.y, p.marker.yaw)
            for oid, pose in p.layout.items():
                obj = self.library.objects[oid]
                n, lat, _ = to_marker @ (pose.x, pose.y, 1.0)
                z = _height(p.marker, pose, sighting)
                edges.append((n, lat - obj.width / 2, lat + obj.width / 2,
                              z - obj.height / 2, z + obj.height / 2))
        n, left, right, low, high = np.array(edges).T
        free_u = (STANDOFF_EDGE * cam.width, (1 - STANDOFF_EDGE) * cam.width)
        free_v = (STANDOFF_EDGE * cam.height, (1 - STANDOFF_EDGE) * cam.height)
        distance = STANDOFF_RANGE_M[1]
        for d in np.arange(STANDOFF_RANGE_M[0], STANDOFF_RANGE_M[1], STANDOFF_STEP_M):
            depth = d - n  # the camera faces the wall head-on from d along the normal
            if np.any(depth <= 0):
                continue
            # the camera's right is the marker frame's +y; up is up, tilted by the pitch
            u0, u1 = (cam.cx + cam.fx * e / depth for e in (left, right))
            v0, v1 = (cam.cy - cam.fy * np.tan(np.arctan2(z - mount.z, depth) + mount.pitch)
                      for z in (high, low))
            if np.all(_inside(u0, u1, free_u) * _inside(v0, v1, free_v) >= STANDOFF_IN_FRAME):
                distance = float(d)
                break
        to_robot = np.linalg.inv(sighting.relative[0])  # the reference marker's frame -> robot's
        # the robot's base behind its camera, both on the normal
        position = to_robot @ (distance + mount.x, mount.y, 1.0)
        marker = to_robot @ (0.0, 0.0, 1.0)
        return Standoff((float(marker[0]), float(marker[1])),
                        (float(position[0]), float(position[1])), distance, mount.yaw)

    def unexplained_copies(self, detection, copies, places) -> Dict[str, str]:
        """{place id: why} for each of `places` that cannot be the place whose marker
        `detection` is: taking it for that place's marker, more of the other copies of the
        pattern seen in the frame (`copies`, TriggerDetector.detect(copies=True)) fall where
        the map has no marker of that pattern (within COPY_TOLERANCE_M, and about as far:
        COPY_DEPTH_RATIO) than for the place that explains the most. A copy no place explains
        (a stray trigger where the library has none) rules nobody out. Two places sharing a
        trigger on one wall: the copy that is not the place's own, taken for it, puts the other
        copy in the bare wall beyond, and the place's objects, in view beside their real
        trigger, must not crown it with a pose shifted along the wall (Willow, seed 2, trial
        4). Needs no layout. Empty when there is no other copy or no pose."""
        if not copies or not places:
            return {}
        ref = places[0]
        pattern = self.library.triggers[detection.id]
        try:
            est = estimate_pose(ref, detection, pattern, self.camera, self.mount)
        except PoseError:
            return {}
        seen_by = dataclasses.replace(self.mount, pitch=est.details.get("camera_pitch",
                                                                        self.mount.pitch))
        marker_z = est.details.get("marker_z", ref.marker.z)
        rel = _se2_inverse(ref.marker.x, ref.marker.y, ref.marker.yaw) @ _se2(est.x, est.y,
                                                                              est.yaw)
        markers = np.array(sorted({(p.marker.x, p.marker.y, p.marker.yaw,
                                    p.marker.z if p.marker.z is not None else marker_z)
                                   for p in self.library.branch(detection.id)}))
        centres = np.array([c.centre for c in copies])
        # a copy's own pixels per metre (its size on the wall) turn the tolerance into pixels,
        # and say how far it is (seen obliquely it looks farther)
        ppm = np.sqrt([max(c.area, 1.0) / (pattern.width * pattern.height) for c in copies])
        reach, depth = COPY_TOLERANCE_M * ppm, self.camera.K[0, 0] / ppm
        missed = {}  # place -> the copies its surroundings have no marker for
        for place in places:
            m = place.marker
            pose = _pose_of(_se2(m.x, m.y, m.yaw) @ rel)
            # its own marker is the copy taken for it, not another
            others = markers[np.hypot(markers[:, 0] - m.x, markers[:, 1] - m.y) > 1e-6]
            predicted, z = self._marker_centres(others, pose, seen_by)
            missed[place.id] = [k for k in range(len(copies)) if not (
                (np.hypot(*(predicted - centres[k]).T) <= reach[k])
                & (z > depth[k] / COPY_DEPTH_RATIO) & (z < depth[k] * COPY_DEPTH_RATIO)).any()]
        # a copy no place explains is a stray (a trigger where the library has none): it tells
        # no place apart
        fewest = min(len(v) for v in missed.values())
        return {pid: (f"another {detection.id} in view at ({centres[v[0]][0]:.0f}, "
                      f"{centres[v[0]][1]:.0f}) px where {pid}'s surroundings have none")
                for pid, v in missed.items() if len(v) > fewest}

    def off_the_floor(self, sighting, places) -> Dict[str, str]:
        """{place id: why} for each of `places` that would put the robot off the map's floor:
        taken for that place's marker, the trigger seen puts every robot position of the pose's
        spread (the nominal, its 1-σ points, the arc's ends: the module docstring) more than
        FLOOR_TOLERANCE_M from a free cell, in a wall or beyond the map. With many places on one
        trigger (a building marked by the planner: 188 in Willow Garage's) most of them stand
        the robot in a wall; their objects need not be looked for. Empty without a map."""
        if self.gridmap is None:
            return {}
        to_free = self._to_free()
        grid = self.gridmap
        refuted, why = {}, {}  # why: marker pose -> the verdict (places may share a marker)
        for place in places:
            m = place.marker
            if (m.x, m.y, m.yaw) not in why:
                at = _se2(m.x, m.y, m.yaw)
                xy = np.array([_pose_of(at @ r)[:2] for r in sighting.relative + sighting.arc])
                row, col = grid.world_to_cell(xy[:, 0], xy[:, 1])
                inside = grid.inside(row, col)
                gap = np.full(len(xy), np.inf)
                gap[inside] = to_free[row[inside], col[inside]]
                why[m.x, m.y, m.yaw] = (
                    f"the robot would stand {gap.min():.2f} m from the floor at "
                    f"({xy[0, 0]:.2f}, {xy[0, 1]:.2f})" if gap.min() > FLOOR_TOLERANCE_M else None)
            if why[m.x, m.y, m.yaw] is not None:
                refuted[place.id] = why[m.x, m.y, m.yaw]
        return refuted

    def _to_free(self):
        """Every cell's distance (m) to the nearest free cell of the map, computed once."""
        if self._to_free_m is None:
            not_free = np.where(self.gridmap.free, 0, 255).astype(np.uint8)
            self._to_free_m = cv2.distanceTransform(not_free, cv2.DIST_L2,
                                                    cv2.DIST_MASK_PRECISE) * self.gridmap.resolution
        return self._to_free_m

    def _marker_centres(self, markers, pose, mount):
        """The frame pixels (Nx2) of `markers` (rows x, y, yaw, z) seen by a camera on a robot at
        `pose` and their depths; NaN for those behind the camera or facing away from it."""
        cam = self._camera_position(pose)
        c = self._to_cameras(markers[None, :, [0, 1, 3]], [pose], mount)[0]
        seen = (c[:, 2] > 0.05) & ((cam[0] - markers[:, 0]) * np.cos(markers[:, 2])
                                   + (cam[1] - markers[:, 1]) * np.sin(markers[:, 2]) > 0)
        out = np.full((len(markers), 2), np.nan)
        if seen.any():
            out[seen] = self.camera.project(c[seen])
        return out, np.where(seen, c[:, 2], np.nan)

    def view(self, sighting, place, oid) -> PredictedView:
        """The predicted view of `place`'s laid-out object `oid` in this sighting."""
        return self.views(sighting, [(place, oid)])[0]

    def views(self, sighting, pairs):
        """The predicted views of (place, laid-out object id) `pairs` in this sighting, in
        order; those not predicted yet are predicted all at once: their outlines and pose
        spreads in one transform and projection (_outlines, _tolerances: with many places on
        one trigger, a view at a time was most of a recovery's prediction), and their occlusion
        in one pass (_hidden_all: the rays of every view)."""
        keys, pending = [], {}
        for place, oid in pairs:
            m, o, pattern = place.marker, place.layout[oid], self.library.objects[oid]
            z = _height(m, o, sighting)
            surveyed_m = layout_sigma(m, o)
            key = (m.x, m.y, m.yaw, o.x, o.y, o.yaw, z, pattern.width, pattern.height,
                   surveyed_m)
            keys.append(key)
            if key in sighting.views or key in pending:
                continue
            if (m.x, m.y, m.yaw) not in sighting.robots:  # the robot: once per marker
                at = _se2(m.x, m.y, m.yaw)
                poses = [_pose_of(at @ r) for r in sighting.relative]
                cameras = [self._camera_position(p) for p in
                           poses + [_pose_of(at @ r) for r in sighting.arc]]
                sighting.robots[m.x, m.y, m.yaw] = _Robot(
                    poses, cameras, _seen_from(sighting.obstacles, poses[0], cameras[0]))
            pending[key] = _Pending(place.id, oid, o, z, pattern, surveyed_m,
                                    sighting.robots[m.x, m.y, m.yaw])
        items = list(pending.values())
        outlines = self._outlines(items, sighting.mount)
        looked = [k for k, view in enumerate(outlines) if view.testable]
        hidden = self._hidden_all([(items[k].robot.cameras, items[k].o, items[k].pattern)
                                   for k in looked])
        seen = [k for k, occluded in zip(looked, hidden) if not occluded]
        for k in set(looked) - set(seen):
            outlines[k] = dataclasses.replace(outlines[k], status=OCCLUDED)
        tolerances = self._tolerances([items[k] for k in seen], [outlines[k] for k in seen],
                                      sighting.mount)
        for k, tolerance in zip(seen, tolerances):
            item = items[k]
            robot = item.robot
            outlines[k] = dataclasses.replace(
                outlines[k], tolerance_m=tolerance,
                covered=_covered(robot.seen, robot.cameras[0], item.o, item.pattern.width))
        sighting.views.update(zip(pending, outlines))
        return [dataclasses.replace(sighting.views[key], place=place.id, object=oid)
                for key, (place, oid) in zip(keys, pairs)]

    def _outlines(self, items, mount):
        """The views of `items` (_Pending) from their markers' nominal poses, before the
        occlusion test: OUT_OF_VIEW, TOO_SMALL, or testable with no tolerance yet."""
        if not items:
            return []
        cam = self.camera
        corners_m = np.array([marker_corners(it.pattern) for it in items])  # K x 4 x 3
        origin = np.array([(it.o.x, it.o.y, it.z) for it in items])
        axes = np.array([marker_axes(it.o) for it in items])
        poses = [it.robot.poses[0] for it in items]
        world = origin[:, None, :] + corners_m @ axes.transpose(0, 2, 1)
        cam_pts = self._to_cameras(world, poses, mount)
        centre_cam = self._to_cameras(origin[:, None, :], poses, mount)[:, 0]
        distance = np.linalg.norm(centre_cam, axis=1)
        normal = -axes[:, :, 2]  # the marker frame's Z points into the wall
        ray = np.array([self._camera_position(p) for p in poses]) - origin
        facing = np.einsum("ij,ij->i", ray, normal)
        angle = np.arccos(np.clip(facing / np.maximum(np.linalg.norm(ray, axis=1), 1e-9),
                                  -1.0, 1.0))
        ahead = (cam_pts[:, :, 2] > 0.05).all(axis=1) & (facing > 0)
        quads = np.zeros((len(items), 4, 2))
        if ahead.any():
            quads[ahead] = cam.project(cam_pts[ahead].reshape(-1, 3)).reshape(-1, 4, 2)
        views = []
        for k, it in enumerate(items):
            a, d = float(angle[k]), float(distance[k])
            if not ahead[k]:
                views.append(PredictedView(it.place, it.object, np.zeros((4, 2)), np.eye(3),
                                           0.0, 0.0, a, d, 0.0, 0.0, OUT_OF_VIEW))
                continue
            quad = quads[k]
            wall_to_px = cv2.getPerspectiveTransform(corners_m[k, :, :2].astype(np.float32),
                                                     quad.astype(np.float32))
            area = abs(cv2.contourArea(quad.astype(np.float32)))
            size_px = math.sqrt(area)
            ppm = size_px / math.sqrt(it.pattern.width * it.pattern.height)
            edges = np.linalg.norm(np.roll(quad, -1, axis=0) - quad, axis=1)
            status = None
            in_frame = _in_frame(quad, cam.width, cam.height)
            if in_frame < min(MIN_IN_FRAME * area, MIN_IN_FRAME_PX):
                status = OUT_OF_VIEW
            elif min(edges) < MIN_SIDE_PX or a > MAX_ANGLE:
                status = TOO_SMALL
            views.append(PredictedView(it.place, it.object, quad, wall_to_px, ppm, size_px, a,
                                       d, 0.0, min(1.0, in_frame / area), status))
        return views

    def _to_cameras(self, world, poses, mount):
        """Map points (K x N x 3) in the optical frame of the camera (on `mount`), each set of N
        on a robot at its pose of `poses` (K of x, y, yaw)."""
        xy0 = np.array([(p[0], p[1], 0.0) for p in poses])
        rz = np.array([_rz(p[2]) for p in poses])
        return mount.to_camera((world - xy0[:, None, :]) @ rz).reshape(world.shape)

    def _camera_position(self, pose):
        return np.array([pose[0], pose[1], 0.0]) + _rz(pose[2]) @ self.mount.translation

    def _tolerances(self, items, views, mount):
        """For each of `items` (_Pending) and its testable view: 3 σ of where the object lands
        on the wall: the largest shift of its predicted centre over the pose's 1-σ points, read
        back through the nominal view, and its layout's σ relative to its marker; at least
        MIN_TOLERANCE_M."""
        if not items:
            return []
        centres = np.array([[(it.o.x, it.o.y, it.z)] for it in items])  # K x 1 x 3
        spread = [it.robot.poses[1:] for it in items]  # the 1-σ poses, as many for each
        n = len(spread[0])
        c = self._to_cameras(np.repeat(centres, n, axis=0),
                             [p for poses in spread for p in poses], mount).reshape(-1, n, 3)
        behind = (c[:, :, 2] <= 0.05).any(axis=1)  # the spread reaches behind: anything goes
        shift = np.zeros(len(items))
        if not behind.all():
            px = self.camera.project(c[~behind].reshape(-1, 3)).reshape(-1, n, 2)
            to_wall = np.linalg.inv(np.array([v.wall_to_px for v, b in zip(views, behind)
                                              if not b]))
            on_wall = np.concatenate([px, np.ones(px.shape[:2] + (1,))], axis=2) \
                @ to_wall.transpose(0, 2, 1)
            shift[~behind] = np.linalg.norm(on_wall[:, :, :2] / on_wall[:, :, 2:], axis=2).max(
                axis=1, initial=0.0)
        surveyed = np.array([it.surveyed_m for it in items])
        return np.where(behind, math.inf,
                        np.maximum(MIN_TOLERANCE_M, 3.0 * np.hypot(shift, surveyed))).tolist()

    def _hidden_all(self, items):
        """For each (cameras, o, pattern) of `items`: whether walls on the map stand between
        the camera and most of the object laid out at `o` (its two edges and its centre, taken
        just in front of its own wall), seen from every camera position of the pose's spread:
        an uncertain pose hides nothing it might not. The first CAMERA_CLEARANCE metres of a
        ray are not looked at: a robot stands in free space, and a camera estimated inside a
        wall is the pose's error, not a wall."""
        grid = self.gridmap
        if grid is None or not items:
            return [False] * len(items)
        front = (WALL_CLEARANCE_CELLS + 1) * grid.resolution
        targets, cams = [], []
        for cameras, o, pattern in items:
            normal = np.array([math.cos(o.yaw), math.sin(o.yaw)])
            along = np.array([-normal[1], normal[0]])
            targets.append(np.array([np.array([o.x, o.y]) + normal * front
                                     + along * k * pattern.width for k in (-0.4, 0.0, 0.4)]))
            cams.append(np.array([cam[:2] for cam in cameras]))
        hidden = np.ones(len(items), bool)
        # the first camera alone first: most objects are seen from it, and then that is all
        for first in (True, False):
            rest = np.flatnonzero(hidden)
            groups = [cams[i][:1] if first else cams[i][1:] for i in rest]
            if not len(rest):
                break
            start = np.vstack([np.repeat(g, 3, axis=0) for g in groups])
            end = np.vstack([np.tile(targets[i], (len(g), 1)) for i, g in zip(rest, groups)])
            blocked = _blocked(grid, self._walls, start, end).reshape(-1, 3).sum(axis=1) < 2
            seen = np.maximum.reduceat(blocked, np.cumsum([0] + [len(g) for g in groups[:-1]]))
            hidden[rest[seen]] = False
        return hidden.tolist()


@dataclass
class _Pending:
    """A view ViewPredictor.views has still to predict: its object laid out at `o` (height z)
    and the robot's poses, cameras and laser returns (Sighting.robots) of its marker."""

    place: str
    object: str
    o: object
    z: float
    pattern: object
    surveyed_m: float
    robot: "_Robot"


class _Robot(NamedTuple):
    """Where the robot stands for one marker (Sighting.robots): its poses (nominal, then the
    1-σ points), its cameras' positions (those poses', then the arc's ends) and the laser's
    returns seen from the nominal pose."""

    poses: list
    cameras: list
    seen: object


def _seen_from(obstacles, pose, camera):
    """The laser's returns (`obstacles`, robot frame) as `camera` on a robot at `pose` sees
    them: their bearings (map frame), ranges, and half-widths seen from there; None without."""
    if obstacles is None or not len(obstacles):
        return None
    c, s = math.cos(pose[2]), math.sin(pose[2])
    rel = obstacles @ np.array([[c, s], [-s, c]]) + [pose[0] - camera[0], pose[1] - camera[1]]
    r = np.hypot(rel[:, 0], rel[:, 1])
    return np.arctan2(rel[:, 1], rel[:, 0]), r, np.arctan2(OBSTACLE_WIDEN_M, np.maximum(r, 1e-6))


def _covered(seen, camera, o, width):
    """The share of the width of the object laid out at `o` that the laser's returns (`seen`,
    _seen_from) stand in front of, seen from `camera` (the module docstring)."""
    if seen is None:
        return 0.0
    normal = np.array([math.cos(o.yaw), math.sin(o.yaw)])
    centre = np.array([o.x, o.y]) - camera[:2]
    half = 0.5 * width * np.array([-normal[1], normal[0]])
    toward = math.atan2(centre[1], centre[0])
    lo, hi = sorted(math.remainder(math.atan2(e[1], e[0]) - toward, math.tau)
                    for e in (centre - half, centre + half))
    if hi - lo <= 0:
        return 0.0
    bearings, r, widen = seen
    bearing = np.remainder(bearings - toward + math.pi, math.tau) - math.pi
    inside = (bearing + widen > lo) & (bearing - widen < hi)
    if not inside.any():
        return 0.0
    bearing, r, widen = bearing[inside], r[inside], widen[inside]
    # how far its wall is along each return's bearing (the wall faces the camera: centre·n < 0)
    along = -(np.cos(bearing + toward) * normal[0] + np.sin(bearing + toward) * normal[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        wall = np.where(along > 1e-6, -(centre @ normal) / along, np.inf)
    near = r < wall - IN_FRONT_M
    if not near.any():
        return 0.0
    bins = lo + (np.arange(COVER_BINS) + 0.5) * (hi - lo) / COVER_BINS
    shadow = np.abs(bins[:, None] - bearing[near]) <= widen[near]
    return float(shadow.any(axis=1).mean())


def _blocked(grid, walls, start, end):
    """For every ray from a row of `start` to the same row of `end`, whether `walls` (a
    _Walls of `grid`) has a wall on it past CAMERA_CLEARANCE, sampled every half cell exactly
    as one np.linspace per ray would. All rays at once, each skipping the samples its
    clearance from the walls proves wall-free: a sample in a cell whose centre lies d cells
    from the nearest wall cell's is more than d - sqrt(2) cells from any point of one, so
    the samples nearer than d - 2 cells are not looked at (most of a ray crosses open floor)."""
    span = np.array([math.sqrt(d @ d) for d in end - start])  # as np.linalg.norm, bit for bit
    looked = span > CAMERA_CLEARANCE
    blocked = np.zeros(len(span), bool)
    if not looked.any():
        return blocked
    start, end, span = start[looked], end[looked], span[looked]
    n = np.maximum(2, (span / (grid.resolution / 2)).astype(int))
    first = CAMERA_CLEARANCE / span
    dt = (1.0 - first) / (n - 1)
    step_cells = span * dt / grid.resolution  # between samples
    index = np.zeros(len(n), int)
    hit = np.zeros(len(n), bool)
    rays = np.arange(len(n))  # those still being followed
    while len(rays):
        i = index[rays]
        t = np.where(i == n[rays] - 1, 1.0, i * dt[rays] + first[rays])
        xs = start[rays, 0] + t * (end[rays, 0] - start[rays, 0])
        ys = start[rays, 1] + t * (end[rays, 1] - start[rays, 1])
        row, col = grid.world_to_cell(xs, ys)
        inside = grid.inside(row, col)
        wall = np.zeros(len(rays), bool)
        wall[inside] = walls.mask[row[inside], col[inside]]
        clear = np.zeros(len(rays))
        clear[inside] = walls.clearance[row[inside], col[inside]]
        hit[rays[wall]] = True
        index[rays] = i + np.maximum(1, np.floor((clear - 2.0) / step_cells[rays])).astype(int)
        rays = rays[~wall & (index[rays] < n[rays])]
    blocked[looked] = hit
    return blocked


@dataclass
class _Walls:
    """What hides a picture (mapworld.wall_mask) and each cell's distance in cells from the
    nearest wall cell, centre to centre (_blocked skips by it)."""

    mask: np.ndarray
    clearance: np.ndarray

    @classmethod
    def of(cls, grid):
        mask = wall_mask(grid)
        clearance = cv2.distanceTransform(np.where(mask, 0, 255).astype(np.uint8), cv2.DIST_L2,
                                          cv2.DIST_MASK_PRECISE)
        return cls(mask, clearance)


def layout_sigma(marker, o):
    """The σ (m) of where the layout pose `o` hangs relative to the library marker `marker`:
    both surveyed positions' errors, and the marker's facing error turning the offset between
    them (geometry.survey_sigma: a library's `sigma:`, else a tape measure's)."""
    mx, my, myaw = survey_sigma(marker)
    ox, oy, _ = survey_sigma(o)
    offset = math.hypot(o.x - marker.x, o.y - marker.y)
    return math.sqrt((mx ** 2 + my ** 2 + ox ** 2 + oy ** 2) / 2 + (offset * myaw) ** 2)
