"""Place recognition on one camera frame (thesis §3.2): trigger → scene features → vote.

    trigger scan (ORB, whole frame)  ─ none: no recognition
    SIFT on the region around the trigger, once, with its FLANN index
    match-then-vote over the trigger's branch in voting order, one object at a time, early stop
    winner below min_confidence: no recognition (better unsure than confidently wrong)
    confirmation: the vote goes on over the winner's objects the early stop left untested;
        the winner must still lead alone (no other place's vote floored at zero), and hold
        more of the objects found than any other place, else no recognition

Why the confirmation (not in the thesis): the vote stops as soon as one place leads alone, so a
single missed object can crown a wrong place at full confidence. With Table 10, a frame of A
whose small fire alarm is not found gives "fiducial matched, fire alarm failed" and C leads
alone with weight 1 without its door ever being tested. Voting on the winner's untested objects
costs only a FLANN query each (the frame is already described): C's absent door takes its vote
back to zero and the frame is a failure. It is the same fuzzy vote, so a winner with one object
hidden among several found (F's turtlebot out of view, B's door covered, §4.3.2) still stands.
The reported weight and confidence stay the early-stopped vote's (the thesis's figures).
The winner's vote goes on as the thesis's (floored at zero); every other place's is the sum of
all its reports, none floored: the floor lets a place whose own object failed before any was
found forget that failure, while the winner's failures in the confirmation count in full. With
people, lighting and a lens in the way (the realistic profile), one miss of the winner's own
object then handed the lead to a place that had failed earlier and forgotten it: Atrium Hall's
north_wall_east, astronaut and coffee found, its low-texture moon missed, fell to 0.58 against
west_corridor_end's floored 0.70, though west_corridor_end had failed its own chelsea first
(summed: -0.30). The winner keeps the thesis's floor, over its reports with the objects found
first (_finds_first): in the order tested a miss of its own before its first find was forgotten,
and never being confidently wrong depended on the library's order (Broun Hall's objects listed
posters first: a stray trigger at D's twin with a door was D, 27 wrong places in 200 adversarial
trials). Allowing a sum below zero named a stray trigger with E's fire alarm and no poster E
(adversarial campaign, seed 1: 11 wrong places).

With the objects' layout and the camera (not in the thesis; docs/thesis_deviations.md):

    predicted views (prediction.py): each candidate place's objects where they should appear
    an object no holder can show from here (out of view, hidden by the map, too small) is not
        tested: it neither confirms nor refutes (Recognition.untested)
    each other object is matched in each holder's predicted view, rectified (matching.ViewRegion),
        and counts for a holder only if it landed where that holder predicts it (found in any
        holder's view), or where a holder laid out alike predicts it (both predictions within
        both tolerances of each other: where it landed cannot tell them apart); a miss weighs
        by how findable the object was there (detectability.py). Once found in one holder's
        view, it is not searched in the others': where it landed decides (it is one object,
        seen once; a holder predicting it elsewhere takes it as a place without it, as when
        its own view was searched and missed)
    voting order: the frame's, the objects whose testable views look most like their photos
        first (matching.likeness), the library's among equals: the vote cannot stop before an
        object is found, and in the library's order a frame searched the absent objects of
        every other place of the trigger first
    second look: when the winner fails its confirmation, the objects the early stop never
        reached are tested too, and a place that then leads alone and passes the confirmation
        (the others' failures not forgotten, the most of the objects found) is the answer, its
        confidence its share of those votes
Places or objects without a layout are matched in the region around the trigger, as above.

With the camera (layout or not): every copy of the trigger in the frame is found, and a place
that, taking the copy most seen for its own, would have no marker where another copy is seen
is not a candidate (prediction.ViewPredictor.unexplained_copies; Recognition.refuted). Places
sharing a trigger on one wall otherwise lend each other their objects, and the pose of the
copy seen is published at the other place's marker. With a layout and a map, neither is a place
that would stand the robot in a wall (ViewPredictor.off_the_floor). Where the copy most seen
names no place, each other trigger found in the frame is tried in turn.
"""
import functools
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional

import cv2
import numpy as np

from .opencv_check import require_opencv
from .matching import ObjectMatcher, SceneFeatures, TriggerDetection, TriggerDetector, \
    ViewRegion, landing_error, likeness, project, pyramid, roi_around, seen_thumbnail, to_gray
from .detectability import Detectability
from .prediction import Standoff, ViewPredictor
from .voting import Report, VoteResult, match_then_vote, sole_leader, update, v_binary, \
    weights_of

# the rectified region reaches this far beyond the object's edges, besides its tolerance
VIEW_MARGIN_M = 0.05
MAX_VIEW_MARGIN_M = 1.0
# a match with fewer inliers than this share of the object's usual at that size is refused: a
# part of it, such as a look-alike's shared title. With the library's photos taken by a camera
# (Broun Hall, seed 1): of 1,397 matches accepted in the ideal profile, 0.5 % kept under 0.52 of
# the usual, and a look-alike of poster 2 0.21 (7 inliers where it gets 34: 0.2 let it crown a
# stray trigger); of 408 in the realistic one, 1 % under 0.37 and 3 under 0.3 (doors, 0.25-0.3)
MIN_INLIER_SHARE = 0.3

# The place confidence a winner needs (Recognizer, Recoverer, the CLI and the node's default).
MIN_CONFIDENCE = 0.9
# Summed evidence this close to the best tied place's is a tie (Recognizer.tied_places): less
# than one certain report, as one object a person stands in front of, tells the places apart
TIE_MARGIN = 1.0


@dataclass
class Recognition:
    trigger: Optional[TriggerDetection]
    vote: Optional[VoteResult]
    place: Optional[object]  # library.Place, or None when not recognised
    timings: Dict[str, float] = field(default_factory=dict)  # stage -> seconds
    roi: Optional[tuple] = None  # (x0, y0, x1, y1) described by SIFT, if it was
    confirmations: List[Report] = field(default_factory=list)  # objects voted after the vote
    untested: List[Report] = field(default_factory=list)  # predicted not testable from here
    second_look: Optional[dict] = None  # place, weight, confidence when the second look chose
    # places of the trigger's branch that other copies of it in the frame or the map's floor
    # rule out, and why; the recovery adds a winner the map refutes (Recoverer._refuted)
    refuted: Dict[str, str] = field(default_factory=dict)
    # () -> the head-on view of the trigger that shows its candidates' objects
    # (prediction.Standoff): worked out only when asked, as most frames publish without it
    standoff_of: Optional[Callable[[], Optional[Standoff]]] = field(default=None, repr=False)

    @property
    def recognised(self):
        return self.place is not None

    def pictures_found(self, place):
        """How many of library place `place`'s objects the frame matched where they land for it
        (the vote's and the confirmations' reports)."""
        if self.vote is None:
            return 0
        return len({r.object for r in list(self.vote.reports) + list(self.confirmations)
                    if r.matched and r.object in place.objects
                    and (r.counts_for is None or place.id in r.counts_for)})

    @functools.cached_property
    def standoff(self) -> Optional[Standoff]:
        return None if self.standoff_of is None else self.standoff_of()


class Recognizer:
    """Recognises the library place a frame shows. Library pictures are described once, here.

    roi_half_size_m: (across, up and down) half sizes in metres of the region around the
    trigger where its place's objects stand, converted to pixels with the trigger's apparent
    size. The defaults cover a wall from the floor to a door's top for a trigger at 1.2 m
    (§3.1: objects are chosen near their marker) and 2.5 m to either side. Used for objects
    without a layout.
    threshold: the vote's optional weight threshold for stopping (§3.2).
    min_confidence: a winner whose place confidence min(1, V_P/V_binary) is below this is
    reported as no recognition.
    confirm: vote on the winner's objects the early stop left untested (module docstring);
    second_look: then on every other untested object before giving up.
    camera, mount, gridmap: the camera model, its mount and the map; with a library layout they
    turn on predicted views and guided matching. detectability: a detectability.Detectability
    (default: the library's, cached next to it).
    """

    def __init__(self, library, roi_half_size_m=(2.5, 1.5), threshold=None,
                 min_confidence=MIN_CONFIDENCE, confirm=True, max_roi_pixels=300_000, detector=None, matcher=None, camera=None,
                 mount=None, gridmap=None, second_look=True, detectability=None):
        require_opencv()  # before the library's pictures are described: SIFT, USAC
        self.library, self.confirm, self.second_look = library, confirm, second_look
        self.roi_half_size_m, self.threshold = roi_half_size_m, threshold
        self.min_confidence, self.max_roi_pixels = min_confidence, max_roi_pixels
        self.detector = detector or TriggerDetector(list(library.triggers.values()))
        self.matcher = matcher or ObjectMatcher(library)
        self._sift = cv2.SIFT_create()
        self.predictor, self.detectability = None, detectability
        if camera is not None and mount is not None:  # the copies check needs no layout
            self.predictor = ViewPredictor(library, camera, mount, gridmap)
            if detectability is None and library.has_layout:
                self.detectability = Detectability.for_library(library, self.matcher)

    def recognize(self, image, scan=None) -> Recognition:
        """scan: the recovery.Scan taken with the frame, if any: what it sees in front of an
        object covers it (prediction.py), and its miss weighs less."""
        t0 = time.perf_counter()
        gray = to_gray(image)
        found = self.detector.detect(gray, copies=self.predictor is not None)
        t1 = time.perf_counter()
        timings = {"trigger": t1 - t0}
        if not found:
            timings["total"] = t1 - t0
            return Recognition(None, None, None, timings)
        # the copy most seen first; where it names no place, each other trigger in the frame:
        # two markers in view, the one most seen may be the one whose objects the frame cuts
        # off or a pillar hides (Willow Garage, a place's three objects in full view beside the
        # other copy), and that place's trigger is the one to go by
        first = None
        for trig in found:
            rec = self._recognize_at(gray, trig, found, dict(timings), scan)
            rec.timings["total"] = time.perf_counter() - t0
            if rec.recognised:
                return rec
            first = first or rec
        return first

    def _recognize_at(self, gray, trig, found, timings, scan):
        """The recognition by the trigger detection `trig` (one of `found`, the frame's)."""
        t1 = time.perf_counter()
        places, refuted, sighting = self._places(trig, found, scan)
        if not places:
            return Recognition(trig, None, None, timings, refuted=refuted)
        standoff_of = (None if sighting is None
                       else functools.partial(self.predictor.standoff, sighting, places))
        frame = _Frame(self, gray, trig, places, sighting)
        t2 = time.perf_counter()
        order = [o for o in self.library.voting_order(places) if o not in frame.untested]
        if frame.sighting is not None:
            order = frame.most_alike_first(order)
        ideal = frame.ideal if frame.sighting is not None else None
        vote = match_then_vote(places, order, frame.test, self.threshold, ideal)
        t3 = time.perf_counter()
        place, confirmations, second = None, [], None
        if vote.winner is not None and vote.confidence >= self.min_confidence:
            place = self.library.places[vote.winner]
            if self.confirm:
                tested = {r.object for r in vote.reports}
                confirmations = [frame.test(o) for o in place.objects
                                 if o in order and o not in tested]
                if not self.confirmed(places, vote, confirmations):
                    place = None
                    if self.second_look:
                        second = self._second_look(places, order, vote, confirmations, frame)
                        if second is not None:
                            place = self.library.places[second["place"]]
        t4 = time.perf_counter()
        timings.update(describe=frame.describe_time + t2 - t1, vote=t3 - t2, confirm=t4 - t3)
        return Recognition(trig, vote, place, timings, frame.roi, confirmations,
                           list(frame.untested.values()), second, refuted, standoff_of)

    def _places(self, trigger, found, scan):
        """The trigger's places that the other copies of it in view and the map's floor leave
        (the module docstring), {place: why} for the others, and the sighting (predicted views,
        or None)."""
        places = self.library.branch(trigger.id)
        if self.predictor is None:
            return places, {}, None
        copies = [d for d in found if d is not trigger and d.id == trigger.id]
        refuted = self.predictor.unexplained_copies(trigger, copies, places)
        sighting = self.predictor.sighting(trigger, places, scan)
        if sighting is not None:
            refuted.update(self.predictor.off_the_floor(
                sighting, [p for p in places if p.id not in refuted]))
        return [p for p in places if p.id not in refuted], refuted, sighting

    def _second_look(self, places, order, vote, confirmations, frame):
        """Test the objects nobody reached (appended to `confirmations`), then the place that
        leads the whole vote alone, holds the most objects found and is confident enough."""
        tested = {r.object for r in list(vote.reports) + confirmations}
        confirmations += [frame.test(o) for o in order if o not in tested]
        leader = sole_leader(self._votes_after(places, vote, confirmations))
        if leader is None or not self.confirmed(places, vote, confirmations, leader):
            return None
        vb = v_binary(places, order, leader, self.threshold,
                      frame.ideal if frame.sighting is not None else None)
        # its share as the confirmation judges it: no other place forgetting its own failures
        # (Broun Hall, realistic: B's fire alarm and door found, its extinguisher behind a
        # person; C, whose fiducial had failed first, kept 0.71 of its door and B got 0.64).
        # V_binary stays the thesis's floored ideal vote; judged by the same rule it could only
        # be higher, so this confidence is the more lenient of the two: the leader must still
        # lead alone, pass the confirmation and hold the most of the objects found
        judged = self._judged(places, vote, confirmations, leader)
        weight = weights_of({pid: max(0.0, v) for pid, v in judged.items()})[leader]
        confidence = min(1.0, weight / vb) if vb > 0 else 0.0
        if confidence < self.min_confidence:
            return None
        return {"place": leader, "weight": weight, "confidence": confidence}

    @classmethod
    def confirmed(cls, places, vote, confirmations, winner=None):
        """Whether the winner (the vote's, or `winner`) survives the confirmation (module
        docstring): after the reports on its untested objects it still leads alone, no other
        place forgetting its own failures, and holds the most of the objects found."""
        winner = vote.winner if winner is None else winner
        return (sole_leader(cls._judged(places, vote, confirmations, winner)) == winner
                and cls._best_supported(places, winner, vote, confirmations))

    @classmethod
    def _judged(cls, places, vote, confirmations, winner):
        """The votes the confirmation judges `winner` by: its own floored as the thesis's, its
        finds first (_finds_first), every other place's summed (_evidence)."""
        votes = cls._evidence(places, vote, confirmations)
        votes[winner] = cls._finds_first(places, vote, confirmations)[winner]
        return votes

    @staticmethod
    def _finds_first(places, vote, reports):
        """Every place's vote, floored as the thesis's, over the vote's reports and `reports`
        with the objects found taken first: the same whatever order they were tested in, so a
        miss of its own tested before its first find is not forgotten."""
        votes = {p.id: 0.0 for p in places}
        for r in sorted(list(vote.reports) + list(reports), key=lambda r: not r.matched):
            update(votes, {p.id for p in places if r.object in p.objects}, r)
        return votes

    @staticmethod
    def _best_supported(places, winner, vote, confirmations):
        """The winner must hold more of the objects found than any other place does. The vote
        floors votes at zero (§3.2), so a place whose own object failed early forgets it: with
        E's poster covered, "fiducial 1 failed, fire alarm found" leaves A leading alone, although
        the one object found is A's, B's and E's alike. With a layout, an object found counts
        for the places where it landed as predicted, and for those it could not be tested in. Misses never count here, however findable
        the model says the object was: the winner needs evidence of its own (at 9.7 m from C,
        its fiducial found and its door missed, the door's miss must not crown A, whose fire
        alarm is too small to tell)."""
        support = Recognizer._support(places, list(vote.reports) + list(confirmations))
        best = support[winner]
        return all(n < best for pid, n in support.items() if pid != winner)

    @staticmethod
    def _support(places, reports):
        """Each place's count of the objects found that may be its own (_may_support)."""
        support = {p.id: 0 for p in places}
        for r in reports:
            if r.matched:
                for p in places:
                    if r.object in p.objects and Recognizer._may_support(r, p.id):
                        support[p.id] += 1
        return support

    def tied_places(self, rec):
        """The places the camera cannot tell apart when it named none (the scan may, recovery.py):
        every object of the trigger's places tested (the second look ran) or predicted
        untestable; each tied place holds the most objects found, at least one, and its summed
        evidence (unfloored, _evidence) is within TIE_MARGIN of the best of them. Empty when a
        place was recognised or none holds an object found.

        One place alone is "tied" too, with a stray trigger: its object was found, but a miss
        of its own (covered, or a look-alike in its stead) took the vote back to zero. A stray
        trigger hung with that object shows the camera the same (the adversarial campaign hangs
        one: views.adversarial_cases), so the camera must not name it; the scan can, as it
        tells tied places apart: the place's pose fits the map and no wall spot without a
        marker fits as well (Recoverer._scan_tiebreak)."""
        if rec.place is not None or rec.vote is None or rec.trigger is None:
            return []
        places = [p for p in self.library.branch(rec.trigger.id) if p.id not in rec.refuted]
        reports = list(rec.vote.reports) + list(rec.confirmations)
        seen = {r.object for r in reports} | {r.object for r in rec.untested}
        if not set(self.library.voting_order(places)) <= seen:
            return []
        support = self._support(places, reports)
        most = max(support.values(), default=0)
        if most < 1:
            return []
        evidence = self._evidence(places, rec.vote, rec.confirmations)
        top = [pid for pid, n in support.items() if n == most]
        lead = max(evidence[pid] for pid in top)
        return [pid for pid in top if evidence[pid] >= lead - TIE_MARGIN]

    @staticmethod
    def _may_support(report, place_id):
        """Whether a found object may be `place_id`'s: unless it was tested in that place's
        predicted view and landed elsewhere. A place from which it was not testable (out of view,
        occluded, too small) cannot be ruled out: a stray trigger with a door beside it, seen
        where D's poster is predicted hidden, must not be told from B, C and F by that door."""
        if report.counts_for is None or place_id in report.counts_for:
            return True
        predicted = report.details.get("predicted") or {}
        return predicted.get(place_id, "in_view") != "in_view"

    @staticmethod
    def _evidence(places, vote, reports):
        """Every place's vote over the vote's reports and then `reports`, none floored at zero
        (module docstring)."""
        votes = {p.id: 0.0 for p in places}
        for r in list(vote.reports) + list(reports):
            update(votes, {p.id for p in places if r.object in p.objects}, r, floor=None)
        return votes

    @staticmethod
    def _votes_after(places, vote, reports):
        votes = dict(vote.steps[-1].votes) if vote.steps else {p.id: 0.0 for p in places}
        for r in reports:
            update(votes, {p.id for p in places if r.object in p.objects}, r)
        return votes


def _lands(corners, view, size_m):
    """Whether an object seen at `corners` (frame pixels) passes `view`'s landing check."""
    return landing_error(project(view.px_to_wall, corners), size_m, view.tolerance_m) is None


def _alike(view, other, size_m):
    """Whether two holders' predicted views of one object lie within both their tolerances of
    each other (on `view`'s wall): a match may land where either predicts it, and where it
    landed does not tell the two holders apart."""
    return landing_error(project(view.px_to_wall, other.corners), size_m,
                         view.tolerance_m + other.tolerance_m) is None


def _view_key(oid, view):
    """Views of one object that share an outline (to 4 px) and a tolerance are one test."""
    return oid, tuple(np.round(view.corners.ravel() / 4).astype(int)), round(view.tolerance_m, 2)


class _Frame:
    """One frame's matching state: the predicted views, the region around the trigger
    (described on first need) and the objects no holder can show."""

    def __init__(self, rec, gray, trigger, places, sighting):
        self.rec, self.gray, self.trigger, self.places = rec, gray, trigger, places
        self._scene, self.roi, self.describe_time = None, None, 0.0
        self._matched = {}  # (object, its outline to 4 px) -> Report: places laid out alike
        self._described = {}  # warp -> keypoints: regions warped alike (matching.ViewRegion)
        self._hosts = []  # regions described, for those lying in them (matching.ViewRegion)
        self._asked = set()  # (place, object) of the views matched so far
        self._holding, self._laying = {}, {}  # object -> its holders, those laying it out
        self.sighting = sighting
        # every view predicted at once (their occlusion test in one pass), taken up as the vote
        # needs them: a region's growth reads the views taken up so far (matching.ViewRegion)
        pairs = [] if sighting is None else [(p, oid) for p in places for oid in p.objects
                                             if oid in (p.layout or {})]
        self._views_at = dict(zip(((p.id, oid) for p, oid in pairs),
                                  rec.predictor.views(sighting, pairs) if pairs else []))
        self._predicted = {}
        self.untested = {}
        for oid in rec.library.voting_order(places):
            laid = self._laid_out(oid)
            if laid and len(laid) == len(self._holders(oid)) and not any(
                    self._view(pid, oid).testable for pid in laid):
                views = self._views(oid)
                self.untested[oid] = Report(
                    oid, False, 0.5, {"predicted": {p: v.status for p, v in views.items()}},
                    counts_for=frozenset(), weights={})

    def _holders(self, oid):
        if oid not in self._holding:
            self._holding[oid] = [p.id for p in self.places if oid in p.objects]
        return self._holding[oid]

    def most_alike_first(self, order):
        """`order` (the library's voting order) with the objects whose predicted views look the
        most like their photos first (matching.likeness, the best of an object's testable
        views; the library's order among equals). The vote stops once one place leads alone,
        which it cannot before an object is found: in the library's order a frame of one of
        many places searched every other place's absent objects first (marked Broun Hall, 25
        places on one trigger: 6-7 objects a recovery). An object with no testable view laid
        out is taken as neither alike nor unlike (0)."""
        levels = pyramid(self.gray)
        seen = {}  # outline -> its seen_thumbnail: holders laid out alike share theirs

        def seen_at(corners):
            key = corners.tobytes()
            if key not in seen:
                seen[key] = seen_thumbnail(levels, corners)
            return seen[key]

        def alike(oid):
            thumb = self.rec.matcher.objects[oid].thumb
            views = (self._views_at[(pid, oid)] for pid in self._laid_out(oid))
            shown = [seen_at(v.corners) for v in views if v.testable]
            return float(likeness(shown, thumb).max()) if shown else 0.0
        return sorted(order, key=lambda oid: -alike(oid))

    def _laid_out(self, oid):
        """The holders of `oid` that say where it hangs (none without a sighting)."""
        if self.sighting is None:
            return []
        if oid not in self._laying:
            self._laying[oid] = [p.id for p in self.places
                                 if oid in p.objects and oid in (p.layout or {})]
        return self._laying[oid]

    def _view(self, pid, oid):
        self._predicted.setdefault((pid, oid), self._views_at[(pid, oid)])
        return self._predicted[(pid, oid)]

    def _views(self, oid):
        return {pid: self._view(pid, oid) for pid in self._laid_out(oid)}

    def scene(self):
        if self._scene is None:
            t0 = time.perf_counter()
            pattern = self.rec.library.triggers[self.trigger.id]
            x0, y0, x1, y1, ppm = roi_around(self.trigger, (pattern.width, pattern.height),
                                             self.gray.shape, self.rec.roi_half_size_m)
            self._scene = SceneFeatures(self.gray, (x0, y0, x1, y1), ppm,
                                        self.rec.max_roi_pixels, self.rec._sift)
            self.roi = (x0, y0, x1, y1)
            self.describe_time += time.perf_counter() - t0
        return self._scene

    def test(self, oid) -> Report:
        views = self._views(oid)
        if not views:  # no holder has a layout for it: the thesis's test
            return self.rec.matcher.match(self.scene(), oid)
        results, weights, per_view = {}, {}, {}
        for pid, view in views.items():
            per_view[pid] = view.to_dict()
            if view.testable and any(r.matched for r in results.values()):
                per_view[pid].update(searched=False)  # found already: its landing decides
                self._asked.add((pid, oid))  # no region grows over it (_companions)
            elif view.testable:
                results[pid] = self._match_view(oid, view)
                weights[pid] = self._findable(oid, view)
                per_view[pid].update(matched=results[pid].matched,
                                     inliers=results[pid].details["n_inliers"],
                                     refused=results[pid].details.get("refused"))
        free = [pid for pid in self._holders(oid) if pid not in views]
        if free:
            plain = self.rec.matcher.match(self.scene(), oid)
            for pid in free:
                results[pid], weights[pid] = plain, 1.0
        hits = [r for r in results.values() if r.matched]
        landed = {pid for pid, r in results.items() if r.matched}
        found = [results[pid] for pid in landed if pid in views]
        for pid, view in views.items():  # found in another holder's view, where this one's is
            if view.testable and pid not in landed and any(
                    self._lands_found(r, oid, view) for r in found):
                landed.add(pid)
                per_view[pid].update(matched=True, shared=True)
        for pid in self._twins(oid, views, landed, found):
            landed.add(pid)
            per_view[pid].update(matched=True, shared=True, alike=True)
        landed = frozenset(landed)
        if landed:
            best = max(hits, key=lambda r: r.details["n_inliers"])
            counts = landed
        else:
            best = max(results.values(), key=lambda r: r.confidence)
            counts = frozenset(results)
        details = dict(best.details, predicted={pid: v.status or "in_view"
                                                for pid, v in views.items()}, views=per_view)
        return Report(oid, bool(landed), best.confidence, details, counts_for=counts,
                      weights=None if landed else weights)

    def ideal(self, pid):
        """The certain, true reports for place `pid` from this view (voting.v_binary): a match
        counts where `pid`'s view of the object is and for every holder laid out alike
        (_alike: they share it, as a real match is shared), a
        miss where it was testable, weighed by how findable it was."""
        truth = self.rec.library.places[pid]

        def test(oid):
            views = self._views(oid)
            if not views:
                return Report(oid, oid in truth.objects, 1.0)
            if oid in truth.objects and pid in views and views[pid].testable:
                pattern = self.rec.library.objects[oid]
                return Report(oid, True, 1.0, counts_for=frozenset(
                    p for p, v in views.items() if v.testable
                    and (p == pid or _alike(views[pid], v, (pattern.width, pattern.height)))))
            tested = {p: v for p, v in views.items() if v.testable}
            return Report(oid, oid in truth.objects and pid not in views, 1.0,
                          counts_for=frozenset(tested) | {
                p for p in self._holders(oid) if p not in views},
                weights={p: self._findable(oid, v) for p, v in tested.items()})
        return test

    def _match_view(self, oid, view):
        self._asked.add((view.place, oid))
        key = _view_key(oid, view)
        if key not in self._matched:
            self._matched[key] = self._match_region(oid, view)
        return self._matched[key]

    def _match_region(self, oid, view):
        pattern = self.rec.library.objects[oid]
        obj = self.rec.matcher.objects[oid]
        size_m = (pattern.width, pattern.height)
        margin = self._margin(view)
        t0 = time.perf_counter()
        region = ViewRegion(self.gray, view, size_m, obj.size_px[0] / pattern.width, margin,
                            sift=self.rec._sift, described=self._described, hosts=self._hosts,
                            companions=self._companions(view), photo_mean=obj.mean)
        self.describe_time += time.perf_counter() - t0
        report = self.rec.matcher.match(
            region, oid, refuse=lambda c, n: (region.landing(c, size_m, view.tolerance_m)
                                              or self._too_few(oid, view, n)))
        if report.details.get("corners") is not None:  # back in the frame, for the picture
            report.details["corners"] = project(region.to_frame,
                                                report.details["corners"]).tolist()
        return report

    def _companions(self, view):
        """ViewRegion's companions: the testable views predicted so far, not yet matched."""
        for (pid, oid), other in self._predicted.items():
            if other.testable and (pid, oid) not in self._asked:
                pattern = self.rec.library.objects[oid]
                yield (other, (pattern.width, pattern.height),
                       self.rec.matcher.objects[oid].size_px[0] / pattern.width,
                       self._margin(other))

    @staticmethod
    def _margin(view):
        return min(MAX_VIEW_MARGIN_M, view.tolerance_m + VIEW_MARGIN_M)

    def _twins(self, oid, views, landed, found):
        """The testable holders of `oid` not in `landed` whose view is laid out alike with a
        landed one's (_alike): where the match landed cannot tell them apart, so it is theirs as
        much (if its inliers are enough there). Each landing check alone is a 3-σ test of a
        surveyed layout: in marked Broun Hall (realistic, seed 3) L4's water fountain landed
        0.21 m from where L4 predicts it (tolerance 0.17 m: L4's marker and fountain surveyed
        0.09 m apart from the truth), 0.16 m from where L1, laid out alike, predicts its own,
        and L1 was named with L4's fountain."""
        pattern = self.rec.library.objects[oid]
        size_m = (pattern.width, pattern.height)
        inliers = max((r.details["n_inliers"] for r in found), default=0)
        return [pid for pid, view in views.items()
                if view.testable and pid not in landed
                and any(q in views and _alike(views[q], view, size_m) for q in landed)
                and self._too_few(oid, view, inliers) is None]

    def _lands_found(self, report, oid, view):
        """Whether a match found in another holder's view passes `view`'s landing and inliers
        checks: then it is this holder's as much. Each view is searched in its own rectified
        region, and the survey moves them apart: a match that one region's search missed by
        chance must not count against a holder it lands on (a frame of A whose fiducial was
        found only in C's region, 6 inliers, took it from A and crowned C)."""
        pattern = self.rec.library.objects[oid]
        return (_lands(np.asarray(report.details["corners"]), view, (pattern.width, pattern.height))
                and self._too_few(oid, view, report.details["n_inliers"]) is None)

    def _too_few(self, oid, view, inliers):
        """Why `inliers` are too few for `oid` seen so (a part of it, such as a look-alike's
        shared title), or None."""
        d = self.rec.detectability
        expected = 0.0 if d is None else d.inliers(oid, view.size_px, view.angle) * view.visible
        if inliers < MIN_INLIER_SHARE * expected:
            return f"{inliers} inliers where it gets {expected:.0f}"
        return None

    def _findable(self, oid, view):
        """How much a miss of `oid` in `view` tells: how often it is found seen so, in the part
        of it nothing the laser sees stands in front of."""
        d = self.rec.detectability
        return (1.0 if d is None else d.rate(oid, view.size_px, view.angle)) * (1.0 - view.covered)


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
