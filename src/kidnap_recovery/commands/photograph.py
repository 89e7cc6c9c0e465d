"""`kidnap_recovery photograph`: the library's object photos, taken with the simulated camera.

For each library object, its picture in the world (the first labelled with the object's id) is
photographed as a person would for the library: 1-3 m in front (further if it would not fit
the frame), a few degrees off its normal, with the world's light and the camera's effects, then
rectified by its corners and cropped (sim/photograph.py). The photos are written to the
library's image paths (or, with --out, into DIR as <object>.png). Triggers and the room marker
are printed from their files: their library pictures stay those files. An object no spot in
front of it frames whole is said on stderr, and the others are still photographed (exit 2).
"""
import os
import sys

import cv2
import numpy as np

from ..errors import InputError
from .render import resolution_arg


def add_parser(subparsers):
    p = subparsers.add_parser("photograph", help="take the library's object photos in the "
                              "simulated world", description=__doc__)
    p.add_argument("--world", required=True, help="world file (config/<building>/world.yaml)")
    p.add_argument("--library", required=True, help="library file whose object photos to take")
    p.add_argument("--out", metavar="DIR",
                   help="write DIR/<object>.png instead of over the library's images")
    p.add_argument("--resolution", type=resolution_arg, metavar="WxH",
                   help="the camera's video mode (default: the world's camera)")
    p.add_argument("--seed", type=int, default=0, help="random seed (poses, noise, exposure)")
    p.set_defaults(func=run)


def run(args):
    from ..library import Library
    from ..sim.photograph import take
    from ..sim.world import World

    world = World.load(args.world)
    library = Library.load(args.library, check_images=False)
    camera = world.camera_model(*args.resolution) if args.resolution else world.camera
    pictures = {}
    for oid, pattern in library.objects.items():
        obj = next((o for o in world.objects if o.label == oid and o.texture), None)
        if obj is None:
            raise InputError(f"{args.library}: objects.{oid}: no picture labelled {oid!r} in "
                             f"{args.world}")
        if args.out is None and pattern.image is None:
            raise InputError(f"{args.library}: objects.{oid}: no image path to write (use "
                             "--out DIR)")
        pictures[oid] = (obj, pattern)
    if args.out:
        try:
            os.makedirs(args.out, exist_ok=True)
        except OSError as e:
            raise InputError(f"--out {args.out}: cannot create the directory ({e.strerror})") \
                from None
    sift = cv2.SIFT_create()
    unframed = []  # each object no spot frames whole: said, and the others still photographed
    for k, (oid, (obj, pattern)) in enumerate(pictures.items()):
        try:
            photo, (x, y, z), d, off = take(world, obj, np.random.default_rng([args.seed, k]),
                                            camera)
        except InputError as e:
            print(f"kidnap_recovery photograph: {e}", file=sys.stderr)
            unframed.append(oid)
            continue
        path = os.path.join(args.out, f"{oid}.png") if args.out else pattern.image
        try:
            ok = cv2.imwrite(path, photo)
        except cv2.error:
            ok = False
        if not ok:
            raise InputError(f"{path}: cannot write the photo of {oid}")
        n = len(sift.detect(cv2.cvtColor(photo, cv2.COLOR_BGR2GRAY)))
        print(f"{oid:22s} from ({x:.2f}, {y:.2f}, {z:.2f}), {d:.2f} m, {off:+.1f} deg off "
              f"axis: {photo.shape[1]}x{photo.shape[0]} px, {n} SIFT keypoints -> {path}")
    if unframed:
        raise InputError(f"{args.world}: {len(unframed)} of {len(pictures)} objects not "
                         f"photographed ({', '.join(unframed)}; above); the others' photos "
                         "are written")
    return 0
