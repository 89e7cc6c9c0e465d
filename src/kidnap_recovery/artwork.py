"""Procedural pictures of the library's objects and markers, drawn with OpenCV (seeded).

They stand for the real objects of Broun Hall: the simulator paints the textures on its walls,
tools/make_library_images.py turns them into the library's "photos", and the synthetic scenes
and the benchmark draw unrelated posters with `poster`. Everything is deterministic in `seed`.

Each drawing takes (width, height) in pixels and returns a BGR uint8 image of that size. They
are feature-rich on purpose: text, edges, corners and textured patches give SIFT and ORB
something distinctive to describe.
"""
import cv2
import numpy as np

from .opencv_check import MARKER_IMAGES, require_opencv

FONTS = (cv2.FONT_HERSHEY_SIMPLEX, cv2.FONT_HERSHEY_DUPLEX, cv2.FONT_HERSHEY_COMPLEX,
         cv2.FONT_HERSHEY_TRIPLEX)
WORDS = ("ROBOT", "LAB", "SEMINAR", "ENGINEERING", "AUBURN", "MAP", "VISION", "SIFT", "DATA",
         "SENSOR", "LIDAR", "CAMERA", "ROS", "NAVIGATION", "FUZZY", "VOTE", "HALL", "WING",
         "SYSTEMS", "CONTROL", "ELECTRICAL", "POWER", "SIGNAL", "GRADUATE", "TALK", "2016")


def noise_field(rng, width, height, scale):
    """Smooth random field in [0, 1]: white noise upsampled from a coarse grid."""
    small = rng.random((max(2, height // scale), max(2, width // scale))).astype(np.float32)
    field = cv2.resize(small, (width, height), interpolation=cv2.INTER_CUBIC)
    return cv2.normalize(field, None, 0.0, 1.0, cv2.NORM_MINMAX)


def texture(rng, width, height, colors, scale=12):
    """A mottled patch blending two BGR colours: blobs give SIFT scale-space extrema."""
    f = (0.6 * noise_field(rng, width, height, scale)
         + 0.4 * noise_field(rng, width, height, max(2, scale // 4)))[..., None]
    c0, c1 = (np.array(c, np.float32) for c in colors)
    return np.clip(c0 * (1 - f) + c1 * f, 0, 255).astype(np.uint8)


def text(img, s, org, height_px, color, thickness=None, font=cv2.FONT_HERSHEY_DUPLEX):
    """putText sized by cap height in pixels (OpenCV's fontScale is in font units)."""
    scale = height_px / 22.0
    th = thickness or max(1, int(round(height_px / 9)))
    cv2.putText(img, s, (int(org[0]), int(org[1])), font, scale, color, th, cv2.LINE_AA)


def centred_text(img, s, cy, height_px, color, font=cv2.FONT_HERSHEY_DUPLEX, max_w=None):
    scale = height_px / 22.0
    th = max(1, int(round(height_px / 9)))
    (w, _), _ = cv2.getTextSize(s, font, scale, th)
    limit = max_w or img.shape[1] * 0.92
    if w > limit:  # shrink to fit rather than run off the object
        scale *= limit / w
        w = int(limit)
    cv2.putText(img, s, (int((img.shape[1] - w) / 2), int(cy)), font, scale, color, th,
                cv2.LINE_AA)


def shapes(img, rng, n, box, palette):
    """Random filled and outlined shapes inside box = (x0, y0, x1, y1)."""
    x0, y0, x1, y1 = box
    for _ in range(n):
        color = tuple(int(c) for c in palette[rng.integers(len(palette))])
        cx, cy = int(rng.integers(x0, x1)), int(rng.integers(y0, y1))
        r = int(rng.integers(max(3, (x1 - x0) // 30), max(5, (x1 - x0) // 7)))
        kind = rng.integers(4)
        filled = -1 if rng.random() < 0.6 else max(1, r // 6)
        if kind == 0:
            cv2.circle(img, (cx, cy), r, color, filled, cv2.LINE_AA)
        elif kind == 1:
            cv2.rectangle(img, (cx - r, cy - r // 2), (cx + r, cy + r // 2), color, filled)
        elif kind == 2:
            pts = np.array([[cx, cy - r], [cx + r, cy + r], [cx - r, cy + r]], np.int32)
            if filled < 0:
                cv2.fillPoly(img, [pts], color, cv2.LINE_AA)
            else:
                cv2.polylines(img, [pts], True, color, filled, cv2.LINE_AA)
        else:
            k = int(rng.integers(5, 9))
            ang = np.sort(rng.random(k)) * 2 * np.pi
            rad = r * (0.5 + 0.5 * rng.random(k))
            pts = np.stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)], 1).astype(np.int32)
            cv2.fillPoly(img, [pts], color, cv2.LINE_AA)
    return img


def grid_marker(width, height, seed, cells=(4, 8)):
    """A black-bordered binary grid: many strong right-angle corners for ORB (trigger style)."""
    rng = np.random.default_rng(seed)
    cols, rows = cells
    img = np.full((height, width, 3), 255, np.uint8)
    b = int(round(min(width, height) * 0.08))
    cv2.rectangle(img, (0, 0), (width - 1, height - 1), (0, 0, 0), -1)
    inner = img[b:height - b, b:width - b]
    inner[:] = 255
    ih, iw = inner.shape[:2]
    pad = int(round(min(iw, ih) * 0.06))
    cw, ch = (iw - 2 * pad) / cols, (ih - 2 * pad) / rows
    bits = rng.random((rows, cols)) < 0.5
    bits[0, 0], bits[0, -1], bits[-1, -1], bits[-1, 0] = True, False, True, True  # orientation
    for r in range(rows):
        for c in range(cols):
            if bits[r, c]:
                p0 = (int(pad + c * cw), int(pad + r * ch))
                p1 = (int(pad + (c + 1) * cw) - 1, int(pad + (r + 1) * ch) - 1)
                cv2.rectangle(inner, p0, p1, (0, 0, 0), -1)
    return img


def trigger(width, height, seed=11):
    return grid_marker(width, height, seed, cells=(5, 10))


def room_marker(width, height, seed=12):
    img = grid_marker(width, height, seed, cells=(7, 7))
    # a red centre disc tells it apart from the trigger at a glance (and to colour cameras)
    cv2.circle(img, (width // 2, height // 2), min(width, height) // 10, (30, 30, 200), -1,
               cv2.LINE_AA)
    return img


def fiducial(width, height, marker_id=1):
    """An ArUco 6x6 marker on a white card with a printed caption."""
    require_opencv(MARKER_IMAGES)
    img = np.full((height, width, 3), 250, np.uint8)
    side = int(min(width, height) * 0.74)
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_6X6_50)
    m = cv2.aruco.generateImageMarker(dictionary, marker_id, side)
    x0, y0 = (width - side) // 2, int(height * 0.06)
    img[y0:y0 + side, x0:x0 + side] = m[..., None]
    cap_y = y0 + side + int(height * 0.09)
    centred_text(img, f"FIDUCIAL MARKER {marker_id}", cap_y, height * 0.045, (20, 20, 20))
    centred_text(img, "ROBOT LOCALIZATION - DO NOT REMOVE", cap_y + height * 0.07,
                 height * 0.028, (40, 40, 160))
    return img


def fire_alarm(width, height, seed=21):
    rng = np.random.default_rng(seed)
    img = texture(rng, width, height, ((215, 215, 220), (190, 195, 200)), scale=20)
    m = int(width * 0.07)
    body = texture(rng, width - 2 * m, height - 2 * m, ((25, 25, 190), (45, 40, 215)), 16)
    img[m:height - m, m:width - m] = body
    cv2.rectangle(img, (m, m), (width - m, height - m), (10, 10, 110), 3, cv2.LINE_AA)
    centred_text(img, "FIRE", height * 0.22, height * 0.13, (255, 255, 255),
                 font=cv2.FONT_HERSHEY_TRIPLEX)
    centred_text(img, "ALARM", height * 0.36, height * 0.09, (255, 255, 255))
    # the pull handle
    hx0, hx1 = int(width * 0.25), int(width * 0.75)
    hy0, hy1 = int(height * 0.44), int(height * 0.62)
    cv2.rectangle(img, (hx0 - 8, hy0 - 8), (hx1 + 8, hy1 + 8), (20, 20, 20), -1)
    cv2.rectangle(img, (hx0, hy0), (hx1, hy1), (230, 230, 235), -1)
    centred_text(img, "PULL DOWN", (hy0 + hy1) / 2 + height * 0.015, height * 0.04, (20, 20, 150))
    # coarse, high-contrast parts stay describable when the alarm is 40 px tall in a frame
    cv2.rectangle(img, (int(width * 0.42), hy1 + 8), (int(width * 0.58), int(height * 0.70)),
                  (20, 20, 20), -1)
    cv2.circle(img, (int(width * 0.28), int(height * 0.80)), int(width * 0.1), (20, 20, 20), -1,
               cv2.LINE_AA)
    cv2.circle(img, (int(width * 0.28), int(height * 0.80)), int(width * 0.06), (250, 250, 250),
               -1, cv2.LINE_AA)
    text(img, "IN CASE", (width * 0.45, height * 0.79), height * 0.035, (255, 255, 255))
    text(img, "OF FIRE", (width * 0.45, height * 0.85), height * 0.035, (255, 255, 255))
    for sx, sy in ((m * 2, m * 2), (width - m * 2, m * 2), (m * 2, height - m * 2),
                   (width - m * 2, height - m * 2)):
        cv2.circle(img, (sx, sy), max(3, width // 40), (160, 160, 170), -1, cv2.LINE_AA)
        cv2.line(img, (sx - 4, sy), (sx + 4, sy), (60, 60, 60), 1, cv2.LINE_AA)
    return img


def fire_extinguisher(width, height, seed=22):
    rng = np.random.default_rng(seed)
    img = texture(rng, width, height, ((200, 205, 210), (175, 180, 185)), scale=18)
    # the wall sign above it
    sh = int(height * 0.14)
    cv2.rectangle(img, (int(width * 0.06), int(height * 0.02)),
                  (int(width * 0.94), int(height * 0.02) + sh), (30, 30, 200), -1)
    centred_text(img, "FIRE", height * 0.02 + sh * 0.45, sh * 0.3, (255, 255, 255))
    centred_text(img, "EXTINGUISHER", height * 0.02 + sh * 0.85, sh * 0.22, (255, 255, 255))
    # the cylinder
    cx, w = width // 2, int(width * 0.5)
    top, bottom = int(height * 0.30), int(height * 0.97)
    body = texture(rng, w, bottom - top, ((20, 20, 170), (50, 50, 220)), scale=14)
    shade = np.linspace(0.6, 1.15, w)[None, :, None] * np.ones((bottom - top, 1, 1))
    img[top:bottom, cx - w // 2:cx - w // 2 + w] = np.clip(body * shade, 0, 255).astype(np.uint8)
    cv2.ellipse(img, (cx, top), (w // 2, w // 6), 0, 180, 360, (30, 30, 180), -1, cv2.LINE_AA)
    # valve, gauge, handle, hose
    cv2.rectangle(img, (cx - w // 8, int(height * 0.22)), (cx + w // 8, top), (40, 40, 40), -1)
    cv2.circle(img, (cx + w // 5, int(height * 0.235)), w // 8, (240, 240, 240), -1, cv2.LINE_AA)
    cv2.circle(img, (cx + w // 5, int(height * 0.235)), w // 8, (30, 30, 30), 2, cv2.LINE_AA)
    cv2.line(img, (cx + w // 5, int(height * 0.235)), (cx + w // 4, int(height * 0.22)),
             (0, 0, 200), 2, cv2.LINE_AA)
    cv2.line(img, (cx - w // 8, int(height * 0.21)), (cx + w // 2, int(height * 0.18)),
             (50, 50, 50), 5, cv2.LINE_AA)
    hose = np.array([[cx - w // 8, int(height * 0.25)], [cx - w // 2 - 8, int(height * 0.35)],
                     [cx - w // 2 - 10, int(height * 0.7)]], np.int32)
    cv2.polylines(img, [hose], False, (25, 25, 25), 6, cv2.LINE_AA)
    # the instruction label
    ly0, ly1 = int(height * 0.45), int(height * 0.75)
    lx0, lx1 = cx - int(w * 0.38), cx + int(w * 0.38)
    cv2.rectangle(img, (lx0, ly0), (lx1, ly1), (235, 240, 240), -1)
    for i, s in enumerate(("ABC", "DRY", "CHEMICAL", "P.A.S.S.", "5 LB")):
        text(img, s, (lx0 + 4, ly0 + (i + 1) * (ly1 - ly0) / 6), (ly1 - ly0) / 10,
             (20, 20, 20) if i % 2 else (20, 20, 160), font=FONTS[i % len(FONTS)])
    return img


def door(width, height, seed=23, room="368"):
    rng = np.random.default_rng(seed)
    wood = texture(rng, width, height, ((40, 85, 140), (70, 125, 180)), scale=10)
    grain = np.sin(np.linspace(0, 60, width))[None, :] * 12 + noise_field(rng, width, height,
                                                                           3) * 18
    img = np.clip(wood.astype(np.float32) + grain[..., None], 0, 255).astype(np.uint8)
    cv2.rectangle(img, (0, 0), (width - 1, height - 1), (30, 40, 60), max(4, width // 30))
    # four raised panels
    mx, my = int(width * 0.13), int(height * 0.06)
    pw = (width - 3 * mx) // 2
    for r, (y0, y1) in enumerate(((my, int(height * 0.40)), (int(height * 0.55), height - my))):
        for c in range(2):
            x0 = mx + c * (pw + mx)
            cv2.rectangle(img, (x0, y0), (x0 + pw, y1), (25, 55, 95), 4)
            cv2.rectangle(img, (x0 + 8, y0 + 8), (x0 + pw - 8, y1 - 8), (90, 150, 200), 2)
            cv2.line(img, (x0, y0), (x0 + 8, y0 + 8), (25, 55, 95), 2, cv2.LINE_AA)
            cv2.line(img, (x0 + pw, y1), (x0 + pw - 8, y1 - 8), (25, 55, 95), 2, cv2.LINE_AA)
    # the room sign
    sy0, sy1 = int(height * 0.42), int(height * 0.53)
    sx0, sx1 = int(width * 0.18), int(width * 0.62)
    cv2.rectangle(img, (sx0, sy0), (sx1, sy1), (35, 35, 35), -1)
    cv2.rectangle(img, (sx0 + 3, sy0 + 3), (sx1 - 3, sy1 - 3), (220, 220, 220), 1)
    text(img, room, (sx0 + 8, sy0 + (sy1 - sy0) * 0.55), (sy1 - sy0) * 0.38, (240, 240, 240))
    text(img, "BROUN HALL", (sx0 + 8, sy0 + (sy1 - sy0) * 0.85), (sy1 - sy0) * 0.15,
         (200, 220, 240), font=cv2.FONT_HERSHEY_SIMPLEX)
    # lever handle and lock
    hx, hy = int(width * 0.84), int(height * 0.50)
    cv2.circle(img, (hx, hy), width // 16, (170, 175, 180), -1, cv2.LINE_AA)
    cv2.circle(img, (hx, hy), width // 16, (60, 60, 60), 2, cv2.LINE_AA)
    cv2.rectangle(img, (hx - width // 5, hy - 5), (hx, hy + 5), (190, 195, 200), -1)
    cv2.circle(img, (hx, hy + height // 22), width // 36, (60, 60, 60), -1, cv2.LINE_AA)
    # kick plate
    cv2.rectangle(img, (4, height - height // 14), (width - 4, height - 4), (150, 155, 160), -1)
    for x in range(10, width - 10, max(8, width // 18)):
        cv2.circle(img, (x, height - height // 28), 2, (90, 90, 90), -1)
    return img


def poster(width, height, seed, title=None, palette=None):
    """A seminar-style poster: title, a drawing of shapes, a 'photo', lines of text."""
    rng = np.random.default_rng(seed)
    if palette is None:
        palette = [tuple(int(v) for v in rng.integers(0, 256, 3)) for _ in range(5)]
    bg = tuple(int(v) for v in 200 + rng.integers(0, 55, 3))
    img = texture(rng, width, height, (bg, tuple(max(0, c - 25) for c in bg)), scale=30)
    words = list(WORDS)
    rng.shuffle(words)
    band = int(height * 0.13)
    cv2.rectangle(img, (0, 0), (width, band), palette[0], -1)
    centred_text(img, title or " ".join(words[:2]), band * 0.68, band * 0.45, (255, 255, 255),
                 font=FONTS[int(rng.integers(len(FONTS)))])
    # a drawing and a mottled "photograph"
    y0 = band + int(height * 0.03)
    shapes(img, rng, 14, (int(width * 0.06), y0, int(width * 0.55), int(height * 0.55)), palette)
    px0, px1 = int(width * 0.58), int(width * 0.95)
    py1 = int(height * 0.52)
    img[y0:py1, px0:px1] = texture(rng, px1 - px0, py1 - y0, (palette[1], palette[2]), scale=6)
    cv2.rectangle(img, (px0, y0), (px1, py1), (30, 30, 30), 2)
    # body text
    y = int(height * 0.62)
    line_h = height * 0.045
    i = 2
    while y < height * 0.93:
        n = int(rng.integers(2, 4))
        text(img, " ".join(words[(i + k) % len(words)] for k in range(n)).lower(),
             (width * 0.06, y), line_h * 0.55, (30, 30, 30), font=FONTS[i % 2])
        y += int(line_h)
        i += n
    cv2.rectangle(img, (0, 0), (width - 1, height - 1), palette[3], max(3, width // 60))
    return img


def road_block(width, height, seed=25):
    rng = np.random.default_rng(seed)
    img = texture(rng, width, height, ((185, 190, 195), (160, 165, 170)), scale=24)
    # two striped boards on legs
    for y0, y1 in ((int(height * 0.10), int(height * 0.32)), (int(height * 0.45),
                                                              int(height * 0.62))):
        board = np.full((y1 - y0, width, 3), 255, np.uint8)
        step = max(12, width // 7)
        for x in range(-(y1 - y0), width, step * 2):
            pts = np.array([[x, y1 - y0], [x + step, y1 - y0], [x + step + (y1 - y0), 0],
                            [x + (y1 - y0), 0]], np.int32)
            cv2.fillPoly(board, [pts], (0, 110, 245), cv2.LINE_AA)
        img[y0:y1] = board
        cv2.rectangle(img, (0, y0), (width - 1, y1), (40, 40, 40), 2)
    sy0, sy1 = int(height * 0.33), int(height * 0.44)
    cv2.rectangle(img, (int(width * 0.12), sy0), (int(width * 0.88), sy1), (255, 255, 255), -1)
    centred_text(img, "ROAD CLOSED", (sy0 + sy1) / 2 + (sy1 - sy0) * 0.3, (sy1 - sy0) * 0.55,
                 (20, 20, 20), max_w=width * 0.72)
    for x in (int(width * 0.15), int(width * 0.85)):
        cv2.line(img, (x, int(height * 0.62)), (x - width // 10, height - 4), (40, 40, 40), 8)
        cv2.line(img, (x, int(height * 0.62)), (x + width // 10, height - 4), (40, 40, 40), 8)
    cv2.circle(img, (int(width * 0.5), int(height * 0.06)), width // 14, (0, 200, 255), -1,
               cv2.LINE_AA)
    centred_text(img, "DETOUR ->", height * 0.75, height * 0.05, (0, 0, 0), max_w=width * 0.5)
    return img


def chair(width, height, seed=26):
    rng = np.random.default_rng(seed)
    img = texture(rng, width, height, ((190, 200, 205), (165, 175, 180)), scale=24)
    fabric = texture(rng, width, height, ((120, 60, 30), (190, 120, 60)), scale=9)
    bx0, bx1 = int(width * 0.15), int(width * 0.85)
    by0, by1 = int(height * 0.04), int(height * 0.48)
    img[by0:by1, bx0:bx1] = fabric[by0:by1, bx0:bx1]
    cv2.rectangle(img, (bx0, by0), (bx1, by1), (30, 30, 30), 4)
    for i in range(3):  # quilting seams on the back
        y = by0 + (by1 - by0) * (i + 1) // 4
        cv2.line(img, (bx0 + 6, y), (bx1 - 6, y), (60, 30, 15), 2, cv2.LINE_AA)
    seat = np.array([[int(width * 0.08), int(height * 0.55)],
                     [int(width * 0.92), int(height * 0.55)],
                     [width - 2, int(height * 0.66)], [2, int(height * 0.66)]], np.int32)
    cv2.fillPoly(img, [seat], (100, 50, 25), cv2.LINE_AA)
    cv2.polylines(img, [seat], True, (20, 20, 20), 3, cv2.LINE_AA)
    cv2.rectangle(img, (int(width * 0.45), by1), (int(width * 0.55), int(height * 0.55)),
                  (50, 50, 50), -1)
    for x0, x1 in ((0.12, 0.08), (0.88, 0.92), (0.35, 0.30), (0.65, 0.70)):
        cv2.line(img, (int(width * x0), int(height * 0.66)), (int(width * x1), height - 6),
                 (40, 40, 40), 7, cv2.LINE_AA)
        cv2.circle(img, (int(width * x1), height - 8), 6, (20, 20, 20), -1, cv2.LINE_AA)
    shapes(img, rng, 5, (bx0 + 20, by0 + 20, bx1 - 20, by1 - 40),
           [(230, 230, 230), (40, 170, 230), (20, 20, 20)])
    text(img, "ECE LAB", (bx0 + 6, by1 - 10), (by1 - by0) * 0.09, (230, 230, 230),
         font=cv2.FONT_HERSHEY_SIMPLEX)
    return img


def turtlebot(width, height, seed=27):
    rng = np.random.default_rng(seed)
    img = texture(rng, width, height, ((185, 195, 200), (160, 170, 175)), scale=24)
    cx = width // 2
    # the base, seen from the side-front
    cv2.ellipse(img, (cx, int(height * 0.85)), (int(width * 0.45), int(height * 0.12)), 0, 0, 360,
                (40, 40, 40), -1, cv2.LINE_AA)
    cv2.ellipse(img, (cx, int(height * 0.80)), (int(width * 0.45), int(height * 0.10)), 0, 0, 360,
                (70, 70, 70), -1, cv2.LINE_AA)
    for i, x in enumerate(np.linspace(cx - width * 0.3, cx + width * 0.3, 5)):
        cv2.circle(img, (int(x), int(height * 0.83)), 6, ((0, 200, 0), (0, 0, 220))[i % 2], -1,
                   cv2.LINE_AA)
    # plates and standoffs
    for y in (0.62, 0.42, 0.22):
        cv2.rectangle(img, (int(width * 0.1), int(height * y)), (int(width * 0.9),
                                                                  int(height * y) + 10),
                      (25, 25, 25), -1)
    for x in (0.15, 0.85, 0.38, 0.62):
        cv2.line(img, (int(width * x), int(height * 0.22)), (int(width * x), int(height * 0.75)),
                 (200, 200, 200), 4)
    # laptop and depth camera
    cv2.rectangle(img, (int(width * 0.25), int(height * 0.47)), (int(width * 0.75),
                                                                 int(height * 0.62)),
                  (60, 60, 60), -1)
    lap = texture(rng, int(width * 0.46), int(height * 0.12), ((160, 100, 40), (230, 180, 90)), 5)
    img[int(height * 0.485):int(height * 0.485) + lap.shape[0],
        int(width * 0.27):int(width * 0.27) + lap.shape[1]] = lap
    kx0, kx1 = int(width * 0.22), int(width * 0.78)
    cv2.rectangle(img, (kx0, int(height * 0.08)), (kx1, int(height * 0.2)), (20, 20, 20), -1)
    for x, c in ((0.33, (60, 60, 200)), (0.5, (200, 200, 200)), (0.67, (90, 90, 90))):
        cv2.circle(img, (int(width * x), int(height * 0.14)), int(height * 0.035), c, -1,
                   cv2.LINE_AA)
    text(img, "TurtleBot", (int(width * 0.28), int(height * 0.38)), height * 0.05,
         (20, 20, 20), font=cv2.FONT_HERSHEY_TRIPLEX)
    text(img, "kobuki", (int(width * 0.38), int(height * 0.955)), height * 0.03,
         (200, 200, 200))
    return img


# id -> drawing(width, height) for the Broun Hall library (config/broun_hall/library.yaml)
POSTER_TITLES = {"poster_1": "ROBOT SEMINAR", "poster_2": "CAREER FAIR"}


def lookalike(label, width, height, seed):
    """A poster drawn like `label`'s (same title and style, other content), or None when `label`
    is not one of the posters drawn here: a person takes it for the original, SIFT should not."""
    if label not in POSTER_TITLES:
        return None
    return poster(width, height, seed, POSTER_TITLES[label])


BROUN_HALL = {
    "trigger": trigger,
    "room_marker": room_marker,
    "fiducial_1": lambda w, h: fiducial(w, h, 1),
    "fire_alarm": fire_alarm,
    "fire_extinguisher": fire_extinguisher,
    "door": door,
    "poster_1": lambda w, h: poster(w, h, 31, POSTER_TITLES["poster_1"]),
    "poster_2": lambda w, h: poster(w, h, 32, POSTER_TITLES["poster_2"]),
    "road_block": road_block,
    "chair_2": chair,
    "turtlebot": turtlebot,
}
# Printed markers: the library image is the print file itself, so its corners are the
# marker's physical corners (the pose estimate relies on that).
PRINTED = ("trigger", "room_marker")


def pixel_size(width_m, height_m, long_side):
    """(w, h) in pixels with the object's aspect ratio and the given long side."""
    if width_m >= height_m:
        return long_side, max(16, int(round(long_side * height_m / width_m)))
    return max(16, int(round(long_side * width_m / height_m))), long_side


def photograph(texture_img, rng, geometric=True):
    """A library 'photo' of an object: what a camera makes of its true appearance.

    Exposure and gamma change, a little blur and sensor noise; unless printed (geometric=False),
    also a slight perspective and a small crop. The size stays the texture's.
    """
    h, w = texture_img.shape[:2]
    img = texture_img
    if geometric:
        src = np.float32([[0, 0], [w, 0], [w, h], [0, h]])
        jitter = rng.uniform(-0.035, 0.035, (4, 2)) * [w, h]
        jitter += rng.uniform(0.0, 0.02, (4, 2)) * [[w, h], [-w, h], [-w, -h], [w, -h]]  # crop
        H = cv2.getPerspectiveTransform(src, np.float32(src + jitter))
        img = cv2.warpPerspective(img, np.linalg.inv(H), (w, h), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_REPLICATE)
    gain, gamma = rng.uniform(0.8, 1.15), rng.uniform(0.8, 1.25)
    f = np.clip((img.astype(np.float32) / 255.0 * gain), 0, 1) ** gamma * 255.0
    f = cv2.GaussianBlur(f, (0, 0), rng.uniform(0.5, 0.9))
    f += rng.normal(0, 2.5, f.shape)
    return np.clip(f, 0, 255).astype(np.uint8)
