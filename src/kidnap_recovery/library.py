"""The feature library: triggers, objects (in voting order) and the places they mark.

The YAML format (config/<building>/library.yaml) is the user-facing one; the node gets the same
dict from the parameter server. Units are metres and radians in the map frame (REP 103).
Every validation error is one line naming the file, the key path and what was expected.
"""
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np
import yaml

from . import yamlfile
from .errors import InputError
from .gridmap import FREE, OCCUPIED
from .yamlfile import shown

PLACE_KINDS = ("hallway", "room")
# Marker centres may sit up to this many cells inside their own wall without blinding them.
WALL_CLEARANCE_CELLS = 2
# Metres in front of a marker that must be free (and no wall) for a camera to see it at all.
FRONT_CLEARANCE = 0.5


class LibraryError(InputError):
    """Invalid library input; str() is a one-line message naming the file and key path."""

    def __init__(self, source, key, message):
        self.source, self.key = source, key
        super().__init__(f"{source}: {key}: {message}" if key else f"{source}: {message}")


@dataclass(frozen=True)
class Pattern:
    """A planar thing with a picture: a trigger marker or a library object."""

    id: str
    width: float  # metres
    height: float  # metres
    image: Optional[str] = None  # absolute path, or None where only the matrix matters


@dataclass(frozen=True)
class PoseSigma:
    """Standard deviations of a surveyed pose (`kidnap_recovery survey`): metres, radians."""
    x: float
    y: float
    yaw: float
    z: Optional[float] = None


@dataclass(frozen=True)
class MarkerPose:
    x: float
    y: float
    yaw: float  # direction the marker's face points to, radians in the map frame
    z: Optional[float] = None  # height of the marker's centre above the floor, if known
    sigma: Optional[PoseSigma] = None  # the survey's standard deviations, if surveyed


@dataclass(frozen=True)
class Place:
    id: str
    trigger: str
    kind: str
    marker: MarkerPose
    objects: tuple
    second_marker: Optional[MarkerPose] = None
    # where each object hangs (its centre on its wall, facing yaw), map frame; None without one
    layout: Optional[Dict[str, MarkerPose]] = field(default=None, hash=False)


@dataclass
class Library:
    name: str
    triggers: Dict[str, Pattern]
    objects: Dict[str, Pattern]  # insertion order is the voting order
    places: Dict[str, Place]
    room_marker: Optional[Pattern] = None  # the second marker every room shares (§3.1.4)
    source: str = "<library>"
    extra: dict = field(default_factory=dict)  # top-level keys other tools own (e.g. marking)
    base_dir: str = "."  # where its image paths were relative to (its file's directory)

    # -- loading -----------------------------------------------------------------------------
    @classmethod
    def load(cls, path, check_images=True):
        """Load and validate a library YAML file; image paths are relative to it."""
        data = yamlfile.read(path, lambda message: LibraryError(path, "", message))
        return cls.from_dict(data, source=path, base_dir=os.path.dirname(os.path.abspath(path)),
                             check_images=check_images)

    @classmethod
    def from_dict(cls, data, source="<library>", base_dir=".", check_images=True):
        """Validate a library dict (from a file or the parameter server)."""
        v = Validator(source, base_dir, check_images)
        data = v.mapping(data, "", required=("triggers", "objects", "places"),
                         optional=("name", "room_marker", "marking"))
        name = v.string(data.get("name", os.path.splitext(os.path.basename(source))[0]), "name")
        triggers = {k: v.pattern(val, f"triggers.{k}") for k, val in
                    v.ids(data["triggers"], "triggers").items()}
        objects = {k: v.pattern(val, f"objects.{k}") for k, val in
                   v.ids(data["objects"], "objects", allow_empty=True).items()}
        for k in objects:
            if k in triggers:
                raise LibraryError(source, f"objects.{k}", "id already used by a trigger")
        places = {k: v.place(val, f"places.{k}", triggers, objects) for k, val in
                  v.ids(data["places"], "places").items()}
        room_marker = None
        if data.get("room_marker") is not None:
            room_marker = v.pattern(data["room_marker"], "room_marker")
        elif any(p.kind == "room" for p in places.values()):
            v.fail("room_marker", "missing (the second marker's picture and size, used by rooms)")
        extra = {k: data[k] for k in ("marking",) if k in data}
        return cls(name, triggers, objects, places, room_marker, source, extra, base_dir)

    def check_against(self, grid):
        """Every marker and laid-out object must lie on the map `grid` (a GridMap) and face
        free space, and an object must not be hidden from its marker by a wall: one off it,
        facing a wall or behind one is a typo, a flipped yaw or the wrong map.
        Raises LibraryError."""
        for p in self.places.values():
            for key, pose in (("marker", p.marker), ("second_marker", p.second_marker)):
                if pose is not None:
                    check_marker(grid, pose, self.source, f"places.{p.id}.{key}")
            for oid, pose in (p.layout or {}).items():
                key = f"places.{p.id}.layout.{oid}"
                check_marker(grid, pose, self.source, key)
                if not in_sight(grid, pose, p.marker):
                    raise LibraryError(self.source, key, f"a wall on the map {grid.source} "
                                                         f"stands between it and the marker")

    @property
    def has_layout(self):
        return any(p.layout for p in self.places.values())

    # -- saving ------------------------------------------------------------------------------
    def to_dict(self, base_dir=None):
        def rel(path):
            if path is None or base_dir is None:
                return path
            return os.path.relpath(path, base_dir)

        def pattern(p):
            d = {"width": p.width, "height": p.height}
            if p.image is not None:
                d["image"] = rel(p.image)
            return d

        def pose(m):
            d = {"x": m.x, "y": m.y, "yaw": m.yaw}
            if m.z is not None:
                d["z"] = m.z
            if m.sigma is not None:
                d["sigma"] = {k: v for k, v in vars(m.sigma).items() if v is not None}
            return d

        places = {}
        for p in self.places.values():
            d = {"trigger": p.trigger, "kind": p.kind, "marker": pose(p.marker),
                 "objects": list(p.objects)}
            if p.second_marker is not None:
                d["second_marker"] = pose(p.second_marker)
            if p.layout:
                d["layout"] = {o: pose(m) for o, m in p.layout.items()}
            places[p.id] = d
        out = {"name": self.name,
               "triggers": {k: pattern(t) for k, t in self.triggers.items()},
               "objects": {k: pattern(o) for k, o in self.objects.items()},
               "places": places}
        if self.room_marker is not None:
            out["room_marker"] = pattern(self.room_marker)
        out.update(self.extra)
        return out

    def save(self, path):
        base = os.path.dirname(os.path.abspath(path))
        with open(path, "w") as f:
            yaml.safe_dump(self.to_dict(base_dir=base), f, sort_keys=False,
                           default_flow_style=None)

    # -- queries -----------------------------------------------------------------------------
    def branch(self, trigger_id) -> List[Place]:
        """The places a trigger selects, in library order."""
        return [p for p in self.places.values() if p.trigger == trigger_id]

    def voting_order(self, places) -> List[str]:
        """The library's objects that any of `places` holds, in voting order."""
        held = set().union(*(set(p.objects) for p in places)) if places else set()
        return [o for o in self.objects if o in held]

    def matrix(self):
        """Rows = objects in voting order, columns = places: 1 where the place holds it."""
        return [[1 if o in p.objects else 0 for p in self.places.values()] for o in self.objects]

    def distance(self, a, b):
        return set_distance(self._set(a), self._set(b))

    def _set(self, place_id):
        p = self.places[place_id]
        return frozenset(p.objects)

    def pairwise_distances(self):
        ids = list(self.places)
        return {(a, b): self.distance(a, b) for i, a in enumerate(ids) for b in ids[i + 1:]}

    def quality(self):
        """The thesis's library figure (§3.1.2): the average pairwise distance; and the minimum."""
        d = list(self.pairwise_distances().values())
        if not d:
            return {"mean": None, "min": None}
        return {"mean": sum(d) / len(d), "min": min(d)}


def check_marker(grid, pose, source, key, facing=True):
    """Raise LibraryError(source, key, ...) unless the marker `pose` is on the map and (if
    `facing`) the FRONT_CLEARANCE metres it faces past its own wall are mostly free and nowhere
    occupied."""
    x0, y0 = grid.origin[0], grid.origin[1]
    x1, y1 = x0 + grid.width * grid.resolution, y0 + grid.height * grid.resolution
    if not (x0 <= pose.x < x1 and y0 <= pose.y < y1):  # in metres: cells of 1e40 m overflow
        raise LibraryError(source, key, f"({pose.x:g}, {pose.y:g}) is off the map {grid.source} "
                                        f"(x {x0:g}..{x1:g}, y {y0:g}..{y1:g})")
    if not facing:
        return
    wall = (WALL_CLEARANCE_CELLS + 1) * grid.resolution
    t = np.arange(wall, wall + FRONT_CLEARANCE, grid.resolution / 2)
    ahead = grid.value_at(pose.x + t * math.cos(pose.yaw), pose.y + t * math.sin(pose.yaw))
    if (ahead == OCCUPIED).any() or not np.mean(ahead == FREE) >= 0.5:
        raise LibraryError(source, key, f"faces no free space on the map {grid.source}: the "
                                        f"{FRONT_CLEARANCE:g} m in front of it along yaw "
                                        f"{pose.yaw:g} are wall or unknown (wrong yaw?)")


def front_point(pose, distance=FRONT_CLEARANCE):
    """The point `distance` metres in front of a marker or object on its wall."""
    return pose.x + distance * math.cos(pose.yaw), pose.y + distance * math.sin(pose.yaw)


def in_sight(grid, a, b):
    """No occupied cell on the segment between the points in front of poses a and b."""
    (xa, ya), (xb, yb) = front_point(a), front_point(b)
    n = max(2, int(math.hypot(xb - xa, yb - ya) / (grid.resolution / 2)) + 1)
    t = np.linspace(0.0, 1.0, n)
    return not (grid.value_at(xa + t * (xb - xa), ya + t * (yb - ya)) == OCCUPIED).any()


def set_distance(a, b):
    """D(O_A, O_B) = 1 - NS / (N_A + N_B - NS) (thesis §3.1): 0 for equal sets, 1 for disjoint.

    The sets are the places' objects without the trigger: the trigger is shared by the whole
    branch and is not voted, so counting it would only shrink every distance by the same
    shared element (see docs/thesis_deviations.md).
    """
    a, b = set(a), set(b)
    union = len(a | b)
    if union == 0:
        return 0.0
    return 1.0 - len(a & b) / union


class Validator(yamlfile.Checker):
    error = LibraryError

    def __init__(self, source, base_dir, check_images):
        super().__init__(source)
        self.base_dir, self.check_images = base_dir, check_images

    def ids(self, value, key, allow_empty=False):
        if value is None and allow_empty:
            return {}
        value = self.mapping(value, key, optional=value.keys() if isinstance(value, dict) else ())
        if not value and not allow_empty:
            self.fail(key, "expected at least one entry")
        for k in value:
            if not isinstance(k, str) or not k.strip():
                self.fail(f"{key}.{k}", "id must be a non-empty string")
        return value

    def string(self, value, key):
        if not isinstance(value, str) or not value.strip():
            self.fail(key, f"expected a non-empty string, got {yamlfile.kind(value)}")
        return value

    def number(self, value, key, positive=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"expected a number, got {yamlfile.kind(value)}")
        if positive and value <= 0:
            self.fail(key, f"expected a positive size in metres, got {value}")
        if positive and value > 100:
            self.fail(key, f"expected a size in metres, got {value} (over 100 m)")
        return float(value)

    def pattern(self, value, key):
        value = self.mapping(value, key, required=("width", "height"), optional=("image",))
        width = self.number(value["width"], f"{key}.width", positive=True)
        height = self.number(value["height"], f"{key}.height", positive=True)
        image = None
        if value.get("image") is not None:
            rel = self.string(value["image"], f"{key}.image")
            image = os.path.normpath(os.path.join(self.base_dir, rel))
            if self.check_images:
                self.readable_image(image, f"{key}.image")
        return Pattern(key.rsplit(".", 1)[-1], width, height, image)

    def readable_image(self, path, key):
        import cv2  # only needed where images are checked

        if not os.path.isfile(path):
            self.fail(key, f"image not found: {path}")
        img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
        if img is None or img.size == 0:
            self.fail(key, f"image unreadable (not a PNG/JPEG?): {path}")
        if min(img.shape) < 16:
            self.fail(key, f"image too small ({img.shape[1]}x{img.shape[0]} px): {path}")

    def pose(self, value, key):
        value = self.mapping(value, key, required=("x", "y", "yaw"), optional=("z", "sigma"))
        z = value.get("z")
        sigma = None if value.get("sigma") is None else self.sigma(value["sigma"], f"{key}.sigma")
        return MarkerPose(self.number(value["x"], f"{key}.x"), self.number(value["y"], f"{key}.y"),
                          self.number(value["yaw"], f"{key}.yaw"),
                          None if z is None else self.number(z, f"{key}.z"), sigma)

    def sigma(self, value, key):
        value = self.mapping(value, key, required=("x", "y", "yaw"), optional=("z",))
        out = {}
        for k in ("x", "y", "yaw", "z"):
            if value.get(k) is not None:
                out[k] = self.number(value[k], f"{key}.{k}")
                if out[k] < 0:
                    self.fail(f"{key}.{k}", f"expected a standard deviation >= 0, got {out[k]}")
        return PoseSigma(**out)

    def object_ids(self, objs, key, known, allow_empty=False, unknown_hint=""):
        """A list of distinct ids of `known` objects."""
        if not isinstance(objs, list) or (not objs and not allow_empty):
            self.fail(key, f"expected a {'' if allow_empty else 'non-empty '}list of object ids, "
                           f"got {yamlfile.kind(objs)}")
        for i, o in enumerate(objs):
            if not isinstance(o, str) or o not in known:
                self.fail(f"{key}[{i}]", f"unknown object {shown(o)}{unknown_hint}")
            if o in objs[:i]:
                self.fail(f"{key}[{i}]", f"duplicate object '{o}'")
        return objs

    def second_marker_fits(self, kind, second, key):
        """Rooms have a second marker (§3.1.4, §3.3.3), hallways none."""
        if kind == "room" and second is None:
            self.fail(key, "missing (a room needs a second marker, §3.1.4, §3.3.3)")
        if kind == "hallway" and second is not None:
            self.fail(key, "only rooms have a second marker")

    def place(self, value, key, triggers, objects):
        value = self.mapping(value, key, required=("trigger", "kind", "marker", "objects"),
                             optional=("second_marker", "layout"))
        trigger = self.string(value["trigger"], f"{key}.trigger")
        if trigger not in triggers:
            self.fail(f"{key}.trigger", f"unknown trigger '{trigger}' (triggers: "
                                        f"{', '.join(triggers)})")
        kind = value["kind"]
        if kind not in PLACE_KINDS:
            self.fail(f"{key}.kind", f"expected one of {', '.join(PLACE_KINDS)}, got {shown(kind)}")
        marker = self.pose(value["marker"], f"{key}.marker")
        objs = value["objects"]
        self.object_ids(objs, f"{key}.objects", objects)
        second = value.get("second_marker")
        self.second_marker_fits(kind, second, f"{key}.second_marker")
        second = None if second is None else self.pose(second, f"{key}.second_marker")
        layout = self.layout(value.get("layout"), f"{key}.layout", objs, objects)
        return Place(key.split(".", 1)[1], trigger, kind, marker, tuple(objs), second, layout)

    def layout(self, value, key, place_objects, objects):
        """Objects of the place with their poses on the map, as the marker's; or None. Objects
        left out (a fiducial the planner added) are searched for around the trigger."""
        if value is None:
            return None
        value = self.mapping(value, key, optional=value.keys() if isinstance(value, dict) else ())
        for oid in value:
            if oid not in objects:
                self.fail(f"{key}.{oid}", f"unknown object {shown(oid)}")
            if oid not in place_objects:
                self.fail(f"{key}.{oid}", f"not one of the place's objects "
                                          f"({', '.join(place_objects)})")
        return {oid: self.pose(value[oid], f"{key}.{oid}") for oid in place_objects
                if oid in value}
