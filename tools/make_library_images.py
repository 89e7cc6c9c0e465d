#!/usr/bin/env python3
"""Draw the Broun Hall library's pictures: config/broun_hall/{textures,images}/<id>.png.

textures/ hold each object's true appearance (the simulator paints them on its walls).
images/ hold the library's photos: the triggers and the room marker are printed from their
files, so their pictures are the files with exposure, gamma, blur and noise
(artwork.photograph); every other object is then photographed in the world as a person would
for the library, with the simulated camera (`kidnap_recovery photograph`, seed 0: 1-3 m off, a
few degrees off axis, the webcam's effects, rectified and cropped by hand). Deterministic: the
same files every run, so the output is committed. Sizes follow library.yaml's aspect ratios.

    python3 tools/make_library_images.py [--library config/broun_hall/library.yaml]
        [--world config/broun_hall/world.yaml]
"""
import argparse
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
from kidnap_recovery import artwork  # noqa: E402
from kidnap_recovery.cli import main as kidnap_recovery  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402

LONG_SIDE = {"door": 600}  # px; the rest use DEFAULT_LONG_SIDE
DEFAULT_LONG_SIDE = 480


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--library", default=os.path.join(here, "..", "config", "broun_hall",
                                                      "library.yaml"))
    ap.add_argument("--world", default=os.path.join(here, "..", "config", "broun_hall",
                                                    "world.yaml"),
                    help="the world whose pictures the objects' photos are taken of")
    args = ap.parse_args(argv)
    lib = Library.load(args.library, check_images=False)
    patterns = {**lib.triggers, "room_marker": lib.room_marker, **lib.objects}
    base = os.path.dirname(os.path.abspath(args.library))
    for d in ("textures", "images"):
        os.makedirs(os.path.join(base, d), exist_ok=True)
    for seed, (pid, draw) in enumerate(artwork.BROUN_HALL.items()):
        p = patterns[pid]
        w, h = artwork.pixel_size(p.width, p.height, LONG_SIDE.get(pid, DEFAULT_LONG_SIDE))
        tex = draw(w, h)
        photo = artwork.photograph(tex, np.random.default_rng(1000 + seed),
                                   geometric=pid not in artwork.PRINTED)
        cv2.imwrite(os.path.join(base, "textures", f"{pid}.png"), tex,
                    [cv2.IMWRITE_PNG_COMPRESSION, 9])
        cv2.imwrite(p.image, photo, [cv2.IMWRITE_PNG_COMPRESSION, 9])
        print(f"{pid:18s} {w}x{h}  {os.path.relpath(p.image, base)}")
    return kidnap_recovery(["photograph", "--world", args.world, "--library", args.library])


if __name__ == "__main__":
    sys.exit(main())
