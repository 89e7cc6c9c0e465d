"""The simulated building: walls, rooms, pictures on the walls, the robot and its sensors.

The YAML format is documented in docs/world_format.md. Units: metres and radians in the map
frame (REP 103); colours are [r, g, b] 0-255 in the file and BGR inside (OpenCV's order).
"""
import math
import os
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np

from .. import yamlfile
from ..camera import CameraModel, CameraMount, CameraError
from ..errors import InputError
from ..gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from ..yamlfile import shown
from .effects import WebcamEffects
from .geometry import point_segment_distance
from .laser import Laser
from .robot import OdometryNoise

DEFAULT_WALL_RGB = (222, 214, 196)
DOOR_BGR = (90, 120, 150)  # a wooden door leaf
# Bounds that only a typo exceeds (a coordinate in mm, a step in degrees): past them the
# simulator would try to allocate gigabytes rather than fail.
MAX_GRID_CELLS = 50_000_000  # 350 x 350 m at 5 cm
MAX_IMAGE_SIDE = 16384  # px
MAX_BEAMS = 100_000


class WorldError(InputError):
    """Invalid world file; str() names the file and the key path."""

    def __init__(self, source, key, message):
        super().__init__(f"{source}: {key}: {message}" if key else f"{source}: {message}")


@dataclass
class WallObject:
    """A planar picture (or a plain coloured panel) on a wall, facing direction `yaw`."""

    id: str
    x: float  # centre on the wall, map frame
    y: float
    z: float  # centre height above the floor
    yaw: float  # direction the picture faces (its outward normal)
    width: float
    height: float
    texture: Optional[str] = None  # absolute path of the picture (its true appearance)
    color: Optional[Tuple[int, int, int]] = None  # BGR, for panels without a picture
    label: Optional[str] = None  # what it is: a library object/trigger id (evaluation only)
    place: Optional[str] = None  # the library place it belongs to, if any
    generated: bool = False  # its picture was drawn by `kidnap_recovery world`, not supplied

    @property
    def normal(self):
        return np.array([math.cos(self.yaw), math.sin(self.yaw)])

    @property
    def right(self):
        """Unit vector along the picture, left to right as seen by someone facing it."""
        return np.array([-math.sin(self.yaw), math.cos(self.yaw)])

    def corners(self):
        """World corners (4x3): top-left, top-right, bottom-right, bottom-left, seen from the front."""
        c = np.array([self.x, self.y])
        half = self.right * self.width / 2
        top, bottom = self.z + self.height / 2, self.z - self.height / 2
        left, right = c - half, c + half
        return np.array([[*left, top], [*right, top], [*right, bottom], [*left, bottom]])


@dataclass
class Room:
    id: str
    name: str
    seed: Tuple[float, float]  # a point inside: the map's free space is flood-filled from it


@dataclass
class Door:
    """A door leaf across a doorway (x1, y1, x2, y2): a wall segment when closed."""

    id: str
    leaf: Tuple[float, float, float, float]
    closed: bool


@dataclass
class World:
    name: str
    source: str
    wall_height: float
    segments: np.ndarray  # (N, 4) float: x1, y1, x2, y2
    segment_colors: np.ndarray  # (N, 3) uint8 BGR
    objects: List[WallObject]
    rooms: Dict[str, Room]
    start: Tuple[float, float, float]
    camera: CameraModel
    sensor: Tuple[float, float, float]  # focal length, sensor width, sensor height (mm)
    camera_mount: CameraMount
    camera_rate: float
    effects: WebcamEffects
    laser: Laser
    odometry: OdometryNoise
    max_v: float = 0.7
    max_w: float = math.pi
    floor_bgr: Tuple[int, int, int] = (120, 130, 138)
    ceiling_bgr: Tuple[int, int, int] = (235, 238, 240)
    doors: Tuple[Door, ...] = ()  # the closed ones' leaves are in segments
    # the scripted demo's kidnaps (label, (x, y, yaw)); none: the demo draws its own
    # (evaluation/demo.py)
    kidnaps: Tuple[Tuple[str, Tuple[float, float, float]], ...] = ()

    @classmethod
    def load(cls, path):
        data = yamlfile.read(path, lambda message: WorldError(path, "", message))
        return _Parser(path).world(data)

    def object(self, object_id):
        return next(o for o in self.objects if o.id == object_id)

    def camera_model(self, width=None, height=None):
        """The world's camera, or the same lens and sensor in another video mode."""
        if width is None and height is None:
            return self.camera
        focal, sensor_w, sensor_h = self.sensor
        try:
            cam = CameraModel.from_sensor_geometry(focal, sensor_w, sensor_h, width, height)
        except CameraError as e:
            raise WorldError(self.source, "camera", str(e)) from None
        cam.distortion = self.camera.distortion.copy()
        return cam

    @property
    def bounds(self):
        """(xmin, ymin, xmax, ymax) of the walls."""
        s = self.segments
        xs, ys = np.concatenate([s[:, 0], s[:, 2]]), np.concatenate([s[:, 1], s[:, 3]])
        return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())

    def to_gridmap(self, resolution=0.05, wall_thickness=0.10, margin=1.0):
        """The occupancy grid a good SLAM run would give: walls occupied (wall_thickness wide),
        the space reachable from every room's seed free, the rest unknown."""
        import cv2

        xmin, ymin, xmax, ymax = self.bounds
        cells = (xmax - xmin + 2 * margin) * (ymax - ymin + 2 * margin) / resolution ** 2
        if not cells <= MAX_GRID_CELLS:  # in floats: an absurd span may overflow to inf
            raise WorldError(self.source, "walls", f"span {xmax - xmin:g} x {ymax - ymin:g} m: "
                             f"{cells:.3g} cells at {resolution:g} m, too many for a grid map")
        ox = math.floor((xmin - margin) / resolution) * resolution
        oy = math.floor((ymin - margin) / resolution) * resolution
        w = int(math.ceil((xmax + margin - ox) / resolution))
        h = int(math.ceil((ymax + margin - oy) / resolution))
        grid = GridMap(np.full((h, w), UNKNOWN, dtype=np.int8), resolution, (ox, oy, 0.0),
                       source=self.source)
        # a cell is a wall cell if its centre lies within half a wall of a segment; at least
        # half a cell, so that a wall never has a gap a 4-connected flood fill could leak through
        half = max(wall_thickness / 2, resolution * 0.5 * math.sqrt(2))
        occ = np.zeros((h, w), dtype=bool)
        pad = int(math.ceil(half / resolution)) + 1
        for seg in self.segments:
            r0, c0 = grid.world_to_cell(min(seg[0], seg[2]), min(seg[1], seg[3]))
            r1, c1 = grid.world_to_cell(max(seg[0], seg[2]), max(seg[1], seg[3]))
            r0, c0 = max(int(r0) - pad, 0), max(int(c0) - pad, 0)
            r1, c1 = min(int(r1) + pad, h - 1), min(int(c1) + pad, w - 1)
            rows, cols = np.mgrid[r0:r1 + 1, c0:c1 + 1]
            x, y = grid.cell_to_world(rows, cols)
            occ[r0:r1 + 1, c0:c1 + 1] |= point_segment_distance(x, y, seg) <= half
        fill = np.where(occ, 255, 0).astype(np.uint8)
        mask = np.zeros((h + 2, w + 2), dtype=np.uint8)
        for room in self.rooms.values():
            r, c = grid.world_to_cell(*room.seed)
            if not grid.inside(r, c) or occ[r, c]:
                raise WorldError(self.source, f"rooms.{room.id}.seed", "not in free space")
            if fill[r, c] == 0:
                cv2.floodFill(fill, mask, (int(c), int(r)), 128, flags=4)
        grid.data[fill == 128] = FREE
        grid.data[occ] = OCCUPIED
        return grid


class _Parser(yamlfile.Checker):
    error = WorldError

    def __init__(self, source):
        super().__init__(source)
        self.base = os.path.dirname(os.path.abspath(source))

    def number(self, value, key, positive=False, minimum=None):
        if (isinstance(value, bool) or not isinstance(value, (int, float))
                or not math.isfinite(value)):
            self.fail(key, f"expected a number, got {yamlfile.kind(value)}")
        if positive and value <= 0:
            self.fail(key, f"expected a positive number, got {value}")
        if minimum is not None and value < minimum:
            self.fail(key, f"expected at least {minimum}, got {value}")
        return float(value)

    def point(self, value, key):
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            self.fail(key, f"expected [x, y], got {shown(value)}")
        return tuple(self.number(v, f"{key}[{i}]") for i, v in enumerate(value))

    def color(self, value, key):
        if (not isinstance(value, (list, tuple)) or len(value) != 3
                or not all(isinstance(v, int) and 0 <= v <= 255 for v in value)):
            self.fail(key, f"expected [r, g, b] with 0-255 integers, got {shown(value)}")
        return (value[2], value[1], value[0])

    def fields(self, value, key, names):
        """Optional numeric fields of a dataclass, keeping its defaults for the absent ones."""
        value = self.mapping(value or {}, key, optional=names)
        return {k: self.number(v, f"{key}.{k}") for k, v in value.items()}

    def world(self, data):
        data = self.mapping(data, "", required=("walls", "rooms", "robot"),
                            optional=("name", "wall_height", "wall_color", "floor_color",
                                      "ceiling_color", "objects", "camera", "laser", "doors"))
        wall_height = self.number(data.get("wall_height", 2.7), "wall_height", positive=True)
        default_color = self.color(data.get("wall_color", list(DEFAULT_WALL_RGB)), "wall_color")
        segments, colors = self.walls(data["walls"], default_color)
        doors = self.doors(data.get("doors") or [])
        closed = [d.leaf for d in doors if d.closed]
        if closed:
            segments = np.vstack([segments, closed])
            colors = np.vstack([colors, np.tile(DOOR_BGR, (len(closed), 1)).astype(np.uint8)])
        objects = self.objects(data.get("objects") or [])
        rooms = self.rooms(data["rooms"])
        robot = self.mapping(data["robot"], "robot", required=("start",),
                             optional=("max_v", "max_w", "odometry", "kidnaps"))
        start = self.pose(robot["start"], "robot.start")
        kidnaps = self.kidnaps(robot.get("kidnaps") or [])
        odometry = OdometryNoise(**self.fields(robot.get("odometry"), "robot.odometry",
                                               tuple(OdometryNoise.__dataclass_fields__)))
        camera, sensor, mount, rate, effects = self.camera(data.get("camera") or {})
        laser_cfg = self.mapping(data.get("laser") or {}, "laser",
                                 optional=tuple(Laser.__dataclass_fields__))
        try:
            laser = Laser(**{k: (v if k == "frame_id" else self.number(v, f"laser.{k}"))
                             for k, v in laser_cfg.items()})
        except ValueError as e:
            self.fail("laser", str(e))
        beams = (laser.angle_max - laser.angle_min) / laser.angle_increment
        if not beams < MAX_BEAMS:
            self.fail("laser.angle_increment", f"{beams:.3g} beams: expected at most {MAX_BEAMS}")
        extra = {}
        for k in ("floor_color", "ceiling_color"):
            if k in data:
                extra[k.replace("_color", "_bgr")] = self.color(data[k], k)
        return World(name=str(data.get("name", os.path.basename(self.source))), source=self.source,
                     wall_height=wall_height, segments=segments, segment_colors=colors,
                     objects=objects, rooms=rooms, start=start, camera=camera, sensor=sensor,
                     camera_mount=mount, camera_rate=rate, effects=effects, laser=laser,
                     odometry=odometry, doors=doors, kidnaps=kidnaps,
                     max_v=self.number(robot.get("max_v", 0.7), "robot.max_v", positive=True),
                     max_w=self.number(robot.get("max_w", math.pi), "robot.max_w", positive=True),
                     **extra)

    def pose(self, value, key, optional=()):
        pose = self.mapping(value, key, required=("x", "y", "yaw"), optional=optional)
        return tuple(self.number(pose[k], f"{key}.{k}") for k in ("x", "y", "yaw"))

    def kidnaps(self, kidnaps):
        if not isinstance(kidnaps, list):
            self.fail("robot.kidnaps", f"expected a list of poses, got {yamlfile.kind(kidnaps)}")
        out = []
        for i, k in enumerate(kidnaps):
            key = f"robot.kidnaps[{i}]"
            pose = self.pose(k, key, optional=("label",))
            label = k.get("label", f"kidnapped to ({pose[0]:g}, {pose[1]:g})")
            if not isinstance(label, str):
                self.fail(f"{key}.label", f"expected a text, got {shown(label)}")
            out.append((label, pose))
        return tuple(out)

    def walls(self, walls, default_color):
        if not isinstance(walls, list) or not walls:
            self.fail("walls", "expected a non-empty list of polylines")
        segs, colors = [], []
        for i, wall in enumerate(walls):
            key = f"walls[{i}]"
            wall = self.mapping(wall, key, required=("points",), optional=("color",))
            color = self.color(wall["color"], f"{key}.color") if "color" in wall else default_color
            pts = wall["points"]
            if not isinstance(pts, list) or len(pts) < 2:
                self.fail(f"{key}.points", "expected a list of at least two [x, y] points")
            pts = [self.point(p, f"{key}.points[{j}]") for j, p in enumerate(pts)]
            for a, b in zip(pts, pts[1:]):
                if a != b:
                    segs.append((*a, *b))
                    colors.append(color)
        return np.array(segs, dtype=float), np.array(colors, dtype=np.uint8)

    def doors(self, doors):
        if not isinstance(doors, list):
            self.fail("doors", f"expected a list, got {yamlfile.kind(doors)}")
        out = []
        for i, d in enumerate(doors):
            key = f"doors[{i}]"
            d = self.mapping(d, key, required=("id", "points", "closed"))
            pts = d["points"]
            if not isinstance(pts, list) or len(pts) != 2:
                self.fail(f"{key}.points", "expected the two ends of the leaf, [[x, y], [x, y]]")
            a, b = (self.point(p, f"{key}.points[{j}]") for j, p in enumerate(pts))
            if a == b:
                self.fail(f"{key}.points", "the leaf's ends are the same point")
            if not isinstance(d["closed"], bool):
                self.fail(f"{key}.closed", f"expected true or false, got {shown(d['closed'])}")
            if isinstance(d["id"], bool) or not isinstance(d["id"], (str, int)):
                self.fail(f"{key}.id", f"expected a name, got {shown(d['id'])}")
            out.append(Door(str(d["id"]), (*a, *b), d["closed"]))
        return tuple(out)

    def objects(self, objects):
        if not isinstance(objects, list):
            self.fail("objects", f"expected a list, got {yamlfile.kind(objects)}")
        out, seen = [], set()
        for i, o in enumerate(objects):
            key = f"objects[{i}]"
            o = self.mapping(o, key, required=("id", "x", "y", "z", "yaw", "width", "height"),
                             optional=("texture", "color", "label", "place", "generated"))
            for k in ("id", "label", "place"):
                if k in o and (isinstance(o[k], bool) or not isinstance(o[k], (str, int))):
                    self.fail(f"{key}.{k}", f"expected a name, got {shown(o[k])}")
            if o["id"] in seen:
                self.fail(f"{key}.id", f"duplicate id {shown(o['id'])}")
            seen.add(o["id"])
            if ("texture" in o) == ("color" in o):
                self.fail(key, "expected exactly one of texture, color")
            texture = None
            if "texture" in o:
                texture = os.path.normpath(os.path.join(self.base, str(o["texture"])))
                if not os.path.isfile(texture):
                    self.fail(f"{key}.texture", f"image not found: {texture}")
            color = self.color(o["color"], f"{key}.color") if "color" in o else None
            generated = o.get("generated", False)
            if not isinstance(generated, bool):
                self.fail(f"{key}.generated", f"expected true or false, got {shown(generated)}")
            nums = {k: self.number(o[k], f"{key}.{k}", positive=k in ("width", "height"))
                    for k in ("x", "y", "z", "yaw", "width", "height")}
            out.append(WallObject(id=str(o["id"]), texture=texture, color=color,
                                  label=o.get("label"), place=o.get("place"),
                                  generated=generated, **nums))
        return out

    def rooms(self, rooms):
        rooms = self.mapping(rooms, "rooms",
                             optional=rooms.keys() if isinstance(rooms, dict) else ())
        if not rooms:
            self.fail("rooms", "expected at least one room")
        out = {}
        for rid, r in rooms.items():
            key = f"rooms.{rid}"
            r = self.mapping(r, key, required=("seed",), optional=("name",))
            out[str(rid)] = Room(str(rid), str(r.get("name", rid)),
                                 self.point(r["seed"], f"{key}.seed"))
        return out

    def camera(self, cfg):
        cfg = self.mapping(cfg, "camera", optional=("width", "height", "focal_mm", "sensor_mm",
                                                     "distortion", "rate", "mount", "effects"))
        sensor = cfg.get("sensor_mm", [4.80, 3.60])
        if not isinstance(sensor, list) or len(sensor) != 2:
            self.fail("camera.sensor_mm", f"expected [width, height], got {shown(sensor)}")
        size = {k: cfg.get(k, d) for k, d in (("width", 1280), ("height", 720))}
        for k, v in size.items():
            if not isinstance(v, int) or isinstance(v, bool) or not 0 < v <= MAX_IMAGE_SIDE:
                self.fail(f"camera.{k}", f"expected a positive integer up to {MAX_IMAGE_SIDE}, "
                                         f"got {shown(v)}")
        sensor = (self.number(cfg.get("focal_mm", 3.67), "camera.focal_mm", positive=True),
                  self.number(sensor[0], "camera.sensor_mm[0]", positive=True),
                  self.number(sensor[1], "camera.sensor_mm[1]", positive=True))
        try:
            model = CameraModel.from_sensor_geometry(*sensor, **size)
        except CameraError as e:
            self.fail("camera", str(e))
        if "distortion" in cfg:
            d = cfg["distortion"]
            if not isinstance(d, list) or len(d) != 5:
                self.fail("camera.distortion",
                          "expected the 5 plumb_bob coefficients k1 k2 p1 p2 k3")
            model.distortion = np.array([self.number(v, f"camera.distortion[{i}]")
                                         for i, v in enumerate(d)])
        mount = CameraMount(**self.fields(cfg.get("mount"), "camera.mount",
                                          ("x", "y", "z", "yaw", "pitch")))
        rate = self.number(cfg.get("rate", 10.0), "camera.rate", positive=True)
        effects = WebcamEffects(**self.fields(cfg.get("effects"), "camera.effects",
                                              tuple(WebcamEffects.__dataclass_fields__)))
        return model, sensor, mount, rate, effects
