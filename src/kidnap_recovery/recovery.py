"""The recovery pipeline on one frame: recognise the place, estimate the pose, check it.

    image ─► Recognizer (trigger ORB → SIFT on its region → match-then-vote → confirmation)
          ─► pose from the trigger marker (PnP by default, or the thesis's model)
          ─► refined with the scan around that estimate (ScanMatcher.refine), then checked:
             the scan taken at the pose must agree with the map
          ─► RecoveryResult (status "recovered" with a pose and covariance, or why not)

The thesis publishes the pose and lets amcl filter it; we check first, so that a wrong pose is
never published: a place confidence under `min_confidence` or a scan that contradicts the map is
a failure the caller can retry (turn, take another frame), not a pose.
"""
import math
import time
from dataclasses import dataclass, field, replace
from typing import Optional

import numpy as np

from .geometry import (PoseError, PoseEstimate, SecondSighting, covariance_6x6, estimate_pose,
                       room_turn)
from .localizer import LikelihoodField, beam_endpoints, select_beams
from .matching import TriggerDetector, to_gray
from .pose2d import wrap
from .recognition import Recognition, Recognizer

# Statuses of a RecoveryResult; only RECOVERED carries a pose to publish.
RECOVERED = "recovered"
NO_TRIGGER = "no_trigger"
NOT_RECOGNISED = "not_recognised"
NO_POSE = "no_pose"
SCAN_REJECTED = "scan_rejected"
# the thesis's room model (§3.4.2): turn by `turn` and call recover_second with a new frame
NEEDS_SECOND = "needs_second_marker"
# Farthest (in σ of the marker's own estimate) the scan may move the pose: beyond, the scan fits
# a look-alike stretch better than what the marker measured (the symmetric hallways), and
# neither is to be trusted. 4 σ: chi-square, 3 degrees of freedom, 99.9 %.
MAX_REFINE_MAHALANOBIS = 4.0
MAX_DISTANCE_CHANGE = 0.1  # of the marker's distance: PnP's own error is 1-5 % (evaluate)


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
class RecoveryResult:
    status: str
    reason: str
    recognition: Optional[Recognition] = None
    pose: Optional[PoseEstimate] = None  # also kept when rejected, for the log; publish if ok
    scan_agreement: Optional[float] = None  # fraction of beams ending on a mapped obstacle
    timings: dict = field(default_factory=dict)
    turn: Optional[float] = None  # NEEDS_SECOND: the turn toward the second marker (rad, CCW)

    @property
    def ok(self):
        return self.status == RECOVERED

    @property
    def place(self):
        rec = self.recognition
        if rec is None:
            return None
        return rec.place.id if rec.place is not None else (rec.vote.winner if rec.vote else None)

    def to_dict(self):
        """The ~result message's JSON (also the CLI's and the evaluation's record)."""
        rec = self.recognition
        vote = rec.vote if rec is not None else None
        reports = []
        if vote is not None:
            for r in list(vote.reports) + list(rec.confirmations):
                reports.append({"object": r.object, "matched": r.matched,
                                "confidence": round(r.confidence, 4),
                                "good_matches": r.details.get("n_good"),
                                "inliers": r.details.get("n_inliers")})
        out = {"status": self.status, "reason": self.reason, "place": self.place,
               "trigger": rec.trigger.id if rec is not None and rec.trigger is not None else None,
               "weight": round(vote.weight, 4) if vote else None,
               "confidence": round(vote.confidence, 4) if vote else None,
               "objects_tested": vote.tested if vote else 0, "reports": reports,
               "scan_agreement": (round(self.scan_agreement, 3)
                                  if self.scan_agreement is not None else None),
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
    covariance) and the scan (a likelihood field), by a few rounds of sampling around the
    estimate (cross-entropy). The marker pins the distance; the scan pins what the marker
    measures poorly far away (the side-to-side position on its arc, the heading), and the
    prior keeps it from sliding to a look-alike stretch of hallway.
    """

    SIGMA_HIT = 0.08  # m: the likelihood field's width (the URG-04LX's ±30 mm and map cells)
    MIN_SIGMA = np.array([0.02, 0.02, np.radians(0.5)])  # floor of the prior, and of the result

    def __init__(self, gridmap, hit_distance=0.15, max_beams=90, samples=300, rounds=4, seed=0):
        self.field = LikelihoodField(gridmap, max_dist=1.0, sigma_hit=self.SIGMA_HIT, z_hit=0.9,
                                     z_rand=0.1)
        self.hit_distance, self.max_beams = hit_distance, max_beams
        self.samples, self.rounds = samples, rounds
        self.rng = np.random.default_rng(seed)

    # float32 ranges at range_max read a hair under a float64 range_max: no-returns all the same
    MAX_RANGE_TOLERANCE = 1e-4  # m

    def _beams(self, scan):
        if not np.isfinite(np.asarray(scan.mount, dtype=float)).all():
            return np.zeros(0), np.zeros(0)  # no laser pose (bad TF): nothing measured
        return select_beams(np.asarray(scan.ranges, dtype=float),
                            np.asarray(scan.angles, dtype=float), scan.range_min,
                            scan.range_max - self.MAX_RANGE_TOLERANCE, self.max_beams)

    def _distances(self, poses, scan, beams):
        ranges, angles = beams
        hx, hy = beam_endpoints(poses, ranges, angles, scan.mount)
        return self.field.distances(hx, hy)

    def agreement(self, pose, scan: Scan):
        beams = self._beams(scan)
        if len(beams[0]) == 0:
            return None  # nothing measured: the scan cannot confirm or contradict
        d = self._distances(np.array([pose], dtype=float), scan, beams)
        return float(np.mean(d <= self.hit_distance))

    def refine(self, pose, cov3, scan: Scan):
        """(x, y, yaw) and a 3×3 covariance; the input back unchanged when the scan is empty."""
        beams = self._beams(scan)
        mean = np.asarray(pose, dtype=float)
        if len(beams[0]) < 10:
            return mean, cov3
        prior = np.asarray(cov3, dtype=float) + np.diag(self.MIN_SIGMA ** 2)
        prior_inv = np.linalg.inv(prior)
        # z_rand's density over the laser's range; a scan without a finite one: as the localizer
        norm = scan.range_max if np.isfinite(scan.range_max) else max(float(beams[0].max()), 1.0)
        log_floor = np.log(self.field.z_rand / norm)

        def score(poses):
            d = self._distances(poses, scan, beams)
            pz = self.field.z_hit * np.exp(-d * d / (2 * self.SIGMA_HIT ** 2))
            log_lik = np.logaddexp(np.log(pz + 1e-300), log_floor).sum(axis=1)
            dev = poses - pose
            dev[:, 2] = wrap(dev[:, 2])
            return log_lik - 0.5 * np.einsum("ni,ij,nj->n", dev, prior_inv, dev)

        spread = prior * 2.0  # look a little wider than the marker's own estimate
        best, best_score = mean, score(mean[None, :])[0]
        for _ in range(self.rounds):
            poses = self.rng.multivariate_normal(mean, spread, size=self.samples)
            poses = np.vstack([poses, best])
            scores = score(poses)
            elite = poses[np.argsort(scores)[-max(10, self.samples // 10):]]
            i = int(np.argmax(scores))
            if scores[i] > best_score:
                best, best_score = poses[i], scores[i]
            mean = best
            spread = np.cov(elite.T) + np.diag(self.MIN_SIGMA ** 2)
        best = best.copy()
        best[2] = wrap(best[2])
        return best, spread


def position_sigma(pose):
    """The marker estimate's 1-σ position uncertainty along its worst direction (m)."""
    cov = np.asarray(pose.covariance, dtype=float).reshape(6, 6)[:2, :2]
    return float(np.sqrt(max(np.linalg.eigvalsh(cov)[-1], 0.0)))


class Recoverer:
    """One frame (and the scan taken with it) to a checked pose, or the reason there is none."""

    def __init__(self, library, camera, mount, gridmap=None, pose_model="pnp", calibration=None,
                 min_confidence=0.9, min_scan_agreement=0.6, refine=True, recognizer=None,
                 **recognizer_args):
        self.library, self.camera, self.mount = library, camera, mount
        self.pose_model, self.calibration = pose_model, calibration
        self.min_scan_agreement = min_scan_agreement
        self.recognizer = recognizer or Recognizer(library, min_confidence=min_confidence,
                                                   **recognizer_args)
        self.scan_matcher = ScanMatcher(gridmap) if gridmap is not None else None
        self.refine = refine
        # the thesis's room model takes the room marker from a second frame (§3.4.2)
        self.room_detector = (TriggerDetector([library.room_marker])
                              if pose_model == "thesis" and library.room_marker is not None
                              else None)

    def recover(self, image, scan: Optional[Scan] = None) -> RecoveryResult:
        t0 = time.perf_counter()
        rec = self.recognizer.recognize(image)
        timings = {f"recognition_{k}": v for k, v in rec.timings.items()}
        if rec.trigger is None:
            return self._done(NO_TRIGGER, "no trigger marker in sight", rec, None, None, timings,
                              t0)
        if rec.place is None:
            vote = rec.vote
            why = ("no place leads the vote" if vote is None or vote.winner is None else
                   f"place {vote.winner} not confirmed (confidence {vote.confidence:.2f})")
            return self._done(NOT_RECOGNISED, why, rec, None, None, timings, t0)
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
        return self._posed(rec, None, scan, timings, t0)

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

    def _posed(self, rec, second, scan, timings, t0):
        """The recognised place's pose from its marker (and the room's second sighting), refined
        with the scan and checked against it."""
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
        status, reason, pose, agreement = self._checked(rec.place, pose, scan)
        if scan is not None and self.scan_matcher is not None:
            timings["scan"] = time.perf_counter() - t2
        return self._done(status, reason, rec, pose, agreement, timings, t0)

    def _checked(self, place, pose, scan):
        """The marker's pose refined with the scan and checked against it: (status, reason,
        pose, scan agreement)."""
        if self.scan_matcher is None or scan is None:
            return RECOVERED, f"place {place.id}", pose, None
        if self.refine:
            # a marker estimate vaguer than the laser reaches (a trigger 13 m away: σ 12 m)
            # leaves the scan to choose among stretches it cannot tell apart
            spread = position_sigma(pose)
            if spread > scan.range_max:
                return (SCAN_REJECTED, f"place {place.id}: the marker places the robot only "
                        f"within {spread:.1f} m (1 σ), farther than the laser reaches "
                        f"({scan.range_max:g} m)", pose, None)
            measured = pose.distance
            pose, moved = self._refined(pose, scan)
            if moved > MAX_REFINE_MAHALANOBIS:
                return (SCAN_REJECTED, f"place {place.id}: the scan fits best {moved:.1f} σ from "
                        "the marker's pose (marker and scan disagree)", pose, None)
            # the marker pins its distance (a vague estimate is vague along its arc): a scan
            # fit at another distance slid along a look-alike hallway (doors every 4 m)
            refined = self._camera_distance(pose, place.marker)
            if abs(refined - measured) > MAX_DISTANCE_CHANGE * measured:
                return (SCAN_REJECTED, f"place {place.id}: the scan fits best {refined:.1f} m from "
                        f"the marker, which measured {measured:.1f} m", pose, None)
        agreement = self.scan_matcher.agreement((pose.x, pose.y, pose.yaw), scan)
        if agreement is not None and agreement < self.min_scan_agreement:
            return (SCAN_REJECTED, f"place {place.id}: the scan contradicts the pose "
                    f"({100 * agreement:.0f} % of beams on the map)", pose, agreement)
        return RECOVERED, f"place {place.id}", pose, agreement

    def _camera_distance(self, pose, marker):
        """Horizontal distance from the camera, the robot at `pose`, to the marker (m)."""
        mx, my = np.asarray(self.mount.translation, dtype=float)[:2]
        cx = pose.x + mx * math.cos(pose.yaw) - my * math.sin(pose.yaw)
        cy = pose.y + mx * math.sin(pose.yaw) + my * math.cos(pose.yaw)
        return math.hypot(marker.x - cx, marker.y - cy)

    def _refined(self, pose, scan):
        """(the refined pose, its Mahalanobis distance from the marker's pose under the marker's
        covariance)."""
        cov = np.asarray(pose.covariance, dtype=float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        (x, y, yaw), cov3 = self.scan_matcher.refine((pose.x, pose.y, pose.yaw), cov, scan)
        dev = np.array([x - pose.x, y - pose.y, wrap(yaw - pose.yaw)])
        prior = cov + np.diag(ScanMatcher.MIN_SIGMA ** 2)
        moved = float(np.sqrt(dev @ np.linalg.solve(prior, dev)))
        details = dict(pose.details, marker_pose={"x": pose.x, "y": pose.y, "yaw": pose.yaw})
        return replace(pose, x=float(x), y=float(y), yaw=float(yaw),
                       covariance=covariance_6x6(cov3), model=pose.model + "+scan",
                       details=details), moved

    @staticmethod
    def _done(status, reason, rec, pose, agreement, timings, t0):
        timings["total"] = time.perf_counter() - t0
        return RecoveryResult(status, reason, rec, pose, agreement, timings)
