"""A simulated building from the user's own map: walls traced from a map_server occupancy grid,
rooms from its free space, and a library's markers and objects hung on those walls.

The walls (`trace_walls`), in this order, each step for a defect SLAM maps have:
1. dotted walls: occupied cells are closed (dilate, then erode) with a square about GAP_M
   wide (3 cells at 0.05 m), so gaps of up to 2 cells between wall dots are bridged;
2. speckle: occupied blobs under SPECK_M2 after closing, and unknown blobs under SPECK_M2,
   are free space (a dust speck, a cell the scan never hit in the middle of a room);
3. unknown regions larger than a speck are solid (an unmapped room, the space behind a wall);
4. laser streaks: free structures thinner than STREAK_M (rays through a window or an open door
   into unknown space) are removed by an opening of the free space, and free islands under
   ISLAND_M2 go too;
5. the boundary of what is left free is traced (OpenCV's findContours, on the free mask
   upsampled twice so the traced line is a quarter cell inside the free boundary rather than
   half a cell) and simplified to polylines (approxPolyDP, SIMPLIFY_M).

Objects (`hang`): each marker's pose is projected onto the nearest wall segment within
WALL_TOLERANCE_M whose direction is within WALL_ANGLE_DEG of square to the marker's yaw; the
picture then faces out of that wall. A place's objects go beside its trigger along the same
wall (`layout_along_wall`), unless the place has a `layout` (object id -> map pose), which is
used as given (still snapped to the wall). Pictures the library lacks are drawn (artwork.py).
"""
import dataclasses
import math
import os
import re
import zlib
from dataclasses import dataclass
from typing import List, Optional

import cv2
import numpy as np

from . import artwork
from .errors import InputError
from .gridmap import OCCUPIED, UNKNOWN
from .library import MarkerPose
from .sim.geometry import point_segment_distance
from .sim.world import WorldError

GAP_M = 0.15  # widest gap in a dotted wall that is closed
SPECK_M2 = 0.05  # blobs (occupied or unknown) smaller than this are noise
STREAK_M = 0.20  # free structures thinner than this are laser streaks, not floor
ISLAND_M2 = 0.5  # free regions smaller than this are not floor either
SIMPLIFY_M = 0.05  # largest distance of a traced wall from its simplified polyline
UPSAMPLE = 2
ROOM_MIN_M2 = 2.0  # free components smaller than this get no room of their own
WALL_TOLERANCE_M = 0.30  # a marker this far from a wall is still hung on it
WALL_ANGLE_DEG = 30.0
OBJECT_GAP_M = 0.10  # between neighbouring pictures on a wall
WALL_END_MARGIN_M = 0.05  # kept clear at either end of a wall
COLLINEAR_M = 0.05  # segments this close to a wall's line continue the wall
FLOOR_STANDING_M = 1.6  # pictures at least this tall (doors) stand on the floor
DEFAULT_MARKER_Z = 1.2
LONG_SIDE_PX = 480


class MapWorldError(WorldError):
    """A map or library the world cannot be made from; str() names the file and the key."""


@dataclass
class Walls:
    polylines: List[np.ndarray]  # each (k, 2) map points; closed ones repeat their first point
    traced_points: int  # boundary points before simplification (one segment each)
    free: np.ndarray  # bool (h, w): the cleaned free space the walls enclose

    @property
    def segments(self):
        segs = [np.hstack([p[:-1], p[1:]]) for p in self.polylines if len(p) > 1]
        return np.vstack(segs) if segs else np.empty((0, 4))


def _cells(area_m2, resolution):
    return max(1, int(round(area_m2 / resolution ** 2)))


def _drop_small(mask, min_cells):
    """`mask` without its 8-connected components of fewer than min_cells cells."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    keep = stats[:, cv2.CC_STAT_AREA] >= min_cells
    keep[0] = False
    return keep[labels]


def _kernel(shape, size_m, resolution):
    """An odd kernel about size_m wide (an even one would shift the mask by a cell)."""
    k = 2 * int(round(size_m / resolution / 2)) + 1
    return cv2.getStructuringElement(shape, (k, k))


def solid_mask(grid):
    """What walls are made of, and what blocks sight: steps 1-3 of the module's rule, as a
    bool (h, w) mask (closed occupied cells and unknown regions, specks of either left out)."""
    closed, speck = _closed(grid), _cells(SPECK_M2, grid.resolution)
    unknown = (grid.data == UNKNOWN) & ~closed
    return _drop_small(closed, speck) | _drop_small(unknown, speck)


def wall_mask(grid):
    """The occupied part of solid_mask (steps 1-2: dotted walls closed, specks left out): what
    hides a picture from the camera (prediction.py), as the world's walls do."""
    return _drop_small(_closed(grid), _cells(SPECK_M2, grid.resolution))


def _closed(grid):
    occupied = grid.data == OCCUPIED
    return cv2.morphologyEx(occupied.astype(np.uint8), cv2.MORPH_CLOSE,
                            _kernel(cv2.MORPH_RECT, GAP_M, grid.resolution)).astype(bool)


def clean_free_space(grid):
    """The floor of the building: steps 1-4 of the module's rule, as a bool (h, w) mask."""
    solid = solid_mask(grid)
    free = ~solid
    free = thicker_than(free, STREAK_M, grid.resolution)
    return _drop_small(free, _cells(ISLAND_M2, grid.resolution))


def floor_edge_distance(grid):
    """Distance (m) from every cell of `grid` to the edge of its floor (clean_free_space), from
    either side: to the walls `world` traces, where the pictures hang. A SLAM map's wall is
    often unknown cells between the floor and the occupied ones (Willow Garage's grey walls:
    0.3-0.5 m of them), which the occupied cells alone put a picture on it that far off. The
    floor ends at the map's border too, as `world` traces it."""
    floor = np.pad(clean_free_space(grid), 1, constant_values=False)
    if not floor.any():  # no edge: nothing hangs anywhere
        return np.full(grid.data.shape, np.inf, dtype=np.float32)
    to_edge = [cv2.distanceTransform(np.where(side, 255, 0).astype(np.uint8), cv2.DIST_L2,
                                     cv2.DIST_MASK_PRECISE) for side in (floor, ~floor)]
    return (np.where(floor, to_edge[0], to_edge[1]) * grid.resolution)[1:-1, 1:-1]


def thicker_than(mask, width_m, resolution):
    """`mask` without its parts thinner than width_m: an opening by a disc that wide."""
    disc = _kernel(cv2.MORPH_ELLIPSE, width_m, resolution)
    return cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN, disc).astype(bool) & mask


def trace_walls(grid):
    """Walls (polylines in the map frame) around the cleaned free space of `grid`."""
    free = clean_free_space(grid)
    if not free.any():
        raise MapWorldError(grid.source, "", "no free space left after cleaning the map "
                            f"(free regions under {ISLAND_M2} m² and streaks under "
                            f"{STREAK_M} m wide are not floor)")
    up = cv2.resize(free.astype(np.uint8), None, fx=UPSAMPLE, fy=UPSAMPLE,
                    interpolation=cv2.INTER_NEAREST)
    contours, _ = cv2.findContours(up, cv2.RETR_LIST, cv2.CHAIN_APPROX_NONE)
    res = grid.resolution
    eps = SIMPLIFY_M / res * UPSAMPLE
    polylines, traced = [], 0
    for c in contours:
        traced += len(c)
        simple = cv2.approxPolyDP(c, eps, closed=True).reshape(-1, 2).astype(float)
        if len(simple) < 2:
            continue
        simple = np.vstack([simple, simple[:1]])
        xy = np.column_stack([grid.origin[0] + (simple[:, 0] + 0.5) / UPSAMPLE * res,
                              grid.origin[1] + (simple[:, 1] + 0.5) / UPSAMPLE * res])
        polylines.append(xy)
    return Walls(polylines, traced, free)


def rooms_from(grid, free):
    """One room per free component of at least ROOM_MIN_M2: {id: (x, y) seed}, the seed the
    point farthest from its walls."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats(free.astype(np.uint8), connectivity=4)
    clearance = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, 5)
    order = sorted(range(1, n), key=lambda k: -stats[k, cv2.CC_STAT_AREA])
    rooms = {}
    for k in order:
        if stats[k, cv2.CC_STAT_AREA] < _cells(ROOM_MIN_M2, grid.resolution):
            continue
        inside = np.where(labels == k, clearance, -1)
        r, c = np.unravel_index(int(np.argmax(inside)), inside.shape)
        x, y = grid.cell_to_world(r, c)
        rooms[f"area_{len(rooms) + 1}"] = (round(float(x), 3), round(float(y), 3))
    return rooms


# -- hanging pictures ----------------------------------------------------------------------------
@dataclass
class Wall:
    """Where a marker hangs: its point on the wall, the wall's outward normal (yaw), and the
    extent of the straight wall around it along `right` (metres left and right of the point)."""

    x: float
    y: float
    yaw: float
    left: float
    right: float

    @property
    def along(self):
        return np.array([-math.sin(self.yaw), math.cos(self.yaw)])


def wall_at(segments, x, y, yaw, source, key):
    """The Wall a marker at (x, y) facing `yaw` hangs on, or MapWorldError naming `key`."""
    if len(segments) == 0:
        raise MapWorldError(source, key, "the map has no walls")
    d = point_segment_distance(x, y, segments.T)
    e = segments[:, 2:] - segments[:, :2]
    length = np.hypot(e[:, 0], e[:, 1])
    facing = np.array([math.cos(yaw), math.sin(yaw)])
    with np.errstate(invalid="ignore", divide="ignore"):
        square = np.abs(e @ facing) / length <= math.sin(math.radians(WALL_ANGLE_DEG))
    ok = square & (d <= WALL_TOLERANCE_M) & (length > 0)
    if not ok.any():
        near = np.flatnonzero(square & (length > 0))
        nearest = f"{d[near].min():.2f} m" if near.size else "none"
        raise MapWorldError(source, key, f"no wall within {WALL_TOLERANCE_M} m of "
                            f"({x:.2f}, {y:.2f}) facing yaw {yaw:.2f} (nearest such wall: "
                            f"{nearest})")
    i = int(np.flatnonzero(ok)[np.argmin(d[ok])])
    p, u = segments[i, :2], e[i] / length[i]
    s = float(np.clip((np.array([x, y]) - p) @ u, 0.0, length[i]))
    foot = p + s * u
    normal = np.array([-u[1], u[0]])
    if normal @ facing < 0:
        normal = -normal
    wall_yaw = math.atan2(normal[1], normal[0])
    along = np.array([-normal[1], normal[0]])  # a picture's `right`, as WallObject's
    lo, hi = _collinear_extent(segments, foot, along, normal)
    return Wall(float(foot[0]), float(foot[1]), wall_yaw, -lo, hi)


def _collinear_extent(segments, foot, along, normal):
    """(lo, hi) along `along` from `foot` of the straight wall through it: segments within
    COLLINEAR_M of its line, chained outward while they overlap or nearly touch."""
    rel0, rel1 = segments[:, :2] - foot, segments[:, 2:] - foot
    on_line = (np.abs(rel0 @ normal) <= COLLINEAR_M) & (np.abs(rel1 @ normal) <= COLLINEAR_M)
    a, b = rel0 @ along, rel1 @ along
    lo_s, hi_s = np.minimum(a, b)[on_line], np.maximum(a, b)[on_line]
    lo = hi = 0.0
    grown = True
    while grown:
        touch = (lo_s <= hi + COLLINEAR_M) & (hi_s >= lo - COLLINEAR_M)
        new_lo, new_hi = min(lo, lo_s[touch].min()), max(hi, hi_s[touch].max())
        grown = (new_lo, new_hi) != (lo, hi)
        lo, hi = new_lo, new_hi
    return lo, hi


def wall_spots(grid, walls, spacing, min_length):
    """Where a marker could hang on the traced walls: one Wall (as wall_at gives it) about
    every `spacing` metres along each straight stretch of wall at least `min_length` long that
    faces the cleaned free space, the spots spread evenly over the stretch. A SLAM wall is
    jagged: its traced segments are short, the straight stretches (wall_at's extent) longer."""
    segments = walls.segments
    e = segments[:, 2:] - segments[:, :2]
    length = np.hypot(e[:, 0], e[:, 1])
    out_m = 2.5 * grid.resolution  # beyond the quarter cell the trace sits inside the floor
    stretches = []
    for (x0, y0, _, _), (ex, ey), n in zip(segments, e, length):
        if n < grid.resolution:
            continue
        mid = np.array([x0 + ex / 2, y0 + ey / 2])
        normal = np.array([-ey, ex]) / n
        if not _is_free(grid, walls.free, mid + out_m * normal):
            normal = -normal
            if not _is_free(grid, walls.free, mid + out_m * normal):
                continue
        wall = wall_at(segments, mid[0], mid[1], math.atan2(normal[1], normal[0]), "", "")
        if wall.left + wall.right >= min_length:
            foot = np.array([wall.x, wall.y])
            stretches.append((wall.left + wall.right, foot - wall.left * wall.along,
                              wall.along, wall.yaw))
    stretches.sort(key=lambda s: -s[0])
    spots = []
    for total, start, along, yaw in stretches:
        n = max(1, int(total // spacing))
        for i in range(n):
            p = start + (i + 0.5) * total / n * along
            if any(math.hypot(p[0] - s.x, p[1] - s.y) < spacing / 2
                   and abs(math.remainder(yaw - s.yaw, math.tau)) < math.pi / 4 for s in spots):
                continue
            wall = wall_at(segments, p[0], p[1], yaw, "", "")
            if wall.left + wall.right >= min_length:
                spots.append(wall)
    return spots


def _is_free(grid, free, point):
    r, c = (int(v) for v in grid.world_to_cell(*point))
    return grid.inside(r, c) and bool(free[r, c])


def layout_along_wall(wall, trigger_width, widths):
    """Offsets (m along the wall from the marker, + to the right) of pictures of `widths` beside
    a trigger of trigger_width, OBJECT_GAP_M apart, each on the side with more wall left (so
    alternately on a wall centred on the marker; right on a tie), staying WALL_END_MARGIN_M
    from the wall's ends. None if they do not fit."""
    room = {1: wall.right - WALL_END_MARGIN_M, -1: wall.left - WALL_END_MARGIN_M}
    if min(room.values()) < trigger_width / 2:
        return None
    used = {1: trigger_width / 2, -1: trigger_width / 2}
    offsets = []
    for w in widths:
        fits = [s for s in (1, -1) if used[s] + OBJECT_GAP_M + w <= room[s]]
        if not fits:
            return None
        side = max(fits, key=lambda s: (room[s] - used[s], s))
        offsets.append(side * (used[side] + OBJECT_GAP_M + w / 2))
        used[side] += OBJECT_GAP_M + w
    return offsets


def overhang(wall, width):
    """Why a picture `width` wide centred on the wall's point does not fit on its straight
    wall (it would hang round the wall's corner or off its end), or None if it fits."""
    if min(wall.left, wall.right) >= width / 2:
        return None
    return (f"a {width:.2f} m wide picture at ({wall.x:.2f}, {wall.y:.2f}) reaches past the "
            f"end of its wall ({wall.left:.2f} m of straight wall on one side, "
            f"{wall.right:.2f} m on the other)")


def hung_on(segments, pose, width, source, key):
    """wall_at for a picture placed where the library says, which must fit on that wall."""
    wall = wall_at(segments, pose.x, pose.y, pose.yaw, source, key)
    why = overhang(wall, width)
    if why is not None:
        raise MapWorldError(source, key, why)
    return wall


def needed_length(trigger_width, widths):
    return trigger_width + sum(OBJECT_GAP_M + w for w in widths) + 2 * WALL_END_MARGIN_M


@dataclass
class Hung:
    id: str
    label: str
    place: str
    x: float
    y: float
    z: float
    yaw: float
    width: float
    height: float
    texture: str
    generated: bool

    def to_dict(self, base_dir):
        d = {"id": self.id, "label": self.label, "place": self.place,
             "texture": os.path.relpath(self.texture, base_dir)}
        d.update({k: round(float(getattr(self, k)), 4)
                  for k in ("x", "y", "z", "yaw", "width", "height")})
        if self.generated:
            d["generated"] = True
        return d


def _height(pattern, z):
    if pattern.height >= FLOOR_STANDING_M:
        return pattern.height / 2
    return DEFAULT_MARKER_Z if z is None else z


class Pictures:
    """The texture of each library pattern: textures/<id>.png beside its image's folder (the
    true appearance, as shipped libraries have), else its image, else one drawn and written to
    `out_dir` (and a library photo of it, so the library can describe it)."""

    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.generated = {}  # pattern id -> (texture path, photo path)

    def texture(self, pid, pattern, marker=False):
        """marker: a trigger (or the room marker), drawn as a printed grid marker."""
        if pattern.image is not None:
            from .scenes import texture_path

            return texture_path(dataclasses.replace(pattern, id=pid)), False
        if pid not in self.generated:
            img = _draw(pid, pattern, marker)
            paths = []
            # a printed marker's photo is its print file: its corners are the marker's
            for sub, picture in (("textures", img),
                                 ("images", artwork.photograph(img, _rng(pid), not marker))):
                d = os.path.join(self.out_dir, sub)
                os.makedirs(d, exist_ok=True)
                paths.append(os.path.join(d, f"{pid}.png"))
                if not cv2.imwrite(paths[-1], picture):
                    raise InputError(f"{paths[-1]}: cannot write the generated picture")
            self.generated[pid] = tuple(paths)
        return self.generated[pid][0], True


def _rng(pid):
    return np.random.default_rng(zlib.crc32(pid.encode()))


def _draw(pid, pattern, marker=False):
    """A picture for a pattern the library has no image of: a fiducial for fiducial_N, Broun
    Hall's drawing for its ids, a grid marker of its own for any other trigger (`marker`: each
    trigger its own branch of places, thesis §3.1.4), else a picture of its own: a mottled ground
    and bold random shapes, seeded by its id. No text: SIFT matches shared glyphs across pictures
    ("POSTER A" and "POSTER B" look alike to it, as posters from one generator do)."""
    w, h = artwork.pixel_size(pattern.width, pattern.height, LONG_SIDE_PX)
    fiducial = re.fullmatch(r"fiducial_(\d+)", pid)
    if fiducial and int(fiducial.group(1)) < 50:
        return artwork.fiducial(w, h, int(fiducial.group(1)))
    if pid in artwork.BROUN_HALL:
        return artwork.BROUN_HALL[pid](w, h)
    if marker:
        return artwork.trigger(w, h, zlib.crc32(pid.encode()))
    rng = np.random.default_rng(zlib.crc32(pid.encode()))
    light = [tuple(int(v) for v in rng.integers(170, 256, 3)) for _ in range(2)]
    dark = [tuple(int(v) for v in rng.integers(0, 140, 3)) for _ in range(4)]
    img = artwork.texture(rng, w, h, light, scale=max(4, w // 16))
    return artwork.shapes(img, rng, 50, (0, 0, w, h), dark)


def hang(library, segments, pictures):
    """Every place's trigger, second marker and objects as Hung pictures on the walls."""
    out = []
    src = library.source
    for p in library.places.values():
        key = f"places.{p.id}"
        m = p.marker
        trig = library.triggers[p.trigger]
        wall = wall_at(segments, m.x, m.y, m.yaw, src, f"{key}.marker")
        layout = getattr(p, "layout", None) or {}
        pats = [(o, library.objects[o]) for o in p.objects]
        free = [(o, pat) for o, pat in pats if o not in layout]
        offsets = layout_along_wall(wall, trig.width, [pat.width for _, pat in free])
        if offsets is None:
            raise MapWorldError(src, key, f"its trigger and {len(free)} objects need "
                                f"{needed_length(trig.width, [q.width for _, q in free]):.2f} m "
                                f"along the wall at ({wall.x:.2f}, {wall.y:.2f}); the wall "
                                f"there is {wall.left + wall.right:.2f} m long")
        tex, gen = pictures.texture(p.trigger, trig, marker=True)
        out.append(Hung(f"{p.id}_trigger", "trigger", p.id, wall.x, wall.y,
                        _height(trig, m.z), wall.yaw, trig.width, trig.height, tex, gen))
        if p.second_marker is not None:
            s = p.second_marker
            w2 = hung_on(segments, s, library.room_marker.width, src, f"{key}.second_marker")
            tex, gen = pictures.texture("room_marker", library.room_marker, marker=True)
            out.append(Hung(f"{p.id}_room_marker", "room_marker", p.id, w2.x, w2.y,
                            _height(library.room_marker, s.z), w2.yaw, library.room_marker.width,
                            library.room_marker.height, tex, gen))
        for (oid, pat), off in zip(free, offsets):
            x, y = np.array([wall.x, wall.y]) + off * wall.along
            tex, gen = pictures.texture(oid, pat)
            out.append(Hung(f"{p.id}_{oid}", oid, p.id, float(x), float(y), _height(pat, m.z),
                            wall.yaw, pat.width, pat.height, tex, gen))
        for oid, pose in layout.items():
            pat = library.objects[oid]
            w3 = hung_on(segments, pose, pat.width, src, f"{key}.layout.{oid}")
            tex, gen = pictures.texture(oid, pat)
            out.append(Hung(f"{p.id}_{oid}", oid, p.id, w3.x, w3.y, _height(pat, pose.z),
                            w3.yaw, pat.width, pat.height, tex, gen))
    return out


def as_hung(library, hung):
    """(the library with its markers' x, y, yaw where `hung` hangs them and every object's
    pose in its place's layout, the largest move of a given pose in metres). Snapping onto a
    traced wall moves a marker by up to a cell or so; a library left at the old pose would carry
    that as an unstated survey error (the evaluation's `ideal` profile means an exact library;
    `realistic` adds a stated one). Objects the library gave no layout are written where they
    were hung, as a user would measure them after hanging: the recognizer then predicts where
    each should appear instead of searching round the trigger."""
    at = {h.id: h for h in hung}
    moves = [0.0]

    def moved(pose, hid):
        h = at[hid]
        moves.append(math.hypot(h.x - pose.x, h.y - pose.y))
        return dataclasses.replace(pose, x=round(h.x, 4), y=round(h.y, 4), yaw=round(h.yaw, 6))

    def where_hung(hid):
        h = at[hid]
        return MarkerPose(round(h.x, 4), round(h.y, 4), round(h.yaw, 6), round(h.z, 4))

    places = {}
    for pid, p in library.places.items():
        given = p.layout or {}
        places[pid] = dataclasses.replace(
            p, marker=moved(p.marker, f"{pid}_trigger"),
            second_marker=(None if p.second_marker is None
                           else moved(p.second_marker, f"{pid}_room_marker")),
            layout={oid: (moved(given[oid], f"{pid}_{oid}") if oid in given
                          else where_hung(f"{pid}_{oid}")) for oid in p.objects})
    return dataclasses.replace(library, places=places), max(moves)


def with_generated_images(library, pictures):
    """The library with the photos of the pictures drawn for it (None if none were drawn)."""
    if not pictures.generated:
        return None

    def fill(pid, pattern):
        if pattern is None or pattern.image is not None or pid not in pictures.generated:
            return pattern
        return dataclasses.replace(pattern, image=pictures.generated[pid][1])

    return dataclasses.replace(
        library, triggers={k: fill(k, v) for k, v in library.triggers.items()},
        objects={k: fill(k, v) for k, v in library.objects.items()},
        room_marker=fill("room_marker", library.room_marker))


@dataclass
class MapWorld:
    data: dict  # the world file's content
    walls: Walls
    hung: List[Hung]
    library: Optional[object]  # the library as hung: poses on the walls, generated photos
    moved_m: float  # the largest move of a library pose onto its wall


def build(grid, library=None, out_dir=".", name=None, start=None):
    """The world file's content for `grid` (and `library`'s places), pictures under out_dir."""
    walls = trace_walls(grid)
    rooms = rooms_from(grid, walls.free)
    if not rooms:
        raise MapWorldError(grid.source, "", f"no free region of at least {ROOM_MIN_M2} m²")
    segments = walls.segments
    pictures = Pictures(out_dir)
    hung = hang(library, segments, pictures) if library is not None else []
    if start is None:
        sx, sy = next(iter(rooms.values()))
        start = (sx, sy, 0.0)
    data = {
        "name": name or os.path.splitext(os.path.basename(grid.source))[0],
        "walls": [{"points": [[round(float(x), 4), round(float(y), 4)] for x, y in p]}
                  for p in walls.polylines],
        "rooms": {k: {"seed": list(v)} for k, v in rooms.items()},
        "objects": [h.to_dict(out_dir) for h in hung],
        "robot": {"start": {"x": float(start[0]), "y": float(start[1]),
                            "yaw": float(start[2])}},
    }
    lib, moved = None, 0.0
    if library is not None:
        lib, moved = as_hung(with_generated_images(library, pictures) or library, hung)
    return MapWorld(data, walls, hung, lib, moved)

