"""Place recognition on one camera frame (thesis §3.2): trigger → scene features → vote.

    trigger scan (ORB, whole frame)  ─ none: no recognition
    SIFT on the region around the trigger, once, with its FLANN index
    match-then-vote over the trigger's branch in voting order, one object at a time, early stop
    winner below min_confidence: no recognition (better unsure than confidently wrong)
    confirmation: the vote goes on over the winner's objects the early stop left untested;
        the winner must still lead alone, and hold more of the objects found than any other
        place, else no recognition

Why the confirmation (not in the thesis): the vote stops as soon as one place leads alone, so a
single missed object can crown a wrong place at full confidence. With Table 10, a frame of A
whose small fire alarm is not found gives "fiducial matched, fire alarm failed" and C leads
alone with weight 1 without its door ever being tested. Voting on the winner's untested objects
costs only a FLANN query each (the frame is already described): C's absent door takes its vote
back to zero and the frame is a failure. It is the same fuzzy vote, so a winner with one object
hidden among several found (F's turtlebot out of view, B's door covered, §4.3.2) still stands.
The reported weight and confidence stay the early-stopped vote's (the thesis's figures).
"""
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import cv2
import numpy as np

from .matching import ObjectMatcher, SceneFeatures, TriggerDetection, TriggerDetector, \
    roi_around, to_gray
from .voting import Report, VoteResult, match_then_vote, sole_leader, update

# The place confidence a winner needs (Recognizer, Recoverer, the CLI and the node's default).
MIN_CONFIDENCE = 0.9


@dataclass
class Recognition:
    trigger: Optional[TriggerDetection]
    vote: Optional[VoteResult]
    place: Optional[object]  # library.Place, or None when not recognised
    timings: Dict[str, float] = field(default_factory=dict)  # stage -> seconds
    roi: Optional[tuple] = None  # (x0, y0, x1, y1) described by SIFT
    confirmations: List[Report] = field(default_factory=list)  # winner's objects voted after

    @property
    def recognised(self):
        return self.place is not None


class Recognizer:
    """Recognises the library place a frame shows. Library pictures are described once, here.

    roi_half_size_m: (across, up and down) half sizes in metres of the region around the
    trigger where its place's objects stand, converted to pixels with the trigger's apparent
    size. The defaults cover a wall from the floor to a door's top for a trigger at 1.2 m
    (§3.1: objects are chosen near their marker) and 2.5 m to either side.
    threshold: the vote's optional weight threshold for stopping (§3.2).
    min_confidence: a winner whose place confidence min(1, V_P/V_binary) is below this is
    reported as no recognition.
    confirm: vote on the winner's objects the early stop left untested (module docstring).
    """

    def __init__(self, library, roi_half_size_m=(2.5, 1.5), threshold=None,
                 min_confidence=MIN_CONFIDENCE,
                 confirm=True, max_roi_pixels=300_000, detector=None, matcher=None):
        self.library, self.confirm = library, confirm
        self.roi_half_size_m, self.threshold = roi_half_size_m, threshold
        self.min_confidence, self.max_roi_pixels = min_confidence, max_roi_pixels
        self.detector = detector or TriggerDetector(list(library.triggers.values()))
        self.matcher = matcher or ObjectMatcher(library)
        self._sift = cv2.SIFT_create()

    def recognize(self, image) -> Recognition:
        t0 = time.perf_counter()
        gray = to_gray(image)
        found = self.detector.detect(gray)
        t1 = time.perf_counter()
        timings = {"trigger": t1 - t0}
        if not found:
            timings["total"] = t1 - t0
            return Recognition(None, None, None, timings)
        trig = found[0]
        pattern = self.library.triggers[trig.id]
        x0, y0, x1, y1, ppm = roi_around(trig, (pattern.width, pattern.height), gray.shape,
                                         self.roi_half_size_m)
        scene = SceneFeatures(gray, (x0, y0, x1, y1), ppm, self.max_roi_pixels, self._sift)
        t2 = time.perf_counter()
        places = self.library.branch(trig.id)
        vote = match_then_vote(places, self.library.voting_order(places),
                               lambda oid: self.matcher.match(scene, oid), self.threshold)
        t3 = time.perf_counter()
        place, confirmations = None, []
        if vote.winner is not None and vote.confidence >= self.min_confidence:
            place = self.library.places[vote.winner]
            if self.confirm:
                confirmations = self._confirm(vote, scene)
                if not self.confirmed(places, vote, confirmations):
                    place = None
        t4 = time.perf_counter()
        timings.update(describe=t2 - t1, vote=t3 - t2, confirm=t4 - t3, total=t4 - t0)
        return Recognition(trig, vote, place, timings, (x0, y0, x1, y1), confirmations)

    def _confirm(self, vote, scene):
        tested = {r.object for r in vote.reports}
        winner = self.library.places[vote.winner]
        return [self.matcher.match(scene, oid) for oid in winner.objects if oid not in tested]

    @classmethod
    def confirmed(cls, places, vote, confirmations):
        """Whether the winner survives the confirmation (module docstring): after the reports on
        its untested objects it still leads alone and holds the most of the objects found."""
        return (sole_leader(cls._votes_after(places, vote, confirmations)) == vote.winner
                and cls._best_supported(places, vote, confirmations))

    @staticmethod
    def _best_supported(places, vote, confirmations):
        """The winner must hold more of the objects found than any other place does. The vote
        floors votes at zero (§3.2), so a place whose own object failed early forgets it: with
        E's poster covered, "fiducial 1 failed, fire alarm found" leaves A leading alone, although
        the one object found is A's, B's and E's alike."""
        found = {r.object for r in list(vote.reports) + list(confirmations) if r.matched}
        support = {p.id: len(found.intersection(p.objects)) for p in places}
        best = support[vote.winner]
        return all(n < best for pid, n in support.items() if pid != vote.winner)

    @staticmethod
    def _votes_after(places, vote, reports):
        votes = dict(vote.steps[-1].votes)
        for r in reports:
            update(votes, {p.id for p in places if r.object in p.objects}, r)
        return votes


def annotate(image, rec: Recognition):
    """The debug image (as the thesis's Figure 21): trigger box, described region, each matched
    object's outline and name, and the place with its weight and confidence."""
    out = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR) if image.ndim == 2 else image.copy()
    scale = max(0.4, out.shape[1] / 1600)
    font = cv2.FONT_HERSHEY_SIMPLEX

    def label(s, org, color):
        # kept inside the frame: an object touching the top edge must not lose its name
        (w, h), _ = cv2.getTextSize(s, font, scale, 4)
        org = (int(min(max(org[0], 0), out.shape[1] - w)), int(max(org[1], h + 2)))
        cv2.putText(out, s, org, font, scale, (0, 0, 0), 4, cv2.LINE_AA)
        cv2.putText(out, s, org, font, scale, color, 1, cv2.LINE_AA)

    if rec.roi is not None:
        x0, y0, x1, y1 = rec.roi
        cv2.rectangle(out, (x0, y0), (x1 - 1, y1 - 1), (160, 160, 160), 1)
    if rec.trigger is not None:
        quad = np.int32(np.round(rec.trigger.corners))
        cv2.polylines(out, [quad], True, (0, 255, 255), 2, cv2.LINE_AA)
        label(f"{rec.trigger.id} ({rec.trigger.n_inliers})", quad[0] + [0, -6], (0, 255, 255))
    if rec.vote is not None:
        for r in rec.vote.reports + rec.confirmations:
            if r.matched and r.details.get("corners") is not None:
                quad = np.int32(np.round(r.details["corners"]))
                cv2.polylines(out, [quad], True, (0, 220, 0), 2, cv2.LINE_AA)
                label(f"{r.object} {r.confidence:.0%}", quad[0] + [0, -6], (0, 255, 0))
    if rec.place is not None:
        head = (f"place {rec.place.id}: weight {rec.vote.weight:.4f}, "
                f"confidence {rec.vote.confidence:.2%}")
        color = (0, 255, 0)
    elif rec.trigger is None:
        head, color = "no trigger", (0, 0, 255)
    else:
        best = rec.vote.winner if rec.vote else None
        head = ("not recognised" if best is None else
                f"not recognised (best {best}, confidence {rec.vote.confidence:.2%}, "
                f"{'unconfirmed' if rec.confirmations else 'too unsure'})")
        color = (0, 0, 255)
    label(head, (10, 30 * scale / 0.5), color)
    return out
