#!/usr/bin/env python3
"""Draw the Broun Hall library's pictures: config/broun_hall/{textures,images}/<id>.png.

textures/ hold each object's true appearance (the simulator paints them on its walls);
images/ hold the library's pictures: the printed markers' files (the trigger and the room
marker are printed from them: artwork.photograph's exposure, gamma, blur and noise only), and
the objects' photos taken with the simulated camera in the world (`kidnap_recovery photograph`,
seed 0: a person's frame from 1-3 m, a few degrees off axis, in the world's light, rectified by
its clicked corners and cropped). Deterministic: the same files every run, so the output is
committed. Sizes follow library.yaml's aspect ratios. The library's detectability cache is
measured again the next time the library is used (`kidnap_recovery library show LIBRARY
--camera config/broun_hall/camera.yaml` does it at once).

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
from kidnap_recovery.cli import main as cli  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402

LONG_SIDE = {"door": 600}  # px; the rest use DEFAULT_LONG_SIDE
DEFAULT_LONG_SIDE = 480


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    building = os.path.join(here, "..", "config", "broun_hall")
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--library", default=os.path.join(building, "library.yaml"))
    ap.add_argument("--world", default=os.path.join(building, "world.yaml"))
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
        cv2.imwrite(os.path.join(base, "textures", f"{pid}.png"), tex,
                    [cv2.IMWRITE_PNG_COMPRESSION, 9])
        print(f"{pid:18s} {w}x{h}  textures/{pid}.png")
        if pid in artwork.PRINTED:
            photo = artwork.photograph(tex, np.random.default_rng(1000 + seed), geometric=False)
            cv2.imwrite(p.image, photo, [cv2.IMWRITE_PNG_COMPRESSION, 9])
            print(f"{'':18s} {os.path.relpath(p.image, base)} (printed)")
    # the objects' photos, taken in the world the textures were just painted in
    return cli(["photograph", "--world", args.world, "--library", args.library, "--seed", "0"])


if __name__ == "__main__":
    sys.exit(main())
