"""`kidnap_recovery recognize IMAGE --library LIB`: which library place does a photo show?

Runs trigger detection and the match-then-vote on one image; prints the place, its weight and
confidence, each tested object's report and the time taken. Exit 1 when no place is recognised.
With --bag BAG instead of IMAGE: the same on every (--every N-th) frame of the bag's image topic,
each with its stamp and the localizer's pose from the bag; exit 1 when no frame is recognised.
"""
import json
import math
import os

import cv2

from ..errors import InputError
from ..recognition import MIN_CONFIDENCE
from .evaluate import _positive  # the same positive-integer option


def add_parser(sub):
    p = sub.add_parser("recognize", help="recognise the place a photo shows (trigger + vote)",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("image", nargs="?", help="photo (PNG/JPEG)")
    p.add_argument("--bag", help="a rosbag instead of a photo: every frame of its image topic")
    p.add_argument("--topic", help="with --bag: the image topic (sensor_msgs/Image or "
                                   "CompressedImage; default /camera/image_raw, else "
                                   "/camera/image_raw/compressed)")
    p.add_argument("--every", type=_positive, default=1, metavar="N",
                   help="with --bag: every N-th frame only (default 1)")
    p.add_argument("--library", required=True, help="library YAML")
    p.add_argument("--threshold", type=float, metavar="W",
                   help="stop the vote only when the leader's weight is at least W")
    p.add_argument("--min-confidence", type=float, default=MIN_CONFIDENCE, metavar="C",
                   help="a winner below this place confidence is no recognition (default "
                        f"{MIN_CONFIDENCE:g}, as the recovery)")
    p.add_argument("--annotate", metavar="OUT.png",
                   help="write the annotated debug image (with --bag: a directory, one "
                        "frame_<stamp>.png a frame)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args):
    from ..library import Library
    from ..recognition import Recognizer, annotate

    if (args.image is None) == (args.bag is None):
        raise InputError("expected an IMAGE or --bag BAG (one of them)")
    if args.bag is None and (args.topic is not None or args.every != 1):
        raise InputError("--topic and --every need --bag")
    if args.threshold is not None and not 0 < args.threshold <= 1:
        raise InputError(f"--threshold: expected a weight in (0, 1], got {args.threshold}")
    if not 0 <= args.min_confidence <= 1:
        raise InputError(f"--min-confidence: expected a confidence in [0, 1], got "
                         f"{args.min_confidence}")
    if args.bag is not None:
        return run_bag(args)
    image = cv2.imread(args.image, cv2.IMREAD_COLOR) if os.path.isfile(args.image) else None
    if image is None:
        raise InputError(f"cannot read image: {args.image}")
    lib = Library.load(args.library)
    rec = Recognizer(lib, threshold=args.threshold,
                     min_confidence=args.min_confidence).recognize(image)
    if args.annotate and not cv2.imwrite(args.annotate, annotate(image, rec)):
        raise InputError(f"cannot write image: {args.annotate}")
    out = to_dict(rec)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(render(out))
    return 0 if rec.recognised else 1


def run_bag(args):
    """recognize on every frame of a bag: the same recognizer as for a photo, so a frame gives
    the answer its image saved as a PNG gives."""
    from ..library import Library
    from ..recognition import Recognizer, annotate
    from ..ros.bag import first_checked, read_frames

    bag_frames = first_checked(read_frames(args.bag, image_topic=args.topic, every=args.every))
    lib = Library.load(args.library)
    recognizer = Recognizer(lib, threshold=args.threshold, min_confidence=args.min_confidence)
    if args.annotate:
        try:
            os.makedirs(args.annotate, exist_ok=True)
        except OSError as e:
            raise InputError(f"{args.annotate}: cannot create the directory: {e.strerror}")
    frames, recognised, count = [], 0, 0
    for frame in bag_frames:
        rec = recognizer.recognize(frame.image)
        recognised += rec.recognised
        count += 1
        if args.annotate:
            out = os.path.join(args.annotate, f"frame_{frame.stamp:.3f}.png")
            if not cv2.imwrite(out, annotate(frame.image, rec)):
                raise InputError(f"cannot write image: {out}")
        d = {"stamp": round(frame.stamp, 6), "robot_pose": _pose(frame.robot_pose),
             "truth_pose": _pose(frame.truth_pose), **to_dict(rec)}
        if args.json:
            frames.append(d)
        else:
            print(frame_header(d))
            print("  " + render(d).replace("\n", "\n  "), flush=True)
    if args.json:
        print(json.dumps(frames, indent=2))
    else:
        print(f"{recognised} of {count} frames recognised")
    return 0 if recognised else 1


def _pose(pose):
    return None if pose is None else [round(float(v), 4) for v in pose]


def frame_header(d):
    pose = d["robot_pose"]
    where = ("localizer: unknown" if pose is None else
             f"localizer: ({pose[0]:.2f}, {pose[1]:.2f}, {math.degrees(pose[2]):.1f}°)")
    return f"t={d['stamp']:.3f} s  {where}"


def to_dict(rec):
    trig = None
    if rec.trigger is not None:
        trig = {"id": rec.trigger.id, "inliers": rec.trigger.n_inliers,
                "corners": rec.trigger.corners.round(2).tolist()}
    vote = rec.vote
    return {
        "place": rec.place.id if rec.place is not None else None,
        "best": vote.winner if vote else None,
        "weight": vote.weight if vote else 0.0,
        "confidence": vote.confidence if vote else 0.0,
        "stopped_early": vote.stopped_early if vote else False,
        "trigger": trig,
        "reports": [report_dict(r) for r in (vote.reports if vote else [])],
        "confirmations": [report_dict(r) for r in rec.confirmations],
        "timings_s": {k: round(v, 4) for k, v in rec.timings.items()},
    }


def report_dict(r):
    return {"object": r.object, "matched": r.matched, "confidence": r.confidence,
            "good": r.details.get("n_good"), "inliers": r.details.get("n_inliers"),
            "query_keypoints": r.details.get("n_query")}


def render(d):
    lines = []
    if d["trigger"] is None:
        lines.append("no trigger found")
    else:
        lines.append(f"trigger {d['trigger']['id']} ({d['trigger']['inliers']} inliers)")
        for r in d["reports"]:
            lines.append(report_line(r, "vote"))
        for r in d["confirmations"]:
            lines.append(report_line(r, "confirm"))
        if d["place"] is not None:
            lines.append(f"place {d['place']}: weight {d['weight']:.4f}, confidence "
                         f"{d['confidence']:.2%}" + (" (stopped early)" if d["stopped_early"]
                                                     else ""))
        elif d["best"] is not None:
            lines.append(f"not recognised: best {d['best']} at confidence {d['confidence']:.2%}"
                         + (", lost its lead on confirmation" if d["confirmations"] else ""))
        else:
            lines.append("not recognised: no place leads")
    t = d["timings_s"]
    lines.append("time: " + ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in t.items()))
    return "\n".join(lines)


def report_line(r, stage):
    return (f"  {stage:7s} {r['object']:20s} {'match  ' if r['matched'] else 'failure'} "
            f"R={r['confidence']:.4f}  good={r['good']} inliers={r['inliers']} "
            f"N_q={r['query_keypoints']}")
