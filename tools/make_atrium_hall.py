#!/usr/bin/env python3
"""Draw the Atrium Hall pictures: config/atrium_hall/{textures,images}/.

textures/<object>.jpg are the prints hung on the walls (what the simulator paints): real
photographs from scikit-image's bundled sample images (skimage.data), cropped to each object's
aspect ratio as a print shop would. images/<object>.jpg are the library's photos OF those prints,
made the way a person's photo of a print differs from the print file:
  - perspective: the print seen from 1.2-2 m, 4-12 degrees off its normal, a little tilted and
    rolled, with the wall around it;
  - crop margin: cropped by hand to an upright box a few per cent larger than the print (a strip
    of wall shows, unevenly on each side; the perspective is not undone);
  - white balance and exposure: per-channel gains, gain and gamma of another light;
  - optics and sensor: vignetting, lens blur, sensor noise, then JPEG.
The trigger and room marker are printed from their files, so their library pictures are those
files (exposure, blur and noise only, as tools/make_library_images.py does for Broun Hall): the
pose from the trigger relies on the picture's corners being the print's.

Deterministic: the same files every run, so the output is committed. scikit-image is a tools
dependency only (the package, its tests and its nodes never import it):

    python3 -m pip install -r requirements-tools.txt
    python3 tools/make_atrium_hall.py
    python3 tools/make_atrium_hall.py --survey   # how findable each bundled sample would be

--survey prints, for every photograph scikit-image bundles, what the library quality report
(`kidnap_recovery library show`) would say of it as a SURVEY_SIZE_M print: its photo's
keypoints, how far and how obliquely it is found, its warning. The library's objects were
chosen from it (docs/atrium_hall.md).
"""
import argparse
import os
import sys
import tempfile
import zlib

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from kidnap_recovery import artwork  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402

BASE = os.path.join(HERE, "..", "config", "atrium_hall")
LONG_SIDE = 512  # px of the prints' long side (the photos' too)
WALL_BGR = (200, 212, 218)  # the atrium's wall (world.yaml's wall_color, as BGR)
JPEG_QUALITY = 88
SAMPLE = {"cameraman": "camera"}  # object id -> skimage.data name, where they differ
# the photographs skimage.data bundles (no download), by their object ids
SURVEY = ("astronaut", "brick", "cameraman", "cell", "chelsea", "clock", "coffee", "coins",
          "colorwheel", "grass", "gravel", "horse", "hubble_deep_field", "immunohistochemistry",
          "logo", "microaneurysms", "moon", "page", "retina", "rocket", "text")
SURVEY_SIZE_M = (0.6, 0.5)


def sample(name):
    """A skimage.data image as 8-bit BGR."""
    from skimage import data  # a tools dependency: imported only here

    img = getattr(data, name)()
    if img.dtype == bool:  # a silhouette: black on white
        img = np.where(img, 0, 255).astype(np.uint8)
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, axis=2)
    if img.shape[2] == 4:  # RGBA: on white paper
        a = img[..., 3:].astype(np.float32) / 255.0
        img = (img[..., :3] * a + 255.0 * (1.0 - a)).astype(np.uint8)
    return np.ascontiguousarray(img[..., ::-1])


def photo_rng(oid):
    """The random draws of the photo of `oid`'s print: its own, whatever the library's order."""
    return np.random.default_rng([3000, zlib.crc32(oid.encode())])


def print_of(img, width_m, height_m):
    """The print: the photo centre-cropped to the object's aspect ratio, LONG_SIDE px."""
    h, w = img.shape[:2]
    aspect = width_m / height_m
    if w / h > aspect:
        cw, ch = int(round(h * aspect)), h
    else:
        cw, ch = w, int(round(w / aspect))
    x0, y0 = (w - cw) // 2, (h - ch) // 2
    out_w, out_h = artwork.pixel_size(width_m, height_m, LONG_SIDE)
    return cv2.resize(img[y0:y0 + ch, x0:x0 + cw], (out_w, out_h), interpolation=cv2.INTER_AREA)


def rotation(yaw, pitch, roll):
    cy, sy, cp, sp, cr, sr = (np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch),
                              np.cos(roll), np.sin(roll))
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
    rz = np.array([[cr, -sr, 0], [sr, cr, 0], [0, 0, 1]])
    return rz @ rx @ ry


def photo_of_print(tex, width_m, rng):
    """A hand-held photo of print `tex` (width_m wide) on its wall, cropped by hand."""
    h, w = tex.shape[:2]
    m_per_px = width_m / w
    # the wall around the print, lightly mottled, and the print on it
    pad = int(0.25 * max(w, h))
    wall = np.empty((h + 2 * pad, w + 2 * pad, 3), np.float32)
    wall[:] = WALL_BGR
    wall += 6.0 * (artwork.noise_field(rng, wall.shape[1], wall.shape[0], 40)[..., None] - 0.5)
    wall[pad:pad + h, pad:pad + w] = tex
    # the camera: 1.2-2 m away, off the print's normal by 4-12 degrees, tilted and rolled a bit
    distance = rng.uniform(1.2, 2.0)
    yaw = np.radians(rng.uniform(4, 12)) * rng.choice((-1, 1))
    pitch = np.radians(rng.uniform(1, 6)) * rng.choice((-1, 1))
    roll = np.radians(rng.uniform(-2.5, 2.5))
    r = rotation(yaw, pitch, roll)
    photo_w = int(1.35 * max(w, h))  # the print fills about three quarters of the frame
    f = 0.75 * photo_w * distance / (max(w, h) * m_per_px)

    def project(px):
        xyz = np.column_stack([(px[:, 0] - wall.shape[1] / 2) * m_per_px,
                               (px[:, 1] - wall.shape[0] / 2) * m_per_px, np.zeros(len(px))])
        cam = xyz @ r.T + [0, 0, distance]
        return f * cam[:, :2] / cam[:, 2:] + photo_w / 2

    wall_corners = np.float32([[0, 0], [wall.shape[1], 0], [wall.shape[1], wall.shape[0]],
                               [0, wall.shape[0]]])
    hom = cv2.getPerspectiveTransform(wall_corners, np.float32(project(wall_corners)))
    img = cv2.warpPerspective(wall, hom, (photo_w, photo_w), flags=cv2.INTER_AREA,
                              borderMode=cv2.BORDER_REPLICATE)
    # another light: white balance, exposure, gamma; the lens's vignetting and blur; noise
    balance = rng.uniform(0.88, 1.12, 3)
    img = np.clip(img / 255.0 * balance * rng.uniform(0.8, 1.15), 0, 1) ** rng.uniform(0.85, 1.2)
    yy, xx = np.mgrid[0:photo_w, 0:photo_w] / photo_w - 0.5
    img *= (1.0 - rng.uniform(0.1, 0.3) * (xx ** 2 + yy ** 2) / 0.5)[..., None]
    img = cv2.GaussianBlur(img * 255.0, (0, 0), rng.uniform(0.7, 1.4))
    img += rng.normal(0, rng.uniform(1.5, 3.0), img.shape)
    # cropped by hand: an upright box around the print, 1-6 % larger on each side
    pc = project(np.float32([[pad, pad], [pad + w, pad], [pad + w, pad + h], [pad, pad + h]]))
    (x0, y0), (x1, y1) = pc.min(axis=0), pc.max(axis=0)
    mx, my = rng.uniform(0.01, 0.06, 2) * (x1 - x0), rng.uniform(0.01, 0.06, 2) * (y1 - y0)
    crop = img[int(y0 - my[0]):int(y1 + my[1]), int(x0 - mx[0]):int(x1 + mx[1])]
    long_side = max(crop.shape[:2])
    crop = cv2.resize(crop, None, fx=LONG_SIDE / long_side, fy=LONG_SIDE / long_side,
                      interpolation=cv2.INTER_AREA)
    return np.clip(crop, 0, 255).astype(np.uint8)


def survey():
    """The quality report's figures of every bundled sample as a SURVEY_SIZE_M print."""
    from kidnap_recovery import quality
    from kidnap_recovery.camera import CameraModel
    from kidnap_recovery.detectability import Detectability, measure
    from kidnap_recovery.matching import ObjectMatcher

    base = Library.load(os.path.join(BASE, "library.yaml"), check_images=False).to_dict()
    w, h = SURVEY_SIZE_M
    with tempfile.TemporaryDirectory() as tmp:
        objects = {}
        for oid in SURVEY:
            tex = print_of(sample(SAMPLE.get(oid, oid)), w, h)
            path = os.path.join(tmp, f"{oid}.jpg")
            cv2.imwrite(path, photo_of_print(tex, w, photo_rng(oid)),
                        [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
            objects[oid] = {"image": path, "width": w, "height": h}
        place = dict(next(iter(base["places"].values())), objects=list(SURVEY))
        place.pop("layout", None)
        place.pop("second_marker", None)
        lib = Library.from_dict({**base, "objects": objects, "places": {"survey": {
            **place, "kind": "hallway"}}}, source="<survey>", base_dir=BASE)
        matcher, sift = ObjectMatcher(lib), cv2.SIFT_create()
        model = Detectability({oid: measure(p, matcher, sift) for oid, p in lib.objects.items()})
        fx = CameraModel.load_yaml(os.path.join(BASE, "camera.yaml")).fx
        figures = quality.object_figures(lib, model, matcher, fx)
    print(f"{w:g} x {h:g} m prints: keypoints, found head-on up to (m), up to an angle of (deg, "
          "at 128 px); most findable first")
    for oid, f in sorted(figures.items(), key=lambda kv: (-kv[1]["reach_m"], kv[0])):
        print(f"  {oid:22s}{f['keypoints']:6d}{f['reach_m']:8.1f}"
              f"{'' if f['max_angle_deg'] is None else f['max_angle_deg']:>6}"
              f"  {'poor: ' + f['warning'].split(': ', 1)[1] if f['warning'] else ''}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--survey", action="store_true",
                    help="print how findable each bundled sample is; write nothing")
    if ap.parse_args().survey:
        return survey()
    lib = Library.load(os.path.join(BASE, "library.yaml"), check_images=False)
    for d in ("textures", "images"):
        os.makedirs(os.path.join(BASE, d), exist_ok=True)
    markers = {**lib.triggers, "room_marker": lib.room_marker}
    for seed, (pid, p) in enumerate(markers.items()):  # printed from their files
        tex = artwork.BROUN_HALL[pid](*artwork.pixel_size(p.width, p.height, 480))
        cv2.imwrite(os.path.join(BASE, "textures", f"{pid}.png"), tex,
                    [cv2.IMWRITE_PNG_COMPRESSION, 9])
        cv2.imwrite(p.image, artwork.photograph(tex, np.random.default_rng(2000 + seed),
                                                geometric=False),
                    [cv2.IMWRITE_PNG_COMPRESSION, 9])
    for oid, p in lib.objects.items():
        tex = print_of(sample(SAMPLE.get(oid, oid)), p.width, p.height)
        photo = photo_of_print(tex, p.width, photo_rng(oid))
        # the print's file is a photograph's: JPEG at a print shop's quality
        cv2.imwrite(os.path.join(BASE, "textures", f"{oid}.jpg"), tex,
                    [cv2.IMWRITE_JPEG_QUALITY, 95])
        cv2.imwrite(p.image, photo, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
        n = len(cv2.SIFT_create().detect(cv2.cvtColor(photo, cv2.COLOR_BGR2GRAY)))
        print(f"{oid:22s} print {tex.shape[1]}x{tex.shape[0]}, photo {photo.shape[1]}x"
              f"{photo.shape[0]}, {n} SIFT keypoints")


if __name__ == "__main__":
    main()
