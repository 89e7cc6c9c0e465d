"""Evaluation profiles: the real world's troubles as seeded perturbations (issue 17).

    profile = Profile.named("realistic")             # or Profile.named("ideal", ["survey"])
    setup = profile.apply(world, library, camera, seed)

`ideal` is the simulator as it is: the recovery gets the true library, camera and mount, and
the world's own map. Each part of `realistic` (sizes in config/evaluation_profiles.yaml) spoils
one of these, drawing from its own random stream (seed, part):

survey       the library's marker and second-marker poses as a tape measure gives them, and its
             layout's object poses (each object on its own); the world keeps the true ones
calibration  the recovery's camera model: focal length and principal point off, no lens
             distortion (the frames are rendered with one), the mount off
mapping      the map from a simulated mapping run (mapping_run) of the building with furniture
             along its walls and its doors in the other state: range noise, lost returns and
             sparse beams dot the walls, the space behind furniture stays unknown
clutter      boxes on the floor and people in front of the triggers, some standing, some walking
             to and fro (between two kidnaps they walk on, and the standing ones are drawn
             again where `restand` is on): the laser sees the boxes and the
             people's legs, the camera sees each as a flat upright rectangle facing it (drawn over
             the frame where no wall is nearer; a box's picture is not drawn)
lighting     another exposure and white balance than the library's photos, and the ceiling lamp
             over some places' triggers off (the walls within its radius darker)
relief       some objects stand out from the wall: their picture folded about its vertical centre
             line, one half on the wall and the other turned out of it (as a picture wrapped round
             a box's corner), so that one homography fits it only roughly

The furniture and clutter are laser obstacles (World.segments) the renderer does not draw as
walls: the robot's world is the drawn world plus them.
"""
import dataclasses
import functools
import math
import os
import tempfile

import cv2
import numpy as np

from .. import yamlfile
from ..camera import CameraMount
from ..errors import InputError
from ..footprint import ROBOT_RADIUS
from ..gridmap import FREE, OCCUPIED, UNKNOWN
from ..library import PoseSigma
from ..sim.geometry import cast_rays, point_segment_distance
from ..sim.renderer import NEAR, Renderer
from ..sim.simulation import Simulation

PARTS = ("survey", "calibration", "mapping", "clutter", "lighting", "relief")
PROFILES_FILE = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                              "config", "evaluation_profiles.yaml"))
LEG = (0.06, 0.12)  # a leg's half-width and the legs' half-spacing (m)
BODY = (0.45, 1.70)  # a standing person's width and height (m)
FIGURE_BGR = [(60, 50, 45), (40, 40, 110), (110, 70, 30), (70, 90, 70), (90, 60, 100)]
BOX_BGR = (70, 110, 150)  # cardboard
CLUTTER_BGR = (128, 128, 128)  # laser-only segments: the colour is never drawn


class ProfileError(InputError):
    def __init__(self, source, key, message):
        super().__init__(f"{source}: {key}: {message}" if key else f"{source}: {message}")


# -- the profiles file ---------------------------------------------------------------------------
_SIZES = {  # part -> key -> kind: the keys a part takes and what each must be (_Checker.value)
    "survey": {"sigma_xy": "length", "sigma_z": "length", "sigma_yaw_deg": "angle",
               "layout_sigma_xy": "length", "layout_sigma_z": "length",
               "layout_sigma_yaw_deg": "angle"},
    "calibration": {"focal_pct": "percent", "aspect_pct": "percent", "principal_px": "pixels",
                    "distortion": "list5",
                    "mount_sigma_xyz": "length", "mount_sigma_yaw_deg": "angle",
                    "mount_sigma_pitch_deg": "angle"},
    "mapping": {"spacing": "spacing", "beams": "count", "range_sigma": "length",
                "pose_sigma": "length", "dropout": "fraction", "furniture": "count0",
                "flip_doors": "bool"},
    "clutter": {"boxes": "count0", "people_per_place": "count0", "walking": "fraction",
                "walk_speed": "speed", "walk_length": "length", "walk_interval": "duration",
                "restand": "bool"},
    "lighting": {"exposure": "gain", "white_balance_bgr": "gains3", "lamps_off": "fraction",
                 "lamp_radius": "length", "lamp_dim": "fraction"},
    "relief": {"objects": "names", "fold_deg": "fold"},
}


class _Checker(yamlfile.Checker):
    error = ProfileError

    def value(self, v, key, kind):
        if kind == "bool":
            if not isinstance(v, bool):
                self.fail(key, f"expected true or false, got {yamlfile.shown(v)}")
            return v
        if kind == "names":
            if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
                self.fail(key, f"expected a list of object labels, got {yamlfile.shown(v)}")
            return list(v)
        if kind in ("list5", "gains3"):
            n = 5 if kind == "list5" else 3
            if not isinstance(v, list) or len(v) != n:
                self.fail(key, f"expected a list of {n} numbers, got {yamlfile.shown(v)}")
            return [self.value(x, f"{key}[{i}]", "real" if n == 5 else "gain")
                    for i, x in enumerate(v)]
        if not yamlfile.is_number(v):
            self.fail(key, f"expected a number, got {yamlfile.shown(v)}")
        limits = {"length": (0, 10), "angle": (0, 45), "percent": (0, 50), "pixels": (0, 500),
                  "spacing": (0.3, 20), "count": (8, 100000), "count0": (0, 10000),
                  "fraction": (0, 1), "gain": (0.05, 20), "real": (-2, 2), "fold": (0, 80),
                  "speed": (0, 3), "duration": (0, 3600)}[kind]
        if not limits[0] <= v <= limits[1]:
            self.fail(key, f"expected {limits[0]:g}-{limits[1]:g}, got {v}")
        if kind.startswith("count") and int(v) != v:
            self.fail(key, f"expected a whole number, got {v}")
        return int(v) if kind.startswith("count") else float(v)

    def profiles(self, data):
        data = self.mapping(data, "", required=("parts", "profiles"))
        parts = self.mapping(data["parts"], "parts", required=PARTS)
        sizes = {}
        for part in PARTS:
            key = f"parts.{part}"
            given = self.mapping(parts[part], key, required=tuple(_SIZES[part]))
            sizes[part] = {k: self.value(given[k], f"{key}.{k}", kind)
                           for k, kind in _SIZES[part].items()}
        profiles = self.mapping(data["profiles"], "profiles", required=("ideal", "realistic"),
                                optional=[k for k in data["profiles"]]
                                if isinstance(data["profiles"], dict) else ())
        out = {}
        for name, names in profiles.items():
            key = f"profiles.{name}"
            if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
                self.fail(key, f"expected a list of parts, got {yamlfile.shown(names)}")
            unknown = [n for n in names if n not in PARTS]
            if unknown:
                self.fail(key, f"unknown part {unknown[0]!r} (expected {', '.join(PARTS)})")
            out[str(name)] = tuple(n for n in PARTS if n in names)
        return sizes, out


def load_profiles(path=PROFILES_FILE):
    """(part -> sizes, profile name -> parts) from the profiles file."""
    data = yamlfile.read(path, lambda message: ProfileError(path, "", message))
    return _Checker(path).profiles(data)


@dataclasses.dataclass(frozen=True)
class Profile:
    name: str
    parts: tuple  # the parts switched on, in PARTS order
    sizes: dict  # part -> its sizes (every part's, on or off)
    source: str = PROFILES_FILE

    @classmethod
    def named(cls, name="ideal", perturb=None, path=PROFILES_FILE):
        """The profile `name` of the file; `perturb` (part names), when given, switches on
        exactly these parts instead (the name then says which)."""
        sizes, profiles = load_profiles(path)
        if name not in profiles:
            raise ProfileError(path, "profiles", f"no profile {name!r} (expected one of "
                               f"{', '.join(profiles)})")
        parts = profiles[name]
        if perturb is not None:
            unknown = [p for p in perturb if p not in PARTS]
            if unknown:
                raise InputError(f"--perturb: unknown part {unknown[0]!r} (expected "
                                 f"{', '.join(PARTS)})")
            parts = tuple(p for p in PARTS if p in perturb)
            name = "+".join(parts) or "ideal"
        return cls(name, parts, sizes, path)

    def describe(self):
        """What summary.json's settings say of the profile: its parts and their sizes."""
        return {"name": self.name, "parts": {p: self.sizes[p] for p in self.parts},
                "source": os.path.relpath(self.source) if os.path.isfile(self.source)
                else self.source}

    def rng(self, seed, part, *stream):
        """The part's random stream (`stream`: one of its own, that switching the part's other
        draws on or off does not shift)."""
        return np.random.default_rng([int(seed), 17, PARTS.index(part), *stream])

    def apply(self, world, library, camera, seed, asset_dir=None):
        """The Setup of an evaluation with this profile (asset_dir: where the pictures it cuts
        are written; default a new temporary directory, not the working one)."""
        on = set(self.parts)
        if "relief" in on:
            world = folded(world, rng=self.rng(seed, "relief"),
                           asset_dir=asset_dir or tempfile.mkdtemp(prefix="kidnap_recovery_"),
                           **self.sizes["relief"])
        rng = {p: self.rng(seed, p) for p in PARTS}
        mount = world.camera_mount
        render_camera, recovery_camera = camera, camera
        if "calibration" in on:
            render_camera, recovery_camera, mount = miscalibrated(
                camera, mount, rng["calibration"], self.sizes["calibration"])
        furniture = (along_walls(world, rng["mapping"], self.sizes["mapping"]["furniture"])
                     if "mapping" in on else [])
        boxes, people, walkers, crowd = [], [], [], None
        if "clutter" in on:
            c = self.sizes["clutter"]
            boxes = along_walls(world, rng["clutter"], c["boxes"],
                                sizes=((0.3, 0.6), (0.3, 0.6), (0.4, 0.8)))
            people = people_in_front(world, rng["clutter"], c["people_per_place"],
                                     avoid=furniture + boxes)
            people, walkers = walking(world, people, rng["clutter"], c, avoid=furniture + boxes)
            if c["restand"]:  # the standing people are the crowd's, drawn again at each kidnap
                crowd = Standing(world, furniture + boxes, c["people_per_place"],
                                 1.0 - c["walking"], [int(seed), 17, PARTS.index("clutter"), 2])
                people = []
        obstacles = ([b.segments for b in furniture + boxes]
                     + [leg for p in people for leg in legs(p)])
        robot_world = with_obstacles(world, obstacles)
        figures = [Figure(b.x, b.y, b.width, b.height, BOX_BGR) for b in boxes]
        figures += [Figure(p[0], p[1], *BODY, FIGURE_BGR[k % len(FIGURE_BGR)])
                    for k, p in enumerate(people)]
        lamps = (lamps_off(library, rng["lighting"], self.sizes["lighting"])
                 if "lighting" in on else [])
        return Setup(
            profile=self, building=world, world=robot_world, drawn_segments=world.segments,
            drawn_colors=world.segment_colors,
            library=(surveyed(library, rng["survey"], self.sizes["survey"],
                              self.rng(seed, "survey", 1)) if "survey" in on
                     else as_built(library)),
            camera=recovery_camera, mount=mount, render_camera=render_camera,
            map_world=(mapped_world(world, furniture, self.sizes["mapping"]) if "mapping" in on
                       else None),
            map_seed=[int(seed), 17, PARTS.index("mapping"), 1], figures=figures, lamps=lamps,
            lighting=self.sizes["lighting"] if "lighting" in on else None, walkers=walkers,
            walk_interval=self.sizes["clutter"]["walk_interval"], standing=crowd)


@dataclasses.dataclass
class Figure:
    """Something standing on the floor the camera sees as an upright rectangle facing it."""

    x: float
    y: float
    width: float
    height: float
    bgr: tuple


@dataclasses.dataclass
class Setup:
    """What a profile makes of a world, a library and a camera: the robot's world (with the
    obstacles), what the recovery is given (library, camera, mount), what renders (camera,
    figures, lamps, lighting) and what the map is made from."""

    profile: Profile
    building: object  # the world as given
    world: object
    drawn_segments: np.ndarray  # the walls the renderer draws (the world's, not the obstacles)
    drawn_colors: np.ndarray
    library: object
    camera: object
    mount: object
    render_camera: object
    map_world: object  # the world the mapping run drives in (None: the world's own map)
    map_seed: list  # the mapping run's own stream: the same map at every call
    figures: list  # standing
    lamps: list
    lighting: dict
    walkers: list = dataclasses.field(default_factory=list)
    walk_interval: float = 0.0  # s the walkers walk on between two kidnaps
    standing: object = None  # a Standing: the standing people drawn again at each kidnap

    def gridmap(self):
        """The map the recovery localizes against: the building's own (without the
        obstacles), or the mapping run's."""
        if self.map_world is None:
            return self.building.to_gridmap()
        return self._mapped[0]

    def map_sigma(self):
        """The σ (m) of where gridmap()'s walls are, as it is made (the ScanMatcher's map
        error). The world's own map: 0, its error is inside the likelihood's flat top (a wall
        is the band of cells whose centres lie within half its thickness of the wall's line:
        the line always runs between the band's outer cell centres, where the likelihood field
        reads 0). The mapping run's: per cell (mapping_run), each stop's walls off by where the
        mapper thinks it stood, a stretch of wall by the mean over the stops that saw it."""
        return 0.0 if self.map_world is None else self._mapped[1]

    @functools.cached_property
    def _mapped(self):
        return mapping_run(self.map_world, np.random.default_rng(self.map_seed),
                           self.profile.sizes["mapping"], with_sigma=True)

    def simulation(self, world, seed):
        """A Simulation of `world` (the robot's world, or one altered from it): the laser and
        the bumper see the obstacles, the camera draws the walls, then the figures and the
        lighting."""
        camera = self.render_camera
        drawn = dataclasses.replace(world, segments=self.drawn_segments,
                                    segment_colors=self.drawn_colors)
        lens = np.any(camera.distortion)
        pinhole = dataclasses.replace(camera, distortion=np.zeros(5)) if lens else camera
        crowded = self.walkers or self.standing is not None
        sim = (CrowdSimulation(drawn, self.walkers, self.walk_interval, self.standing, seed=seed,
                               camera=pinhole)
               if crowded else Simulation(drawn, seed=seed, camera=pinhole))
        if self.figures or crowded or self.lighting or lens:
            r = sim.renderer
            sim.renderer = SceneRenderer(drawn, self, camera, effects=r.webcam.effects,
                                         rng=r.webcam.rng)
        sim.world = world
        return sim


# -- survey --------------------------------------------------------------------------------------
def surveyed_pose(pose, rng, sizes):
    """A pose (anything with x, y, yaw and z, z None when unknown) as surveyed: off by the
    survey's error."""
    return dataclasses.replace(
        pose, x=pose.x + rng.normal(0, sizes["sigma_xy"]),
        y=pose.y + rng.normal(0, sizes["sigma_xy"]),
        yaw=pose.yaw + math.radians(rng.normal(0, sizes["sigma_yaw_deg"])),
        z=None if pose.z is None else pose.z + rng.normal(0, sizes["sigma_z"]))


def surveyed(library, rng, sizes, layout_rng):
    """The library with every marker pose off by the survey's error, and saying so: each
    marker's `sigma:` is the survey's (as `kidnap_recovery survey` writes one), so that the
    recovery's covariance holds the error it has, not a guess at it. Every object pose of its
    layout is off by the layout's error (layout_sigma_*, drawn from `layout_rng`: the markers'
    draws stay those of a library without a layout); an object several places hold is measured
    once. The layout's σ is left unstated: the recovery then takes a tape measure's, the size
    the profile draws."""
    sigma = PoseSigma(sizes["sigma_xy"], sizes["sigma_xy"], math.radians(sizes["sigma_yaw_deg"]),
                      sizes["sigma_z"])
    layout_sizes = {k: sizes[f"layout_{k}"] for k in ("sigma_xy", "sigma_z", "sigma_yaw_deg")}
    measured = {}

    def object_pose(oid, pose):
        key = (oid, pose.x, pose.y, pose.z, pose.yaw)
        if key not in measured:
            measured[key] = surveyed_pose(pose, layout_rng, layout_sizes)
        return measured[key]

    def marker(pose):
        return dataclasses.replace(surveyed_pose(pose, rng, sizes), sigma=sigma)
    return _with_poses(library, marker, object_pose)


def as_built(library):
    """The library of a world made from it (the ideal profile): its marker poses are the
    world's, and a marker that states no `sigma:` says so (σ 0) instead of being taken for a
    tape measure's survey."""
    exact = PoseSigma(0.0, 0.0, 0.0, 0.0)
    return _with_poses(library, lambda pose: pose if pose.sigma is not None
                       else dataclasses.replace(pose, sigma=exact))


def _with_poses(library, marker, layout_object=None):
    """The library with `marker` applied to every marker and second-marker pose, in the places'
    order, and layout_object(object id, pose) to every object pose of a layout."""
    places = {pid: dataclasses.replace(
        p, marker=marker(p.marker), second_marker=p.second_marker and marker(p.second_marker),
        layout=(p.layout and {oid: layout_object(oid, pose) for oid, pose in p.layout.items()}
                if layout_object else p.layout))
        for pid, p in library.places.items()}
    return dataclasses.replace(library, places=places)


# -- calibration ---------------------------------------------------------------------------------
def miscalibrated(camera, mount, rng, sizes):
    """(the camera that renders: the lens's distortion; the recovery's model: focal length and
    principal point off, no distortion; the recovery's mount: off)."""
    render = dataclasses.replace(camera, distortion=np.asarray(sizes["distortion"], float))
    # one focal error for both axes, and a far smaller one of their ratio: a calibration pins
    # the aspect ratio much better than the focal length (an aspect error reads as a turn of
    # the marker, foreshortened)
    common = 1 + rng.uniform(-1, 1) * sizes["focal_pct"] / 100
    f = common * (1 + np.array([0.5, -0.5]) * rng.uniform(-1, 1) * sizes["aspect_pct"] / 100)
    c = rng.uniform(-1, 1, 2) * sizes["principal_px"]
    model = dataclasses.replace(camera, fx=camera.fx * f[0], fy=camera.fy * f[1],
                                cx=camera.cx + c[0], cy=camera.cy + c[1], distortion=np.zeros(5))
    e = rng.normal(0, sizes["mount_sigma_xyz"], 3)
    a = np.radians(rng.normal(0, [sizes["mount_sigma_yaw_deg"], sizes["mount_sigma_pitch_deg"]]))
    told = CameraMount(mount.x + e[0], mount.y + e[1], mount.z + e[2], mount.yaw + a[0],
                       mount.pitch + a[1])
    return render, model, told


# -- obstacles -----------------------------------------------------------------------------------
def _rectangle(x, y, w, d, yaw):
    """The four sides (4x4 segments) of a w x d rectangle centred at (x, y), turned by yaw."""
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(x + c * u - s * v, y + s * u + c * v)
               for u, v in ((-w / 2, -d / 2), (w / 2, -d / 2), (w / 2, d / 2), (-w / 2, d / 2))]
    return np.array([(*corners[k], *corners[(k + 1) % 4]) for k in range(4)])


@dataclasses.dataclass
class Box:
    """A box standing on the floor: centre, size (along its wall, out from it, up), heading."""

    x: float
    y: float
    width: float
    depth: float
    height: float
    yaw: float

    @property
    def segments(self):
        return _rectangle(self.x, self.y, self.width, self.depth, self.yaw)


def along_walls(world, rng, count, sizes=((0.4, 1.2), (0.4, 0.8), (0.7, 1.0)), gap=(0.05, 0.3),
                tries_per_box=50):
    """`count` boxes standing along walls, `gap` from them, their long side along the wall;
    none within 1.2 m of a picture or of a room's seed (a kidnap needs room). sizes: width,
    depth and height ranges (m)."""
    grid = world.to_gridmap()
    walls = world.segments
    rows, cols = np.nonzero(grid.data == FREE)
    out = []
    for _ in range(tries_per_box * max(count, 1)):
        if len(out) >= count:
            break
        k = rng.integers(len(rows))
        p = np.array(grid.cell_to_world(rows[k], cols[k]), float)
        seg = walls[int(np.argmin(point_segment_distance(p[0], p[1], walls.T)))]
        w, depth, height = (rng.uniform(*r) for r in sizes)
        n = p - _closest(seg, *p)  # out from the wall
        if np.hypot(*n) < 1e-6:
            continue
        centre = _closest(seg, *p) + n / np.hypot(*n) * (rng.uniform(*gap) + depth / 2)
        box = Box(*centre, w, depth, height, math.atan2(seg[3] - seg[1], seg[2] - seg[0]))
        ends = box.segments[:, :2]
        if (np.min(point_segment_distance(ends[:, 0:1], ends[:, 1:2], walls.T)) < 0.03
                or not np.all(grid.value_at(ends[:, 0], ends[:, 1]) == FREE)
                or any(math.hypot(o.x - box.x, o.y - box.y) < 1.2 for o in world.objects)
                or any(math.hypot(r.seed[0] - box.x, r.seed[1] - box.y) < 1.2
                       for r in world.rooms.values())
                or any(math.hypot(b.x - box.x, b.y - box.y) < 1.0 for b in out)):
            continue
        out.append(box)
    return out


def _closest(seg, x, y):
    p, e = np.array(seg[:2]), np.array(seg[2:]) - np.array(seg[:2])
    u = np.clip(((x - p[0]) * e[0] + (y - p[1]) * e[1]) / max(e @ e, 1e-12), 0, 1)
    return p + u * e


def people_in_front(world, rng, per_place, avoid=(), clearance=0.5, keep_clear=None):
    """Standing people: per_place of them 1.5-8 m in front of each place's trigger, up to 1.2 m
    to its side, at least `clearance` from walls and obstacles (and keep_clear, ((x, y), r):
    r from that point). (x, y) each."""
    obstacles = np.vstack([world.segments] + [b.segments for b in avoid])
    out = []
    for t in (o for o in world.objects if o.label == "trigger" and o.place):
        placed = 0
        for _ in range(200):
            if placed >= per_place:
                break
            d, u = rng.uniform(1.5, 8.0), rng.uniform(-1.2, 1.2)
            p = np.array([t.x, t.y]) + d * t.normal + u * t.right
            if (np.min(point_segment_distance(p[0], p[1], obstacles.T)) < clearance
                    or any(math.hypot(*(p - q)) < 0.8 for q in out)
                    or (keep_clear is not None
                        and math.hypot(*(p - keep_clear[0])) < keep_clear[1])):
                continue
            out.append(p)
            placed += 1
    return [tuple(map(float, p)) for p in out]


@dataclasses.dataclass(frozen=True)
class Walker:
    """A person walking to and fro between a and b (x, y) at `speed`, `phase` m along the way
    at time 0."""

    a: tuple
    b: tuple
    speed: float
    phase: float

    def at(self, t):
        """Where the walker is at time t (s): (x, y)."""
        a, b = np.asarray(self.a), np.asarray(self.b)
        length = float(np.hypot(*(b - a)))
        if length < 1e-6:
            return tuple(map(float, a))
        s = (self.phase + self.speed * t) % (2 * length)
        u = s if s <= length else 2 * length - s
        return tuple(map(float, a + (b - a) * u / length))


def walking(world, people, rng, sizes, avoid=(), clearance=0.5):
    """(standing, walkers): a share `walking` of the people walk to and fro through where they
    stood, in a direction drawn at random, up to walk_length long and `clearance` short of the
    walls and obstacles each way, at walk_speed ± 20 % (so that no two kidnaps' interval is a
    whole number of their rounds)."""
    obstacles = np.vstack([world.segments] + [b.segments for b in avoid])
    standing, walkers = [], []
    for p in people:
        if rng.random() >= sizes["walking"]:
            standing.append(p)
            continue
        a = rng.uniform(0, 2 * math.pi)
        d = np.array([[math.cos(a), math.sin(a)], [-math.cos(a), -math.sin(a)]])
        t, _, _ = cast_rays(p, d, obstacles)
        reach = np.minimum(np.where(np.isfinite(t), t, np.inf) - clearance,
                           sizes["walk_length"] / 2)
        ends = np.asarray(p) + d * np.maximum(reach, 0.0)[:, None]
        length = float(np.hypot(*(ends[0] - ends[1])))
        walkers.append(Walker(tuple(map(float, ends[1])), tuple(map(float, ends[0])),
                              sizes["walk_speed"] * float(rng.uniform(0.8, 1.2)),
                              float(rng.uniform(0, 2 * max(length, 1e-6)))))
    return standing, walkers


PERSONAL_SPACE = ROBOT_RADIUS + 0.4  # m: a walker's centre from the robot's, passing it


class Standing:
    """The standing people of a crowd drawn again at each kidnap (clutter's `restand`): as
    people_in_front draws them, per_place in front of each place's trigger, each standing with
    probability `share` (the walkers are the others), none within PERSONAL_SPACE of the robot;
    kidnap k's from its own random stream (seed + [k]), so the same run draws the same people."""

    def __init__(self, world, avoid, per_place, share, seed):
        self.world, self.avoid, self.per_place = world, avoid, per_place
        self.share, self.seed = share, list(seed)

    def at_kidnap(self, k, robot):
        rng = np.random.default_rng(self.seed + [int(k)])
        people = people_in_front(self.world, rng, self.per_place, avoid=self.avoid,
                                 keep_clear=(robot[:2], PERSONAL_SPACE))
        return [p for p in people if rng.random() < self.share]


class CrowdSimulation(Simulation):
    """A Simulation with people walking (and standing people drawn again at each kidnap: a
    Standing): its clock runs with the robot's steps, and a kidnap's first scan comes
    `interval` s after the last; the laser sees the people's legs where they are, the camera
    their figures (set on the renderer before each frame)."""

    def __init__(self, world, walkers, interval, standing=None, seed=0, **kw):
        super().__init__(world, seed=seed, **kw)
        self.walkers, self.interval, self.clock = walkers, interval, 0.0
        self.standing, self.standing_now = standing, []

    def positions(self, robot):
        """Where the people are now: the standing ones where this kidnap put them, the walkers
        each stepping round the robot at `robot` (x, y, yaw) rather than through it:
        PERSONAL_SPACE from its centre at the nearest."""
        out = list(self.standing_now)
        for walker in self.walkers:
            x, y = walker.at(self.clock)
            dx, dy = x - robot[0], y - robot[1]
            d = math.hypot(dx, dy)
            if d < PERSONAL_SPACE:
                ux, uy = (dx / d, dy / d) if d > 1e-9 else (1.0, 0.0)
                x, y = robot[0] + ux * PERSONAL_SPACE, robot[1] + uy * PERSONAL_SPACE
            out.append((x, y))
        return out

    def segments(self, robot):
        return np.vstack([self.world.segments] +
                         [leg for p in self.positions(robot) for leg in legs(p)])

    def step(self, v, w, dt):
        self.clock += dt
        return super().step(v, w, dt)

    def scan(self):
        return self.laser.scan(self.segments(self.robot.pose), self.robot.pose, self.rng)

    def scan_at(self, pose, rng):
        """A kidnap's first scan: the walkers walked on, the standing people stand elsewhere.
        Kidnap k starts k + 1 intervals into the walk, its noise from its own streams
        (Simulation.next_kidnap): a retry's wait used to move every later trial's walkers."""
        k = self.next_kidnap()
        self.clock = (k + 1) * self.interval
        if self.standing is not None:
            self.standing_now = self.standing.at_kidnap(k, pose)
        return self.laser.scan(self.segments(pose), pose, rng)

    def image(self, pose=None, dt=0.1, yaw_rate=None):
        robot = self.robot.pose if pose is None else pose
        self.renderer.crowd = [Figure(x, y, *BODY, FIGURE_BGR[k % len(FIGURE_BGR)])
                               for k, (x, y) in enumerate(self.positions(robot))]
        return super().image(pose, dt, yaw_rate)


def legs(person):
    """A person's two legs as small squares (segments) side by side."""
    x, y = person
    return [_rectangle(x + dx, y, 2 * LEG[0], 2 * LEG[0], 0.0) for dx in (-LEG[1], LEG[1])]


def with_obstacles(world, obstacles):
    """The world with laser obstacles added to its segments."""
    if not obstacles:
        return world
    segs = np.vstack([world.segments] + [np.asarray(o) for o in obstacles])
    colors = np.vstack([world.segment_colors,
                        np.tile(CLUTTER_BGR, (len(segs) - len(world.segments), 1))])
    return dataclasses.replace(world, segments=segs, segment_colors=colors.astype(np.uint8))


# -- mapping -------------------------------------------------------------------------------------
def mapped_world(world, furniture, sizes):
    """The building as the mapping run saw it: its furniture, its doors in the other state."""
    w = with_obstacles(world, [b.segments for b in furniture])
    if not sizes["flip_doors"] or not world.doors:
        return w
    leaves = {tuple(d.leaf) for d in world.doors}
    keep = np.array([tuple(s) not in leaves for s in w.segments.tolist()])
    flipped = [d.leaf for d in world.doors if not d.closed]  # open now: closed when mapped
    segs = np.vstack([w.segments[keep]] + ([np.array(flipped)] if flipped else []))
    colors = np.vstack([w.segment_colors[keep]] +
                       ([np.tile(CLUTTER_BGR, (len(flipped), 1))] if flipped else []))
    return dataclasses.replace(w, segments=segs, segment_colors=colors.astype(np.uint8),
                               doors=tuple(dataclasses.replace(d, closed=not d.closed)
                                           for d in world.doors))


WALL_STRETCH = 0.5  # m: the stretch of a mapped wall whose stops' errors a scan averages
WALL_REACH = 0.1  # m: how far from a mapped wall cell a beam that hit that wall may end


def mapping_run(world, rng, sizes, resolution=0.05, with_sigma=False):
    """The occupancy grid a mapping run of `world` makes: stops every `spacing` m over the free
    space (jittered), a full turn of `beams` beams at each, with range noise, lost returns and
    the mapper's own pose error; a cell is occupied where returns land more often than beams
    pass through it, free where beams only pass, unknown where none came. The same extent as
    World.to_gridmap(), so the two compare cell by cell. with_sigma: (grid, the σ (m) of where
    its walls are, per cell: NaN away from them): a stop's returns land off by its pose error
    (σ, and σ/10 rad turning them by their RMS range), a stretch of wall by the mean of the
    errors of the stops that mapped it (those with a return within WALL_STRETCH), and by where
    in its cell the returns binned into it fell (uniform over the cell: resolution/√12); each
    wall cell's σ reaches the cells a beam ending on that wall may end in (WALL_REACH)."""
    grid = world.to_gridmap(resolution)
    truth = grid.data.copy()
    laser = world.laser
    stops = _mapping_stops(world, grid, rng, sizes["spacing"])
    angles = np.linspace(0, 2 * math.pi, sizes["beams"], endpoint=False)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    hits = np.zeros(truth.shape, np.int32)
    passes = np.zeros(truth.shape, np.int32)
    # per cell, the stops with a return within WALL_STRETCH of it (a scan's beams land on a
    # stretch of wall mapped by all of them) and the sum of their error variances
    stops_hit = np.zeros(truth.shape, np.int32)
    offset_var = np.zeros(truth.shape)
    k = int(round(WALL_STRETCH / resolution))
    disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
    step = resolution / 2
    for sx, sy in stops:
        t, _, _ = cast_rays((sx, sy), dirs, world.segments)
        r = t + rng.normal(0, sizes["range_sigma"], t.shape)
        returned = (r <= laser.range_max) & (rng.random(t.shape) >= sizes["dropout"])
        # where the mapper thinks it stood and faced
        ex, ey = rng.normal(0, sizes["pose_sigma"], 2)
        turn = rng.normal(0, sizes["pose_sigma"] / 10)
        c, sn = math.cos(turn), math.sin(turn)
        d = dirs @ np.array([[c, sn], [-sn, c]])
        ox, oy = sx + ex, sy + ey
        seen = np.where(returned, r, np.where(np.isfinite(t) & (t <= laser.range_max), 0.0,
                                              laser.range_max))
        n = np.arange(1, int(laser.range_max / step) + 1) * step
        along = n[None, :] < (seen[:, None] - resolution)
        px = ox + d[:, 0:1] * n[None, :]
        py = oy + d[:, 1:2] * n[None, :]
        _accumulate(grid, passes, px[along], py[along])
        hx, hy = ox + d[returned, 0] * r[returned], oy + d[returned, 1] * r[returned]
        _accumulate(grid, hits, hx, hy)
        if with_sigma:  # the cells near this stop's returns, and its error's variance there
            mine = np.zeros(truth.shape, np.int32)
            _accumulate(grid, mine, hx, hy)
            near = cv2.dilate((mine > 0).astype(np.uint8), disk) > 0
            stops_hit[near] += 1
            reach = float(np.sqrt(np.mean(r[returned] ** 2))) if returned.any() else 0.0
            offset_var[near] += sizes["pose_sigma"] ** 2 * (1 + (reach / 10) ** 2)
    data = np.full(truth.shape, UNKNOWN, np.int8)
    data[passes > 0] = FREE
    data[(hits > 0) & (hits >= 0.5 * passes)] = OCCUPIED
    mapped = dataclasses.replace(grid, data=data, source=f"{world.source} (mapping run)")
    if not with_sigma:
        return mapped
    wall = (data == OCCUPIED) & (stops_hit > 0)
    sigma = np.zeros(truth.shape, np.float32)
    sigma[wall] = np.sqrt(offset_var[wall] / stops_hit[wall] ** 2 + resolution ** 2 / 12)
    reach = int(round(WALL_REACH / resolution))
    spread = cv2.dilate(sigma, cv2.getStructuringElement(cv2.MORPH_ELLIPSE,
                                                         (2 * reach + 1, 2 * reach + 1)))
    near = cv2.dilate(wall.astype(np.uint8), np.ones((2 * reach + 1,) * 2, np.uint8)) > 0
    return mapped, np.where(near, spread, np.nan)


MAPPING_CLEARANCE = 0.25  # m: the mapping robot's centre stays this far from any wall


def _mapping_stops(world, grid, rng, spacing):
    """Where the mapping run stops: one place in every `spacing` × `spacing` block of the
    floor the robot can stand in, drawn uniformly over that block's standable cells (a mapping
    run drives through every part of the building it can reach). Drawing one jittered point per
    block and dropping those in a wall left half of Broun Hall's blocks unvisited, a hallway's
    end among them, unlike any mapping run a user would keep."""
    clearance = cv2.distanceTransform(np.where(grid.data == OCCUPIED, 0, 255).astype(np.uint8),
                                      cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * grid.resolution
    # a cell centre this far from an occupied cell is the clearance from the wall inside it
    rows, cols = np.nonzero((grid.data == FREE)
                            & (clearance > MAPPING_CLEARANCE + grid.resolution))
    order = rng.permutation(len(rows))
    x, y = grid.cell_to_world(rows[order], cols[order])
    _, first = np.unique(np.column_stack([np.floor(x / spacing), np.floor(y / spacing)]),
                         axis=0, return_index=True)
    half = grid.resolution / 2
    stops = np.column_stack([x[first], y[first]]) + rng.uniform(-half, half, (len(first), 2))
    clear = np.min(point_segment_distance(stops[:, 0:1], stops[:, 1:2], world.segments.T),
                   axis=1) > MAPPING_CLEARANCE
    return stops[clear]


def _accumulate(grid, counts, x, y):
    r, c = grid.world_to_cell(x, y)
    ok = grid.inside(r, c)
    np.add.at(counts, (r[ok], c[ok]), 1)


def map_difference(mapped, truth):
    """How a map differs from the world's own, in shares of the world's map's cells: wall
    cells missing (no occupied cell within one cell), free cells unknown, free cells occupied
    (furniture, a door), and occupied cells off any wall."""
    wall = truth.data == OCCUPIED
    occ = mapped.data == OCCUPIED
    near = cv2.dilate(occ.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    near_wall = cv2.dilate(wall.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    free = truth.data == FREE
    return {"wall_cells_missing": float(np.mean(~near[wall])),
            "free_cells_unknown": float(np.mean(mapped.data[free] == UNKNOWN)),
            "free_cells_occupied": float(np.mean(occ[free & ~near_wall])),
            "occupied_off_walls": float(np.mean(~near_wall[occ])) if occ.any() else 0.0}


# -- relief ---------------------------------------------------------------------------------------
def folded(world, rng, asset_dir, objects, fold_deg):
    """The world with the pictures labelled `objects` folded about their vertical centre line:
    one half (which, drawn at random) stays on the wall, the other turns out of it by fold_deg
    about the centre line."""
    out = []
    for o in world.objects:
        if o.label not in objects or o.texture is None:
            out.append(o)
            continue
        img = cv2.imread(o.texture, cv2.IMREAD_COLOR)
        half_px = img.shape[1] // 2
        turn_right = bool(rng.integers(2))
        f = math.radians(fold_deg)
        for side, crop in (("left", img[:, :half_px]), ("right", img[:, half_px:])):
            path = os.path.join(asset_dir, f"relief_{o.id}_{side}.png")
            os.makedirs(asset_dir, exist_ok=True)
            cv2.imwrite(path, crop)
            sign = 1.0 if side == "right" else -1.0
            turned = (side == "right") == turn_right
            # the half's own right vector: along the wall, or turned toward the viewer
            a = -f if turned else 0.0
            yaw = o.yaw + (a if side == "right" else -a)
            along = np.array([-math.sin(yaw), math.cos(yaw)])
            centre = np.array([o.x, o.y]) + sign * along * o.width / 4
            out.append(dataclasses.replace(o, id=f"{o.id}_{side}", x=float(centre[0]),
                                           y=float(centre[1]), yaw=float(yaw),
                                           width=o.width / 2, texture=path))
    return dataclasses.replace(world, objects=out)


# -- lighting ------------------------------------------------------------------------------------
def lamps_off(library, rng, sizes):
    """The points under the lamps that are off: 1.5 m in front of a share of the places'
    triggers (at least one place when the share is above zero)."""
    places = list(library.places.values())
    n = int(round(sizes["lamps_off"] * len(places)))
    n = max(n, 1) if sizes["lamps_off"] > 0 else 0
    chosen = rng.choice(len(places), size=n, replace=False) if n else []
    return [(p.marker.x + 1.5 * math.cos(p.marker.yaw), p.marker.y + 1.5 * math.sin(p.marker.yaw))
            for p in (places[k] for k in chosen)]


class SceneRenderer(Renderer):
    """The renderer (with the lens's distortion), then the figures standing in the way and the
    lighting (post-processing: the sim's renderer is not changed)."""

    def __init__(self, world, setup, camera, **kw):
        super().__init__(world, camera=camera, **kw)
        self.setup = setup
        self.crowd = []  # the crowd's figures where they are now (CrowdSimulation sets them)

    @property
    def figures(self):
        return self.setup.figures + self.crowd

    def render_clean(self, pose):
        img = super().render_clean(pose)
        if self.figures:
            self._draw_figures(img, pose)
        if self.setup.lighting:
            img = self._light(img, pose)
        return img

    def _draw_figures(self, img, pose):
        for px, f in self.figure_quads(pose):
            if np.all(px[:, 0] < 0) or np.all(px[:, 0] > img.shape[1]):
                continue
            cv2.fillConvexPoly(img, np.round(px * 16).astype(np.int32), f.bgr, cv2.LINE_AA,
                               shift=4)

    def figure_quads(self, pose, beyond=0.0):
        """The image quads (4x2 px) of the figures in front of the camera, nearer than
        `beyond` m or not at all hidden by a wall, far to near."""
        (ox, oy, _), heading = self.camera_pose(pose)
        origin = np.array([ox, oy])
        across = np.array([math.sin(heading), -math.cos(heading)])
        todo = []
        for f in self.figures:
            rel = np.array([f.x, f.y]) - origin
            dist = float(np.hypot(*rel))
            t, _, _ = cast_rays(origin, rel[None, :], self.world.segments)
            if dist > 0.2 and t[0] >= 1.0 and (not beyond or dist < beyond):
                todo.append((dist, f))
        out = []
        for _, f in sorted(todo, key=lambda t: -t[0]):
            half = across * f.width / 2
            c = np.array([f.x, f.y])
            corners = np.array([[*(c - half), f.height], [*(c + half), f.height],
                                [*(c + half), 0.0], [*(c - half), 0.0]])
            pc = self.world_to_camera(pose, corners)
            if np.all(pc[:, 2] > NEAR):
                out.append((self.camera.project(pc), f))
        return out

    def hidden(self, pose, obj):
        """The share of wall picture `obj`'s image the figures in front of it cover."""
        (ox, oy, _), _ = self.camera_pose(pose)
        pc = self.world_to_camera(pose, obj.corners())
        if np.any(pc[:, 2] <= NEAR):
            return 0.0
        pic = self.camera.project(pc).astype(np.float32).reshape(-1, 1, 2)
        area = abs(cv2.contourArea(pic))
        if area < 1.0:
            return 0.0
        covered = sum(cv2.intersectConvexConvex(pic, q.astype(np.float32).reshape(-1, 1, 2))[0]
                      for q, _ in self.figure_quads(pose, math.hypot(obj.x - ox, obj.y - oy)))
        return float(min(1.0, covered / area))

    def _light(self, img, pose):
        """Exposure and white balance; darker columns where the wall in sight is near an off
        lamp (the lamp lit the wall, so its floor and ceiling are dimmed with it)."""
        s = self.setup.lighting
        gain = np.full(img.shape[1], s["exposure"], np.float32)
        if self.setup.lamps:
            cam = self.camera
            (ox, oy, _), heading = self.camera_pose(pose)
            fwd = np.array([math.cos(heading), math.sin(heading)])
            right = np.array([math.sin(heading), -math.cos(heading)])
            k = (np.arange(img.shape[1]) - cam.cx) / cam.fx
            dirs = fwd[None, :] + k[:, None] * right[None, :]
            t, _, _ = cast_rays((ox, oy), dirs, self.world.segments)
            t = np.where(np.isfinite(t), t, 1e6)
            hx, hy = ox + dirs[:, 0] * t, oy + dirs[:, 1] * t
            near = np.min([np.hypot(hx - lx, hy - ly) for lx, ly in self.setup.lamps], axis=0)
            u = np.clip(near / s["lamp_radius"], 0, 1)
            gain *= (s["lamp_dim"] + (1 - s["lamp_dim"]) * u * u * (3 - 2 * u)).astype(np.float32)
        scale = gain[None, :, None] * np.asarray(s["white_balance_bgr"], np.float32)[None, None]
        return np.clip(img * scale, 0, 255).astype(np.uint8)
