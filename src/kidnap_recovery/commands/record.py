"""`kidnap_recovery record --world W --route ROUTE.yaml -o drive.bag`: a bag from the simulator.

Drives the simulated TurtleBot along the route's waypoints, localized by the built-in localizer,
and writes what `rosbag record /camera/image_raw /camera/camera_info /scan /tf /tf_static
/amcl_pose` of the real robot would hold, plus the simulator's truth on /ground_truth/pose
(geometry_msgs/PoseStamped in map, for scoring only). Offline: no ROS master.
"""

from ..errors import InputError
from .evaluate import _positive_number
from .render import resolution_arg


def add_parser(sub):
    p = sub.add_parser("record", help="drive the simulated robot along a route into a bag",
                       description=__doc__.split("\n\n")[0] + " " + __doc__.split("\n\n")[1])
    p.add_argument("--world", required=True, help="world file (config/<building>/world.yaml)")
    p.add_argument("--route", required=True, metavar="ROUTE.yaml",
                   help="waypoints (x, y[, yaw, pause]) in the map frame and a speed "
                        "(config/broun_hall/route.yaml)")
    p.add_argument("-o", "--output", required=True, metavar="OUT.bag", help="bag to write")
    p.add_argument("--map", help="map_server YAML the localizer uses (default: the world's own)")
    p.add_argument("--camera-hz", type=_positive_number, default=2.0, metavar="HZ",
                   help="camera frames per second (default 2; the scan is the laser's 10 Hz)")
    p.add_argument("--compressed", action="store_true",
                   help="JPEG /camera/image_raw/compressed (sensor_msgs/CompressedImage) instead "
                        "of raw /camera/image_raw (2.7 MB a 1280x720 frame)")
    p.add_argument("--jpeg-quality", type=int, default=90, metavar="Q",
                   help="JPEG quality 1-100 with --compressed (default 90)")
    p.add_argument("--resolution", type=resolution_arg, metavar="WxH",
                   help="camera video mode (default: the world's camera, 1280x720)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.set_defaults(func=run)


def run(args):
    from ..gridmap import GridMap
    from ..ros.bag import record
    from ..sim.drive import Route
    from ..sim.world import World

    if not 1 <= args.jpeg_quality <= 100:
        raise InputError(f"--jpeg-quality: expected 1-100, got {args.jpeg_quality}")
    world = World.load(args.world)
    route = Route.load(args.route)
    gridmap = GridMap.load(args.map) if args.map else None
    camera = world.camera_model(*args.resolution) if args.resolution else None
    summary = record(world, route, args.output, camera_hz=args.camera_hz,
                     compressed=args.compressed, seed=args.seed, gridmap=gridmap, camera=camera,
                     jpeg_quality=args.jpeg_quality)
    minutes = summary.simulated_s / 60.0
    print(f"{summary.path}: {summary.frames} frames, {summary.simulated_s:.1f} s simulated in "
          f"{summary.wall_s:.1f} s, {summary.size_bytes / 1e6:.1f} MB "
          f"({summary.size_bytes / 1e6 / max(minutes, 1e-9):.0f} MB per simulated minute)")
    print("topics: " + " ".join(summary.topics))
    return 0
