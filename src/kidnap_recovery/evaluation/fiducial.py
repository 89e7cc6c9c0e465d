"""The fiducial peer (issue 17): what a user would pick instead, on the very same frames.

One AprilTag (OpenCV's 36h11 dictionary, TAG_SIZE the black square's edge, a one-cell white
border around it) hangs below each place's trigger in an altered world, its id the place's
index in the library. Each frame of the `fiducial` campaign (kidnapped as `random`) goes to our
recovery and to the peer, in alternating order in one process, so the machine's noise hits both
alike. The peer is what aruco_detect and apriltag_ros do: detect the tags
(cv2.aruco.ArucoDetector, sub-pixel corners), take the largest, solve its pose
(cv2.SOLVEPNP_IPPE_SQUARE) with the camera model and mount the recovery is given, and put the
robot where the tag's known map pose says (surveyed with the same error as the library's
markers under the profile's survey part). It has no scan check.

Scores: the peer is "recovered" with a tag in view (at least 1 % of it in the frame, as a
trigger), "wrong_id" with a tag that is not in view or not in the building, "failure" with none.
Confidently wrong, for both: a wrong answer published (a wrong place the scan check let through,
a wrong id) or a pose more than CONFIDENTLY_WRONG (0.5 m or 10°) off, flipped poses included.
"""
import dataclasses
import math
import os
import time

import cv2
import numpy as np

from ..opencv_check import TAG_DETECTION, require_opencv
from ..pose2d import wrap
from .realistic import PARTS, surveyed_pose
from .scoring import RECOVERED_OUTCOME, WRONG_PLACE, angle_deg, stats
from .views import in_view, place_case, with_objects

TAG_SIZE = 0.16  # m, the tag's black square
TAG_CELLS = 8  # 6 x 6 data cells and a black border; the white border adds one cell a side
TAG_GAP = 0.05  # m between the trigger's bottom and the tag's picture
CONFIDENTLY_WRONG = (0.5, 10.0)  # m, degrees
BANDS = 2.0  # m, the distance bands of the report


def tag_dictionary():
    """The tags' ArUco dictionary; MissingDependency where OpenCV's ArUco API is older than 4.7."""
    require_opencv(TAG_DETECTION)
    return cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)


def tag_texture(asset_dir, tag_id, cell_px=16):
    """The tag's picture with its white border (a PNG in asset_dir)."""
    path = os.path.join(asset_dir, f"apriltag36h11_{tag_id}.png")
    if not os.path.isfile(path):
        os.makedirs(asset_dir, exist_ok=True)
        tag = cv2.aruco.generateImageMarker(tag_dictionary(), tag_id, TAG_CELLS * cell_px)
        cv2.imwrite(path, cv2.copyMakeBorder(tag, cell_px, cell_px, cell_px, cell_px,
                                             cv2.BORDER_CONSTANT, value=255))
    return path


def tags(world, library, asset_dir):
    """{tag id: its wall picture}, one below each place's trigger (above it, the camera at
    0.45 m would lose it within about 3 m). A tag is no place's object, so the kidnaps that
    see a place's trigger and objects are the random campaign's."""
    side = TAG_SIZE * (TAG_CELLS + 2) / TAG_CELLS
    out = {}
    for k, pid in enumerate(library.places):
        t = place_case(world, pid).target
        out[k] = dataclasses.replace(t, id=f"apriltag_{k}", label="apriltag", place=None,
                                     z=t.z - t.height / 2 - TAG_GAP - side / 2, width=side,
                                     height=side, texture=tag_texture(asset_dir, k), color=None)
    return out


def cases(world, library, asset_dir):
    """The random campaign's cases in the world with the tags hung."""
    tagged = with_objects(world, tags(world, library, asset_dir).values())
    return [place_case(tagged, pid) for pid in library.places]


class TagPeer:
    """Tag detection and PnP, as aruco_detect / apriltag_ros; poses of the base in the map."""

    def __init__(self, tag_poses, camera, mount):
        self.tag_poses, self.camera, self.mount = tag_poses, camera, mount
        dictionary = tag_dictionary()
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self.detector = cv2.aruco.ArucoDetector(dictionary, params)
        s = TAG_SIZE / 2
        self.square = np.array([[-s, s, 0], [s, s, 0], [s, -s, 0], [-s, -s, 0]], np.float64)

    def locate(self, image):
        """(tag id or None, base pose (x, y, yaw) or None, seconds)."""
        t0 = time.perf_counter()
        gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        corners, ids, _ = self.detector.detectMarkers(gray)
        if ids is None or len(ids) == 0:
            return None, None, time.perf_counter() - t0
        k = int(np.argmax([abs(cv2.contourArea(c.reshape(4, 2))) for c in corners]))
        tag_id = int(ids[k][0])
        pose = None
        if tag_id in self.tag_poses:
            ok, rvec, tvec = cv2.solvePnP(self.square, corners[k].reshape(4, 2).astype(np.float64),
                                          self.camera.K, self.camera.distortion,
                                          flags=cv2.SOLVEPNP_IPPE_SQUARE)
            if ok:
                pose = self._base_pose(self.tag_poses[tag_id], rvec, tvec)
        return tag_id, pose, time.perf_counter() - t0

    def _base_pose(self, tag, rvec, tvec):
        cam_tag = np.eye(4)
        cam_tag[:3, :3], cam_tag[:3, 3] = cv2.Rodrigues(rvec)[0], tvec.ravel()
        map_tag = np.eye(4)  # the tag's axes: x to its right, y up, z out of the wall
        map_tag[:3, :3] = np.column_stack([[*tag.right, 0.0], [0.0, 0.0, 1.0], [*tag.normal, 0.0]])
        map_tag[:3, 3] = (tag.x, tag.y, tag.z)
        map_base = map_tag @ np.linalg.inv(cam_tag) @ np.linalg.inv(self.mount.matrix)
        return (float(map_base[0, 3]), float(map_base[1, 3]),
                float(math.atan2(map_base[1, 0], map_base[0, 0])))


class SideBySide:
    """Our recoverer with the peer run on each frame it is given, the order alternating."""

    def __init__(self, ours, peer):
        self.ours, self.peer, self.frames, self.last = ours, peer, 0, None

    def recover(self, image, scan=None, around=()):
        self.frames += 1
        if self.frames % 2:
            self.last = self.peer.locate(image)
            return self.ours.recover(image, scan, around)
        result = self.ours.recover(image, scan, around)
        self.last = self.peer.locate(image)
        return result

    def __getattr__(self, name):  # recover_second and the rest are ours
        return getattr(self.ours, name)


def trials(ev, count):
    """The fiducial campaign's records: the random campaign's fields for our recovery and
    peer_* fields for the peer on the same frame."""
    # the cases the trials kidnap into (Evaluation.kidnap keeps them): their tagged world
    campaign_cases = ev._cases.setdefault("fiducial", ev.cases("fiducial"))
    world = campaign_cases[0].world
    tag_objects = {int(o.id.split("_")[1]): o for o in world.objects if o.label == "apriltag"}
    known = tag_objects  # the tags' map poses the peer is given
    if "survey" in ev.profile.parts:
        rng = np.random.default_rng([ev.seed, 17, PARTS.index("survey"), 1])
        known = {k: surveyed_pose(o, rng, ev.profile.sizes["survey"])
                 for k, o in tag_objects.items()}
    both = SideBySide(ev.recoverer(), TagPeer(known, ev.setup.camera, ev.setup.mount))
    renderer = ev.sim(world, "fiducial").renderer
    out = []
    for i in range(count):
        r = ev.trial("fiducial", i, both)
        truth = (r["true_x"], r["true_y"], r["true_yaw"])
        seen = {k for k, o in tag_objects.items()
                if in_view(renderer, renderer.world.segments, truth, o) >= 0.01}
        r.update(peer_scores(both.last, truth, seen))
        r["confidently_wrong"] = confidently_wrong(r)
        out.append(r)
    return out


def peer_scores(located, truth, seen):
    tag_id, pose, seconds = located
    out = {"peer_id": tag_id, "peer_time_s": seconds, "peer_position_error_m": None,
           "peer_heading_error_deg": None}
    if tag_id is None:
        out["peer_outcome"] = "failure"
    elif tag_id not in seen:
        out["peer_outcome"] = "wrong_id"
    else:
        out["peer_outcome"] = RECOVERED_OUTCOME if pose is not None else "failure"
    if pose is not None:
        out["peer_position_error_m"] = math.hypot(pose[0] - truth[0], pose[1] - truth[1])
        out["peer_heading_error_deg"] = angle_deg(wrap(pose[2] - truth[2]))
    out["peer_confidently_wrong"] = (out["peer_outcome"] == "wrong_id" or _off(
        out["peer_position_error_m"], out["peer_heading_error_deg"]))
    return out


def _off(position, heading):
    return position is not None and (position > CONFIDENTLY_WRONG[0]
                                     or heading > CONFIDENTLY_WRONG[1])


def confidently_wrong(r):
    """Our recovery's answer published and wrong: a wrong place, or a pose too far off."""
    return bool(r["published"] and (r["outcome"] == WRONG_PLACE or _off(
        r["position_error_m"], r["heading_error_deg"])))


def side_by_side(records):
    """summary.json's fiducial block: both methods' figures, overall and by distance band."""
    def figures(rows):
        ours = [r for r in rows if r["outcome"] == RECOVERED_OUTCOME]
        peer = [r for r in rows if r["peer_outcome"] == RECOVERED_OUTCOME]
        n = len(rows)
        return {
            "trials": n,
            "ours": {"recovered_rate": len(ours) / n if n else None,
                     "confidently_wrong": sum(r["confidently_wrong"] for r in rows),
                     "position_error_m": stats(r["position_error_m"] for r in ours),
                     "heading_error_deg": stats(r["heading_error_deg"] for r in ours)},
            "peer": {"detection_rate": len(peer) / n if n else None,
                     "wrong_ids": sum(r["peer_outcome"] == "wrong_id" for r in rows),
                     "confidently_wrong": sum(r["peer_confidently_wrong"] for r in rows),
                     "position_error_m": stats(r["peer_position_error_m"] for r in peer),
                     "heading_error_deg": stats(r["peer_heading_error_deg"] for r in peer)}}
    out = figures(records)
    ours_t = np.median([r["latency_s"] for r in records]) if records else None
    peer_t = np.median([r["peer_time_s"] for r in records]) if records else None
    out["time_per_frame_s"] = {"ours_p50": ours_t, "peer_p50": peer_t,
                               "ratio": ours_t / peer_t if records and peer_t else None}
    out["bands"] = {}
    for r in records:
        lo = BANDS * math.floor(r["trigger_distance_m"] / BANDS)
        out["bands"].setdefault(f"{lo:g}-{lo + BANDS:g}", []).append(r)
    out["bands"] = {k: figures(v) for k, v in sorted(out["bands"].items(),
                                                     key=lambda kv: float(kv[0].split("-")[0]))}
    return out


def report_section(block):
    """report.md's side-by-side table."""
    def f(v, fmt="{:.3f}"):
        return "–" if v is None else fmt.format(v)
    t = block["time_per_frame_s"]
    out = ["## Side by side: an AprilTag per place (aruco_detect / apriltag_ros)\n",
           f"The same {block['trials']} frames and poses (the random campaign's kidnaps, a 36h11 "
           f"tag of {TAG_SIZE:g} m below each trigger), given to both in alternating order. "
           f"Confidently wrong: a wrong place or tag id published, or a pose more than "
           f"{CONFIDENTLY_WRONG[0]:g} m or {CONFIDENTLY_WRONG[1]:g}° off. Time per frame (p50): "
           f"ours {f(t['ours_p50'])} s, the peer's {f(t['peer_p50'], '{:.4f}')} s, ratio "
           f"{f(t['ratio'], '{:.1f}')}.\n",
           "| distance (m) | trials | ours: recovered | ours: confidently wrong | ours: position "
           "error mean (m) | ours: heading error mean (°) | peer: detected | peer: wrong ids | "
           "peer: confidently wrong | peer: position error mean (m) | peer: heading error "
           "mean (°) |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, b in [("all", block)] + list(block["bands"].items()):
        o, p = b["ours"], b["peer"]
        out.append(f"| {name} | {b['trials']} | {f(o['recovered_rate'], '{:.1%}')} | "
                   f"{o['confidently_wrong']} | {f(o['position_error_m']['mean'])} | "
                   f"{f(o['heading_error_deg']['mean'], '{:.2f}')} | "
                   f"{f(p['detection_rate'], '{:.1%}')} | {p['wrong_ids']} | "
                   f"{p['confidently_wrong']} | {f(p['position_error_m']['mean'])} | "
                   f"{f(p['heading_error_deg']['mean'], '{:.2f}')} |")
    out.append("")
    return out
