"""A person's photo of a picture on a wall, taken with the simulated camera (issue 17).

For a library photo a person stands 1-3 m in front of the picture (further when it would not
fit the frame, nearer when it would fill less than MIN_FILL of it: a small sign is framed, not
shot from across the hall), a few degrees off its normal, holds the camera at about the picture's height,
level give or take a few degrees, and takes one frame: the world's walls, light and the
camera's effects (exposure, blur, noise, vignetting) are in it. Then they rectify it by
clicking its four corners (a pixel or so off) and crop it to the picture. The photo keeps the
pixels the picture had in the frame: a far or small picture gives a small photo. Where a narrow
aisle leaves no such spot, they step in until the picture nearly fills the frame, their back to
the shelf behind.
"""
import math

import numpy as np

from ..camera import CameraMount
from ..errors import InputError
from ..matching import rectify
from .geometry import point_segment_distance
from .renderer import Renderer

DISTANCE_M = (1.0, 3.0)
OFF_AXIS_DEG = (2.0, 8.0)
HEIGHT_M = 0.1  # the camera within this of the picture's centre height
PITCH_DEG = 3.0  # and tilted up or down by at most this
AIM_DEG = 1.5  # aimed at the picture's centre give or take this
FILL = 0.8  # the picture spans at most this share of the frame's width and height
MIN_FILL = 0.4  # and at least this share of one of them (as near as 0.5 m, to frame it)
NEAREST_M = 0.5
CLICK_PX = 1.0  # sd of each corner clicked when rectifying
STAND_OFF_M = 0.25  # the photographer's distance to any wall
# no room for that (a narrow aisle): they step in until the picture nearly fills the frame, with
# their back to the shelf behind
CRAMPED_FILL = 0.95
CRAMPED_STAND_OFF_M = 0.15


def _extent(obj, camera):
    """The distance (m) at which the picture just fills the frame's width or height."""
    return max(obj.width * camera.fx / camera.width, obj.height * camera.fy / camera.height)


def distance_range(obj, camera):
    """(near, far) distances: DISTANCE_M, pushed out until the picture fits in FILL of the frame,
    and drawn in (not nearer than NEAREST_M) until it fills MIN_FILL of it."""
    extent = _extent(obj, camera)
    fit, fill = extent / FILL, max(NEAREST_M, extent / MIN_FILL)
    near = max(min(DISTANCE_M[0], fill), fit)
    return near, max(near, min(DISTANCE_M[1], fill))


def take(world, obj, rng, camera=None, tries=50):
    """(photo BGR, camera position (x, y, z), distance m, off-axis deg) of wall picture `obj`:
    taken from distance_range(), or where that leaves no room (a narrow aisle) from as near as
    CRAMPED_FILL of the frame with CRAMPED_STAND_OFF_M behind."""
    cam = camera or world.camera
    near, far = distance_range(obj, cam)
    shot = _shoot(world, obj, rng, cam, (near, far), STAND_OFF_M, tries)
    if shot is not None:
        return shot
    cramped = min(near, max(NEAREST_M, _extent(obj, cam) / CRAMPED_FILL))
    shot = _shoot(world, obj, rng, cam, (cramped, far), CRAMPED_STAND_OFF_M, tries)
    if shot is None:
        raise InputError(f"{world.source}: objects[{world.objects.index(obj)}] ({obj.id}): no "
                         f"pose {near:.1f}-{far:.1f} m in front of it sees it whole, nor "
                         f"{cramped:.1f}-{far:.1f} m with {CRAMPED_STAND_OFF_M:g} m behind "
                         f"(tried {tries} each)")
    return shot


def _shoot(world, obj, rng, cam, distances, stand_off, tries):
    """take()'s photo from `distances` (near, far) with `stand_off` m to any wall, or None."""
    from ..evaluation.views import in_view  # what the camera sees, as the campaigns judge it

    centre, n, right = np.array([obj.x, obj.y]), obj.normal, obj.right
    for _ in range(tries):
        d = rng.uniform(*distances)
        off = math.radians(rng.uniform(*OFF_AXIS_DEG)) * rng.choice((-1.0, 1.0))
        x, y = centre + d * (math.cos(off) * n + math.sin(off) * right)
        if point_segment_distance(x, y, world.segments.T).min() < stand_off:
            continue
        yaw = math.atan2(obj.y - y, obj.x - x) + math.radians(rng.uniform(-AIM_DEG, AIM_DEG))
        z = obj.z + rng.uniform(-HEIGHT_M, HEIGHT_M)
        pitch = math.atan2(z - obj.z, d) + math.radians(rng.uniform(-PITCH_DEG, PITCH_DEG))
        renderer = Renderer(world, camera=cam, mount=CameraMount(0.0, 0.0, z, 0.0, pitch),
                            rng=rng)
        pose = (float(x), float(y), yaw)
        if in_view(renderer, world.segments, pose, obj) < 0.999:
            continue
        frame = renderer.render(pose)
        corners = renderer.project(pose, obj.corners()) + rng.normal(0, CLICK_PX, (4, 2))
        photo = rectify(frame, corners, obj.width / obj.height)
        return photo, (float(x), float(y), z), float(d), math.degrees(off)
    return None
