"""`kidnap_recovery survey --bag BAG --library LIB -o SURVEYED.yaml`: the library's marker and
object poses from a localized drive.

Every trigger, room marker and library object the robot saw while localized is posed on the map
(PnP composed with the localizer's pose at the image's stamp) and each one's sightings are fitted
robustly (survey.py). Writes the library with the surveyed poses and their σ (library key
`sigma`), a report (per marker and object: sightings, σ, the correction; markers the library
lacks as new candidate places) and, with --map, the survey on the map as a PNG. Things seen
fewer than --min-sightings times keep the library's pose, each named on stderr. Exit 1 when no
marker could be surveyed. Offline: no ROS master.
"""
import os
import sys
import time

from ..errors import InputError
from ..survey import SurveyConfig
from .evaluate import _positive, _positive_number  # the same options


def add_parser(sub):
    p = sub.add_parser("survey", help="survey the library's marker and object poses from a bag",
                       description=__doc__.split("\n\n")[0] + " " + __doc__.split("\n\n")[1])
    p.add_argument("--bag", required=True, help="bag of a localized drive (rosbag record "
                   "/camera/image_raw /camera/camera_info /scan /tf /tf_static /amcl_pose)")
    p.add_argument("--library", required=True, help="library YAML whose places to survey")
    p.add_argument("-o", "--output", required=True, metavar="SURVEYED.yaml",
                   help="library to write, with the surveyed poses and their sigma")
    p.add_argument("--topic", help="image topic (default: /camera/image_raw, its compressed "
                                   "twin, or the bag's only image topic)")
    p.add_argument("--every", type=_positive, default=1, metavar="N",
                   help="survey every N-th image (default 1)")
    p.add_argument("--photos", metavar="DIR", help="write each marker's and object's best "
                   "sighting, rectified, as DIR/<place>_<what>.png")
    p.add_argument("--use-photos", action="store_true",
                   help="with --photos: the written library's pictures are those photos (each "
                        "trigger's, the room marker's and each object's best), not the user's")
    p.add_argument("--report", metavar="REPORT.yaml",
                   help="the report (default: SURVEYED.report.yaml beside the output)")
    p.add_argument("--map", help="map_server YAML the robot was localized on: each frame's "
                   "localizer pose is refined with its scan on it, and the survey plotted on it")
    p.add_argument("--plot", metavar="OUT.png",
                   help="the plot (with --map; default: SURVEYED.png beside the output)")
    p.add_argument("--poses", choices=("localizer", "truth"), default="localizer",
                   help="the robot's pose at each image: the localizer's from the bag (default) "
                        "or the simulator's truth (/ground_truth), to tell its error apart")
    p.add_argument("--world", help="the simulator's world the bag was recorded in: the report "
                   "gives each pose's error against its truth")
    defaults = SurveyConfig()
    p.add_argument("--min-sightings", type=_positive, default=defaults.min_sightings,
                   metavar="N", help="fewer sightings keep the library's pose (default "
                   f"{defaults.min_sightings})")
    p.add_argument("--max-distance", type=_positive_number, default=defaults.max_distance,
                   metavar="M", help=f"drop sightings farther (default {defaults.max_distance:g} "
                   "m)")
    p.add_argument("--max-robot-sigma", type=_positive_number, default=defaults.max_robot_sigma,
                   metavar="M", help="drop frames whose localizer position sigma is larger "
                   f"(default {defaults.max_robot_sigma:g} m)")
    p.set_defaults(func=run)


def run(args):
    import cv2

    from ..gridmap import GridMap
    from ..library import Library
    from ..ros.bag import read_frames  # rosbag imports rospy: only here, not in the core
    from ..survey import Surveyor, plot, world_truth, write

    lib = Library.load(args.library)
    grid = GridMap.load(args.map) if args.map else None
    truth = None
    if args.world:
        from ..sim.world import World
        truth = world_truth(World.load(args.world), lib)
    if args.use_photos and not args.photos:
        raise InputError("--use-photos: needs --photos (the directory to keep them in)")
    if args.plot and grid is None:
        raise InputError("--plot: needs --map (the survey is drawn on it)")
    config = SurveyConfig(min_sightings=args.min_sightings, max_distance=args.max_distance,
                          max_robot_sigma=args.max_robot_sigma)
    surveyor = Surveyor(lib, config, photos=args.photos is not None, gridmap=grid)
    t0, first, last = time.perf_counter(), None, None
    for frame in read_frames(args.bag, image_topic=args.topic, every=args.every):
        if args.poses == "truth":
            if frame.truth_pose is None:
                raise InputError(f"{args.bag}: --poses truth: no ground truth at "
                                 f"{frame.stamp:.3f} s (a bag from `kidnap_recovery record` "
                                 "has /ground_truth)")
            frame.robot_pose, frame.robot_covariance = frame.truth_pose, None
        surveyor.add(frame)
        first = frame.stamp if first is None else first
        last = frame.stamp
    result = surveyor.result()
    extra = {"bag": {"path": args.bag, "duration_s": round((last or 0) - (first or 0), 2),
                     "poses": args.poses},
             "survey_time_s": round(time.perf_counter() - t0, 2)}
    rep = write(lib, result, config, args.output, args.report, args.photos, truth, extra,
                args.use_photos)
    if grid is not None:
        plot_path = args.plot or os.path.splitext(args.output)[0] + ".png"
        if not cv2.imwrite(plot_path, plot(result, grid)):
            raise InputError(f"cannot write image: {plot_path}")
    for w in rep["warnings"]:
        print(f"kidnap_recovery survey: warning: {w}", file=sys.stderr)
    print(render(rep))
    markers = [e for e in result.estimates.values() if e.key in ("marker", "second_marker")]
    return 0 if any(e.surveyed for e in markers) else 1


def render(rep):
    """The report as a table: one row per thing surveyed or seen."""
    lines = [f"{rep['frames']} frames, {rep['frames_used']} localized and used; "
             f"{rep['survey_time_s']:.1f} s",
             f"{'place':<8}{'what':<20}{'seen':>5}{'used':>6}  {'sigma x,y,z cm':<16}"
             f"{'yaw°':>6}  {'correction cm, °':<18}{'error cm, °' if _has_error(rep) else ''}"]
    for e in rep["surveyed"] + rep["new_candidates"]:
        if not e["sightings"]:
            continue
        s = e.get("sigma")
        sig = (f"{100 * s['x']:.1f},{100 * s['y']:.1f},{100 * s['z']:.1f}" if s else "kept")
        yaw = f"{s['yaw_deg']:.2f}" if s else ""
        c = e.get("correction")
        corr = f"{100 * c['distance']:.1f}, {c['dyaw_deg']:+.2f}" if c else ""
        err = e.get("error")
        err = f"{100 * err['distance']:.1f}, {err['dyaw_deg']:+.2f}" if err else ""
        lines.append(f"{e['place']:<8}{e['what']:<20}{e['sightings']:>5}"
                     f"{e.get('used', 0):>6.1f}  {sig:<16}{yaw:>6}  {corr:<18}{err}")
    return "\n".join(lines)


def _has_error(rep):
    return any("error" in e for e in rep["surveyed"])
