"""What the simulated camera can see, kidnap poses that see it, and the altered worlds.

A wall picture is "in view" in proportion to the part of it inside the frame and not hidden by a
wall (2-D rays to points along it: the walls are full height); a picture seen from behind or
partly behind the camera is out of view. The goal population of a campaign ("within the field
of view") is a trigger fully in view and each of its place's objects at least half in view.
"""
import dataclasses
import math
import os

import cv2
import numpy as np

from .. import artwork
from ..errors import InputError
from ..gridmap import FREE
from ..pose2d import wrap
from ..sim.geometry import cast_rays
from ..sim.simulation import ROBOT_RADIUS

OBJECT_IN_VIEW = 0.5  # share of a place's object that must be in the frame for "in view"
MAX_OFF_AXIS = math.radians(50)  # off the marker's normal: beyond, a marker is seen too obliquely
OCCLUSION_SAMPLES = 7
COVER_BGR = (245, 245, 245)  # "covered by white paper" (§4.3.2)


class EvaluationError(InputError):
    """A campaign that cannot be set up (no pose sees the trigger, unknown place, ...)."""


def in_view(renderer, segments, pose, obj):
    """Share (0-1) of wall picture `obj` that the camera at base `pose` sees."""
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
    return float(min(1.0, inside / area) * seen)


def triggers_in_view(renderer, world, pose, threshold=0.999):
    """The trigger pictures of `world` the camera sees (at least `threshold` of each)."""
    return [o for o in world.objects if o.label == "trigger"
            and in_view(renderer, world.segments, pose, o) >= threshold]


def sees_case(renderer, case, pose, max_distance=math.inf):
    """True when the case's trigger is fully in view, no more than MAX_OFF_AXIS off its normal
    (and no further than max_distance), and each of its objects at least half in view."""
    segs, t = case.world.segments, case.target
    (cx, cy, _), _ = renderer.camera_pose(pose)
    d = math.hypot(t.x - cx, t.y - cy)
    off_axis = math.acos(min(1.0, ((cx - t.x) * t.normal[0] + (cy - t.y) * t.normal[1]) / d))
    return (d <= max_distance and off_axis <= MAX_OFF_AXIS
            and in_view(renderer, segs, pose, t) >= 0.999
            and all(in_view(renderer, segs, pose, o) >= OBJECT_IN_VIEW for o in case.objects))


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


def place_case(world, place_id, name=None):
    objs = [o for o in world.objects if o.place == place_id]
    trig = [o for o in objs if o.label == "trigger"]
    if not trig:
        raise EvaluationError(f"{world.source}: no trigger picture of place {place_id}")
    others = [o for o in objs if o.label not in ("trigger", "room_marker")]
    return Case(name or place_id, world, trig[0], place_id, others)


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


def _picture(like, id, x, y, yaw, texture=None, label=None, z=None, width=None, height=None):
    return dataclasses.replace(like, id=id, x=x, y=y, yaw=yaw, texture=texture or like.texture,
                               label=label or like.label, place=None,
                               z=like.z if z is None else z,
                               width=like.width if width is None else width,
                               height=like.height if height is None else height)


def lookalike_texture(asset_dir, object_id, like_path, seed):
    """A poster in the style (and with the title) of a library poster, its content different."""
    titles = {"poster_1": "ROBOT SEMINAR", "poster_2": "CAREER FAIR"}
    h, w = cv2.imread(like_path).shape[:2]
    path = os.path.join(asset_dir, f"lookalike_{object_id}_{seed}.png")
    os.makedirs(asset_dir, exist_ok=True)
    cv2.imwrite(path, artwork.poster(w, h, seed, titles.get(object_id)))
    return path


def adversarial_cases(world, library, asset_dir):
    """Covered objects (§4.3.2), stray triggers and look-alike posters (issue 10). A stray
    trigger stands on a bare wall at the south end of a hallway, where C, D or E's wall would be
    turned by a half turn (the building looks the same turned about its centre)."""
    cases = covered_cases(world, library)
    trig = next(o for o in world.objects if o.label == "trigger")
    lab = {o.label: o for o in world.objects if o.place and o.label}
    north = math.pi / 2

    def stray(name, x, objects):
        t = _picture(trig, f"stray_trigger_{name}", x, 0.0, north)
        w = with_objects(world, [t] + objects)
        return Case(f"stray trigger {name}", w, t, None, objects)

    def at(label, x, texture=None):
        return _picture(lab[label], f"stray_{label}_{x}", x, 0.0, north, texture=texture)

    poster_2 = next(o for o in world.objects if o.label == "poster_2")
    fake_2 = lookalike_texture(asset_dir, "poster_2", poster_2.texture, 1032)
    cases += [
        stray("alone (E's twin)", 15.0, []),
        stray("with a fire alarm (E's twin, no poster)", 15.0, [at("fire_alarm", 15.8)]),
        stray("with a fire alarm and a look-alike of poster 2 (E's twin)", 15.0,
              [at("fire_alarm", 15.8), at("poster_2", 14.15, fake_2)]),
        stray("with a door (D's twin, no poster)", 1.5, [at("door", 2.4)]),
        stray("with fiducial 1 and poster 1 (C's twin, no place's set)", 28.5,
              [at("fiducial_1", 29.3), at("poster_1", 27.6)]),
    ]
    # a real place whose poster was replaced by a look-alike: it is still D, or nothing
    poster_1 = next(o for o in world.objects if o.label == "poster_1")
    fake_1 = lookalike_texture(asset_dir, "poster_1", poster_1.texture, 1031)
    fake = dataclasses.replace(poster_1, id="lookalike_poster_1", texture=fake_1, label=None)
    w = with_objects(world, [fake], replace_ids={poster_1.id})
    d = place_case(w, "D")
    cases.append(Case("D with a look-alike of poster 1", w, d.target, "D", d.objects + [fake]))
    return cases
