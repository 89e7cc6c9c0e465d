"""Synthetic camera frames of a place, composed from the library's pictures.

A flat wall (mottled paint, a floor band, clutter) holds the trigger and the place's objects at
their sizes in metres and usual mounting heights; the whole wall is then seen through a random
perspective (a camera not square to it), and the frame gets blur, noise and an exposure change.
Objects are drawn from their textures (true appearance, config/<building>/textures/<id>.png)
when present, else from the library image itself. Deterministic in `seed`. Used by the unit
tests, bench/recognition.py and the README demo; the 3-D simulator lives in sim/.
"""
import os
from dataclasses import dataclass, field
from typing import Dict, Optional, Sequence

import cv2
import numpy as np

from . import artwork
from .matching import ImageError, pattern_outline, project

# centre height above the floor (m) of objects that do not stand on the floor
WALL_HEIGHT = {"fiducial_1": 1.2, "fire_alarm": 1.4, "poster_1": 1.5, "poster_2": 1.5}
DEFAULT_WALL_HEIGHT = 1.45
FLOOR_OBJECTS = ("door", "fire_extinguisher", "road_block", "chair_2", "turtlebot")
TRIGGER_HEIGHT = 1.2
MAX_GAP_M = 0.25  # between neighbours on the wall


def texture_path(pattern):
    """The object's true-appearance picture: textures/<id>.png beside images/, if it exists."""
    tex = os.path.join(os.path.dirname(os.path.dirname(pattern.image)), "textures",
                       f"{pattern.id}.png")
    return tex if os.path.isfile(tex) else pattern.image


def load_picture(pattern):
    img = cv2.imread(texture_path(pattern), cv2.IMREAD_COLOR)
    if img is None:
        raise ImageError(f"cannot read picture of '{pattern.id}': {texture_path(pattern)}")
    return img


@dataclass
class Scene:
    image: np.ndarray  # BGR
    place: Optional[str]
    corners: Dict[str, np.ndarray] = field(default_factory=dict)  # id -> 4x2 true outline, px


def compose(library, objects: Sequence[str], size=(1280, 720), seed=0, trigger=True,
            px_per_m=None, yaw_skew=0.25, blur=0.8, noise=3.0, distractors=2,
            extra_pictures: Sequence[np.ndarray] = (), place=None) -> Scene:
    """A frame showing `objects` (library object ids) beside the trigger.

    px_per_m: scale on the wall (default: the nearest view, at most 2.4 m of wall high, that
    shows every object). yaw_skew: up to this fraction of foreshortening across the frame.
    distractors: unrelated posters on the wall, wherever they fall.
    extra_pictures: further BGR pictures hung on the wall (e.g. non-library posters).
    """
    rng = np.random.default_rng(seed)
    w, h = size
    trig = next(iter(library.triggers.values()))
    widths = [library.objects[o].width for o in objects] + [0.5] * len(extra_pictures)
    ppm = px_per_m or fitting_px_per_m(trig.width, widths, size)
    wall = _wall(rng, w, h, ppm)
    corners = {}
    cx, cy = w / 2 + rng.uniform(-0.08, 0.08) * w, h * 0.42
    floor_y = cy + TRIGGER_HEIGHT * ppm
    items = []
    if trigger:
        items.append((trig.id, load_picture(trig), trig.width, trig.height, cx, cy))
    # objects alternate right and left of the trigger, each a gap away from the last
    right, left = cx + trig.width * ppm / 2, cx - trig.width * ppm / 2
    pictures = [(o, load_picture(library.objects[o]), library.objects[o].width,
                 library.objects[o].height) for o in objects]
    pictures += [(None, p, 0.5, 0.5 * p.shape[0] / p.shape[1]) for p in extra_pictures]
    pictures += [(None, artwork.poster(240, 340, int(rng.integers(1 << 30))), 0.45, 0.64)
                 for _ in range(distractors)]
    for i, (oid, pic, ow, oh) in enumerate(pictures):
        gap = rng.uniform(0.1, MAX_GAP_M) * ppm
        if i % 2 == 0:
            x = right + gap + ow * ppm / 2
            right = x + ow * ppm / 2
        else:
            x = left - gap - ow * ppm / 2
            left = x - ow * ppm / 2
        if oid in FLOOR_OBJECTS:
            y = floor_y - oh * ppm / 2
        else:
            y = floor_y - WALL_HEIGHT.get(oid, DEFAULT_WALL_HEIGHT) * ppm
        items.append((oid, pic, ow, oh, x, y))
    for oid, pic, ow, oh, x, y in items:
        quad = _paste(wall, pic, x, y, ow * ppm, oh * ppm)
        if oid is not None:
            corners[oid] = quad
    # the camera is not square to the wall: one side nearer than the other
    k = rng.uniform(-yaw_skew, yaw_skew)
    src = np.float32([[0, 0], [w, 0], [w, h], [0, h]])
    dst = np.float32([[0, h * max(0, k) / 2], [w, h * max(0, -k) / 2],
                      [w, h - h * max(0, -k) / 2], [0, h - h * max(0, k) / 2]])
    dst += rng.uniform(-0.02, 0.02, (4, 2)).astype(np.float32) * [w, h]
    H = cv2.getPerspectiveTransform(src, dst)
    frame = cv2.warpPerspective(wall, H, (w, h), flags=cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_REFLECT)
    corners = {oid: project(H, q) for oid, q in corners.items()}
    f = frame.astype(np.float32) * rng.uniform(0.8, 1.1)
    if blur > 0:
        f = cv2.GaussianBlur(f, (0, 0), blur)
    f += rng.normal(0, noise, f.shape)
    return Scene(np.clip(f, 0, 255).astype(np.uint8), place, corners)


def fitting_px_per_m(trigger_width, widths, size):
    """The largest scale at which at most 2.4 m of wall is seen high (floor to above a door)
    and the objects, laid out alternately right and left of the trigger, fit across."""
    w, h = size
    sides = [trigger_width / 2, trigger_width / 2]
    for i, ow in enumerate(widths):
        sides[i % 2] += MAX_GAP_M + ow
    # the trigger may sit up to 8 % of the width off centre
    return min(h / 2.4, (0.5 - 0.08) * w / max(sides))


def place_scene(library, place_id, **kw) -> Scene:
    """A frame of a library place: its trigger and all its objects."""
    return compose(library, library.places[place_id].objects, place=place_id, **kw)


def _wall(rng, w, h, ppm):
    paint = tuple(int(v) for v in rng.integers(170, 225, 3))
    wall = artwork.texture(rng, w, h, (paint, tuple(c - 20 for c in paint)), scale=40)
    floor = int(h * 0.42 + TRIGGER_HEIGHT * ppm)
    if floor < h:
        wall[floor:] = artwork.texture(rng, w, h - floor, ((90, 100, 110), (60, 70, 80)), 8)
        cv2.line(wall, (0, floor), (w, floor), (50, 50, 50), 3)
    # clutter: scuffs, switch plates, stickers, in small patches all over
    palette = [(120, 120, 120), (90, 90, 90), tuple(c - 40 for c in paint)]
    for _ in range(8):
        x, y = int(rng.integers(0, w - w // 8)), int(rng.integers(0, h - h // 8))
        artwork.shapes(wall, rng, 3, (x, y, x + w // 8, y + h // 8), palette)
    return wall


def _paste(canvas, picture, cx, cy, w, h):
    """Draw `picture` resized to w x h px centred at (cx, cy); returns its outline in canvas px."""
    outline = pattern_outline(*picture.shape[1::-1])
    x0, y0 = cx - w / 2, cy - h / 2
    dst = np.array([[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]], np.float64) - 0.5
    H = cv2.getPerspectiveTransform(outline.astype(np.float32), dst.astype(np.float32))
    ch, cw = canvas.shape[:2]
    # INTER_AREA-like quality when shrinking a lot: pre-shrink, then warp
    shrink = min(1.0, 2.0 * w / picture.shape[1])
    if shrink < 1.0:
        small = cv2.resize(picture, None, fx=shrink, fy=shrink, interpolation=cv2.INTER_AREA)
        H = H @ np.diag([picture.shape[1] / small.shape[1], picture.shape[0] / small.shape[0], 1])
        picture = small
    warped = cv2.warpPerspective(picture, H, (cw, ch), flags=cv2.INTER_LINEAR)
    mask = cv2.warpPerspective(np.full(picture.shape[:2], 255, np.uint8), H, (cw, ch))
    canvas[mask > 127] = warped[mask > 127]
    return dst


def main(argv=None):
    """`python3 -m kidnap_recovery.scenes --library LIB --place B -o frame.png`: write a frame."""
    import argparse

    from .library import Library

    ap = argparse.ArgumentParser(description="Write a synthetic camera frame of a library place.")
    ap.add_argument("--library", required=True, help="library YAML")
    ap.add_argument("--place", required=True, help="place id")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--size", default="1280x720", help="WxH in pixels (default 1280x720)")
    ap.add_argument("--px-per-m", type=float,
                    help="scale on the wall (default: the nearest view showing every object)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-trigger", action="store_true", help="leave the trigger out")
    args = ap.parse_args(argv)
    lib = Library.load(args.library)
    if args.place not in lib.places:
        ap.error(f"no place {args.place!r} in {args.library} (places: {', '.join(lib.places)})")
    parts = args.size.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        ap.error(f"--size: expected WxH, got {args.size!r}")
    size = (int(parts[0]), int(parts[1]))
    scene = place_scene(lib, args.place, size=size, px_per_m=args.px_per_m, seed=args.seed,
                        trigger=not args.no_trigger)
    if not cv2.imwrite(args.output, scene.image):
        ap.error(f"cannot write {args.output}")


if __name__ == "__main__":
    main()
