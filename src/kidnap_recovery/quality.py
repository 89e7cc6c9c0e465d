"""The library quality report (`kidnap_recovery library show`): which objects are poor choices
before the robot fails in the building.

Per object: its photo's keypoints, how far and how obliquely it is still matched (from the
detectability model and the camera's focal length), and a warning when it is a poor choice.
Per place: whether the vote still tells it apart when its least findable object is missed.
Across places: look-alike objects (photos that match each other's), and a voting order that
tests the most telling object first.
"""
import math

from .detectability import ANGLES_DEG
from .matching import SceneFeatures, read_gray
from .recognition import Recognizer
from .voting import Report, match_then_vote

MIN_KEYPOINTS = 150  # fewer in a photo: little texture to find it by
MIN_REACH_M = 4.0  # found head-on no farther than this: a poor choice
CONFIDENCE = 0.9  # of the simulated reports in the told-apart check


def object_figures(library, model, matcher, focal_px, min_rate=0.5):
    """object id -> keypoints, reach_m (head-on, matched in min_rate of views), max_angle_deg
    (at 128 px), warning (or None)."""
    out = {}
    for oid, pattern in library.objects.items():
        keypoints = len(matcher.objects[oid].points)
        size_px, angle = model.limits(oid, min_rate)
        reach = (focal_px * math.sqrt(pattern.width * pattern.height) / size_px
                 if size_px else 0.0)
        why = []
        if keypoints < MIN_KEYPOINTS:
            why.append(f"{keypoints} keypoints")
        if reach < MIN_REACH_M:
            far = focal_px * math.sqrt(pattern.width * pattern.height) / MIN_REACH_M
            rate = sum(model.rate(oid, far, math.radians(a)) for a in ANGLES_DEG) / len(
                ANGLES_DEG)
            why.append(f"matched beyond {MIN_REACH_M:g} m in {rate:.0%} of views")
        warning = (f"{oid}: {', '.join(why)}; choose a picture with more texture, or a larger "
                   "one" if why else None)
        out[oid] = {"keypoints": keypoints, "reach_m": round(reach, 1),
                    "max_angle_deg": angle, "warning": warning}
    return out


def told_apart_without_weakest(library, figures):
    """place id -> (its least findable object, whether the whole vote (as the confirmation and
    the second look see it) still names the place when that object is missed and every other
    report is right)."""
    out = {}
    for trigger in library.triggers:
        places = library.branch(trigger)
        order = library.voting_order(places)
        for p in places:
            weakest = min(p.objects, key=lambda o: figures[o]["reach_m"])
            seen = set(p.objects) - {weakest}
            vote = match_then_vote(places, order, lambda o: Report(o, o in seen, CONFIDENCE))
            tested = {r.object for r in vote.reports}
            rest = [Report(o, o in seen, CONFIDENCE) for o in order if o not in tested]
            out[p.id] = (weakest, Recognizer.confirmed(places, vote, rest, winner=p.id))
    return out


def one_picture_places(library):
    """The ids of the places that hold one object (one_picture_warning)."""
    return [p.id for p in library.places.values() if len(p.objects) == 1]


def one_picture_warning(place_id):
    """The warning for a place of one object (`library show`, `mark`)."""
    return (f"place {place_id} has one object: a stray trigger beside a copy of its picture "
            "looks the same to the camera, and only the laser tells them apart (not on a wall "
            "whose surroundings look alike); hang a second object beside the trigger or, where "
            "the wall is too short, above it (the place's `layout`)")


def lookalikes(library, matcher):
    """Pairs (a, b) of objects held by different places whose photo a is found in photo b."""
    scenes = {oid: SceneFeatures(read_gray(p.image)) for oid, p in library.objects.items()}
    holders = {o: {p.id for p in library.places.values() if o in p.objects}
               for o in library.objects}
    pairs = []
    for a in library.objects:
        for b in library.objects:
            if a != b and holders[a] != holders[b] and matcher.match(scenes[b], a).matched:
                pairs.append((a, b))
    return pairs


def proposed_order(library, figures):
    """Objects by how telling they are: those splitting the places most evenly, and found
    farthest, first."""
    n = len(library.places)

    def telling(o):
        k = sum(o in p.objects for p in library.places.values())
        return min(k, n - k) / n * figures[o]["reach_m"]
    return sorted(library.objects, key=telling, reverse=True)
