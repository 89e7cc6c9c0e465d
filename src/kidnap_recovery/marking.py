"""Mark the building (thesis §3.1.1-§3.1.4): the flood-coverage planner.

From a map, a candidates file (where a trigger marker could go and what objects stand around
each spot) and the camera's field of view, choose the places to mark so that every free cell
the robot can be kidnapped to sees a marked place, and every two places of a trigger branch are
at least `threshold` apart in set distance. Fiducial markers are added where the objects alone
cannot separate a candidate from the library, reusing those already placed before a new one.

Decisions that differ from the thesis's text (docs/marking.md has the reasoning):
- choice among passing candidates: the GREATEST total distance to the library (the thesis says
  "least", which picks the most similar candidate; its own Table 9 outcome and its stated aim
  of a distinct library need the greatest); ties by the greatest minimum, then the nearest
  marker to the flooded cell, then file order;
- the set distance excludes the trigger (library.set_distance), so Table 9's printed figures
  are not reproduced, only its decisions;
- a room place covers only the cells that see both its markers (the room pose needs both).

On a map SLAM made (docs/marking.md, "Real maps"): what blocks sight is what
`kidnap_recovery world` makes walls of (mapworld.solid_mask: occupied cells with dotted gaps
closed, and unknown regions larger than a speck); the floor to cover is the free cells where
the robot's centre can be (at least its radius from those), reachable from the start. A
candidate whose trigger and objects do not fit beside its marker on its wall (mapworld's
layout rule) is not chosen, and the report says why.
"""
import itertools
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from . import mapworld, yamlfile
from .errors import InputError
from .footprint import ROBOT_RADIUS
from .library import (PLACE_KINDS, WALL_CLEARANCE_CELLS, Library, LibraryError, MarkerPose,
                      Pattern, Place, Validator, check_marker, set_distance)
from .pose2d import wrap
from .yamlfile import shown

# Distances are ratios of small integers: compare with a tolerance so 0.6 passes 0.6.
_EPS = 1e-9

NO_CANDIDATE = "no candidate visible"
ALL_FAILED = "all candidates failed the distance test"
UNFIT = "only candidates that cannot hold their objects see it"
REASONS = (NO_CANDIDATE, ALL_FAILED, UNFIT)  # Marking.status codes 0-2 of floor cells not covered
# free cells that are not floor to cover, and why
UNREACHABLE = "not reachable from the start"
THIN = "closer than the robot's radius to a wall or an unmapped region"
COVERED, NOT_FREE, NOT_FLOOR = -1, -2, -3


class MarkingError(InputError):
    """Bad planner input (start point, field of view, threshold); one line."""


@dataclass(frozen=True)
class FieldOfView:
    min_range: float  # metres: nearer than this the camera loses the marker's objects
    max_range: float  # metres: farther than this ORB no longer finds the trigger
    angle_limit: float  # radians between the marker's facing direction and the line of sight

    def check(self):
        if not (0 <= self.min_range < self.max_range) or not math.isfinite(self.max_range):
            raise MarkingError(f"field of view: expected 0 <= MIN < MAX, got "
                               f"{self.min_range},{self.max_range}")
        if not 0 < self.angle_limit <= math.pi / 2:
            raise MarkingError(f"field of view: angle limit must be in (0, 90] degrees, got "
                               f"{math.degrees(self.angle_limit):g}")


@dataclass(frozen=True)
class Candidate:
    id: str
    trigger: str
    kind: str
    marker: MarkerPose
    objects: tuple  # ids of the objects (or pre-placed fiducials) around the marker
    second_marker: Optional[MarkerPose] = None
    room: Optional[str] = None  # the room it belongs to, for the report
    fov: Optional[Tuple[float, float]] = None  # (min, max) overriding the planner's ranges
    layout: Optional[Dict[str, MarkerPose]] = field(default=None, hash=False)  # as Place's


@dataclass
class Candidates:
    """The candidates file (docs/marking.md): what may be marked and with what."""

    name: str
    triggers: Dict[str, Pattern]
    objects: Dict[str, Pattern]
    fiducials: Dict[str, Pattern]  # in the order new ones are taken
    candidates: Dict[str, Candidate]
    room_marker: Optional[Pattern] = None
    source: str = "<candidates>"

    @classmethod
    def load(cls, path, check_images=True):
        data = yamlfile.read(path, lambda message: LibraryError(path, "", message))
        return cls.from_dict(data, path, os.path.dirname(os.path.abspath(path)), check_images)

    @classmethod
    def from_dict(cls, data, source="<candidates>", base_dir=".", check_images=True):
        v = Validator(source, base_dir, check_images)
        data = v.mapping(data, "", required=("triggers", "objects", "candidates"),
                         optional=("name", "fiducials", "room_marker"))
        name = v.string(data.get("name", os.path.splitext(os.path.basename(source))[0]), "name")
        pools = {}
        for key, allow_empty in (("triggers", False), ("objects", True), ("fiducials", True)):
            pools[key] = {k: v.pattern(val, f"{key}.{k}") for k, val in
                          v.ids(data.get(key), key, allow_empty=allow_empty).items()}
        seen = {}
        for key, pool in pools.items():
            for k in pool:
                if k in seen:
                    v.fail(f"{key}.{k}", f"id already used in {seen[k]}")
                seen[k] = key
        room_marker = (None if data.get("room_marker") is None
                       else v.pattern(data["room_marker"], "room_marker"))
        cands = {k: _candidate(v, val, f"candidates.{k}", pools) for k, val in
                 v.ids(data["candidates"], "candidates").items()}
        if room_marker is None and any(c.kind == "room" for c in cands.values()):
            v.fail("room_marker", "missing (the second marker's picture and size, used by rooms)")
        return cls(name, pools["triggers"], pools["objects"], pools["fiducials"], cands,
                   room_marker, source)

    def check_on(self, grid):
        """Every marker must lie on the map: a marker off it is a typo or the wrong map. One
        facing its wall is no error here: the report names it as seen from no cell."""
        for c in self.candidates.values():
            for key, pose in (("marker", c.marker), ("second_marker", c.second_marker)):
                if pose is not None:
                    check_marker(grid, pose, self.source, f"candidates.{c.id}.{key}",
                                 facing=False)


def _candidate(v, value, key, pools):
    value = v.mapping(value, key, required=("kind", "marker", "objects"),
                      optional=("trigger", "second_marker", "room", "fov", "layout"))
    triggers = pools["triggers"]
    if "trigger" in value:
        trigger = v.string(value["trigger"], f"{key}.trigger")
        if trigger not in triggers:
            v.fail(f"{key}.trigger",
                   f"unknown trigger '{trigger}' (triggers: {', '.join(triggers)})")
    elif len(triggers) == 1:
        trigger = next(iter(triggers))
    else:
        v.fail(f"{key}.trigger", "missing (needed when the file declares several triggers)")
    kind = value["kind"]
    if kind not in PLACE_KINDS:
        v.fail(f"{key}.kind", f"expected one of {', '.join(PLACE_KINDS)}, got {shown(kind)}")
    objs = value["objects"]
    v.object_ids(objs, f"{key}.objects", set(pools["objects"]) | set(pools["fiducials"]),
                 allow_empty=True, unknown_hint=" (not in objects or fiducials)")
    second = value.get("second_marker")
    v.second_marker_fits(kind, second, f"{key}.second_marker")
    room = value.get("room")
    if room is not None and (isinstance(room, bool) or not isinstance(room, (str, int))):
        v.fail(f"{key}.room", f"expected a room name or number, got {shown(room)}")
    room = None if room is None else str(room)
    fov = value.get("fov")
    if fov is not None:
        if not isinstance(fov, list) or len(fov) != 2:
            v.fail(f"{key}.fov", f"expected [min, max] in metres, got {shown(fov)}")
        fov = (v.number(fov[0], f"{key}.fov[0]"), v.number(fov[1], f"{key}.fov[1]"))
        if not 0 <= fov[0] < fov[1]:
            v.fail(f"{key}.fov", f"expected 0 <= min < max, got {list(fov)}")
    return Candidate(key.split(".", 1)[1], trigger, kind, v.pose(value["marker"], f"{key}.marker"),
                     tuple(objs), None if second is None else
                     v.pose(second, f"{key}.second_marker"), room, fov,
                     v.layout(value.get("layout"), f"{key}.layout", objs,
                              set(pools["objects"]) | set(pools["fiducials"])))


# -- geometry on the grid ------------------------------------------------------------------------
def visible_cells(grid, pose, fov, free=None, blocked=None):
    """Sorted flat indices (int32) of the free cells that see a marker at `pose` within `fov`.

    Vectorised per marker: rays fanned over the angle limit, spaced so that neighbouring rays
    are at most half a cell apart at the far range, find how far each is free; a cell in the
    sector is visible when its distance is within the free range of the ray along its bearing.
    `blocked` cells and the map's edge block the view (default: the occupied cells; plan()
    passes mapworld.solid_mask, so unknown regions block too); `free`: the cells that count
    as seen (default: the free cells). A ray stops at the first of its samples, half a cell
    apart, that lands in a blocked cell, so a blocked region of one cell stops it.
    """
    res = grid.resolution
    h, w = grid.data.shape
    free = grid.free if free is None else free
    blocked = grid.occupied if blocked is None else blocked
    none = np.empty(0, dtype=np.int32)
    a, rmax = fov.angle_limit, fov.max_range
    # Bounding box of the sector: the apex, both edge rays and any axis direction between them.
    dirs = [pose.yaw - a, pose.yaw + a] + [
        k * math.pi / 2 for k in range(-4, 5)
        if abs(wrap(k * math.pi / 2 - pose.yaw)) <= a]
    xs = [pose.x] + [pose.x + rmax * math.cos(t) for t in dirs]
    ys = [pose.y] + [pose.y + rmax * math.sin(t) for t in dirs]
    r0, c0 = (int(v) for v in grid.world_to_cell(min(xs), min(ys)))
    r1, c1 = (int(v) for v in grid.world_to_cell(max(xs), max(ys)))
    r0, c0, r1, c1 = max(r0, 0), max(c0, 0), min(r1, h - 1), min(c1, w - 1)
    if r0 > r1 or c0 > c1:
        return none
    # Cell centres relative to the marker, in float32: a 14 m sector is ~300k cells.
    mx = np.float32((pose.x - grid.origin[0]) / res)
    my = np.float32((pose.y - grid.origin[1]) / res)
    dx = (np.arange(c0, c1 + 1, dtype=np.float32) + 0.5 - mx) * np.float32(res)
    dy = (np.arange(r0, r1 + 1, dtype=np.float32) + 0.5 - my) * np.float32(res)
    dist = np.hypot(dx[None, :], dy[:, None])
    bearing = wrap(np.arctan2(dy[:, None], dx[None, :]) - np.float32(pose.yaw))
    sector = ((dist >= fov.min_range) & (dist <= rmax) & (np.abs(bearing) <= a)
              & free[r0:r1 + 1, c0:c1 + 1])
    if not sector.any():
        return none

    step = res / 2
    n_rays = max(2, int(math.ceil(2 * a * rmax / step)) + 1)
    thetas = np.linspace(-a, a, n_rays)
    s = np.arange(0.0, rmax + step, step, dtype=np.float32) / np.float32(res)  # in cells
    ang = pose.yaw + thetas
    pc = np.floor(mx + np.cos(ang).astype(np.float32)[:, None] * s).astype(np.int32)
    pr = np.floor(my + np.sin(ang).astype(np.float32)[:, None] * s).astype(np.int32)
    off = (pr < 0) | (pr >= h) | (pc < 0) | (pc >= w)
    hit = blocked[np.clip(pr, 0, h - 1), np.clip(pc, 0, w - 1)] | off
    hit[:, s < WALL_CLEARANCE_CELLS] = False
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(s))
    # A free cell before the first blocked sample has its centre at least one step nearer.
    free_range = (np.append(s * np.float32(res), np.inf)[first] - step).astype(np.float32)
    ray = np.clip(np.rint((bearing + a) / (thetas[1] - thetas[0])).astype(np.int32), 0, n_rays - 1)
    vis = sector & (dist <= free_range[ray])
    rr, cc = np.nonzero(vis)
    return ((rr + r0) * w + (cc + c0)).astype(np.int32)


def flood_order(grid, start_cell, free=None):
    """Free cells (or those of the mask `free`) in breadth-first (4-neighbour) order from
    start_cell=(row, col), as flat indices; within one wave by index, so the order is
    reproducible."""
    h, w = grid.data.shape
    pw = w + 2
    inside = grid.free if free is None else free
    free = np.zeros((h + 2, pw), dtype=bool)  # a blocked border spares bounds checks
    free[1:-1, 1:-1] = inside
    free = free.ravel()
    seen = np.zeros_like(free)
    start = (start_cell[0] + 1) * pw + start_cell[1] + 1
    seen[start] = True
    wave = np.array([start], dtype=np.int64)
    waves = [wave]
    steps = np.array([-1, 1, -pw, pw], dtype=np.int64)
    while wave.size:
        nb = (wave[None, :] + steps[:, None]).ravel()
        nb = np.unique(nb[free[nb] & ~seen[nb]])
        seen[nb] = True
        waves.append(nb)
        wave = nb
    padded = np.concatenate(waves)
    return ((padded // pw - 1) * w + (padded % pw - 1)).astype(np.int32)


# -- the decision at one cell (§3.1.2), on plain sets --------------------------------------------
@dataclass(frozen=True)
class Choice:
    option: int  # index into the options given
    fiducials: tuple  # fiducials added to the option's objects
    distances: tuple  # to each library set, in the order given

    @property
    def total(self):
        return sum(self.distances)

    @property
    def minimum(self):
        return min(self.distances) if self.distances else None


def choose_place(options, library_sets, threshold, used_fiducials=(), new_fiducials=(),
                 max_fiducials=3):
    """Pick one of `options` (object sets, in tie-break order) to join `library_sets`.

    An option passes when its set is non-empty and at least `threshold` from every library
    set. Among passing options the greatest total distance wins (ties: greatest minimum, then
    the earlier option). When none passes, fiducials are added one more at a time: first only
    ones already in the library (`used_fiducials`, any combination), then with new ones
    (`new_fiducials`, taken in order; new ones are interchangeable). None: nothing passes with
    up to `max_fiducials` added.
    """
    return _choose([(o, None) for o in options], {None: library_sets}, threshold,
                   used_fiducials, new_fiducials, max_fiducials)


def _choose(options, libraries, threshold, used, new, max_fiducials):
    """choose_place with options (objects, branch) each tested against libraries[branch]."""
    libraries = {b: [frozenset(x) for x in lib] for b, lib in libraries.items()}
    # Only sets sharing an object can be nearer than 1: index each library by object.
    index = {}
    for b, lib in libraries.items():
        index[b] = {}
        for j, x in enumerate(lib):
            for o in x:
                index[b].setdefault(o, []).append(j)
    for k in range(max_fiducials + 1):
        for n_new in range(k + 1):
            best = None
            for i, (objs, b) in enumerate(options):
                objs, lib = frozenset(objs), libraries[b]
                for added in _fiducial_sets(objs, used, new, k - n_new, n_new):
                    s = objs | set(added)
                    near = set().union(*(index[b].get(o, ()) for o in s))
                    d = [set_distance(s, lib[j]) for j in near]
                    if not s or any(x < threshold - _EPS for x in d):
                        continue
                    far = len(lib) - len(near)  # each at distance 1
                    key = (-(sum(d) + far), -min(d + [1.0] * (far > 0), default=1.0))
                    if best is None or key < best[0]:
                        best = (key, i, added, s, lib)
            if best is not None:
                _, i, added, s, lib = best
                return Choice(i, added, tuple(set_distance(s, x) for x in lib))
    return None


def _fiducial_sets(objs, used, new, n_reuse, n_new):
    reuse = [f for f in used if f not in objs]
    fresh = [f for f in new if f not in objs]
    if len(fresh) < n_new:
        return
    for combo in itertools.combinations(reuse, n_reuse):
        yield combo + tuple(fresh[:n_new])


# -- the planner ---------------------------------------------------------------------------------
@dataclass
class PlaceReport:
    id: str
    kind: str
    objects: tuple  # the place's set: the candidate's objects and the fiducials added
    fiducials_added: tuple
    at: tuple  # (x, y) of the flooded cell that asked for it
    min_distance: Optional[float]  # to the branch's places before it (None: first in branch)
    total_distance: float
    covers: int  # free cells that see it
    distance_m: Optional[tuple] = None  # (min, max) trigger distances it covers: distance_band


@dataclass
class MarkingReport:
    places: List[PlaceReport]
    fiducials_used: List[str]  # in the library, in first-use order
    free_cells: int  # the floor to cover: reachable, free, not thinner than the robot
    covered_cells: int
    min_distance: Optional[float]  # smallest pairwise distance within a trigger branch
    mean_distance: Optional[float]  # the thesis's library figure: the mean of those pairs
    uncovered: Dict[str, int]  # reason -> free cells
    uncovered_examples: Dict[str, list]  # reason -> a few (x, y), first in flood order
    failed_candidates: List[str]  # failed the distance test even with fiducials
    unseen_candidates: List[str]  # no reachable free cell sees them: misplaced or facing a wall
    rooms: Dict[str, List[str]] = field(default_factory=dict)  # room -> places chosen in it
    not_floor: Dict[str, int] = field(default_factory=dict)  # why -> free cells not counted
    unfit_candidates: Dict[str, str] = field(default_factory=dict)  # id -> why its objects
    # cannot hang beside its marker

    @property
    def coverage(self):
        return self.covered_cells / self.free_cells if self.free_cells else 0.0

    def to_dict(self):
        def r(x):
            return round(float(x), 4)

        def known(**fields):  # a ROS parameter cannot be null (the node's library is loaded
            return {k: r(v) for k, v in fields.items() if v is not None}  # as parameters)

        return {
            "places": [{"id": p.id, "kind": p.kind, "objects": list(p.objects),
                        "fiducials_added": list(p.fiducials_added),
                        "at": [r(p.at[0]), r(p.at[1])], **known(min_distance=p.min_distance),
                        "total_distance": r(p.total_distance), "covers": p.covers,
                        **({} if p.distance_m is None else
                           {"distance_m": [r(p.distance_m[0]), r(p.distance_m[1])]})}
                       for p in self.places],
            "fiducials_used": list(self.fiducials_used),
            "free_cells": self.free_cells, "covered_cells": self.covered_cells,
            "coverage": r(self.coverage),
            **known(min_distance=self.min_distance, mean_distance=self.mean_distance),
            "uncovered": dict(self.uncovered),
            "uncovered_examples": {k: [[r(x), r(y)] for x, y in v]
                                   for k, v in self.uncovered_examples.items()},
            "failed_candidates": list(self.failed_candidates),
            "unseen_candidates": list(self.unseen_candidates),
            "rooms": {k: list(v) for k, v in self.rooms.items()},
            "not_floor": dict(self.not_floor),
            "unfit_candidates": dict(self.unfit_candidates),
        }


@dataclass
class Marking:
    library: Library
    report: MarkingReport
    order: np.ndarray  # flat cell indices in flood order
    owner: np.ndarray  # (h, w) int32: index into report.places of the first place covering it
    status: np.ndarray  # (h, w) int8: COVERED, NOT_FREE, NOT_FLOOR or the index in REASONS
    floor: np.ndarray  # (h, w) bool: the cells to cover
    visible: Dict[str, np.ndarray]  # candidate id -> flat indices of the cells that see it


def plan(grid, candidates, fov, threshold, start, max_fiducials=3, avoid=frozenset(), reach=None,
         trigger_reach=None):
    """Run the flood marking sequence from start=(x, y); returns a Marking. avoid: objects that
    are poor choices (the library quality report's warnings): where a cell's candidates offer a
    choice, those holding none of them are tried first, the others only when none passes.
    reach: object id -> metres at which it is still matched head-on (the detectability model's,
    as `library show` reports it); a place covers only the cells that see its trigger and each
    of its objects, every one within its own reach (default: the field of view's range).
    trigger_reach: trigger id -> metres at which the trigger detector still finds it head-on
    (detectability.trigger_reach): its places' field of view ends there."""
    fov.check()
    if not 0 < threshold <= 1:
        raise MarkingError(f"threshold: expected a set distance in (0, 1], got {threshold:g}")
    if isinstance(max_fiducials, bool) or not isinstance(max_fiducials, int) or max_fiducials < 0:
        raise MarkingError(f"max fiducials: expected a whole number >= 0, got {max_fiducials!r}")
    candidates.check_on(grid)
    srow, scol = (int(v) for v in grid.world_to_cell(*start))
    if not grid.inside(srow, scol):
        raise MarkingError(f"start ({start[0]:g}, {start[1]:g}): off the map {grid.source}")
    if not grid.free[srow, scol]:
        what = "occupied (in a wall)" if grid.occupied[srow, scol] else "unknown"
        raise MarkingError(f"start ({start[0]:g}, {start[1]:g}): cell is {what} on "
                           f"{grid.source}; pick a free cell")
    solid = mapworld.solid_mask(grid)
    walkable = _walkable(grid, solid)
    if not walkable[srow, scol]:
        raise MarkingError(f"start ({start[0]:g}, {start[1]:g}): closer than the robot's "
                           f"radius ({ROBOT_RADIUS} m) to a wall or an unmapped region on "
                           f"{grid.source}; pick a free cell in the open")

    h, w = grid.data.shape
    cands = list(candidates.candidates.values())
    order = flood_order(grid, (srow, scol), walkable)
    floor = np.zeros(h * w, dtype=bool)
    floor[order] = True
    floor = floor.reshape(h, w)
    segments = _segments(grid)
    hung = [_hung_objects(segments, candidates, c) for c in cands]
    fovs = [_fov_of(fov, c, trigger_reach or {}) for c in cands]
    vis = [_coverage_of(grid, candidates, c, f, (floor, solid), h, reach or {})
           for c, f, h in zip(cands, fovs, hung)]
    seen_by = np.zeros(h * w, dtype=np.int32)
    for v in vis:
        seen_by[v] += 1
    unfit = _unfit_candidates(segments, candidates)
    chosen, reports, used, covered, owner, dead, misfits = _flood_mark(
        grid, candidates, cands, vis, order, seen_by, threshold, max_fiducials, unfit,
        frozenset(avoid))
    for k, r in zip(chosen, reports):
        r.distance_m = distance_band(fovs[k], hung[k], reach or {})

    library = _library(candidates, [cands[k] for k in chosen], [r.objects for r in reports])
    report, status = _report(grid, library, cands, vis, order, seen_by, covered, dead, chosen,
                             reports, used, walkable, misfits)
    library.extra["marking"] = {
        "fov": [fov.min_range, fov.max_range], "angle_deg": round(math.degrees(fov.angle_limit), 6),
        "threshold": threshold, "start": [float(start[0]), float(start[1])],
        **({"reach": {o: float(r) for o, r in sorted(reach.items())}} if reach else {}),
        **({"trigger_reach": {t: float(r) for t, r in sorted(trigger_reach.items())}}
           if trigger_reach else {}),
        **report.to_dict()}
    return Marking(library, report, order, owner.reshape(h, w), status.reshape(h, w), floor,
                   {c.id: v for c, v in zip(cands, vis)})


def _walkable(grid, solid):
    """Free cells where the robot's centre can be: at least ROBOT_RADIUS from every solid cell
    (so free structures thinner than the robot, laser streaks among them, are no floor)."""
    import cv2

    clearance = cv2.distanceTransform((~solid).astype(np.uint8), cv2.DIST_L2, 5)
    return grid.free & ~solid & (clearance * grid.resolution >= ROBOT_RADIUS)


def _segments(grid):
    """The wall segments `kidnap_recovery world` traces from this map (none if it cannot)."""
    try:
        return mapworld.trace_walls(grid).segments
    except mapworld.MapWorldError:
        return np.empty((0, 4))


def _hung_objects(segments, candidates, c):
    """object id -> MarkerPose where `world` hangs each of the candidate's own objects (beside
    its marker, or where its layout says), or {} when they do not fit (it is never chosen)."""
    pool = {**candidates.objects, **candidates.fiducials}
    layout = c.layout or {}
    free = [o for o in c.objects if o not in layout]
    try:
        wall = mapworld.wall_at(segments, c.marker.x, c.marker.y, c.marker.yaw, "", "")
    except mapworld.MapWorldError:
        return {}
    offsets = mapworld.layout_along_wall(wall, candidates.triggers[c.trigger].width,
                                         [pool[o].width for o in free])
    if offsets is None:
        return {}
    hung = dict(layout)
    for o, off in zip(free, offsets):
        x, y = np.array([wall.x, wall.y]) + off * wall.along
        hung[o] = MarkerPose(float(x), float(y), wall.yaw, c.marker.z)
    return hung


def _unfit_candidates(segments, candidates):
    """A function (candidate, objects) -> None if the trigger and those objects hang beside the
    candidate's marker on its wall (its second marker and any objects its layout places on
    their walls too), else why not; the walls are those `kidnap_recovery world` traces from
    this map and the rule is `world`'s (mapworld.hang)."""
    pool = {**candidates.objects, **candidates.fiducials}
    walls = {}

    def wall_of(c):
        """The marker's Wall, or why it has none (a second marker that does not fit, too)."""
        try:
            wall = mapworld.wall_at(segments, c.marker.x, c.marker.y, c.marker.yaw,
                                    candidates.source, f"candidates.{c.id}.marker")
            if c.second_marker is not None:
                mapworld.hung_on(segments, c.second_marker, candidates.room_marker.width,
                                 candidates.source, f"candidates.{c.id}.second_marker")
            return wall
        except mapworld.MapWorldError as e:
            return str(e).split(": ", 2)[-1]

    def why(c, objects):
        if c.id not in walls:
            walls[c.id] = wall_of(c)
        wall = walls[c.id]
        if isinstance(wall, str):
            return wall
        layout = c.layout or {}
        for o in objects:
            if o in layout:
                try:
                    mapworld.hung_on(segments, layout[o], pool[o].width, candidates.source,
                                     f"candidates.{c.id}.layout.{o}")
                except mapworld.MapWorldError as e:
                    return str(e).split(": ", 2)[-1]
        trigger = candidates.triggers[c.trigger].width
        widths = [pool[o].width for o in objects if o not in layout]
        if mapworld.layout_along_wall(wall, trigger, widths) is None:
            return (f"its trigger and {len(widths)} objects need "
                    f"{mapworld.needed_length(trigger, widths):.2f} m along the wall at "
                    f"({wall.x:.2f}, {wall.y:.2f}); the wall there is "
                    f"{wall.left + wall.right:.2f} m long")
        return None

    return why


def _flood_mark(grid, candidates, cands, vis, order, seen_by, threshold, max_fiducials, unfit,
                avoid):
    """The §3.1.2 sequence over the flood order: a decision at each cell not yet in view."""
    w = grid.width
    alive = seen_by.copy()  # candidates not given up that see each cell
    # cell -> candidates seeing it, as a sorted table (candidate order kept within a cell)
    pair_cell = np.concatenate(vis + [np.empty(0, dtype=np.int32)])
    pair_cand = np.concatenate([np.full(len(v), i, dtype=np.int32) for i, v in enumerate(vis)]
                               + [np.empty(0, dtype=np.int32)])
    by_cell = np.argsort(pair_cell, kind="stable")
    pair_cell, pair_cand = pair_cell[by_cell], pair_cand[by_cell]

    covered = np.zeros(grid.data.size, dtype=bool)
    owner = np.full(grid.data.size, -1, dtype=np.int32)
    dead = np.zeros(len(cands), dtype=bool)
    misfits = {}  # candidate id -> why its objects do not fit beside its marker
    for k, c in enumerate(cands):  # those that cannot hold their own objects are never chosen
        why = unfit(c, c.objects)
        if why is not None:
            misfits[c.id] = why
            dead[k] = True
            alive[vis[k]] -= 1
    chosen, reports, used = [], [], []
    branches = {t: [] for t in candidates.triggers}  # the object sets chosen, per trigger
    i, chunk = 0, 4096
    while i < len(order):
        part = order[i:i + chunk]
        todo = np.flatnonzero(~covered[part] & (alive[part] > 0))
        if todo.size == 0:
            i += chunk
            continue
        i += int(todo[0])
        cell = int(order[i])
        # Same dtype as the table, or numpy converts all of it on every call.
        lo, hi = np.searchsorted(pair_cell, np.array([cell, cell + 1], dtype=pair_cell.dtype))
        here = [int(k) for k in pair_cand[lo:hi] if not dead[k]]
        cx, cy = (float(v) for v in grid.cell_to_world(cell // w, cell % w))
        here.sort(key=lambda k: (math.hypot(cands[k].marker.x - cx, cands[k].marker.y - cy), k))
        # Each trigger branch is its own library (§3.1.4): a candidate is tested in its branch;
        # those holding no object to avoid first, all of them if none of those passes.
        ch = None
        for options in dict.fromkeys(
                (tuple(k for k in here if avoid.isdisjoint(cands[k].objects)), tuple(here))):
            ch = _choose([(cands[k].objects, cands[k].trigger) for k in options], branches,
                         threshold, used, [f for f in candidates.fiducials if f not in used],
                         max_fiducials)
            if ch is not None:
                here = list(options)
                break
        if ch is None:
            # Failure is final: the library only grows, so these never pass later either.
            for k in here:
                dead[k] = True
                alive[vis[k]] -= 1
            continue
        k = here[ch.option]
        c = cands[k]
        objs = c.objects + tuple(ch.fiducials)
        why = unfit(c, objs)
        if why is not None:  # the fiducials it needs do not fit: decide the cell again
            misfits[c.id] = f"with {', '.join(ch.fiducials)}: {why}"
            dead[k] = True
            alive[vis[k]] -= 1
            continue
        used.extend(o for o in objs if o in candidates.fiducials and o not in used)
        v = vis[k]
        owner[v[owner[v] < 0]] = len(chosen)
        covered[v] = True
        chosen.append(k)
        branches[c.trigger].append(objs)
        reports.append(PlaceReport(c.id, c.kind, objs, tuple(ch.fiducials), (cx, cy),
                                   ch.minimum, ch.total, int(v.size)))
    return chosen, reports, used, covered, owner, dead, misfits


def _report(grid, library, cands, vis, order, seen_by, covered, dead, chosen, reports, used,
            walkable, misfits):
    """The report, and each cell's status (COVERED, NOT_FREE, NOT_FLOOR or its index in
    REASONS)."""
    w = grid.width
    reached = np.zeros(grid.data.size, dtype=bool)
    reached[order] = True
    free = grid.free.ravel()
    status = np.full(grid.data.size, NOT_FREE, dtype=np.int8)
    status[free] = NOT_FLOOR
    status[reached] = COVERED
    status[reached & (seen_by == 0)] = REASONS.index(NO_CANDIDATE)
    status[reached & (seen_by > 0) & ~covered] = REASONS.index(ALL_FAILED)
    seen_by_fit = np.zeros(grid.data.size, dtype=np.int32)
    for c, v in zip(cands, vis):
        if c.id not in misfits:
            seen_by_fit[v] += 1
    status[reached & (seen_by > 0) & (seen_by_fit == 0) & ~covered] = REASONS.index(UNFIT)
    rank = np.full(grid.data.size, np.iinfo(np.int32).max, dtype=np.int32)
    rank[order] = np.arange(len(order), dtype=np.int32)
    walkable = walkable.ravel()
    not_floor = {why: int(n) for why, n in ((UNREACHABLE, (walkable & ~reached).sum()),
                                            (THIN, (free & ~walkable).sum())) if n}
    uncovered, examples = {}, {}
    for code, why in enumerate(REASONS):
        idx = np.flatnonzero(status == code)
        if idx.size:
            uncovered[why] = int(idx.size)
            idx = idx[np.argsort(rank[idx], kind="stable")[:5]]
            xs, ys = grid.cell_to_world(idx // w, idx % w)
            examples[why] = [(float(x), float(y)) for x, y in zip(xs, ys)]
    pairs = [d for (a, b), d in library.pairwise_distances().items()
             if library.places[a].trigger == library.places[b].trigger]
    rooms = {c.room: [] for c in cands if c.room is not None}
    for k in chosen:
        if cands[k].room is not None:
            rooms[cands[k].room].append(cands[k].id)
    report = MarkingReport(
        places=reports, fiducials_used=used, free_cells=int(reached.sum()),
        covered_cells=int((covered & reached).sum()),
        min_distance=min(pairs) if pairs else None,
        mean_distance=sum(pairs) / len(pairs) if pairs else None,
        uncovered=uncovered, uncovered_examples=examples,
        failed_candidates=[c.id for c, d in zip(cands, dead) if d and c.id not in misfits],
        unseen_candidates=[c.id for c, v in zip(cands, vis) if not reached[v].any()],
        rooms=rooms, not_floor=not_floor, unfit_candidates=misfits)
    return report, status


def distance_band(f, hung, reach):
    """(min, max) distances from a candidate's trigger within which the plan counts it
    recognised: its field of view `f` (_fov_of), the far end brought in to the nearest reach of
    its objects hung beside it (as _coverage_of counts its cells). The evaluation samples its
    kidnaps there (planned_distances)."""
    return f.min_range, min([f.max_range] + [reach.get(o, f.max_range) for o in hung])


def _fov_of(fov, c, trigger_reach):
    """Candidate `c`'s field of view: the planner's, or its own ranges, the far end brought in
    to its trigger's reach (no nearer than the near end: such a place covers nothing)."""
    near, far = (fov.min_range, fov.max_range) if c.fov is None else c.fov
    return FieldOfView(near, max(near, min(far, trigger_reach.get(c.trigger, far))),
                       fov.angle_limit)


def planned_distances(library):
    """place id -> (min, max) trigger distances the library's plan recorded for it
    (`marking.places[i].distance_m`, written by plan()); places without one are left out (a
    library marked by hand, or planned before the record existed). A record naming no place of
    the library, or not a [min, max] in metres, is a LibraryError naming the file and key."""
    marking = library.extra.get("marking")
    if marking is None:
        return {}
    if not isinstance(marking, dict):
        raise LibraryError(library.source, "marking", f"expected a mapping, got {shown(marking)}")
    places = marking.get("places", [])
    if not isinstance(places, list):
        raise LibraryError(library.source, "marking.places",
                           f"expected a list, got {shown(places)}")
    out = {}
    for i, p in enumerate(places):
        key = f"marking.places[{i}]"
        if not isinstance(p, dict):
            raise LibraryError(library.source, key, f"expected a mapping, got {shown(p)}")
        if "distance_m" not in p:
            continue
        band = p["distance_m"]
        if p.get("id") not in library.places:
            raise LibraryError(library.source, f"{key}.id",
                               f"no place {shown(p.get('id'))} in the library")
        if (not isinstance(band, list) or len(band) != 2
                or not all(isinstance(d, (int, float)) and not isinstance(d, bool)
                           and math.isfinite(d) for d in band)
                or not 0 <= band[0] < band[1]):
            raise LibraryError(library.source, f"{key}.distance_m",
                               f"expected [min, max] in metres with 0 <= min < max, got "
                               f"{shown(band)}")
        out[p["id"]] = (float(band[0]), float(band[1]))
    return out


def _coverage_of(grid, candidates, c, f, masks, hung, reach):
    """The cells from which candidate `c` is recognised within its field of view `f` (_fov_of):
    they see its trigger (and a room's second marker) and both ends of every object hung beside
    it, within its reach (the vote needs them all: a place told from its neighbours by an object
    the camera cannot match from here, hidden round a corner or too far for SIFT, is not
    recognised there)."""
    if f.max_range <= f.min_range:
        return np.empty(0, dtype=np.int32)
    v = visible_cells(grid, c.marker, f, *masks)
    if c.second_marker is not None:
        v = np.intersect1d(v, visible_cells(grid, c.second_marker, f, *masks), assume_unique=True)
    pool = {**candidates.objects, **candidates.fiducials}
    for o, pose in hung.items():
        far = min(f.max_range, reach.get(o, f.max_range))
        if far <= f.min_range:
            return np.empty(0, dtype=np.int32)
        # the whole picture: both its ends (a door half hidden by a corner was not matched)
        along = np.array([-math.sin(pose.yaw), math.cos(pose.yaw)]) * pool[o].width / 2
        for end in (-along, along):
            at = MarkerPose(pose.x + end[0], pose.y + end[1], pose.yaw, pose.z)
            v = np.intersect1d(v, visible_cells(grid, at, FieldOfView(f.min_range, far,
                                                                      f.angle_limit), *masks),
                               assume_unique=True)
    return v


def _library(cands_file, chosen, objects_of):
    pool = {**cands_file.objects, **cands_file.fiducials}
    objects = {}
    for objs in objects_of:
        for o in objs:
            objects.setdefault(o, pool[o])
    places = {c.id: Place(c.id, c.trigger, c.kind, c.marker, tuple(objs), c.second_marker,
                          {o: m for o, m in (c.layout or {}).items() if o in objs} or None)
              for c, objs in zip(chosen, objects_of)}
    triggers = {t: p for t, p in cands_file.triggers.items() if any(c.trigger == t for c in chosen)}
    room_marker = cands_file.room_marker if any(c.kind == "room" for c in chosen) else None
    return Library(cands_file.name, triggers, objects, places, room_marker, source="<marking>")
