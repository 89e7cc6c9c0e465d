"""The recovery pipeline on one frame: recognise the place, estimate the pose, check it.

    image ─► Recognizer (trigger ORB → SIFT on its region → match-then-vote → confirmation)
          ─► pose from the trigger marker (PnP by default, or the thesis's model)
          ─► refined with the scan inside that estimate's uncertainty (ScanMatcher.refine), then
             checked: the scan taken at the pose must agree with the map, and must not fit a pose
             outside the marker's uncertainty far better, nor another inside it as well (an
             alias: reported, never taken)
          ─► RecoveryResult (status "recovered" with a pose and covariance, or why not)

The thesis publishes the pose and lets amcl filter it; we check first, so that a wrong pose is
never published: a place confidence under `min_confidence` or a scan that contradicts the map is
a failure the caller can retry (turn, take another frame), not a pose.
"""
import copy
import math
import time
from dataclasses import dataclass, field, replace
from statistics import NormalDist
from typing import Optional

import cv2
import numpy as np

from .footprint import ROBOT_RADIUS
from .geometry import (PoseError, PoseEstimate, SecondSighting, covariance_6x6, estimate_pose,
                       marker_sighting, picture_in_map, room_turn)
from .localizer import LikelihoodField, beam_endpoints, evenly_spread, select_beams
from .mapworld import floor_edge_distance
from .matching import TriggerDetector, to_gray
from .panorama import panorama
from .pose2d import wrap
from .recognition import MIN_CONFIDENCE, Recognition, Recognizer

# Statuses of a RecoveryResult; only RECOVERED carries a pose to publish.
RECOVERED = "recovered"
NO_TRIGGER = "no_trigger"
NOT_RECOGNISED = "not_recognised"
NO_POSE = "no_pose"
SCAN_REJECTED = "scan_rejected"
# the thesis's room model (§3.4.2): turn by `turn` and call recover_second with a new frame
NEEDS_SECOND = "needs_second_marker"
# the marker pins its distance (PnP's own error is 1-5 %, evaluate): a scan fit that changes it
# by more has slid along a look-alike hallway (doors every 4 m)
MAX_DISTANCE_CHANGE = 0.1
# A pose this far from the truth is a wrong answer, not an error (amcl converges around it): the
# evaluation counts it confidently wrong, and the scan must tell a rival this far off apart
GROSS_ERROR_M, GROSS_ERROR_DEG = 0.5, 10.0
# A place the camera could not tell from others is told apart by the scan only if every other
# one, and every other wall spot the trigger could hang on, fits at least this share of the beams
# fewer (ScanMatcher.agreement): a person or a box the map lacks moves a few beams, not a fifth
TIEBREAK_MARGIN = 0.2
# The winner's pictures, placed in the map by the pose (their own PnP from the camera it puts
# there), must hang on the map's walls: a pose from another place's trigger (the same pattern
# hangs at every place, and the objects matched beside it may be the next place's) puts them in
# the open. A picture's range from its corners is good to PICTURE_RANGE_SIGMA of the range
# (measured: at most 8 % in 167 pictures at 2-14 m, marked Broun Hall, seed 1; a wrong pose put
# them 43-55 % of their range off the wall); WALL_SLACK_M stands for what stands out from a
# wall or the map misses (a folded picture, a wall a cell off).
PICTURE_RANGE_SIGMA = 0.05
WALL_SLACK_M = 0.25
# ... when its outline is fixed by enough inliers: a homography on fewer barely constrains its
# scale, and so the range (Atrium Hall's low-texture retina, matched where its place predicts
# it with 6-7 inliers, was put 0.75-1.1 m off its wall from its right place's pose, and that
# place refused: adversarial campaign, seeds 2, 3, 5 at cccb933)
MIN_PLACED_INLIERS = 10


@dataclass
class Scan:
    """A laser scan in the laser frame, and the laser's mount on the robot (x, y, yaw)."""

    ranges: np.ndarray
    angles: np.ndarray
    range_min: float
    range_max: float
    mount: tuple = (0.0, 0.0, 0.0)


def scans_alike(a, b, tolerance=0.1, fraction=0.1):
    """Whether two scans of one laser see the same: fewer than `fraction` of the beams moved by
    more than `tolerance` m or came or went out of range. Range noise and a passer-by are no
    change; being carried elsewhere is."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.size == 0:
        return False
    fa, fb = np.isfinite(a), np.isfinite(b)
    with np.errstate(invalid="ignore"):
        moved = np.where(fa & fb, np.abs(a - b) > tolerance, fa != fb)
    return float(moved.mean()) < fraction


@dataclass
class ScanFit:
    """What the scan says about the marker's estimate (ScanMatcher.refine).

    pose: the most likely pose inside the marker's gate; covariance: the marker's and the scan's
    information fused at it; information: the scan's own (3×3, x y yaw) there, at the beams'
    own spread (ScanMatcher.beam_spread); beams: the valid beams within the laser's range and
    beyond the robot's footprint; alias: a pose outside the gate that fits the scan clearly
    better, or a rival inside it about as likely (a dict, `inside_gate` telling which), or None;
    standable: whether the robot fits on the map anywhere inside the gate (when not, the
    marker's estimate is returned unrefined)."""

    pose: np.ndarray
    covariance: np.ndarray
    information: np.ndarray
    beams: int
    alias: Optional[dict] = None
    standable: bool = True  # False: no pose inside the gate where the robot fits on the map

    UNCONSTRAINED = 1e-6  # information (1/m², 1/rad²) of what the scan does not see at all

    def scan_covariance(self):
        """The scan's own covariance; ~1e6 along what it does not constrain."""
        return information_to_covariance(self.information, self.UNCONSTRAINED)

    def scan_sigma(self):
        """The scan's information along each axis as a σ (x, y, yaw; each as if the other two
        were known); None where it says nothing."""
        return [float(1.0 / math.sqrt(v)) if v > self.UNCONSTRAINED else None
                for v in np.diag(self.information)]


def information_to_covariance(information, floor):
    """The inverse of a symmetric positive semi-definite information matrix plus `floor` on its
    diagonal, through its eigenvectors: a plain inverse fails when the information is so large
    along some axis (a fit pinned to a fraction of a millimetre) that the floor is rounded away
    on the others."""
    w, v = np.linalg.eigh(np.asarray(information, dtype=float))
    return (v / (np.clip(w, 0.0, None) + floor)) @ v.T


def mahalanobis2(dev, information):
    """devᵀ information dev for (x, y, yaw) deviations (N×3 or 3), the heading wrapped;
    information: the inverse of their covariance."""
    dev = np.array(dev, dtype=float)
    dev[..., 2] = wrap(dev[..., 2])
    return ((dev @ information) * dev).sum(axis=-1)


@dataclass
class RecoveryResult:
    status: str
    reason: str
    recognition: Optional[Recognition] = None
    pose: Optional[PoseEstimate] = None  # also kept when rejected, for the log; publish if ok
    scan_agreement: Optional[float] = None  # fraction of beams ending on a mapped obstacle
    timings: dict = field(default_factory=dict)
    turn: Optional[float] = None  # NEEDS_SECOND: the turn toward the second marker (rad, CCW)
    scan: Optional[ScanFit] = None  # what the scan said about the marker's estimate
    # places the camera could not tell apart, and what the scan said of each (Recoverer)
    tiebreak: Optional[dict] = None
    # the place this frame showed but could not tell from a stray trigger on a wall elsewhere
    # (the scan fits a pose there as well or better), with how many of its pictures it found:
    # {"place": id, "pictures_found": n}. Another frame from the same spot that finds no more of
    # them, its noise drawn afresh, must not name it (policy.search)
    stray_alike: Optional[dict] = None

    @property
    def ok(self):
        return self.status == RECOVERED

    @property
    def place(self):
        """The recognised place's id; None when no place was recognised."""
        rec = self.recognition
        return rec.place.id if rec is not None and rec.place is not None else None

    @property
    def pictures_found(self):
        """How many of the recognised place's pictures the frame found (0 without a place)."""
        rec = self.recognition
        return rec.pictures_found(rec.place) if self.place is not None else 0

    @property
    def candidate(self):
        """The vote's winner, recognised or not (then `place` is None)."""
        rec = self.recognition
        return rec.vote.winner if rec is not None and rec.vote is not None else None

    @property
    def standoff(self):
        """The head-on view of the trigger seen that would show its candidates' objects
        (prediction.Standoff), or None (no trigger, no layout, no pose)."""
        rec = self.recognition
        return rec.standoff if rec is not None else None

    @property
    def scan_alias(self):
        """A pose outside the marker's uncertainty the scan fits clearly better (never taken)."""
        return self.scan.alias if self.scan is not None else None

    def to_dict(self):
        """The ~result message's JSON (also the CLI's and the evaluation's record)."""
        rec = self.recognition
        vote = rec.vote if rec is not None else None
        reports = []
        if vote is not None:
            for r in list(vote.reports) + list(rec.confirmations) + list(rec.untested):
                reports.append({"object": r.object, "matched": r.matched,
                                "confidence": round(r.confidence, 4),
                                "good_matches": r.details.get("n_good"),
                                "inliers": r.details.get("n_inliers"),
                                "predicted": r.details.get("predicted")})
        out = {"status": self.status, "reason": self.reason, "place": self.place,
               "candidate": self.candidate,
               "trigger": rec.trigger.id if rec is not None and rec.trigger is not None else None,
               "weight": round(vote.weight, 4) if vote else None,
               "confidence": round(vote.confidence, 4) if vote else None,
               "objects_tested": vote.tested if vote else 0, "reports": reports,
               "scan_agreement": (round(self.scan_agreement, 3)
                                  if self.scan_agreement is not None else None),
               "scan": (None if self.scan is None else
                        {"beams": self.scan.beams, "sigma": self.scan.scan_sigma(),
                         "information": self.scan.information.round(6).tolist()}),
               "scan_alias": self.scan_alias,
               "scan_tiebreak": self.tiebreak,
               "stray_alike": self.stray_alike,
               "refuted": dict(rec.refuted) if rec is not None else {},
               "timings": {k: round(v, 4) for k, v in self.timings.items()}}
        if self.pose is not None:
            p = self.pose
            out["pose"] = {"x": p.x, "y": p.y, "yaw": p.yaw, "model": p.model,
                           "distance": p.distance, "bearing": p.bearing,
                           "covariance": list(p.covariance)}
        return out


class ScanMatcher:
    """Scores and refines a pose against the map with the scan taken there.

    agreement(): the fraction of valid beams whose endpoint lies within `hit_distance` of a
    mapped obstacle: a pose the scan contradicts (walls where the map has none) scores low.
    refine(): the pose most likely given the marker's estimate (a Gaussian prior with its
    covariance) and the scan (a likelihood field that tells a beam short of the map, clutter it
    lacks, from one through a mapped wall: Z_SHORT), searched only inside the marker's gate
    (Mahalanobis distance² ≤ GATE_CHI2 under the prior): the marker says where the robot can be,
    the scan only where in there. The marker pins the distance; the scan pins what the marker
    measures poorly far away (the side-to-side position on its arc, the heading), and only what
    it sees: the pose published is the posterior's mean in the gate (importance-sampled), its
    covariance the marker's fused with what the scan added to it (ScanFit.information), taken
    at the beams' own spread about the map rather than the field's (beam_spread), so along a
    featureless corridor the marker's uncertainty stays. A pose outside the gate that
    fits the scan clearly better, or one inside it but apart from the estimate that is about as
    likely (a rival: the scan cannot tell the two apart), is an alias, reported and never taken.
    """

    SIGMA_HIT = 0.08  # m: the likelihood field's width (the URG-04LX's ±30 mm and map cells)
    # floor of the prior, and of the result: on a map whose error is stated 0 (the world's own)
    # the beams' spread leaves the fit 1-3 mm, below what the walls' rasterising leaves it; the
    # world traced from marked Broun Hall's map covered the truth in 78.5 % without it (issue 15)
    MIN_SIGMA = np.array([0.005, 0.005, np.radians(0.1)])
    GATE_CHI2 = 14.16  # chi-square, 3 dof, 99.73 %: the 3σ of one dimension
    ALIAS_SCALE = 3.0  # the alias search looks this many gates' widths out
    ALIAS_MARGIN = 3.0  # log-likelihood an alias must win by (a likelihood ratio of e³)
    # A rival a wrong answer away (GROSS_ERROR_M, GROSS_ERROR_DEG) that the estimate beats by
    # more than ALIAS_MARGIN is still an alias when its beams do not beat the rival's together:
    # the paired test of two non-nested fits (Vuong 1989), the gap over the spread of the
    # beams' own differences, one-sided at 95 %. On a map that is not the building, with
    # clutter it lacks, a handful of beams decide a gap the rest do not see (Atrium Hall's
    # pillars, a mapping-run map: a rival 0.74 m away lost by 6.7, 14 beams against 7 of 90,
    # z 0.5, and the estimate was the wrong one, published as certain: realistic, seed 4).
    # Nearer rivals are the same fit's slopes, which a wrong answer is not.
    TOLD_APART_Z = 1.645
    RIVAL_RESTARTS = 4  # independent searches for a rival inside the gate, the samples shared
    SEEN_SHARE = 1e-6  # beam_spread: a direction the scan constrains, of the most constrained's
    TINY = 1e-12  # the floor inverting a covariance or an information that may be singular
    # The map's own error, in cells, when its maker does not state it (map_sigma): every beam
    # is scored against the same walls, so where the map has a wall a cell off (a SLAM map, a
    # world traced from one) all beams agree on the same wrong pose and their number does not
    # shrink it. Without it the marked Broun Hall's refined poses were 0.057 m off with σ of
    # about 1 cm (truth inside the 95 % ellipse 50-56 %).
    MAP_SIGMA_CELLS = 1.0

    # The beam model's two ways of missing the map (Probabilistic Robotics §6.3), told apart at
    # the endpoint: a beam that ends in the open, short of the mapped walls, met something the
    # map lacks (a box, a person's legs): likely (Z_SHORT), no evidence against the pose, so no
    # pull toward a pose that lays the clutter on a wall; one that ends where the mapping run
    # never saw free space (beyond the walls, off the map) went through a mapped wall: evidence
    # against, only z_rand explains it. Without it a box and a person's legs in front of a
    # corridor wall drew Broun Hall's refinement 0.71 m off (realistic profile, seed 1).
    Z_SHORT = 0.1
    OPEN_TOLERANCE = 0.1  # m: an endpoint this near a free cell is in the open (unseen specks)
    # m: the robot's centre stands this far from any mapped obstacle, and in the open: no robot
    # carrying a laser and a camera is thinner (a pose in a wall fits a scan of legs touching it)
    CLEARANCE = 0.1

    def __init__(self, gridmap, hit_distance=0.15, max_beams=90, samples=300, rounds=4, seed=0,
                 map_sigma=None):
        """map_sigma: the σ (m) of where the map's walls are, when known (the evaluation's own
        maps: evaluation/realistic.py map_sigma): one for the whole map, or one per cell (an
        array of the map's shape, NaN away from walls); default MAP_SIGMA_CELLS cells."""
        self.field = LikelihoodField(gridmap, max_dist=1.0, sigma_hit=self.SIGMA_HIT, z_hit=0.9,
                                     z_rand=0.1)
        self.fine = cv2.resize(self.field.dist, None, fx=2, fy=2,
                               interpolation=cv2.INTER_LINEAR).astype(float)
        self.fine_resolution = gridmap.resolution / 2
        not_free = np.where(gridmap.free, 0, 255).astype(np.uint8)
        to_free = cv2.distanceTransform(not_free, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        self.open = cv2.resize((to_free * gridmap.resolution <= self.OPEN_TOLERANCE).astype(
            np.uint8), (self.fine.shape[1], self.fine.shape[0]),
            interpolation=cv2.INTER_NEAREST).astype(bool)
        self._fine_bordered = self._bordered(self.fine, self.field.max_dist)
        self._log_tables = {}
        # where a marker could hang: found once per map, here, not on a failed recovery's clock
        self.wall_spots = self._wall_spots(gridmap)
        if map_sigma is None:
            map_sigma = self.MAP_SIGMA_CELLS * gridmap.resolution
        self.map_sigma = map_sigma if np.ndim(map_sigma) else float(map_sigma)
        self.hit_distance, self.max_beams = hit_distance, max_beams
        self.samples, self.rounds = samples, rounds
        self.seed = seed
        self.reseed(seed)

    def reseed(self, seed):
        """Its random stream drawn from `seed` on: the evaluation gives each trial its own, so
        that a trial's refinements do not depend on how many the trials before it drew."""
        self.rng = np.random.default_rng(seed)

    def restarted(self):
        """This matcher with its random stream from the start, its map's tables shared: the
        evaluation's fresh Recoverer per trial pays for the likelihood table once, as a node
        does once per map, not on every recovery's clock (11 ms)."""
        again = copy.copy(self)
        again.reseed(self.seed)
        return again

    # float32 ranges at range_max read a hair under a float64 range_max: no-returns all the same
    MAX_RANGE_TOLERANCE = 1e-4  # m

    def _beams(self, scan):
        """(the beams scored, at most max_beams evenly spread; how many valid beams the scan
        has: within the laser's range and beyond the robot's footprint)."""
        if not np.isfinite(np.asarray(scan.mount, dtype=float)).all():
            return (np.zeros(0), np.zeros(0)), 0  # no laser pose (bad TF): nothing measured
        ranges = np.array(scan.ranges, dtype=float)
        angles = np.asarray(scan.angles, dtype=float)
        # a beam ending on the robot's own footprint met its body or someone touching it, never a
        # mapped wall (the robot stands in free space): it fits only a pose inside a wall
        mx, my, myaw = (float(v) for v in scan.mount)
        with np.errstate(invalid="ignore"):
            ranges[np.hypot(mx + ranges * np.cos(myaw + angles),
                            my + ranges * np.sin(myaw + angles)) < ROBOT_RADIUS] = np.nan
        valid = select_beams(ranges, angles, scan.range_min,
                             scan.range_max - self.MAX_RANGE_TOLERANCE, ranges.size)
        return evenly_spread(*valid, self.max_beams), len(valid[0])

    def _fine_cells(self, x, y):
        """(row, col, on the map) of map points in the half-cell grid."""
        grid = self.field.map
        col = np.floor((x - grid.origin[0]) / self.fine_resolution).astype(int)
        row = np.floor((y - grid.origin[1]) / self.fine_resolution).astype(int)
        inside = (col >= 0) & (row >= 0) & (col < self.fine.shape[1]) & (row < self.fine.shape[0])
        return row, col, inside

    @staticmethod
    def _bordered(table, off_map):
        """A half-cell grid with a one-cell border of `off_map` (_at_endpoints)."""
        return np.pad(table, 1, constant_values=off_map)

    CHUNK = 512  # poses whose beams _at_endpoints lays out at once: its arrays stay in cache

    def _at_endpoints(self, bordered, poses, scan, beams, combine=None):
        """The values of a half-cell grid (_bordered: its border reads as off it) at the
        beams' endpoints (poses × beams), or `combine`d over each pose's beams (poses). The
        endpoints are laid out in the bordered grid's cells directly (beam_endpoints' sums,
        each beam scaled to cells once: 16 ms for 8,700 poses against 27 through
        beam_endpoints, the same cells to the bit), clamped into the border and read with one flat
        `take`, CHUNK poses at a time: the refinement's searches read thousands of poses' beams
        a frame, the tiebreak's tens of thousands, and in one piece their arrays leave the
        cache (8,700 poses: 23 ms, 9 ms in chunks)."""
        ranges, angles = beams
        grid = self.field.map
        cell = self.fine_resolution
        mx, my, myaw = (float(v) for v in scan.mount)
        bx, by = ranges * np.cos(angles + myaw) / cell, ranges * np.sin(angles + myaw) / cell
        out = np.empty((len(poses),) if combine else (len(poses), len(ranges)))
        for start in range(0, len(poses), self.CHUNK):
            some = poses[start:start + self.CHUNK]
            cos_t, sin_t = np.cos(some[:, 2])[:, None], np.sin(some[:, 2])[:, None]
            # the laser's position, in half cells from the border's corner (hence the + 1)
            lx = (some[:, :1] + cos_t * mx - sin_t * my - grid.origin[0]) / cell + 1
            ly = (some[:, 1:2] + sin_t * mx + cos_t * my - grid.origin[1]) / cell + 1
            col = cos_t * bx
            col -= sin_t * by
            col += lx
            row = sin_t * bx
            row += cos_t * by
            row += ly
            for at, size in ((col, bordered.shape[1]), (row, bordered.shape[0])):
                np.floor(at, out=at)
                np.maximum(at, 0, out=at)
                np.minimum(at, size - 1, out=at)
            row *= bordered.shape[1]
            row += col
            values = bordered.take(row.astype(np.intp))
            out[start:start + self.CHUNK] = combine(values, axis=1) if combine else values
        return out

    def _distances(self, poses, scan, beams, combine=None):
        """Distances of the beams' endpoints to the nearest obstacle, looked up in the field
        interpolated to half cells (bilinear between cell centres): a nearest-cell lookup reads
        zero across a whole wall two cells thick, a flat top that leaves the pose free to slide
        a cell either way."""
        return self._at_endpoints(self._fine_bordered, poses, scan, beams, combine)

    def standable(self, poses):
        """Whether the robot can stand at each pose (N×3): its centre in the open, CLEARANCE
        from any mapped obstacle."""
        poses = np.atleast_2d(poses)
        row, col, inside = self._fine_cells(poses[:, 0], poses[:, 1])
        ok = np.zeros(len(poses), dtype=bool)
        ok[inside] = ((self.fine[row[inside], col[inside]] >= self.CLEARANCE)
                      & self.open[row[inside], col[inside]])
        return ok

    def _map_sigma_at(self, pose, scan, beams):
        """The map's error where the beams end from `pose`: its one σ, or the RMS of its
        per-cell σ there (of the whole map's walls when no beam ends near one)."""
        if not np.ndim(self.map_sigma):
            return self.map_sigma
        grid = self.field.map
        row, col = grid.world_to_cell(*beam_endpoints(np.atleast_2d(pose), *beams, scan.mount))
        inside = grid.inside(row, col)
        there = self.map_sigma[row[inside], col[inside]]
        there = there[np.isfinite(there)]
        if there.size == 0:
            there = self.map_sigma[np.isfinite(self.map_sigma)]
        return float(np.sqrt(np.mean(np.square(there)))) if there.size else 0.0

    def _log_table(self, log_floor):
        """Each half cell's log-likelihood of a beam ending there: a hit's, or in the open a
        short beam's where that is likelier (the larger, not the sum: near a wall the hit's
        slope, and so the fit's precision, stay the likelihood field's); bordered with the
        floor (_bordered); and its largest value."""
        if log_floor not in self._log_tables:
            hit = self.field.z_hit * np.exp(-self.fine ** 2 / (2 * self.SIGMA_HIT ** 2))
            table = self._bordered(
                np.log(np.maximum(hit, self.Z_SHORT * self.open) + math.exp(log_floor)),
                log_floor)
            self._log_tables[log_floor] = table, float(table.max())
        return self._log_tables[log_floor]

    WALL_STEP = 0.1  # m between the wall spots where a marker could hang (wall_spots)
    # the wall's direction read from the map is this good (rad); the turns tried about it
    WALL_TURNS = np.radians([-3.0, -1.5, 0.0, 1.5, 3.0])
    ELSEWHERE_TRIES = 5  # the best coarse fits refined, at least 0.5 m apart
    # as many where the camera found one picture of the place, which a stray trigger beside a
    # copy of it shows alike: in a house of 30 places five missed the bare wall such a stray hung
    # on (its coarse fit, off by the spots' spacing and facing, ranked below rooms alike), and
    # its place was named (AWS RoboMaker's house, seed 5 trial 160 of the adversarial campaign;
    # ten find it). With two pictures found a stray would need copies of both: the tie keeps the
    # five every earlier campaign was measured with
    STRAY_TRIES = 10
    WALL_SPOT_SPREAD = np.diag([0.1, 0.1, np.radians(2.0)]) ** 2  # a wall spot's pose error

    @classmethod
    def _wall_spots(cls, grid):
        """Poses (N×3: x, y, the direction the face points to) where a marker could hang: the
        map's obstacle cells next to free space, every WALL_STEP along a wall, facing the free
        space (the gradient of its mask blurred over a few cells). Not away from the obstacle:
        a SLAM map's wall is often one cell thick with unknown behind it, where the obstacle's
        blur has no gradient (a fifth of AWS RoboMaker's house's wall cells had none, and half
        the rest faced the unknown: the stray test never tried the wall a stray trigger hung
        on). Where the map has no unknown beside its walls the two are the same."""
        free, occupied = grid.free, grid.occupied
        beside = np.zeros_like(free)
        beside[1:] |= free[:-1]
        beside[:-1] |= free[1:]
        beside[:, 1:] |= free[:, :-1]
        beside[:, :-1] |= free[:, 1:]
        blur = cv2.GaussianBlur(free.astype(np.float32), (0, 0), 2.0)
        gy, gx = np.gradient(blur)
        rows, cols = np.nonzero(occupied & beside & (np.hypot(gx, gy) > 1e-3))
        nx, ny = gx[rows, cols], gy[rows, cols]
        step = max(1, int(round(cls.WALL_STEP / grid.resolution)))
        along = np.where(np.abs(ny) > np.abs(nx), cols, rows)  # thinned along the wall
        keep = along % step == 0
        x, y = grid.cell_to_world(rows[keep], cols[keep])
        return np.column_stack([x, y, np.arctan2(ny[keep], nx[keep])])

    def fit_elsewhere(self, pose, cov3, marker, scan, known=(), tries=ELSEWHERE_TRIES):
        """(pose, agreement, k) of the best fit of `scan` with the robot where it would be had the
        marker it saw at `marker` (x, y, facing) hung on another wall spot, beyond where
        refine()'s alias search looks (ALIAS_SCALE gates of the marker's estimate `pose`, with
        its 3×3 covariance `cov3`); None without one where the robot can stand. Coarse (the
        wall spots, a few turns, by agreement), then the best few refined by the scan alone.
        known: the spots (x, y, facing) where the library hangs the same trigger elsewhere,
        each refined whatever its coarse fit (k: the one the best fit is in front of, else
        None): a wall spot's facing, from a mapping run's dotted wall, is off by a few degrees,
        which at 9 m puts the robot half a metre aside, and Atrium Hall's west end, a quarter
        turn of the north end the camera named, was missed among the spots (realistic profile,
        seed 3 trial 106: the north end published)."""
        beams, _ = self._beams(scan)
        known = np.asarray(known, dtype=float).reshape(-1, 3)
        spots = np.vstack([known, self.wall_spots])
        if len(beams[0]) < 10 or len(spots) == 0:
            return None
        dx, dy = pose[0] - marker[0], pose[1] - marker[1]
        c, s = math.cos(marker[2]), math.sin(marker[2])
        rel = np.array([c * dx + s * dy, -s * dx + c * dy, wrap(pose[2] - marker[2])])
        yaw = (spots[:, 2][:, None] + self.WALL_TURNS[None, :]).ravel()
        at = np.repeat(spots[:, :2], len(self.WALL_TURNS), axis=0)
        hyps = np.column_stack([at[:, 0] + np.cos(yaw) * rel[0] - np.sin(yaw) * rel[1],
                                at[:, 1] + np.sin(yaw) * rel[0] + np.cos(yaw) * rel[1],
                                wrap(yaw + rel[2])])
        wide = np.linalg.inv((np.asarray(cov3, dtype=float) + np.diag(self.MIN_SIGMA ** 2))
                             * self.ALIAS_SCALE ** 2)
        kept = self.standable(hyps) & (mahalanobis2(hyps - np.asarray(pose, dtype=float), wide)
                                       > self.GATE_CHI2)
        spot = np.repeat(np.arange(len(spots)), len(self.WALL_TURNS))[kept]
        is_known = spot < len(known)
        hyps = hyps[kept]
        if len(hyps) == 0:
            return None
        coarse = self._distances(hyps, scan, beams, self._hit_share)
        log_lik, _ = self._log_likelihood(scan, beams)
        tried = []
        # the known spots first (their best turn each), then the wall spots' best coarse fits
        for i in np.lexsort((-coarse, ~is_known)):
            if len(tried) == tries + len(known):
                break
            if all(math.hypot(*(hyps[i, :2] - hyps[t, :2])) >= 0.5 for t in tried):
                tried.append(i)
        # a wall spot's pose is the spot's error only; a known spot's is the marker estimate's
        # too, turned with it (at 9 m it is half a metre: Atrium Hall's west end, a quarter
        # turn of the north end named, searched 0.1 m about it, fitted 0.28 of the beams where
        # the truth fits 0.97, realistic profile, seed 3 trial 106 after f9f55c8)
        spreads = np.repeat(self.WALL_SPOT_SPREAD[None], len(tried), axis=0)
        for j, i in enumerate(tried):
            if is_known[i]:
                c, s = math.cos(hyps[i, 2] - pose[2]), math.sin(hyps[i, 2] - pose[2])
                turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
                spreads[j] += turn @ np.asarray(cov3, dtype=float) @ turn.T
        found, ll = self._search(log_lik, hyps[tried], spreads, self.standable, best=hyps[tried])
        winner = int(np.argmax(ll))
        best, best_spot = found[winner], int(spot[tried[winner]])
        return best, self.agreement(best, scan), (best_spot if best_spot < len(known) else None)

    def refit(self, pose, scan):
        """(pose, agreement): the best fit of `scan` about `pose` (x, y, yaw) by the scan alone,
        searched as fit_elsewhere searches about a wall spot, so that the two compare alike."""
        beams, _ = self._beams(scan)
        pose = np.asarray(pose, dtype=float)
        if len(beams[0]) == 0:
            return pose, self.agreement(pose, scan)
        log_lik, _ = self._log_likelihood(scan, beams)
        (found,), _ = self._search(log_lik, pose[None], self.WALL_SPOT_SPREAD, self.standable,
                                   best=pose[None])
        found = pose if found is None else found
        return found, self.agreement(found, scan)

    def agreement(self, pose, scan: Scan):
        beams, _ = self._beams(scan)
        if len(beams[0]) == 0:
            return None  # nothing measured: the scan cannot confirm or contradict
        d = self._distances(np.array([pose], dtype=float), scan, beams)
        return float(self._hit_share(d))

    def _hit_share(self, d, axis=None):
        """The share of beams whose endpoint distances `d` lie within hit_distance of the map
        (agreement's rule, over `axis`: per pose)."""
        return np.mean(d <= self.hit_distance, axis=axis)

    def _log_likelihood(self, scan, beams):
        """(poses (N×3) -> the scan's log-likelihood at each, the beams taken as independent;
        the log-likelihood of a perfect fit, every beam ending on an obstacle: no pose scores
        more)."""
        # z_rand's density over the laser's range; a scan without a finite one: as the localizer
        norm = scan.range_max if np.isfinite(scan.range_max) else max(float(beams[0].max()), 1.0)
        log_floor = float(np.log(self.field.z_rand / norm))
        table, best_cell = self._log_table(log_floor)

        def log_lik(poses, per_beam=False):
            return self._at_endpoints(table, np.atleast_2d(poses), scan, beams,
                                      None if per_beam else np.sum)
        return log_lik, len(beams[0]) * best_cell

    def _steps(self, reach):
        """The central differences' steps (x, y, yaw): half the field's width, the heading's
        moving a beam `reach` m long as far."""
        return self.SIGMA_HIT / 2 * np.array([1.0, 1.0, 1.0 / max(reach, 0.5)])

    def information(self, log_lik, pose, reach):
        """The scan's information at `pose` by the curvature of its log-likelihood (the Laplace
        approximation: a proposal for the posterior, and the scan's certainty at an alias): minus
        the Hessian by central differences (_steps), the negative curvature of a saddle clipped
        to none."""
        h = self._steps(reach)
        e = np.diag(h)
        p = np.asarray(pose, dtype=float)
        pairs = [(a, b) for a in range(3) for b in range(a + 1, 3)]
        poses = ([p] + [p + s * e[a] for a in range(3) for s in (1, -1)]
                 + [p + sa * e[a] + sb * e[b] for a, b in pairs for sa in (1, -1) for sb in (1, -1)])
        f = log_lik(np.array(poses))
        hess = np.zeros((3, 3))
        for a in range(3):
            hess[a, a] = (f[1 + 2 * a] - 2 * f[0] + f[2 + 2 * a]) / h[a] ** 2
        for k, (a, b) in enumerate(pairs):
            pp, pm, mp, mm = f[7 + 4 * k:11 + 4 * k]
            hess[a, b] = hess[b, a] = (pp - pm - mp + mm) / (4 * h[a] * h[b])
        w, v = np.linalg.eigh(-hess)
        return (v * np.clip(w, 0.0, None)) @ v.T

    def beam_spread(self, log_lik, pose, reach):
        """τ: the beams' spread about the map at `pose` as a share of what the likelihood field
        assumes (SIGMA_HIT²), from the sandwich (Huber 1967, White 1982): the fit's covariance
        is H⁻¹ J H⁻¹, H the field's curvature (information()), J the spread of the beams' own
        scores (each one's log-likelihood gradient, the same differences), equal to H where
        the beams follow the field. τ = tr(H⁻¹ J) / rank H, the mean over the directions the
        scan constrains: a 1 cm laser on the world's own map ends far closer to its walls than
        the field's 8 cm (τ ≈ 0.01), a map off or clutter scatters wider (τ up to 1 and more).
        Neighbouring beams share their wall's error: J sums their scores' products up to a few
        beams apart (_long_run), not only each beam's own. Also returned: the projection onto
        the directions the scan constrains (H's range; none: τ = 1), the only ones τ speaks for."""
        h = self._steps(reach)
        p = np.asarray(pose, dtype=float)
        each = log_lik(np.array([p + s * e for e in np.diag(h) for s in (1, -1)]), per_beam=True)
        scores = (each[0::2] - each[1::2]).T / (2 * h)  # beams × (x, y, yaw)
        spread = self._long_run(scores)
        w, v = np.linalg.eigh(self.information(log_lik, p, reach))
        seen = w > self.SEEN_SHARE * max(w.max(), 0.0)
        if not seen.any():
            return 1.0, np.zeros((3, 3))
        tau = float(np.trace((v[:, seen] / w[seen]) @ v[:, seen].T @ spread)) / int(seen.sum())
        return tau, v[:, seen] @ v[:, seen].T

    @staticmethod
    def _long_run(values):
        """Σ over beams of the products of `values` (beams × k), with those of beams up to a
        few apart (Newey and West 1987, Bartlett weights, their lag rule): neighbouring beams
        land on one stretch of wall and share its error."""
        lag = int(4 * (len(values) / 100) ** (2 / 9))
        spread = values.T @ values
        for k in range(1, lag + 1):
            shared = values[k:].T @ values[:-k]
            spread += (1 - k / (lag + 1)) * (shared + shared.T)
        return spread

    def beats(self, pose, other, scan, z_min=None):
        """z (told_apart) when the scan fits `pose` clearly better than `other`: by ALIAS_MARGIN
        in log-likelihood, as an alias beyond the marker's gate must, and told apart over its
        beams' spread at TOLD_APART_Z (or `z_min`), as a rival a wrong answer away must; else
        None."""
        beams, _ = self._beams(scan)
        if len(beams[0]) < 10:
            return None
        log_lik, _ = self._log_likelihood(scan, beams)
        gap = float(np.diff(log_lik(np.array([other, pose], dtype=float)))[0])
        if gap <= self.ALIAS_MARGIN:
            return None
        z = self.told_apart(log_lik, pose, other, gap)
        return z if z >= (self.TOLD_APART_Z if z_min is None else z_min) else None

    def told_apart(self, log_lik, best, rival, gap):
        """z: how well the beams tell `best` from `rival`, which it beats by `gap` (its
        posterior over the rival's): the gap over the long-run spread of the beams' differences
        in log-likelihood (TOLD_APART_Z and more: told apart)."""
        each = log_lik(np.array([best, rival]), per_beam=True)
        diff = (each[0] - each[1])[:, None]
        spread = float(self._long_run(diff - diff.mean())[0, 0])
        return gap / math.sqrt(max(spread, self.TINY))

    def _posterior(self, posterior, best, laplace, inside):
        """(mean, covariance) of the posterior inside the gate, by importance sampling: drawn
        around `best` with twice the σ of its Laplace approximation (the curvature alone misreads
        a likelihood with a flat top, as between the two cells of a wall), weighted by the
        posterior over the proposal; then once more from what that found, widened by √2."""
        mean, proposal, cov = best, 4.0 * laplace, laplace
        for _ in range(2):
            poses = self._draws(mean[None], proposal[None], self.samples)[0]
            log_w = posterior(poses) + 0.5 * mahalanobis2(poses - mean, np.linalg.inv(proposal))
            log_w[~inside(poses)] = -np.inf
            if not np.isfinite(log_w.max()):  # no draw where the robot can stand: keep the last
                break
            w = np.exp(log_w - log_w.max())
            w /= w.sum()
            dev = poses - best
            dev[:, 2] = wrap(dev[:, 2])
            mean_dev = w @ dev
            cov = (w[:, None] * (dev - mean_dev)).T @ (dev - mean_dev)
            mean = best + mean_dev
            proposal = 2.0 * cov + np.diag(self.MIN_SIGMA ** 2)
        return mean, cov

    def _draws(self, centres, spreads, size):
        """`size` draws (k × size × 3) from each Gaussian (centres k×3, spreads k×3×3) through
        a square root of its spread, all k in one decomposition: multivariate_normal's checks
        and SVD, one call per search and round, were a fifth of a refinement. Its eigenvectors
        scaled, not a Cholesky factor: a marker's covariance only semi-definite by a rounding
        still draws, as multivariate_normal's does."""
        w, v = np.linalg.eigh(spreads)
        factors = v * np.sqrt(np.clip(w, 0.0, None))[:, None, :]
        return centres[:, None, :] + np.einsum("ksj,kij->ksi",
                                               self.rng.standard_normal((len(centres), size, 3)),
                                               factors)

    def _search(self, score, centres, spread, allowed, best=None, samples=None):
        """Cross-entropy searches for the best score among poses `allowed` (N×3 -> mask) passes,
        one from each of `centres` (k×3, or one pose), spread first as `spread` (3×3, or k×3×3:
        each its own): a few rounds of samples around each one's best so far, spread as its best
        tenth were. The searches run side by side, each on its own, their poses scored in one
        call a round: the refinement's many small searches cost their calls more than their
        poses. best: each one's start (k×3), scored with its
        samples. Returns each one's best (None where it found no pose allowed) and score."""
        samples = samples or self.samples
        centres = np.array(centres, dtype=float).reshape(-1, 3)
        k = len(centres)
        spread = np.asarray(spread, dtype=float)
        spreads = (spread.copy() if spread.ndim == 3 else np.repeat(spread[None], k, axis=0))
        bests = [None] * k if best is None else list(np.array(best, dtype=float).reshape(k, 3))
        best_scores = np.full(k, -np.inf) if best is None else score(np.array(bests))
        elite_size, floor = max(10, samples // 10), np.diag(self.MIN_SIGMA ** 2)
        for _ in range(self.rounds):
            drawn = self._draws(centres, spreads, samples).reshape(-1, 3)
            ok = allowed(drawn)
            starts = [b for b in bests if b is not None]
            poses = np.vstack([drawn[ok]] + starts)
            which = np.concatenate([np.repeat(np.arange(k), samples)[ok],
                                    np.array([j for j, b in enumerate(bests) if b is not None],
                                             dtype=int)])
            if len(poses) == 0:
                continue
            scores = score(poses)
            order = np.lexsort((scores, which))  # each search's poses together, worst first
            counts = np.bincount(which, minlength=k)
            ends = np.cumsum(counts)
            for j in range(k):
                mine = order[max(ends[j] - counts[j], ends[j] - elite_size):ends[j]]  # its elite
                if len(mine) == 0:
                    continue
                top = mine[-1]
                if scores[top] > best_scores[j]:
                    bests[j], best_scores[j] = poses[top].copy(), scores[top]
                centres[j] = bests[j]
                if len(mine) > 3:
                    elite = poses[mine] - poses[mine].mean(axis=0)
                    spreads[j] = elite.T @ elite / (len(mine) - 1) + floor
        return bests, best_scores

    def refine(self, pose, cov3, scan: Scan) -> ScanFit:
        """The marker's estimate (x, y, yaw) and its 3×3 covariance, refined with the scan; the
        input back unchanged (and no information) when the scan has too few beams."""
        mean = np.asarray(pose, dtype=float)
        beams, in_range = self._beams(scan)
        if len(beams[0]) < 10:
            return ScanFit(mean, np.asarray(cov3, dtype=float), np.zeros((3, 3)), in_range)
        prior = np.asarray(cov3, dtype=float) + np.diag(self.MIN_SIGMA ** 2)
        log_lik, perfect = self._log_likelihood(scan, beams)
        reach = float(np.median(beams[0]))

        prior_inv = np.linalg.inv(prior)

        def gate(poses):
            return mahalanobis2(poses - mean, prior_inv)

        def posterior(poses):
            return log_lik(poses) - 0.5 * gate(poses)

        def inside(poses):
            return (gate(poses) <= self.GATE_CHI2) & self.standable(poses)

        (best,), (best_post,) = self._search(posterior, mean, prior, inside, best=mean)
        best[2] = wrap(best[2])
        if not inside(best[None, :])[0]:  # the search found nowhere to stand inside the gate
            return ScanFit(mean, np.asarray(cov3, dtype=float), np.zeros((3, 3)), in_range,
                           standable=False)
        laplace = np.linalg.inv(prior_inv + self.information(log_lik, best, reach))
        estimate, post = self._posterior(posterior, best, laplace, inside)
        estimate[2] = wrap(estimate[2])
        # what the scan added to the marker's information (the fusion read backwards)
        w, v = np.linalg.eigh(np.linalg.inv(post) - prior_inv)
        info = (v * np.clip(w, 0.0, None)) @ v.T
        # the published covariance: that information as the beams' own spread has it, not
        # SIGMA_HIT's (beam_spread: under SIGMA_HIT the posterior is 5-7 times as wide as the
        # errors on the world's own map, truth in its 95 % ellipse 99.9 %), along what the
        # scan constrains only (elsewhere the sampling's noise and the gate's cut, which 1/τ
        # would blow up), with the map's error added, which no number of beams shrinks (it
        # turns the heading by about σ over the beams' reach), fused with the marker's
        tau, seen = self.beam_spread(log_lik, estimate, reach)
        w, v = np.linalg.eigh(info + (1 / max(tau, self.TINY) - 1) * seen @ info @ seen)
        info = (v * np.clip(w, 0.0, None)) @ v.T
        scan_cov = information_to_covariance(info, ScanFit.UNCONSTRAINED)
        map_sigma = self._map_sigma_at(estimate, scan, beams)
        map_cov = np.diag([map_sigma, map_sigma, map_sigma / reach]) ** 2
        fused = information_to_covariance(
            prior_inv + information_to_covariance(scan_cov + map_cov, self.TINY), self.TINY)
        cov = fused + np.diag(self.MIN_SIGMA ** 2)
        fit = ScanFit(estimate, cov, info, in_range)

        def alias(found, inside_gate, z=None):
            # the scan's own uncertainty there (boundless along what it does not see)
            scan_cov = ScanFit(found, None, self.information(log_lik, found, reach),
                               in_range).scan_covariance()
            fit.alias = {"x": float(found[0]), "y": float(found[1]), "yaw": float(wrap(found[2])),
                         "inside_gate": inside_gate,
                         "log_likelihood_gain": float(log_lik(found)[0] - log_lik(best)[0]),
                         "mahalanobis2": float(gate(found[None, :])[0]),
                         "mahalanobis2_both": float(mahalanobis2(found - mean,
                                                                 np.linalg.inv(prior + scan_cov))),
                         "told_apart_z": z}
            return fit

        # a rival inside the gate, beyond the estimate's own 3σ and the likelihood field's reach
        # (two widths: nearer is the same fit's slope, and no gross error), about as likely: the
        # scan cannot tell the two apart (the atrium's pillars, seen by a few beams, fit two poses
        # 0.8 m apart), and the covariance around one says nothing of the other. Scored by what
        # the estimate's own Gaussian does not explain (up to two gates' worth), so that the
        # slopes of its peak do not draw the search back; a narrow peak is found by restarts
        own_inv = np.linalg.inv(cov)
        near = 4 * self.SIGMA_HIT * np.array([1.0, 1.0 / max(reach, 0.5)])

        def own(poses):
            return mahalanobis2(poses - estimate, own_inv)

        def apart(poses):
            dev = poses - estimate
            moved = (np.hypot(dev[:, 0], dev[:, 1]) > near[0]) | (np.abs(wrap(dev[:, 2])) > near[1])
            return moved & (own(poses) > self.GATE_CHI2) & inside(poses)

        def gross(poses):
            dev = poses - estimate
            return ((np.hypot(dev[:, 0], dev[:, 1]) > GROSS_ERROR_M)
                    | (np.abs(wrap(dev[:, 2])) > math.radians(GROSS_ERROR_DEG)))

        def rival_among(allowed):
            found = [f for f in self._search(
                lambda q: posterior(q) + 0.5 * np.minimum(own(q), 2 * self.GATE_CHI2),
                np.repeat(mean[None], self.RIVAL_RESTARTS, axis=0), prior, allowed,
                samples=self.samples // self.RIVAL_RESTARTS)[0] if f is not None]
            if not found:
                return None, -np.inf
            post = posterior(np.array(found))
            return found[int(np.argmax(post))], float(post.max())

        rival, rival_post = rival_among(apart)
        if rival_post > best_post - self.ALIAS_MARGIN:
            return alias(rival, True)
        # a rival a wrong answer away, which the estimate beats only on a few beams
        if rival is not None and not gross(rival[None, :])[0]:
            rival, rival_post = rival_among(lambda q: apart(q) & gross(q))
        if rival is not None:
            z = self.told_apart(log_lik, best, rival, best_post - rival_post)
            if z < self.TOLD_APART_Z:
                return alias(rival, True, z)
        # beyond the gate, out to ALIAS_SCALE gates: does the scan fit clearly better there? It
        # cannot when the fit inside is within the margin of a perfect one (every beam on an
        # obstacle), and the search is skipped
        if perfect - log_lik(best)[0] <= self.ALIAS_MARGIN:
            return fit
        wide = self.GATE_CHI2 * self.ALIAS_SCALE ** 2
        (far,), (far_ll,) = self._search(log_lik, mean, prior * self.ALIAS_SCALE ** 2,
                                         lambda q: ((gate(q) > self.GATE_CHI2) & (gate(q) <= wide)
                                                    & self.standable(q)),
                                         samples=self.samples // 2)
        if far is not None and far_ll - log_lik(best)[0] > self.ALIAS_MARGIN:
            return alias(far, False)
        return fit


def position_sigma(pose):
    """The pose estimate's 1-σ position uncertainty along its worst direction (m)."""
    cov = np.asarray(pose.covariance, dtype=float).reshape(6, 6)[:2, :2]
    return float(np.sqrt(max(np.linalg.eigvalsh(cov)[-1], 0.0)))


class Recoverer:
    """One frame (and the scan taken with it) to a checked pose, or the reason there is none."""

    def __init__(self, library, camera, mount, gridmap=None, pose_model="pnp", calibration=None,
                 min_confidence=MIN_CONFIDENCE, min_scan_agreement=0.6, refine=True, recognizer=None,
                 map_sigma=None, scan_matcher=None, **recognizer_args):
        """map_sigma: the map's own error (m), if known (ScanMatcher). scan_matcher: another
        Recoverer's of the same map and map_sigma, to share its tables (ScanMatcher.restarted),
        as recognizer shares the described library."""
        self.library, self.camera, self.mount = library, camera, mount
        self.pose_model, self.calibration = pose_model, calibration
        self.min_scan_agreement = min_scan_agreement
        # with the library's layout, the camera, its mount and the map predict each object's view
        self.recognizer = recognizer or Recognizer(library, min_confidence=min_confidence,
                                                   camera=camera, mount=mount, gridmap=gridmap,
                                                   **recognizer_args)
        self.scan_matcher = (scan_matcher.restarted() if scan_matcher is not None
                             else ScanMatcher(gridmap, map_sigma=map_sigma) if gridmap is not None
                             else None)
        self.gridmap = gridmap
        # a wall is an occupied cell or the floor's edge: a SLAM map's grey walls put unknown
        # cells between the two, a mapping run's dotted walls let the floor leak past its cells
        self.wall_distance = (np.minimum(gridmap.distance_to_obstacle(),
                                         floor_edge_distance(gridmap))
                              if gridmap is not None else None)
        self.refine = refine
        # the thesis's room model takes the room marker from a second frame (§3.4.2)
        self.room_detector = (TriggerDetector([library.room_marker])
                              if pose_model == "thesis" and library.room_marker is not None
                              else None)

    def recover(self, image, scan: Optional[Scan] = None, around=()) -> RecoveryResult:
        """around: (rotation, Scan) pairs, the scans of a turn in place from here (rotation by
        odometry, rad, CCW > 0): the tests of whether the scan fits a pose elsewhere as well as
        the place's read them with `scan` (panorama), the pose itself is `scan`'s."""
        t0 = time.perf_counter()
        rec = self.recognizer.recognize(image, scan)
        timings = {f"recognition_{k}": v for k, v in rec.timings.items()}
        if rec.trigger is None:
            return self._done(NO_TRIGGER, "no trigger marker in sight", rec, None, None, timings,
                              t0)
        wide = (panorama(scan, around, ScanMatcher.MAX_RANGE_TOLERANCE)
                if around and scan is not None else scan)
        if rec.place is None:
            vote = rec.vote
            # refuted: by another copy of the trigger in view, or standing the robot off the floor
            why = ("every place of the trigger ruled out (%s: %s)" % next(iter(rec.refuted.items()))
                   if vote is None and rec.refuted else
                   "no place leads the vote" if vote is None or vote.winner is None else
                   f"place {vote.winner} not confirmed (confidence {vote.confidence:.2f})")
            tiebreak, checked = self._scan_tiebreak(rec, scan, timings, wide)
            # the result carries it, not the tie's record as well
            alike = tiebreak.pop("stray_alike", None) if tiebreak is not None else None
            if checked is not None:
                place = self.library.places[tiebreak["place"]]
                pose, agreement, fit = checked
                others = ", ".join(p for p in tiebreak["candidates"] if p != place.id)
                told = (f"told apart by the scan from {others}" if others else
                        "told by the scan from a stray trigger with its object")
                return replace(self._published(f"place {place.id}: {told}",
                                               replace(rec, place=place),
                                               None, pose, agreement, timings, t0, fit),
                               tiebreak=tiebreak)
            if tiebreak is not None:
                why += f"; {tiebreak['why']}"
            return replace(self._done(NOT_RECOGNISED, why, rec, None, None, timings, t0),
                           tiebreak=tiebreak, stray_alike=alike)
        if self.room_detector is not None and rec.place.kind == "room":
            try:
                turn = room_turn(rec.place, rec.trigger, self.library.triggers[rec.trigger.id],
                                 self.camera, self.mount, self.calibration)
            except PoseError as e:
                return self._done(NO_POSE, f"place {rec.place.id}: {e}", rec, None, None,
                                  timings, t0)
            return replace(self._done(NEEDS_SECOND, f"place {rec.place.id} is a room: its "
                                      f"second marker is needed (turn {math.degrees(turn):.0f}°)",
                                      rec, None, None, timings, t0), turn=turn)
        return self._posed(rec, None, scan, timings, t0, wide)

    def recover_second(self, first: RecoveryResult, image, rotation,
                       scan: Optional[Scan] = None) -> RecoveryResult:
        """The thesis's room model (§3.4.2): `first` is recover()'s NEEDS_SECOND result, `image`
        a frame taken after the robot turned in place by `rotation` (rad, CCW > 0, odometry),
        `scan` one taken with it. NEEDS_SECOND again (without a turn) if the room marker is not
        in this frame either."""
        t0 = time.perf_counter()
        rec = first.recognition
        found = self.room_detector.detect(to_gray(image))
        timings = {"room_marker": time.perf_counter() - t0}
        if not found:
            return self._done(NEEDS_SECOND, f"place {rec.place.id}: the room marker is not in "
                              "sight", rec, None, None, timings, t0)
        second = SecondSighting(found[0], self.library.room_marker, rotation)
        return self._posed(rec, second, scan, timings, t0)

    def _posed(self, rec, second, scan, timings, t0, wide=None):
        """The recognised place's pose from its marker (and the room's second sighting), refined
        with the scan and checked against it; `wide`: the scan with a turn's (recover)."""
        t1 = time.perf_counter()
        pattern = self.library.triggers[rec.trigger.id]
        try:
            pose = estimate_pose(rec.place, rec.trigger, pattern, self.camera, self.mount,
                                 model=self.pose_model, calibration=self.calibration,
                                 second=second)
        except PoseError as e:
            timings["pose"] = time.perf_counter() - t1
            return self._done(NO_POSE, f"place {rec.place.id}: {e}", rec, None, None, timings, t0)
        t2 = time.perf_counter()
        timings["pose"] = t2 - t1
        agreement, fit, rejected = None, None, None
        if self.scan_matcher is not None and scan is not None:
            marker_pose = pose
            pose, agreement, fit, rejected = self.scan_check(rec.place, pose, scan)
            stray = None
            if not rejected and (len(rec.place.objects) == 1
                                 or rec.pictures_found(rec.place) == 1):
                rejected = stray = self._a_stray_fits_better(rec.place, marker_pose, pose, scan,
                                                             wide)
            timings["scan"] = time.perf_counter() - t2
        if rejected:
            return replace(self._refuted(SCAN_REJECTED, rejected, rec, pose, agreement, timings,
                                         t0, fit),
                           stray_alike=({"place": rec.place.id, "pictures_found":
                                         rec.pictures_found(rec.place)} if stray else None))
        return self._published(f"place {rec.place.id}", rec, second, pose, agreement, timings,
                               t0, fit)

    # _a_stray_fits_better's test: the best of fit_elsewhere's STRAY_TRIES refined poses
    # must beat the place's at the alias test's level (TOLD_APART_Z: one-sided 95 %) shared
    # among them (Bonferroni): the best of several fits the scan better than the truth by
    # chance more often than one does (2.58 for ten). Its z at the right places it refused in
    # Willow Garage at TOLD_APART_Z: 1.9 and 2.2; at stray triggers in AWS RoboMaker's house:
    # 3.2-3.9.
    STRAY_Z = NormalDist().inv_cdf(1 - (1 - NormalDist().cdf(ScanMatcher.TOLD_APART_Z))
                                   / ScanMatcher.STRAY_TRIES)

    def _a_stray_fits_better(self, place, marker_pose, pose, scan, wide=None):
        """Why a place named on one picture found (Recognition.pictures_found: a place of one
        picture, or one whose others were not seen or not matched) is not named, or None: to the
        camera a trigger on any wall with a copy of that picture beside it is the place, so the
        scan must not fit a pose in
        front of a wall with no marker (seen as the trigger is) clearly better than the place's
        `pose`, by the refinement's own tests of an alias and a rival (ScanMatcher.beats).
        Better, not as well: in a house's rooms some bare wall spot fits nearly as well as the
        truth (0.83-1.0 of the beams against 1.0), and refusing on that refused a tenth of the
        right places (commit b624ebe). In AWS RoboMaker's house a stray trigger with P24's only
        picture fitted P24's pose with 0.70-0.83 of the beams and its own wall with all of them
        (5 of 600 adversarial trials published P24 before); given a second picture above its
        trigger, P24 was named on the first alone where the second went untested (2 of 1,000).
        With `wide` (the scan with a turn's, recover), both poses are fitted to it."""
        cov = np.asarray(marker_pose.covariance, dtype=float).reshape(6, 6)
        wide = scan if wide is None else wide
        elsewhere = self.scan_matcher.fit_elsewhere(
            (marker_pose.x, marker_pose.y, marker_pose.yaw), cov[np.ix_([0, 1, 5], [0, 1, 5])],
            (place.marker.x, place.marker.y, place.marker.yaw), wide,
            tries=ScanMatcher.STRAY_TRIES)
        if elsewhere is None:
            return None
        found, fits, _ = elsewhere
        here = (pose.x, pose.y, pose.yaw)
        if wide is not scan:
            here, _ = self.scan_matcher.refit(here, wide)
        z = self.scan_matcher.beats(found, here, wide, self.STRAY_Z)
        if z is None:
            return None
        return (f"its one picture, which a stray trigger beside a copy of it shows alike, and "
                f"the scan fits a pose at ({found[0]:.1f}, {found[1]:.1f}) in front of a wall "
                f"with no marker far better ({100 * fits:.0f} % of beams on the map, z {z:.1f})")

    def _published(self, reason, rec, second, pose, agreement, timings, t0, fit):
        """The one way to a RECOVERED result, whichever way the place was named (recognised, or
        told apart by the scan): the final check every published pose passes, the winner's
        pictures placed by it hanging on the map's walls (pictures_off_the_walls), else NO_POSE."""
        # the thesis's room pose is the second sighting's; the pictures were seen from the first
        off_wall = self.pictures_off_the_walls(rec, pose) if second is None else None
        if off_wall:
            return self._refuted(NO_POSE, off_wall, rec, None, None, timings, t0)
        return self._done(RECOVERED, reason, rec, pose, agreement, timings, t0, fit)

    def _refuted(self, status, why, rec, pose, agreement, timings, t0, fit=None):
        """A place the map refutes is not named: the scan check rejected the pose its marker
        gives, or its pictures would hang off the walls. As another copy of the trigger in view
        or a pose off the floor rule a place out before the vote (Recognition.refuted), the
        map's verdict rules the winner out after it: the recognition names no place, lists it
        among the refuted with why, and keeps it as the vote's candidate. A stray trigger with
        a place's object beside it (marked Broun Hall's bench) was otherwise named that place,
        the scan refusing only its pose."""
        pid = rec.place.id
        rec = replace(rec, place=None, refuted={**rec.refuted, pid: why})
        return self._done(status, f"place {pid}: {why}", rec, pose, agreement, timings, t0, fit)

    def _scan_tiebreak(self, rec, scan, timings, wide=None):
        """What the scan says of the places the camera could not tell apart
        (Recognizer.tied_places; not in the thesis, docs/thesis_deviations.md), or None when
        there are none or no scan: (a dict with the candidates, each one's check, the place told
        apart (or None) and why not; that place's (pose, agreement, ScanFit) or None). Each
        tied place's pose comes from the trigger with its own marker and is refined and checked
        as a recognised place's is (scan_check). A place is named only when its check passes,
        every other tied place's is rejected with TIEBREAK_MARGIN fewer beams on the map, and
        nowhere else a marker could hang (the library's other markers of this trigger, the map's
        other wall spots, seen as the trigger is) fits as well either: a stray trigger on a twin
        of the place's wall, where the laser sees what it sees at the place, must not be named.
        With `wide` (the scan with a turn's, recover), that last test fits both poses to it."""
        if self.scan_matcher is None or scan is None or self.room_detector is not None:
            return None, None
        tied = self.recognizer.tied_places(rec)
        if not tied:
            return None, None
        t0 = time.perf_counter()
        pattern = self.library.triggers[rec.trigger.id]
        checks, checked = {}, {}
        out = {"candidates": tied, "checks": checks, "place": None}
        passed = []
        for pid in tied:
            place = self.library.places[pid]
            try:
                pose = estimate_pose(place, rec.trigger, pattern, self.camera, self.mount,
                                     model=self.pose_model, calibration=self.calibration)
            except PoseError as e:  # unchecked, so not ruled out
                checks[pid] = {"rejected": str(e), "agreement": None}
                out["why"] = f"{pid} has no pose from the trigger to check ({e})"
                timings["scan_tiebreak"] = time.perf_counter() - t0
                return out, None
            marker_pose = pose
            pose, agreement, fit, rejected = self.scan_check(place, pose, scan)
            if agreement is None:  # rejected before it was scored
                agreement = self.scan_matcher.agreement((pose.x, pose.y, pose.yaw), scan)
            # a passed place's pose is its best fit; only a rejected one is looked at again
            checks[pid] = {"rejected": rejected, "agreement": agreement,
                           "best_agreement": (agreement if rejected is None else
                                              self._best_agreement(agreement, fit, scan))}
            checked[pid] = (pose, agreement, fit, marker_pose)
            if rejected is None:
                passed.append(pid)
            if len(passed) > 1:  # the rest cannot change the answer
                break
        timings["scan_tiebreak"] = time.perf_counter() - t0
        if len(passed) != 1:
            out["why"] = (f"the scan fits {', '.join(passed)} alike" if passed else
                          f"the scan fits none of {', '.join(tied)}")
            return out, None
        (winner,) = passed
        pose, agreement, fit, marker_pose = checked[winner]
        close = [pid for pid in tied if pid != winner
                 and checks[pid]["best_agreement"] > agreement - TIEBREAK_MARGIN]
        if close:
            out["why"] = (f"the scan fits {winner}, and {', '.join(close)} nearly as well")
            return out, None
        marker = self.library.places[winner].marker
        cov = np.asarray(marker_pose.covariance, dtype=float).reshape(6, 6)
        wide = scan if wide is None else wide
        here = (agreement if wide is scan else  # the place refitted as the wall spots are
                self.scan_matcher.refit((pose.x, pose.y, pose.yaw), wide)[1])
        same_trigger = [(pid, p.marker) for pid, p in self.library.places.items()
                        if pid != winner and p.trigger == rec.trigger.id]
        elsewhere = self.scan_matcher.fit_elsewhere(
            (marker_pose.x, marker_pose.y, marker_pose.yaw), cov[np.ix_([0, 1, 5], [0, 1, 5])],
            (marker.x, marker.y, marker.yaw), wide,
            known=[(m.x, m.y, m.yaw) for _, m in same_trigger],
            tries=(ScanMatcher.STRAY_TRIES
                   if rec.pictures_found(self.library.places[winner]) <= 1
                   else ScanMatcher.ELSEWHERE_TRIES))
        timings["scan_tiebreak"] = time.perf_counter() - t0
        if elsewhere is not None:
            (x, y, yaw), fits, spot = elsewhere
            out["elsewhere"] = {"x": float(x), "y": float(y), "yaw": float(yaw),
                                "agreement": fits,
                                "place": None if spot is None else same_trigger[spot][0]}
            if fits > here - TIEBREAK_MARGIN:
                there = ("a wall with no marker (a trigger there would look the same)"
                         if spot is None else f"{same_trigger[spot][0]}'s marker")
                scans = "the scan fits" if wide is scan else "a full turn's scans fit"
                out["why"] = (f"{scans} {winner}, and as well a pose at ({x:.1f}, {y:.1f}) "
                              f"in front of {there}")
                out["stray_alike"] = {"place": winner, "pictures_found": rec.pictures_found(
                    self.library.places[winner])}
                return out, None
        out.update(place=winner, why=None)
        return out, (pose, agreement, fit)

    def _best_agreement(self, agreement, fit, scan):
        """The most beams on the map a tied place's check saw: at the pose it kept, at its
        refined estimate and at its alias. A place the scan could not decide (a rival, an
        alias) keeps its marker's pose, which at 9-10 m leaves nearly every beam off the map, and
        is not ruled out by it: the truth's, so rejected, lost to its half-turn twin at 0.0
        against 0.71 (Atrium Hall, realistic profile, seed 1 trial 197 after f9f55c8)."""
        poses = []
        if fit is not None:
            poses.append(fit.pose)
            if fit.alias is not None:
                poses.append([fit.alias["x"], fit.alias["y"], fit.alias["yaw"]])
        return max([agreement or 0.0] + [self.scan_matcher.agreement(p, scan) or 0.0
                                         for p in poses])

    def pictures_off_the_walls(self, rec, pose):
        """Why the winner's matched pictures, placed in the map from `pose`, do not hang on
        the map's walls (the first that is in the open beyond 3 σ of where the pose's
        covariance and its range error put it, and WALL_SLACK_M), or None. Without a map there
        is nothing to check; a picture matched with fewer than MIN_PLACED_INLIERS is not
        placed."""
        if self.wall_distance is None:
            return None
        cov = np.asarray(pose.covariance, dtype=float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        for report in list(rec.vote.reports) + list(rec.confirmations):
            corners = report.details.get("corners")
            if (not report.matched or corners is None or report.object not in rec.place.objects
                    or report.details.get("n_inliers", MIN_PLACED_INLIERS) < MIN_PLACED_INLIERS
                    or (report.counts_for is not None and rec.place.id not in report.counts_for)
                    or not self._in_frame(corners)):
                continue
            o = self.library.objects[report.object]
            found = picture_in_map(corners, (o.width, o.height), (pose.x, pose.y, pose.yaw),
                                   self.camera, self.mount)
            if found is None:
                continue
            x, y, rng = found
            row, col = (int(v) for v in self.gridmap.world_to_cell(x, y))
            if not self.gridmap.inside(row, col):
                continue  # off the map: its walls are not drawn there
            # the picture moves with the robot and turns about it; its range errs along the ray
            dx, dy = x - pose.x, y - pose.y
            jac = np.array([[1.0, 0.0, -dy], [0.0, 1.0, dx]])
            ray = np.array([dx, dy]) / max(math.hypot(dx, dy), 1e-9)
            spread = jac @ cov @ jac.T + (PICTURE_RANGE_SIGMA * rng) ** 2 * np.outer(ray, ray)
            tolerance = max(WALL_SLACK_M, 3 * math.sqrt(max(np.linalg.eigvalsh(spread)[-1], 0)))
            off = float(self.wall_distance[row, col])
            if off > tolerance:
                return (f"the pose puts its {report.object} {off:.2f} m from any wall "
                        f"(seen {rng:.1f} m away; tolerance {tolerance:.2f} m): the trigger "
                        "seen is not this place's")
        return None

    def _in_frame(self, corners):
        """Whether a picture's outline lies wholly in the frame: a picture cut by the frame's
        edge has its outline extrapolated from the part in view, and its own PnP misplaced it
        by 0.6 m from a right pose (a whiteboard 2 m away, half out of the frame)."""
        c = np.asarray(corners, float).reshape(-1, 2)
        return bool(np.all((c >= 0) & (c <= [self.camera.width - 1, self.camera.height - 1])))

    def scan_check(self, place, pose, scan):
        """(pose, agreement, ScanFit, why the scan rejects it or None): the marker's estimate
        refined with the scan and checked against it. Rejected: a scan that fits a pose outside
        the marker's gate far better, beyond the marker's and the scan's uncertainties together
        (one of the two is wrong, and nothing tells which), or one that contradicts the pose."""
        fit = None
        if self.refine:
            # a marker estimate vaguer than the laser reaches (a trigger 13 m away: σ 12 m)
            # leaves the scan to choose among stretches it cannot tell apart
            spread = position_sigma(pose)
            if spread > scan.range_max:
                return pose, None, None, (f"the marker places the robot only within "
                                          f"{spread:.1f} m (1 σ), farther than the laser "
                                          f"reaches ({scan.range_max:g} m)")
            measured = marker_sighting((pose.x, pose.y, pose.yaw), place.marker, self.mount)[0]
            pose, fit = self._refined(place, pose, scan)
            if not fit.standable:
                return pose, None, fit, ("nowhere within the marker's uncertainty can the robot "
                                         "stand on the map")
            refined = marker_sighting((pose.x, pose.y, pose.yaw), place.marker, self.mount)[0]
            if abs(refined - measured) > MAX_DISTANCE_CHANGE * measured:
                return pose, None, fit, (f"the scan fits best {refined:.1f} m from the "
                                         f"marker, which measured {measured:.1f} m")
        agreement = self.scan_matcher.agreement((pose.x, pose.y, pose.yaw), scan)
        alias = fit.alias if fit is not None else None
        if alias is not None:
            away = math.hypot(alias["x"] - pose.x, alias["y"] - pose.y)
            if alias["told_apart_z"] is not None:
                return pose, agreement, fit, (
                    f"the scan prefers the pose to one {away:.2f} m away on a few beams only "
                    f"(z {alias['told_apart_z']:.1f}), inside the marker's uncertainty")
            if alias["inside_gate"]:
                return pose, agreement, fit, (f"the scan fits a pose {away:.2f} m away about as "
                                              "well, inside the marker's uncertainty")
            if alias["mahalanobis2_both"] > self.scan_matcher.GATE_CHI2:
                return pose, agreement, fit, (f"the scan fits a pose {away:.2f} m away far "
                                              "better, beyond both the marker's and the scan's "
                                              "uncertainty")
        if agreement is not None and agreement < self.min_scan_agreement:
            return pose, agreement, fit, (f"the scan contradicts the pose ({100 * agreement:.0f} "
                                          "% of beams on the map)")
        return pose, agreement, fit, None

    def _refined(self, place, pose, scan):
        """(pose, ScanFit): the pose refined with the scan, or the marker's own when the scan
        has too little to say or fits better outside the marker's gate (an alias: never taken).
        A refined pose's distance and bearing are those of its marker seen from it."""
        cov = np.asarray(pose.covariance, dtype=float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        fit = self.scan_matcher.refine((pose.x, pose.y, pose.yaw), cov, scan)
        if fit.alias is not None or not fit.information.any():
            return pose, fit
        x, y, yaw = (float(v) for v in fit.pose)
        distance, bearing = marker_sighting((x, y, yaw), place.marker, self.mount)
        details = dict(pose.details, marker_pose={"x": pose.x, "y": pose.y, "yaw": pose.yaw,
                                                  "distance": pose.distance,
                                                  "bearing": pose.bearing,
                                                  "covariance": list(pose.covariance)})
        return replace(pose, x=x, y=y, yaw=yaw, covariance=covariance_6x6(fit.covariance),
                       distance=distance, bearing=bearing, model=pose.model + "+scan",
                       details=details), fit

    @staticmethod
    def _done(status, reason, rec, pose, agreement, timings, t0, fit=None):
        timings["total"] = time.perf_counter() - t0
        return RecoveryResult(status, reason, rec, pose, agreement, timings, scan=fit)
