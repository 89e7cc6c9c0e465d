"""`kidnap_recovery render`: the simulated camera's view (and optionally the scan) at a pose."""
import argparse
import math
import os

import cv2
import numpy as np

from ..errors import InputError


class OutputError(InputError):
    pass


def add_parser(subparsers):
    p = subparsers.add_parser("render", help="draw what the simulated camera sees at a pose",
                              description=__doc__)
    p.add_argument("--world", required=True, help="world file (config/<building>/world.yaml)")
    p.add_argument("--pose", required=True, type=_pose, metavar="X,Y,YAW",
                   help="base_footprint pose in the map: metres, metres, radians")
    p.add_argument("-o", "--output", required=True, help="image file to write (PNG, JPEG)")
    p.add_argument("--scan", metavar="PNG", help="also write a top-down picture of the scan")
    p.add_argument("--resolution", type=resolution_arg, metavar="WxH",
                   help="video mode, e.g. 1920x1080 (default: the world's camera)")
    p.add_argument("--clean", action="store_true",
                   help="no webcam effects (noise, blur, exposure, vignetting, JPEG)")
    p.add_argument("--seed", type=int, default=0, help="random seed of noise and exposure")
    p.set_defaults(func=run)


def _pose(text):
    try:
        x, y, yaw = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,YAW, got {text!r}") from None
    if not all(map(math.isfinite, (x, y, yaw))):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return x, y, yaw


def resolution_arg(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got {text!r}") from None
    if w <= 0 or h <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive size, got {text!r}")
    return w, h


def run(args):
    from ..sim.renderer import Renderer
    from ..sim.world import World

    world = World.load(args.world)
    camera = world.camera_model(*args.resolution) if args.resolution else world.camera
    rng = np.random.default_rng(args.seed)
    renderer = Renderer(world, camera=camera, rng=rng)
    img = renderer.render_clean(args.pose) if args.clean else renderer.render(args.pose)
    _write(args.output, img)
    if args.scan:
        from ..sim.scanview import draw_scan

        laser = world.laser
        ranges = laser.scan(world.segments, args.pose, rng=None if args.clean else rng)
        _write(args.scan, draw_scan(world.to_gridmap(), laser, args.pose, ranges))
    return 0


def _write(path, img):
    try:
        ok = cv2.imwrite(path, img)
    except cv2.error:
        ok = False
    if not ok:
        raise OutputError(f"{path}: cannot write (unknown image extension or directory "
                            f"{os.path.dirname(path) or '.'} not writable)")
