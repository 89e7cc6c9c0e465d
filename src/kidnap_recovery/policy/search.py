"""SearchPlan: what the robot does to get a usable view (thesis §3.2, §3.4.2).

    plan = SearchPlan(params)            # turns=False: retries at this view, no search turns
    action = plan.start()
    while not isinstance(action, Finish):
        if isinstance(action, Look):     # a new frame: recover(), or recover_second(
            action = plan.send(result)   #   action.first, frame, action.rotation) for a room
        elif isinstance(action, Turn):   # turn in place by action.angle (rad, CCW > 0)
            action = plan.send(turned)   #   the angle turned, from odometry
        elif isinstance(action, Survey): # the laser scan taken here (recovery.Scan, or None)
            action = plan.send(scan)
        elif isinstance(action, Drive):  # straight ahead action.distance m at most, stopping
            action = plan.send(driven)   #   short of what is ahead; the m driven, by odometry
    action.result                        # ok: publish it; otherwise action.reason says why not

A view with a trigger in sight but no place recognised is tried for attempts_per_view frames,
each after standing still retry_wait s (a person in front of an object walks on meanwhile; a
retry that gets less far than an earlier frame of the view, a person having stepped in front of
the trigger or an object, neither ends them nor replaces the view's result). A place a frame
could not tell from a stray trigger on a wall elsewhere (RecoveryResult.stray_alike: the scan
fits a pose there as well) is not published by a later frame from the same spot that finds no
more of its pictures: that is what the scene is, not the frame's noise, and a fresh draw passing
the test it failed is chance (AWS RoboMaker's house: a stray trigger beside a copy of P24's
picture, refused by one frame as fitting a bare wall as well, then named P24 by the next, 2 of
1,000 adversarial trials); a frame that finds another of its pictures brings what a stray beside
one copy would not show (Atrium Hall: the retina found on a retry). Then (or at once, when no
trigger is in sight) the robot turns search_step, until a full turn is done (by odometry; what is left under half a step is no new view: odometry's error would otherwise add a
turn of a few degrees). A view whose place a frame could not tell from a stray trigger is
looked at again once the spot's full turn is done, its scans in hand (Look.around; before an
approach or where turns are off, a turn with the laser alone, Survey at each stop): what lies
behind the robot tells a place from a bare wall alike in front (docs/thesis_deviations.md, "A
full turn's scans"). Before turning, a view whose trigger is seen but whose frames publish no
pose sends the robot to that trigger's head-on view that shows its places' objects
(prediction.Standoff), approach_legs times a recovery at most: it turns toward it, drives there
(stopping short of what is ahead) and turns its camera to the marker, and the view there is
tried as any other. Far off or obliquely, a picture with little texture is lost where head-on, at
the right distance, it is found (docs/thesis_deviations.md, "A trigger seen without a pose is
approached head-on"). After a full turn with no usable view the robot drives a leg toward open
space, chosen from the scans taken at the turn's stops (policy/leg.py: by the laser alone, it is
lost), then turns again, drive_legs times at most; a spot where no heading is open ends the
search there. The thesis only turns (docs/thesis_deviations.md). A room under the thesis's model
(NEEDS_SECOND) turns by the first result's `turn` toward its second marker, then on by search
steps, trying attempts_per_view frames at each stop, until the marker is seen or a full turn is
done; the rotation between the sightings is what odometry measured. A search that ends without
a pose reports the frame that got farthest of all its views (the latest of those): a trigger
recognised far off whose pose the scan refused, then lost from its standoff, reports the
refusal, not "no trigger". The recovery node
(ros/recovery_node.py) and the evaluation (evaluation/campaigns.py) both run it.
"""
import math
from dataclasses import dataclass
from typing import Optional

from ..pose2d import wrap
from ..recovery import NEEDS_SECOND, NO_TRIGGER, NOT_RECOGNISED, RecoveryResult
from .leg import HEADING_STEP, Surroundings
from .params import SearchParams

FULL_TURN = 2 * math.pi
APPROACHING = "approaching the trigger"


@dataclass(frozen=True)
class Look:
    """Take a new frame and recover from it, after standing still `wait` s; with `first`, as the
    room's second sighting after `rotation` (rad) of turning. around: (rotation, Scan) pairs, the
    scans of a full turn from here, each's rotation from the heading now (rad, by odometry):
    Recoverer.recover(frame, scan, around)."""

    first: Optional[RecoveryResult] = None
    rotation: float = 0.0
    wait: float = 0.0
    around: tuple = ()


@dataclass(frozen=True)
class Turn:
    angle: float  # rad, CCW > 0
    status: str  # what the robot is doing, for ~status


@dataclass(frozen=True)
class Survey:
    """Hand over the laser scan taken at this stop (a recovery.Scan, or None when there is none):
    where to drive after a full turn is chosen from them."""


@dataclass(frozen=True)
class Drive:
    distance: float  # m straight ahead at most; stop short of anything within leg.BAND
    status: str
    approach: bool = False  # toward a trigger's head-on view (else a search leg)


@dataclass(frozen=True)
class Finish:
    result: RecoveryResult
    reason: Optional[str] = None  # why nothing is published (None: result.ok)


def _farther(look, than):
    """`look` where it gets as far as `than` (the later of the two), else `than`."""
    return look if look is not None and _progress(look) >= _progress(than) else than


def _progress(result):
    """How far a frame got: no trigger, a trigger but no place, a place (its pose refused or
    not). Another frame of a view that gets less far does not replace the view's result, nor
    does a later view's replace the search's."""
    return {NO_TRIGGER: 0, NOT_RECOGNISED: 1}.get(result.status, 2)


class SearchPlan:
    def __init__(self, params: SearchParams, turns=True):
        self.p, self.turns = params, turns
        self._steps = self._run()

    def start(self):
        return next(self._steps)

    def send(self, value):
        """The result of a Look, the angle turned for a Turn, the scan for a Survey, the distance
        driven for a Drive: the next action."""
        return self._steps.send(value)

    def _run(self):
        yaw, came_from, legs, result = 0.0, None, 0, None  # yaw: by odometry, from the start
        approaches, best = 0, None  # best: the frame that got farthest, of the whole search
        while True:
            # doubted: places a frame here could not tell from a stray trigger; tie: the heading
            # of the last such view, looked at again with a full turn's scans
            turned, around, doubted, tie = 0.0, Surroundings(), {}, None
            while True:
                for attempt in range(self.p.attempts_per_view):
                    look = yield Look(wait=self.p.retry_wait if attempt else 0.0)
                    if look.stray_alike is not None:
                        place, found = look.stray_alike["place"], look.stray_alike["pictures_found"]
                        doubted[place] = max(found, doubted.get(place, 0))
                        tie = yaw
                    if look.ok and look.pictures_found <= doubted.get(look.place, -1):
                        continue  # a frame from this spot could not tell it from a stray trigger
                    if attempt and _progress(look) < _progress(result):
                        continue  # someone stepped in front: the view's earlier frame stands
                    result = look
                    if best is None or _progress(result) >= _progress(best):
                        best = result
                    if result.status == NEEDS_SECOND:
                        result = yield from self._second_sighting(result)
                        if result.ok:
                            yield Finish(result)
                        # a full turn is done already
                        yield Finish(result, f"{result.reason} (the thesis's room model needs it)")
                    if result.ok:
                        yield Finish(result)
                    if result.status == NO_TRIGGER:
                        break
                if tie is not None and (not self.turns
                                        or self._approachable(result, approaches)):
                    # before driving off: a turn with the laser alone, then the view again, whose
                    # frame, taken after the turn, is the one to approach by where it saw the
                    # same again (odometry's error over the turn would turn the earlier one's
                    # head-on view); one that saw less (no place led its vote, another trigger's
                    # head-on view behind the robot: house, seed 1 trial 170) is not
                    around, yaw = yield from self._scanning_turn(yaw)
                    yaw, look = yield from self._look_again(tie, yaw, around)
                    if (look is not None and look.stray_alike is not None
                            and look.standoff is not None):
                        result = look
                    best, tie = _farther(look, best), None
                if self._approachable(result, approaches):
                    approaches += 1
                    yaw += yield from self._approach(result.standoff)
                    # a new spot: its own turn, scans and doubts
                    turned, around, doubted, tie = 0.0, Surroundings(), {}, None
                    continue
                if not self.turns:
                    yield Finish(best, best.reason)
                if self.p.drive_legs or tie is not None:
                    around.add((yield Survey()), yaw)
                if self._full(turned):
                    if tie is not None:  # the search's own turn gathered the scans
                        yaw, look = yield from self._look_again(tie, yaw, around)
                        best = _farther(look, best)
                    break
                step = yield Turn(min(self.p.search_step, FULL_TURN - turned),
                                  f"searching: {result.reason}; turning "
                                  f"({math.degrees(turned):.0f}° of 360° so far)")
                turned, yaw = turned + step, yaw + step
            where = f" at each of {legs + 1} spots" if legs else ""
            if legs == self.p.drive_legs:
                yield Finish(best, f"no usable view after a full turn{where}: {best.reason}")
            leg = around.leg(yaw, self.p.drive_leg_length, self.p.drive_min_leg, came_from)
            if leg is None:
                yield Finish(best, f"no usable view after a full turn{where}, and no heading "
                                   f"the laser shows open for {self.p.drive_min_leg:g} m to "
                                   f"drive on: {best.reason}")
            turn = wrap(leg.heading - yaw)
            if abs(turn) >= HEADING_STEP / 2:  # less is odometry's error, not another heading
                yaw += yield Turn(turn, f"searching: nothing usable after a full turn; turning "
                                        f"{math.degrees(turn):.0f}° to the most open heading")
            yield Drive(leg.distance, f"searching: driving {leg.distance:.1f} m toward open "
                                      f"space (leg {legs + 1} of {self.p.drive_legs})")
            came_from, legs = wrap(yaw + math.pi), legs + 1

    def _scanning_turn(self, yaw):
        """A full turn by search steps, a scan at each stop but the last (the frame's own), no
        frame: (the Surroundings, the heading after it)."""
        around, turned = Surroundings(), 0.0
        while not self._full(turned):
            around.add((yield Survey()), yaw)
            step = yield Turn(min(self.p.search_step, FULL_TURN - turned),
                              f"telling a place from a bare wall: turning with the laser "
                              f"({math.degrees(turned):.0f}° of 360° so far)")
            turned, yaw = turned + step, yaw + step
        return around, yaw

    def _look_again(self, tie, yaw, around):
        """Back at heading `tie` (a view whose place the scan could not tell from a stray
        trigger on a bare wall), a frame recovered with the spot's full turn of scans; finishes
        when it publishes: (the heading, the frame's result). Without scans (no laser) there is
        nothing to look again with: (the heading, None)."""
        if not around.about(yaw):
            return yaw, None
        yaw += yield from self._turned(wrap(tie - yaw), "telling a place from a bare wall",
                                       "back to it")
        look = yield Look(around=around.about(yaw))
        if look.ok:
            yield Finish(look)
        return yaw, look

    def _approachable(self, result, approaches):
        """Whether to drive to the head-on view of the trigger this view saw without a pose."""
        standoff = result.standoff
        return (result.status != NO_TRIGGER and standoff is not None
                and approaches < self.p.approach_legs and standoff.away > self.p.approach_tolerance)

    def _approach(self, standoff):
        """Turn toward the standoff, drive there (stopping short of what is ahead), turn the
        camera to the marker from where the drive stopped: the angle turned in all."""
        (mx, my), (sx, sy) = standoff.marker, standoff.position
        turned = yield from self._turned(math.atan2(sy, sx), APPROACHING, "toward its head-on "
                                         f"view {standoff.distance:.1f} m out")
        driven = yield Drive(standoff.away, f"approaching the trigger: driving "
                                            f"{standoff.away:.1f} m to its head-on view", True)
        px, py = driven * math.cos(turned), driven * math.sin(turned)
        face = wrap(math.atan2(my - py, mx - px) - standoff.camera_yaw - turned)
        return turned + (yield from self._turned(face, APPROACHING, "to face it"))

    @staticmethod
    def _turned(angle, doing, why):
        """A turn of `angle` (none under half a heading step: odometry's error), its status
        saying what the robot is `doing` and `why` it turns: the angle turned."""
        if abs(angle) < HEADING_STEP / 2:
            return 0.0
        return (yield Turn(angle, f"{doing}: turning {math.degrees(angle):.0f}° {why}"))

    def _full(self, turned):
        return FULL_TURN - abs(turned) < self.p.search_step / 2

    def _second_sighting(self, first):
        rotation, step, result = 0.0, first.turn, first
        while not self._full(rotation):
            rotation += yield Turn(step, f"place {first.place} is a room: turning "
                                         f"{math.degrees(step):.0f}° to its second marker")
            for attempt in range(self.p.attempts_per_view):
                result = yield Look(first, rotation, self.p.retry_wait if attempt else 0.0)
                if result.status != NEEDS_SECOND:
                    return result
            step = math.copysign(self.p.search_step, first.turn)
        return result
