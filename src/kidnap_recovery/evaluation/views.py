"""What the simulated camera can see, kidnap poses that see it, and the altered worlds.

A wall picture is "in view" in proportion to the part of it inside the frame and not hidden by a
wall (2-D rays to points along it: the walls are full height); a picture seen from behind or
partly behind the camera is out of view. Kidnap poses are drawn by the walls alone; what a trial
counts also takes away what stands in front (people and boxes: Renderer.hidden) in the frame it
was given. The goal population of a campaign ("within the field of view") is a trigger fully in
view and each of its place's objects at least half in view; a picture at least HIDDEN covered
does not show, and a trigger that does not show leaves no place to name (answerable).
"""
import dataclasses
import math
import os

import cv2
import numpy as np

from .. import artwork
from ..errors import InputError
from ..footprint import ROBOT_RADIUS
from ..gridmap import FREE
from ..matching import TRIGGER_MAX_OFF_AXIS_DEG
from ..pose2d import wrap
from ..sim.geometry import cast_rays, point_segment_distance

OBJECT_IN_VIEW = 0.5  # share of a place's object that must be in the frame for "in view"
# share of a picture a person or box must cover for it not to show, as an object less than
# OBJECT_IN_VIEW in the frame (realistic profile, 10 runs of 40: triggers hidden less were all
# found, 5 of 7 at 0.5-0.7, none of 34 beyond)
HIDDEN = 0.5
MAX_OFF_AXIS = math.radians(TRIGGER_MAX_OFF_AXIS_DEG)  # beyond, ORB rarely finds the trigger
OCCLUSION_SAMPLES = 7
COVER_BGR = (245, 245, 245)  # "covered by white paper" (§4.3.2)


class EvaluationError(InputError):
    """A campaign that cannot be set up (no pose sees the trigger, unknown place, ...)."""


class Cover:
    """The share of each picture that what stands in front covers in the renderer's last frame
    from `pose` (Renderer.hidden), each picture's computed once: a trial asks it of one frame's
    trigger and objects for the field of view, for what is left to name and for the record."""

    def __init__(self, renderer, pose):
        self.renderer, self.pose, self._shares = renderer, pose, {}

    def __call__(self, obj):
        if obj.id not in self._shares:
            self._shares[obj.id] = self.renderer.hidden(self.pose, obj)
        return self._shares[obj.id]


def in_view(renderer, segments, pose, obj, cover=None):
    """Share (0-1) of wall picture `obj` that the camera at base `pose` sees past the walls
    (cover, a Cover of the frame from `pose`: and past what stands in front of it)."""
    (cx, cy, _), _ = renderer.camera_pose(pose)
    cam = np.array([cx, cy])
    if (cam - [obj.x, obj.y]) @ obj.normal <= 0:
        return 0.0  # seen from behind its wall
    corners = obj.corners()
    pc = renderer.world_to_camera(pose, corners)
    if np.any(pc[:, 2] <= 0.05):
        return 0.0
    px = renderer.camera.project(pc).astype(np.float32).reshape(-1, 1, 2)
    cam_model = renderer.camera
    frame = np.float32([[0, 0], [cam_model.width, 0], [cam_model.width, cam_model.height],
                        [0, cam_model.height]]).reshape(-1, 1, 2)
    area = abs(cv2.contourArea(px))
    if area < 1.0:
        return 0.0
    inside, _ = cv2.intersectConvexConvex(px, frame)
    # rays to points across the picture; a hit short of the point is a wall in between
    s = (np.arange(OCCLUSION_SAMPLES) + 0.5) / OCCLUSION_SAMPLES - 0.5
    pts = np.array([obj.x, obj.y]) + np.outer(s * obj.width, obj.right)
    dirs = pts - cam
    t, _, _ = cast_rays(cam, dirs, segments)
    dist = np.hypot(dirs[:, 0], dirs[:, 1])
    seen = np.mean(t >= 1.0 - 0.02 / np.maximum(dist, 1e-6))
    uncovered = 1.0 - cover(obj) if cover is not None else 1.0
    return float(min(1.0, inside / area) * seen * uncovered)


def triggers_in_view(renderer, pose, threshold=0.999):
    """The trigger pictures the camera sees (at least `threshold` of each), past the walls it
    draws: the laser's obstacles (a person's legs, a box) are not walls to it, and what stands
    in front is a Cover's to judge. Tested against the robot's world, legs a few metres away
    hid marked Broun Hall's G in a frame that shows it whole, and naming G counted as a wrong
    place (realistic profile, seed 4 trial 52, the pose 5 cm off)."""
    world = renderer.world
    return [o for o in world.objects if o.label == "trigger"
            and in_view(renderer, world.segments, pose, o) >= threshold]


def sees_case(renderer, case, pose, max_distance=math.inf, cover=None):
    """True when the case's trigger is fully in view, no more than MAX_OFF_AXIS off its normal
    (and no further than max_distance), and each of its objects at least half in view (cover:
    in_view's)."""
    segs, t = case.world.segments, case.target
    (cx, cy, _), _ = renderer.camera_pose(pose)
    d = math.hypot(t.x - cx, t.y - cy)
    off_axis = math.acos(min(1.0, ((cx - t.x) * t.normal[0] + (cy - t.y) * t.normal[1]) / d))
    return (d <= max_distance and off_axis <= MAX_OFF_AXIS
            and in_view(renderer, segs, pose, t, cover) >= 0.999
            and all(in_view(renderer, segs, pose, o, cover) >= OBJECT_IN_VIEW
                    for o in case.objects))


def hidden_pictures(cover, case):
    """The ids of the case's trigger and objects that something standing in front covers (at
    least HIDDEN of each) in the frame of `cover` (a Cover)."""
    pictures = ([case.target] if case.target is not None else []) + list(case.objects)
    return {o.id for o in pictures if cover(o) >= HIDDEN}


def free_pose(sim, gridmap, x, y):
    return (gridmap.value_at(x, y) == FREE
            and sim.clearance(x, y) >= ROBOT_RADIUS + 0.05)


def sample_in_view(rng, sim, gridmap, case, distance=(2.0, 10.0), max_off_axis=MAX_OFF_AXIS,
                   max_aim_error=math.radians(15), max_side=3.5, tries=200, per_distance=50):
    """A pose from which the case's trigger and objects are in view: distance to the trigger
    uniform in `distance` (the thesis's Table 11 spans 3.4-10.1 m), up to `max_off_axis` off the
    marker's normal and `max_side` to its side (the hallways are 3 m wide, room 368 6.5 m), aimed
    at the trigger give or take `max_aim_error`. Sideways offsets are drawn at each distance
    until one fits, so that far poses are not under-represented."""
    t = case.target
    for _ in range(tries):
        d = rng.uniform(*distance)
        side = min(d * math.sin(max_off_axis), max_side)
        for _ in range(per_distance):
            u = rng.uniform(-side, side)
            a = math.sqrt(d * d - u * u)
            x = t.x + a * t.normal[0] + u * t.right[0]
            y = t.y + a * t.normal[1] + u * t.right[1]
            yaw = math.atan2(t.y - y, t.x - x) + rng.uniform(-max_aim_error, max_aim_error)
            if free_pose(sim, gridmap, x, y) and sees_case(sim.renderer, case, (x, y, yaw)):
                return x, y, wrap(yaw)
    raise EvaluationError(f"case {case.name}: no pose {distance[0]}-{distance[1]} m from "
                          f"{t.id} sees it and its objects (tried {tries} distances)")


@dataclasses.dataclass
class Case:
    """What a trial faces: the world it runs in, the trigger picture, the objects that should be
    in view with it, and the place it truly is (None: a trigger that belongs to no place)."""

    name: str
    world: object
    target: object  # the trigger's WallObject
    place: object  # true place id or None
    objects: list


def answerable(case, library, hidden=(), twinned=frozenset()):
    """Whether the case has a place to name: its own, when its trigger shows and the pictures
    of it still showing (not covered, not replaced by a look-alike, not among the `hidden` ids:
    hidden_pictures) single it out, that is, no other place of its trigger holds them all. A
    stray trigger has none; nor has Broun Hall's A with its fire alarm covered (its fiducial
    alone is C's too), nor a place whose trigger a person stands in front of. Where there is
    none, naming no place is the right answer. A case without a trigger (a kidnap anywhere) has
    some place to find.

    `twinned`: where stray triggers may hang (the adversarial campaign), the places with a
    twin (twinned_places). Such a place whose pictures showing do not outnumber those gone
    from its wall (covered, or a look-alike in their stead) has none to name either: the vote
    over sure reports ties with a stray trigger hung with the same pictures at its twin (one
    found and one missed cancel, §3.2), and the laser sees there what it sees at the place. A
    person in front of a picture is no such absence: the camera sees the person."""
    if case.target is None:
        return True
    if case.place is None or case.target.id in hidden:
        return False
    place = library.places[case.place]
    showing = {o.label for o in case.objects if o.label in place.objects and o.id not in hidden}
    if any(showing <= set(q.objects) for q in library.branch(place.trigger) if q.id != place.id):
        return False
    gone = set(place.objects) - {o.label for o in case.objects}
    return place.id not in twinned or len(showing) > len(gone)


def place_case(world, place_id, name=None):
    objs = [o for o in world.objects if o.place == place_id]
    trig = [o for o in objs if o.label == "trigger"]
    if not trig:
        raise EvaluationError(f"{world.source}: no trigger picture of place {place_id}")
    others = [o for o in objs if o.label not in ("trigger", "room_marker")]
    return Case(name or place_id, world, trig[0], place_id, others)


# Thesis Table 10: the places of the thesis's building (Broun Hall) and their objects
THESIS_TABLE_10 = {"A": {"fiducial_1", "fire_alarm"}, "B": {"fire_alarm", "fire_extinguisher",
                                                            "door"},
                   "C": {"fiducial_1", "door"}, "D": {"door", "poster_1"},
                   "E": {"fire_alarm", "poster_2"},
                   "F": {"door", "road_block", "chair_2", "turtlebot"}}


def is_thesis_library(library):
    """True for the thesis's own library (Table 10's places and objects): only there are the
    thesis's tables a comparison."""
    return {pid: set(p.objects) for pid, p in library.places.items()} == THESIS_TABLE_10


def offcentre_places(world, library, gridmap, distance, offsets):
    """The places with a clear line across their hallway `distance` in front of the trigger:
    at every offset either side the robot fits and sees the trigger past every wall."""
    clearance = gridmap.distance_to_obstacle()
    out = []
    for pid in library.places:
        t = place_case(world, pid).target
        ok = True
        for off in sorted({o * side for o in offsets for side in (-1, 1)}):
            x, y = np.array([t.x, t.y]) + distance * t.normal + off * t.right
            row, col = gridmap.world_to_cell(x, y)
            hit, _, _ = cast_rays((x, y), [[t.x - x, t.y - y]], world.segments)
            ok = ok and (bool(gridmap.inside(row, col)) and gridmap.data[row, col] == FREE
                         and clearance[row, col] >= ROBOT_RADIUS + 0.05
                         and hit[0] >= 1.0 - 0.02 / distance)
        if ok:
            out.append(pid)
    if not out:
        raise EvaluationError(f"{library.source}: no place has a free line {distance:g} m in "
                              f"front of its trigger, {max(offsets):g} m either side")
    return out


def covered(world, object_ids):
    """The world with the given pictures covered by white paper of the same size."""
    objs = [dataclasses.replace(o, texture=None, color=COVER_BGR, label=None)
            if o.id in object_ids else o for o in world.objects]
    return dataclasses.replace(world, objects=objs)


def with_objects(world, extra, replace_ids=()):
    """The world with pictures added (and those of `replace_ids` removed)."""
    objs = [o for o in world.objects if o.id not in replace_ids] + list(extra)
    return dataclasses.replace(world, objects=objs)


def covered_cases(world, library):
    """§4.3.2: each place with one of its objects covered, every object in turn."""
    cases = []
    for pid, place in library.places.items():
        base = place_case(world, pid)
        for o in base.objects:
            w = covered(world, {o.id})
            cases.append(Case(f"{pid} without {o.label}", w,
                              next(x for x in w.objects if x.id == base.target.id), pid,
                              [x for x in w.objects if x.id in {b.id for b in base.objects}]))
    return cases


def _picture(like, id, x, y, yaw, texture=None, label=None):
    return dataclasses.replace(like, id=id, x=x, y=y, yaw=yaw, texture=texture or like.texture,
                               label=label or like.label, place=None)


def lookalike_texture(asset_dir, obj, seed):
    """A picture a person would take for `obj`'s but SIFT should not: a poster in the style (and
    with the title) of a generated poster, its content different; any other picture mirrored
    left to right (the same subject, colours and layout; SIFT's descriptors do not match a
    mirror image)."""
    img = cv2.imread(obj.texture)
    path = os.path.join(asset_dir, f"lookalike_{obj.label}_{seed}.png")
    os.makedirs(asset_dir, exist_ok=True)
    h, w = img.shape[:2]
    drawn = artwork.lookalike(obj.label, w, h, seed)
    img = cv2.flip(img, 1) if drawn is None else drawn
    cv2.imwrite(path, img)
    return path


# -- where a stray trigger goes ------------------------------------------------------------------
TWIN_RADIUS = 5.6  # m: how far the LIDAR (URG-04LX) sees; a twin looks the same within it
TWIN_AGREEMENT = 0.9  # share of the free space around a place that its twin has too
BARE_RADIUS = 1.5  # m: no picture this near a stray trigger on its side of the wall
ON_WALL = 0.05  # m: a picture this near a wall line hangs on it
TWIN_STEP = 0.25  # m between the wall spots a place's twin is looked for at, along the walls
FACE_CLEAR = 0.3  # m: a wall face with floor this far in front of it faces the floor
TWIN_COARSE_STEP, TWIN_COARSE_SLACK = 0.5, 0.1  # the quick filter's half disk and its leniency
ROOM_IN_FRONT = 4.0  # m of free floor a stray trigger needs in front (poses 2-8 m away)


@dataclasses.dataclass
class Site:
    """A bare wall spot where a stray trigger is hung, and the place it stands in for: its
    objects are hung at the same offsets from it as at that place."""

    place: str
    x: float
    y: float
    yaw: float
    why: str  # "twin" (the place's image under a symmetry of the floor) or "bare wall"

    @property
    def right(self):
        return np.array([-math.sin(self.yaw), math.cos(self.yaw)])


def floor_symmetries(world):
    """The isometries the floor might have, about the walls' bounding box centre: (name, 2x2
    matrix, centre). The half turn first, then the mirrors; the quarter turns and the diagonal
    mirrors too when the box is square."""
    x0, y0, x1, y1 = world.bounds
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    ops = [("half turn", [[-1, 0], [0, -1]]), ("mirror", [[-1, 0], [0, 1]]),
           ("mirror", [[1, 0], [0, -1]])]
    if abs((x1 - x0) - (y1 - y0)) < 0.1:
        ops += [("quarter turn", [[0, -1], [1, 0]]), ("quarter turn", [[0, 1], [-1, 0]]),
                ("mirror", [[0, 1], [1, 0]]), ("mirror", [[0, -1], [-1, 0]])]
    return [(name, np.array(m, float), centre) for name, m in ops]


def twinned_places(world, library, gridmap):
    """The places whose trigger has a twin: a spot on a wall, at least BARE_RADIUS from it, where
    the LIDAR sees what it sees at the place (_looks_alike), the trigger's surroundings turned
    and moved with it: a spot a turn of the floor takes it to (floor_symmetries; not a mirror,
    which the laser sees reversed), or any spot along the walls, every TWIN_STEP, facing the
    floor (a stretch of the same hallway, the far wall of a room alike both ways). A stray
    trigger hung there with the place's pictures shows the camera and the laser what the place
    shows (answerable)."""
    spots = _wall_spots(world, gridmap, TWIN_STEP)
    out = set()
    for pid in library.places:
        trig = place_case(world, pid).target
        at, normal = np.array([trig.x, trig.y]), np.asarray(trig.normal, float)
        for _, matrix, centre in floor_symmetries(world):
            image = (at - centre) @ matrix.T + centre
            if (np.linalg.det(matrix) > 0 and math.hypot(*(image - at)) >= BARE_RADIUS
                    and point_segment_distance(image[0:1, None], image[1:2, None],
                                               world.segments.T).min() <= ON_WALL
                    and _looks_alike(gridmap, at, normal, matrix, centre - centre @ matrix.T)):
                out.add(pid)
                break
        else:
            if _twin_along_the_walls(gridmap, at, normal, spots):
                out.add(pid)
    return frozenset(out)


def _wall_spots(world, gridmap, step):
    """(x, y, yaw) every `step` m along each wall, on each face whose front is floor, facing it."""
    out = []
    for x1, y1, x2, y2 in world.segments:
        length = math.hypot(x2 - x1, y2 - y1)
        for u in np.arange(step / 2, length, step):
            x, y = x1 + (x2 - x1) * u / length, y1 + (y2 - y1) * u / length
            for side in (1, -1):
                yaw = math.atan2(side * (x2 - x1), -side * (y2 - y1))
                ahead = (x + FACE_CLEAR * math.cos(yaw), y + FACE_CLEAR * math.sin(yaw))
                if gridmap.value_at(*ahead) == FREE:
                    out.append((x, y, yaw))
    return np.array(out).reshape(-1, 3)


def _twin_along_the_walls(gridmap, at, normal, spots):
    """Whether one of `spots` (_wall_spots) at least BARE_RADIUS from `at` looks, to the LIDAR,
    as the wall spot `at` facing `normal` does: first on a coarse half disk of points (a quick
    filter, TWIN_AGREEMENT less TWIN_COARSE_SLACK), then as _looks_alike."""
    spots = spots[np.hypot(spots[:, 0] - at[0], spots[:, 1] - at[1]) >= BARE_RADIUS]
    if not len(spots):
        return False
    pts = _half_disk(at, normal, TWIN_COARSE_STEP)
    turn = spots[:, 2] - math.atan2(normal[1], normal[0])
    c, s = np.cos(turn)[:, None], np.sin(turn)[:, None]
    d = pts - at
    ix = spots[:, 0:1] + c * d[:, 0] - s * d[:, 1]
    iy = spots[:, 1:2] + s * d[:, 0] + c * d[:, 1]
    a = gridmap.value_at(pts[:, 0], pts[:, 1]) == FREE
    b = gridmap.value_at(ix.ravel(), iy.ravel()).reshape(ix.shape) == FREE
    share = np.count_nonzero(a & b, axis=1) / np.maximum(np.count_nonzero(a | b, axis=1), 1)
    for k in np.flatnonzero(share >= TWIN_AGREEMENT - TWIN_COARSE_SLACK):
        matrix = np.array([[c[k, 0], -s[k, 0]], [s[k, 0], c[k, 0]]])
        if _looks_alike(gridmap, at, normal, matrix, spots[k, :2] - at @ matrix.T):
            return True
    return False


def _half_disk(at, normal, step):
    """Points every `step` m within TWIN_RADIUS of `at` and in front of it (along `normal`, the
    side its wall faces: what a LIDAR in front of it can see), N x 2."""
    u = np.arange(-TWIN_RADIUS, TWIN_RADIUS + step / 2, step)
    dx, dy = [a.ravel() for a in np.meshgrid(u, u)]
    keep = (dx * dx + dy * dy <= TWIN_RADIUS ** 2) & (dx * normal[0] + dy * normal[1] > 0)
    return np.column_stack([dx[keep], dy[keep]]) + at


def _looks_alike(gridmap, at, normal, matrix, offset):
    """True when the free space within TWIN_RADIUS in front of point `at` (facing `normal`)
    maps onto free space under the isometry p -> matrix p + offset: the LIDAR cannot tell the
    two spots apart."""
    pts = _half_disk(at, normal, 2 * gridmap.resolution)
    image = pts @ matrix.T + offset
    a = gridmap.value_at(pts[:, 0], pts[:, 1]) == FREE
    b = gridmap.value_at(image[:, 0], image[:, 1]) == FREE
    union = np.count_nonzero(a | b)
    return union > 0 and np.count_nonzero(a & b) / union >= TWIN_AGREEMENT


def _place_pictures(world, library, pid):
    """(trigger, objects in the library's voting order) of place `pid`'s pictures in `world`."""
    case = place_case(world, pid)
    order = {label: k for k, label in enumerate(library.places[pid].objects)}
    return case.target, sorted(case.objects, key=lambda o: order.get(o.label, len(order)))


def _fits(world, gridmap, site, trigger, objects):
    """The site hangs the trigger and the objects at their offsets on a wall, bare of pictures
    on its side, with free floor in front."""
    n = np.array([math.cos(site.yaw), math.sin(site.yaw)])
    offsets = [0.0] + [_offset(trigger, o) for o in objects]
    pts = np.array([site.x, site.y]) + np.outer(offsets, site.right)
    on_wall = point_segment_distance(pts[:, 0:1], pts[:, 1:2], world.segments.T).min(axis=1)
    if not np.all(on_wall <= ON_WALL):
        return False
    t = np.arange(0.3, ROOM_IN_FRONT, gridmap.resolution)
    if not np.all(gridmap.value_at(site.x + t * n[0], site.y + t * n[1]) == FREE):
        return False
    # the face looks out, not into its wall: a thin wall's far face (a cell away) would leave
    # the floor beyond it free in the grid while the picture faces the wall's back
    hit, _, _ = cast_rays(np.array([site.x, site.y]) + 0.01 * n, n, world.segments,
                          reach=ROOM_IN_FRONT)
    if hit[0] < ROOM_IN_FRONT:
        return False
    return not any(math.hypot(o.x - site.x, o.y - site.y) < BARE_RADIUS
                   and abs(wrap(o.yaw - site.yaw)) < 0.1 for o in world.objects)


def _snapped(yaw):
    """A yaw within 1e-6 rad of a multiple of 45 degrees made exact (a file's 1.57079633 is
    pi/2): walls along the axes stay along them."""
    k = round(yaw / (math.pi / 4))
    return k * math.pi / 4 if abs(yaw - k * math.pi / 4) < 1e-6 else yaw


def stray_sites(world, library, gridmap, count=3, seen=None):
    """Up to `count` bare wall spots for stray triggers. First the places' twins: a place's
    marker under a symmetry of the floor, where the LIDAR sees what it sees at the place (the
    symmetries in turn, the places from the last: in Broun Hall the half turn gives E's, D's
    and C's twins, the cases of issue 10); then, in a building with too few, bare walls, those
    farthest from any picture first. seen: Case -> whether the campaign finds a pose that views
    it (its trigger hung at the site with its place's pictures beside it); a site it does not is
    passed over (in AWS RoboMaker's bookstore the first bare wall faced an aisle the robot does
    not fit in, and the campaign stopped)."""
    sites = []

    def add(site, trigger, objects):
        if (len(sites) < count and _fits(world, gridmap, site, trigger, objects)
                and all(math.hypot(s.x - site.x, s.y - site.y) > BARE_RADIUS for s in sites)
                and (seen is None or seen(stray_case(world, site, trigger, [
                    (o, _offset(trigger, o)) for o in objects])))):
            sites.append(site)

    places = list(reversed(library.places))
    pictures = {pid: _place_pictures(world, library, pid) for pid in places}
    for _, matrix, centre in floor_symmetries(world):
        for pid in places:
            trig, objs = pictures[pid]
            at = np.array([trig.x, trig.y])
            x, y = (at - centre) @ matrix.T + centre
            if math.hypot(x - at[0], y - at[1]) < BARE_RADIUS:
                continue  # on the symmetry's axis: its twin is itself
            nx, ny = matrix @ trig.normal
            if _looks_alike(gridmap, at, np.asarray(trig.normal, float), matrix,
                            centre - centre @ matrix.T):
                add(Site(pid, x, y, _snapped(math.atan2(ny, nx)), "twin"), trig, objs)
    # bare walls: points every metre along each wall, both faces, far from pictures first
    spots = []
    for x1, y1, x2, y2 in world.segments:
        length = math.hypot(x2 - x1, y2 - y1)
        for u in np.arange(0.5, length - 0.49, 1.0):
            x, y = x1 + (x2 - x1) * u / length, y1 + (y2 - y1) * u / length
            far = min([math.hypot(o.x - x, o.y - y) for o in world.objects] + [math.inf])
            for side in (1, -1):
                spots.append((-far, x, y, math.atan2(side * (x2 - x1), -side * (y2 - y1))))
    for k, (_, x, y, yaw) in enumerate(sorted(spots)):
        if len(sites) >= count:
            break
        pid = places[k % len(places)]
        add(Site(pid, x, y, yaw, "bare wall"), *pictures[pid])
    return sites


def _offset(trigger, o):
    """Where picture `o` hangs beside `trigger`, along its wall (m, to its right)."""
    return float((np.array([o.x, o.y]) - [trigger.x, trigger.y]) @ trigger.right)


def stray_case(world, site, trigger, objects, k=0, note=""):
    """The Case of a stray trigger (like `trigger`) hung at `site` with `objects`, (picture,
    offset along the wall) pairs, beside it: site k's."""
    t = _picture(trigger, f"stray_trigger_{k}", site.x, site.y, site.yaw)
    hung = []
    for o, offset in objects:
        x, y = np.array([site.x, site.y]) + offset * site.right
        hung.append(_picture(o, f"stray_{k}_{o.id}", float(x), float(y), site.yaw))
    what = f"with {_names(hung)}" if hung else "alone"
    name = f"stray trigger {what} ({site.place}'s {site.why}{note})"
    return Case(name, with_objects(world, [t] + hung), t, None, hung)


def _names(objects):
    return " and ".join(o.label or f"a look-alike of {o.id.split('lookalike_', 1)[-1]}"
                        for o in objects)


def adversarial_cases(world, library, asset_dir, gridmap=None, seen=None):
    """Covered objects (§4.3.2), stray triggers and look-alike pictures (issue 10), from the
    building's own places and walls. Stray triggers stand at stray_sites(): the first alone,
    with the first object of its place and with that and a look-alike of the place's last
    object; the second with its place's first object; the third with its place's first object
    and, where the last would be, the second's last object (no place's set). Then the second's
    place with its last object replaced by a look-alike: it is still that place, or nothing."""
    gridmap = gridmap if gridmap is not None else world.to_gridmap()
    cases = covered_cases(world, library)
    sites = stray_sites(world, library, gridmap, seen=seen)
    pictures = {s.place: _place_pictures(world, library, s.place) for s in sites}

    def stray(k, objects, note=""):
        """Site k's stray trigger with `objects`: (picture, offset from the trigger) pairs."""
        site = sites[k]
        return stray_case(world, site, pictures[site.place][0], objects, k, note)

    def offset(pid, o):
        return _offset(pictures[pid][0], o)

    def lookalike(o, seed):
        return dataclasses.replace(o, id=f"lookalike_{o.label}", label=None,
                                   texture=lookalike_texture(asset_dir, o, seed))

    if sites:
        p0 = sites[0].place
        objs = pictures[p0][1]
        cases.append(stray(0, []))
        if objs:
            rest = f", without {_names(objs[1:])}" if len(objs) > 1 else ""
            cases.append(stray(0, [(objs[0], offset(p0, objs[0]))], rest))
        if len(objs) > 1:
            fake = lookalike(objs[-1], 1032)
            cases.append(stray(0, [(objs[0], offset(p0, objs[0])),
                                   (fake, offset(p0, objs[-1]))]))
    if len(sites) > 1:
        p1 = sites[1].place
        objs = pictures[p1][1]
        if objs:
            rest = f", without {_names(objs[1:])}" if len(objs) > 1 else ""
            cases.append(stray(1, [(objs[0], offset(p1, objs[0]))], rest))
    if len(sites) > 2:
        p1, p2 = sites[1].place, sites[2].place
        objs = pictures[p2][1]
        sets = [set(p.objects) for p in library.places.values()]
        others = [p1] + [pid for pid in library.places if pid not in (p1, p2)]
        foreign = [o for pid in others for o in reversed(_place_pictures(world, library, pid)[1])
                   if o.label not in {x.label for x in objs}
                   and not any(s <= {objs[0].label, o.label} for s in sets)]
        if len(objs) > 1 and foreign:
            cases.append(stray(2, [(objs[0], offset(p2, objs[0])),
                                   (foreign[0], offset(p2, objs[-1]))], ", no place's set"))
    if len(sites) > 1 and pictures[sites[1].place][1]:
        # a real place whose last object was replaced by a look-alike: it is still it, or nothing
        pid = sites[1].place
        real = pictures[pid][1][-1]
        fake = lookalike(real, 1031)
        w = with_objects(world, [fake], replace_ids={real.id})
        c = place_case(w, pid)
        cases.append(Case(f"{pid} with a look-alike of {real.label}", w, c.target, pid,
                          c.objects))  # the look-alike among them: it keeps the place
    return cases
