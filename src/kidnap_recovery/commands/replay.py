"""`kidnap_recovery replay --bag BAG --library LIB --map MAP`: the recovery on a bag's frames.

Runs what the recovery node runs on each camera frame of a recorded bag (trigger, recognition,
pose from the marker, scan check and refinement with the scan nearest in time), with the
bag's camera_info and TF, and compares each recovered pose with the localizer's pose at the
frame's stamp (TF map -> base, else amcl_pose) — the reference on a real robot — and with the
truth when the bag has it (a simulator recording). Prints one line per frame and a summary;
--out DIR also writes frames.csv, summary.json and map.png. Exit 1 when no frame recovered.
"""
import csv
import json
import math
import os
import time

from ..errors import InputError
from .evaluate import _positive

CSV_FIELDS = ("stamp", "status", "place", "x", "y", "yaw", "reference_x", "reference_y",
              "reference_yaw", "reference_error_m", "reference_error_deg", "truth_x", "truth_y",
              "truth_yaw", "truth_error_m", "truth_error_deg", "time_s", "reason")


def add_parser(sub):
    p = sub.add_parser("replay", help="run the recovery on every frame of a bag, against the "
                                      "localizer's pose recorded with it",
                       description=__doc__.split("\n\n")[0] + " " + __doc__.split("\n\n")[1])
    p.add_argument("--bag", required=True, help="rosbag with camera images, camera_info, TF "
                                                "(and /scan, /amcl_pose)")
    p.add_argument("--library", required=True, help="library YAML")
    p.add_argument("--map", required=True, help="map_server YAML the robot localized against")
    p.add_argument("--topic", help="image topic (default /camera/image_raw, else "
                                   "/camera/image_raw/compressed)")
    p.add_argument("--every", type=_positive, default=1, metavar="N",
                   help="every N-th frame only (default 1)")
    p.add_argument("--pose-model", choices=("thesis", "pnp"), default=None,
                   help="pose from the trigger (default: config/recovery.yaml's, as the node)")
    p.add_argument("--out", metavar="DIR", help="write frames.csv, summary.json and map.png")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def run(args):
    from ..gridmap import GridMap
    from ..library import Library
    from ..policy.params import RecoveryParams
    from ..ros.bag import first_checked, read_frames

    frames = first_checked(read_frames(args.bag, image_topic=args.topic, every=args.every))
    library = Library.load(args.library)
    gridmap = GridMap.load(args.map)
    params = RecoveryParams.load()
    if args.out:
        try:
            os.makedirs(args.out, exist_ok=True)
        except OSError as e:
            raise InputError(f"{args.out}: cannot create the directory: {e.strerror}") from None
    replayer = Replayer(library, gridmap, params, args.pose_model or params.node.pose_model)
    rows = []
    for frame in frames:
        row = replayer.replay(frame)
        rows.append(row)
        if not args.json:
            print(frame_line(row), flush=True)
    summary = summarize(rows, args.bag)
    if args.out:
        write_outputs(args.out, rows, summary, gridmap)
    print(json.dumps(summary, indent=2) if args.json else summary_text(summary))
    return 0 if summary["recovered"] else 1


class Replayer:
    """The recovery node's Recoverer, remade only when the bag's camera or mount changes."""

    def __init__(self, library, gridmap, params, pose_model):
        self.library, self.gridmap, self.params = library, gridmap, params
        self.pose_model = pose_model
        self.key, self.recoverer, self.recognizer = None, None, None

    def _recoverer(self, camera, mount):
        from ..recovery import Recoverer

        key = (camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy,
               tuple(camera.distortion), mount.x, mount.y, mount.z, mount.yaw, mount.pitch)
        if key != self.key:
            p = self.params
            self.recoverer = Recoverer(self.library, camera, mount, self.gridmap,
                                       pose_model=self.pose_model,
                                       min_confidence=p.publish.min_confidence,
                                       min_scan_agreement=p.publish.min_scan_agreement,
                                       threshold=p.node.vote_threshold,
                                       recognizer=self.recognizer)
            self.recognizer = self.recoverer.recognizer  # the library described once
            self.key = key
        return self.recoverer

    def replay(self, frame):
        """One CSV row: the recovery's outcome on the frame and its errors."""
        recoverer = self._recoverer(frame.camera, frame.mount)
        t0 = time.perf_counter()  # the recovery's time, as the node's: the library described once
        result = recoverer.recover(frame.image, frame.scan)
        row = {"stamp": round(frame.stamp, 6), "status": result.status,
               "place": result.place or result.candidate, "reason": result.reason,
               "time_s": round(time.perf_counter() - t0, 4)}
        pose = None
        if result.ok:
            pose = (result.pose.x, result.pose.y, result.pose.yaw)
            row.update(x=pose[0], y=pose[1], yaw=pose[2])
        for name, ref in (("reference", frame.robot_pose), ("truth", frame.truth_pose)):
            if ref is None:
                continue
            row.update({f"{name}_x": ref[0], f"{name}_y": ref[1], f"{name}_yaw": ref[2]})
            if pose is not None:
                row[f"{name}_error_m"] = math.hypot(pose[0] - ref[0], pose[1] - ref[1])
                row[f"{name}_error_deg"] = abs(math.degrees(math.remainder(pose[2] - ref[2],
                                                                           2 * math.pi)))
        return row


def frame_line(row):
    head = f"t={row['stamp']:.3f} s  {row['status']:15s}"
    if row.get("x") is None:
        return f"{head} {row['reason']}"
    text = (f"{head} place {row['place']}  ({row['x']:.2f}, {row['y']:.2f}, "
            f"{math.degrees(row['yaw']):.1f}°)")
    for name, label in (("reference", "localizer"), ("truth", "truth")):
        if row.get(f"{name}_error_m") is not None:
            text += (f"  vs {label} {row[f'{name}_error_m']:.3f} m "
                     f"{row[f'{name}_error_deg']:.2f}°")
    return text


def _errors(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None]
    if not values:
        return None
    return {"mean": sum(values) / len(values), "max": max(values), "n": len(values)}


def summarize(rows, bag):
    statuses = {}
    for r in rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    times = [r["time_s"] for r in rows]
    return {"bag": bag, "frames": len(rows), "recovered": statuses.get("recovered", 0),
            "statuses": statuses,
            "places": sorted({r["place"] for r in rows if r.get("x") is not None}),
            "reference_error_m": _errors(rows, "reference_error_m"),
            "reference_error_deg": _errors(rows, "reference_error_deg"),
            "truth_error_m": _errors(rows, "truth_error_m"),
            "truth_error_deg": _errors(rows, "truth_error_deg"),
            "frames_without_reference": sum(r.get("reference_x") is None for r in rows),
            "time_per_frame_s": sum(times) / len(times) if times else None}


def summary_text(s):
    lines = [f"{s['recovered']} of {s['frames']} frames recovered ("
             + ", ".join(f"{k} {v}" for k, v in sorted(s["statuses"].items())) + ")"]
    if s["places"]:
        lines.append("places: " + ", ".join(s["places"]))
    for name, label in (("reference", "the localizer"), ("truth", "the truth")):
        m, d = s[f"{name}_error_m"], s[f"{name}_error_deg"]
        if m is not None:
            lines.append(f"against {label}: position {m['mean']:.3f} m mean, {m['max']:.3f} m "
                         f"max; heading {d['mean']:.2f}° mean, {d['max']:.2f}° max "
                         f"({m['n']} poses)")
    if s["frames_without_reference"]:
        lines.append(f"{s['frames_without_reference']} frames without the localizer's pose "
                     "(no map -> odom TF or amcl_pose yet)")
    if s["time_per_frame_s"] is not None:
        lines.append(f"time per frame: {s['time_per_frame_s']:.3f} s")
    return "\n".join(lines)


def write_outputs(out, rows, summary, gridmap):
    import cv2

    from ..evaluation.report import plot_map
    from ..recovery import GROSS_ERROR_DEG, GROSS_ERROR_M

    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    with open(os.path.join(out, "frames.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: "" if r.get(k) is None else r[k] for k in CSV_FIELDS})
    # the map: the localizer's pose at each frame, the recovered pose joined to it
    records = [{"true_x": r["reference_x"], "true_y": r["reference_y"],
                "true_yaw": r["reference_yaw"], "est_x": r.get("x"), "est_y": r.get("y"),
                "est_yaw": r.get("yaw"),
                "outcome": "recovered" if r.get("x") is not None else "failure",
                "confidently_wrong": (r.get("reference_error_m") or 0) > GROSS_ERROR_M
                or (r.get("reference_error_deg") or 0) > GROSS_ERROR_DEG}
               for r in rows if r.get("reference_x") is not None]
    path = os.path.join(out, "map.png")
    if not cv2.imwrite(path, plot_map(gridmap, records, reference="localizer's pose",
                                     wrong=f"over {GROSS_ERROR_M:g} m or {GROSS_ERROR_DEG:g} deg from it")):
        raise InputError(f"{path}: cannot write")
