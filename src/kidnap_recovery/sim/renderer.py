"""The camera's view of the world: a pinhole camera (camera.CameraModel) on the robot.

How: one ray per image column against the wall segments gives each column's wall depth (the
caster, sim/geometry.py, tests each wall only against the columns it spans: walls outside the
field of view cost a few comparisons, so a frame's cost follows what is in view); with a
level camera every wall then spans one interval of rows of its column, so the frame is a colour
per row (floor, ceiling) or per column (wall): cheap, and exact for vertical walls on a flat
floor. Each picture on a wall is drawn with its own homography (the true perspective of a
plane) from a mip level of its texture, masked per column where a nearer wall hides it. A camera pitch is a pure rotation, so a pitched
view is the level view warped by K R K⁻¹; lens distortion is a final remap. Then the webcam
effects (sim/effects.py).
"""
import math

import cv2
import numpy as np

from ..camera import CameraMount
from ..errors import InputError
from .effects import Webcam
from .geometry import cast_rays

NEAR = 0.05  # m: nothing closer to the lens than this is drawn
LIGHT = np.array([0.6, 0.8])  # horizontal direction walls are lit from (windows, corridor lights)
FOG = 40.0  # m: the distance at which surfaces have lost 1/e of their brightness
BASEBOARD = (0.10, 0.55)  # height (m) and relative brightness of the skirting along the walls


def _shade(depth, facing):
    """Brightness factor of a surface at `depth` whose normal has dot `facing` with LIGHT."""
    return (0.82 + 0.18 * facing) * np.exp(-np.asarray(depth) / FOG)


class _Texture:
    """A picture and its mip levels (halved with area averaging), so far pictures do not alias."""

    def __init__(self, path):
        img = cv2.imread(path, cv2.IMREAD_COLOR)
        if img is None:
            raise InputError(f"{path}: cannot read the texture (not a PNG/JPEG?)")
        self.levels = [img]
        while min(self.levels[-1].shape[:2]) > 8:
            h, w = self.levels[-1].shape[:2]
            self.levels.append(cv2.resize(self.levels[-1], ((w + 1) // 2, (h + 1) // 2),
                                          interpolation=cv2.INTER_AREA))

    def level_for(self, scale):
        """The level whose pixels are about the size of screen pixels (scale: screen px per
        texture px at level 0); the sharper one when in between."""
        lvl = int(math.floor(math.log2(1.0 / scale))) if scale < 1 else 0
        return self.levels[min(max(lvl, 0), len(self.levels) - 1)]


class Renderer:
    def __init__(self, world, camera=None, mount=None, effects=None, rng=None):
        self.world = world
        self.camera = camera or world.camera
        self.mount = mount or world.camera_mount
        self.webcam = Webcam(effects or world.effects, rng)
        self.textures = {}
        for o in world.objects:
            if o.texture is not None and o.texture not in self.textures:
                self.textures[o.texture] = _Texture(o.texture)
        m = self.mount
        self._level_mount = CameraMount(m.x, m.y, m.z, m.yaw, 0.0)
        self._pitch_warp = self._pitch_setup() if abs(self.mount.pitch) > 1e-9 else None
        self._distort_maps = self._distortion_setup() if np.any(self.camera.distortion) else None

    # -- the camera -----------------------------------------------------------------------------
    def camera_pose(self, pose):
        """Optical centre (x, y, z) in the map and the heading of the optical axis."""
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        m = self.mount
        return (x + c * m.x - s * m.y, y + s * m.x + c * m.y, m.z), yaw + m.yaw

    def world_to_camera(self, pose, points):
        """Map points (Nx3) to the optical frame of the camera at base pose (x, y, yaw)."""
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        p = np.asarray(points, dtype=float).reshape(-1, 3) - [x, y, 0.0]
        base = np.column_stack([c * p[:, 0] + s * p[:, 1], -s * p[:, 0] + c * p[:, 1], p[:, 2]])
        return self.mount.to_camera(base)

    def project(self, pose, points):
        """Pixels (Nx2) of map points (Nx3) seen from base pose; through camera.py's model."""
        return self.camera.project(self.world_to_camera(pose, points))

    def hidden(self, pose, obj):
        """The share of wall picture `obj`'s image that something standing in front of it
        covers: nothing stands anywhere in a world of walls (realistic.SceneRenderer draws people
        and boxes)."""
        return 0.0

    # -- frames ---------------------------------------------------------------------------------
    def render(self, pose, dt=0.1, yaw_rate=0.0):
        """A webcam frame (BGR uint8) at base pose; dt since the last frame and the turn rate
        drive the exposure's wander and the motion blur."""
        img = self.render_clean(pose)
        blur = abs(yaw_rate) * self.webcam.effects.exposure_time * self.camera.fx
        return self.webcam.apply(img, dt=dt, blur_px=blur)

    def render_clean(self, pose):
        """The ideal image: no noise, no blur, constant exposure."""
        cam = self.camera
        if self._pitch_warp is None:
            img = self._render_level(pose, cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height)
        else:
            h_warp, (cx, cy, w, h) = self._pitch_warp
            level = self._render_level(pose, cam.fx, cam.fy, cx, cy, w, h)
            img = cv2.warpPerspective(level, h_warp, (cam.width, cam.height),
                                      flags=cv2.INTER_LINEAR)
        if self._distort_maps is not None:
            # a barrel lens reaches past the ideal frame's edge at the corners: no black rims
            img = cv2.remap(img, *self._distort_maps, interpolation=cv2.INTER_LINEAR,
                            borderMode=cv2.BORDER_REPLICATE)
        return img

    def _pitch_setup(self):
        """Homography level view -> pitched view, and the level canvas that covers the frame."""
        cam = self.camera
        r = self.mount.rotation.T @ self._level_mount.rotation  # level optical -> pitched optical
        k = cam.K
        # where the pitched frame's border lands in an (unbounded) level image with the same K
        w, h = cam.width, cam.height
        us, vs = np.linspace(-0.5, w - 0.5, 9), np.linspace(-0.5, h - 0.5, 9)
        border = np.array([[u, v, 1.0] for u in us for v in (vs[0], vs[-1])] +
                          [[u, v, 1.0] for u in (us[0], us[-1]) for v in vs])
        rays = (np.linalg.inv(k) @ border.T)
        lvl = k @ (r.T @ rays)
        if np.any(lvl[2] <= 0):
            raise ValueError("camera pitch too steep to render (the view leaves the half-space "
                             "in front of the level camera)")
        lvl = lvl[:2] / lvl[2]
        u0, v0 = np.floor(lvl.min(axis=1))
        u1, v1 = np.ceil(lvl.max(axis=1))
        canvas = (cam.cx - u0, cam.cy - v0, int(u1 - u0) + 1, int(v1 - v0) + 1)
        k_level = np.array([[cam.fx, 0, canvas[0]], [0, cam.fy, canvas[1]], [0, 0, 1.0]])
        return k @ r @ np.linalg.inv(k_level), canvas

    def _distortion_setup(self):
        cam = self.camera
        vv, uu = np.mgrid[0:cam.height, 0:cam.width].astype(np.float32)
        ideal = cam.undistort(np.column_stack([uu.ravel(), vv.ravel()]))
        return (ideal[:, 0].reshape(uu.shape).astype(np.float32),
                ideal[:, 1].reshape(uu.shape).astype(np.float32))

    # -- the level view ----------------------------------------------------------------------------
    def _render_level(self, pose, fx, fy, cx, cy, w, h):
        world = self.world
        (ox, oy, zc), heading = self.camera_pose(pose)
        fwd = np.array([math.cos(heading), math.sin(heading)])
        right = np.array([math.sin(heading), -math.cos(heading)])
        k = (np.arange(w) - cx) / fx
        dirs = fwd[None, :] + k[:, None] * right[None, :]  # forward component 1: t is the depth
        depth, seg, _ = cast_rays((ox, oy), dirs, world.segments)
        hit = seg >= 0
        depth = np.where(hit, np.maximum(depth, NEAR), np.inf)
        # floor and ceiling: the distance of a floor/ceiling pixel depends on its row only
        v = np.arange(h, dtype=float)
        with np.errstate(divide="ignore"):
            d_floor = np.where(v > cy, fy * zc / (v - cy), np.inf)
            d_ceil = np.where(v < cy, fy * (world.wall_height - zc) / (cy - v), np.inf)
        background = np.where((v < cy)[:, None],
                              np.outer(_shade(d_ceil, 0.0), world.ceiling_bgr),
                              np.outer(_shade(d_floor, 0.0), world.floor_bgr))

        # walls: colour per column, lit by the side that faces the camera
        segs = world.segments[np.where(hit, seg, 0)]
        normal = np.column_stack([segs[:, 1] - segs[:, 3], segs[:, 2] - segs[:, 0]])
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        toward = np.sign(np.sum(normal * (np.array([ox, oy]) - segs[:, :2]), axis=1))
        facing = (normal * toward[:, None]) @ LIGHT
        wall = world.segment_colors[np.where(hit, seg, 0)] * _shade(depth, facing)[:, None]
        top = cy - fy * (world.wall_height - zc) / depth
        bottom = cy + fy * zc / depth
        skirt = cy + fy * (zc - BASEBOARD[0]) / depth
        img = self._compose(h, w, background, wall, np.where(hit, top, h), bottom, skirt)

        # pictures, far to near, so that one hung over another (a door in a recess) wins
        origin = np.array([ox, oy])
        todo = []
        for o in world.objects:
            rel = origin - [o.x, o.y]
            if rel @ o.normal <= 0:
                continue  # seen from behind the wall
            todo.append((float(np.hypot(*rel)), o))
        for _, o in sorted(todo, key=lambda t: -t[0]):
            self._draw_object(img, o, origin, zc, fwd, right, dirs, depth, fx, fy, cx, cy)
        return img

    @staticmethod
    def _compose(h, w, background, wall, top, bottom, skirt):
        """The frame from a colour per row (floor/ceiling), per column (wall) and per column
        (skirting): one palette index per pixel, gathered as 32-bit words (a 3-channel np.where
        costs ten times as much)."""
        palette = np.zeros((h + 2 * w, 4), dtype=np.uint8)
        palette[:h, :3] = background
        palette[h:h + w, :3] = np.clip(wall, 0, 255)
        palette[h + w:, :3] = np.clip(wall * BASEBOARD[1], 0, 255)
        r = np.arange(h, dtype=np.int16)[:, None]

        def rows(v):  # first row at or below v, as int16 (clipped to just outside the frame)
            return np.ceil(np.clip(v, -1, h)).astype(np.int16)[None, :]

        last = np.floor(np.clip(bottom, -1, h)).astype(np.int16)[None, :]
        column = (h + np.arange(w)).astype(np.int16)[None, :]
        idx = np.where((r >= rows(top)) & (r <= last), column + np.int16(w) * (r >= rows(skirt)), r)
        words = palette.view(np.uint32).ravel().take(idx)
        return cv2.cvtColor(words.view(np.uint8).reshape(h, w, 4), cv2.COLOR_BGRA2BGR)

    def _draw_object(self, img, o, origin, zc, fwd, right, dirs, wall_depth, fx, fy, cx, cy):
        h, w = img.shape[:2]
        ends = np.array([[o.x, o.y]]) + np.outer([-0.5, 0.5], o.right * o.width)
        d_ends = (ends - origin) @ fwd
        if d_ends.max() <= NEAR:
            return
        # keep the part of the picture in front of the near plane (depth is linear along it)
        s0, s1 = 0.0, 1.0
        if d_ends.min() < NEAR:
            s_near = (NEAR - d_ends[0]) / (d_ends[1] - d_ends[0])
            s0, s1 = (s_near, 1.0) if d_ends[0] < NEAR else (0.0, s_near)
        p0, p1 = ends[0] + s0 * (ends[1] - ends[0]), ends[0] + s1 * (ends[1] - ends[0])
        top, bottom = o.z + o.height / 2 - zc, o.z - o.height / 2 - zc
        quad3 = [(p0, top), (p1, top), (p1, bottom), (p0, bottom)]
        dst = np.array([[cx + fx * ((p - origin) @ right) / ((p - origin) @ fwd),
                         cy - fy * z / ((p - origin) @ fwd)] for p, z in quad3])
        x0, y0 = np.floor(dst.min(axis=0)).astype(int)
        x1, y1 = np.ceil(dst.max(axis=0)).astype(int)
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w - 1), min(y1, h - 1)
        if x1 < x0 or y1 < y0:
            return
        # columns where no nearer wall hides the picture (it hangs on its wall: allow 2 cm)
        cols = slice(x0, x1 + 1)
        t_obj, _, _ = cast_rays(origin, dirs[cols], np.array([[*ends[0], *ends[1]]]))
        visible = t_obj <= wall_depth[cols] + 0.02
        if not visible.any():
            return
        mask = np.zeros((y1 - y0 + 1, x1 - x0 + 1), dtype=np.uint8)
        shift = 4  # sub-pixel corners for fillConvexPoly
        cv2.fillConvexPoly(mask, np.round((dst - [x0, y0]) * (1 << shift)).astype(np.int32), 1,
                           lineType=cv2.LINE_8, shift=shift)
        mask &= visible[None, :].astype(np.uint8)
        roi = img[y0:y1 + 1, x0:x1 + 1]
        facing = float(o.normal @ LIGHT)
        shade = float(_shade(max(float(d_ends.mean()), NEAR), facing))
        if o.texture is None:
            patch = np.empty_like(roi)
            patch[:] = np.clip(np.asarray(o.color, float) * shade, 0, 255).astype(np.uint8)
        else:
            tex0 = self.textures[o.texture].levels[0]
            edges = np.abs(np.diff(np.vstack([dst, dst[:1]]), axis=0))
            heights = np.hypot(*edges[[1, 3]].T).max()
            scale = max(heights / tex0.shape[0],
                        np.hypot(*edges[[0, 2]].T).max() / ((s1 - s0) * tex0.shape[1]))
            tex = self.textures[o.texture].level_for(scale)
            th, tw = tex.shape[:2]
            # texture edge coordinates (pixel centres at +0.5) of the visible part
            src = np.array([[s0 * tw, 0], [s1 * tw, 0], [s1 * tw, th], [s0 * tw, th]]) - 0.5
            hom = cv2.getPerspectiveTransform(src.astype(np.float32),
                                              (dst - [x0, y0]).astype(np.float32))
            patch = cv2.warpPerspective(tex, hom, (roi.shape[1], roi.shape[0]),
                                        flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
            patch = cv2.convertScaleAbs(patch, alpha=shade)
        np.copyto(roi, patch, where=mask[:, :, None].astype(bool))
