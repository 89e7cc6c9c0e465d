"""The campaigns: kidnap the simulated robot, recover from what it sees, score against the truth.

random       poses facing a place's trigger within the field of view (Table 11), places in turn;
             with anywhere=True any free pose, and the robot searches by turning (§3.2) until
             it recovers or has turned a full turn
offcentre    Table 13: 8 m from the trigger, 0, 0.2, 0.5, 1 m off the centre line, rotated 0 or
             5.7-8.2°; at place B as the thesis in its building, elsewhere at every place with a
             free line there
covered      §4.3.2: each place with one object covered by white paper, every object in turn
adversarial  the covered cases, stray triggers on bare walls and look-alike pictures (issue 10)
mcl          the random campaign's kidnap poses and scans given to MCL global localization
fiducial     random's kidnaps with an AprilTag below each trigger: our recovery and the tag peer
             on the same frames (fiducial.py)

Every trial runs the recovery node's SearchPlan (policy/search.py, with config/recovery.yaml's
parameters) on the simulator: a view with a trigger but no place recognised is retried
(attempts_per_view), the frame and scan taken after the plan's wait and one camera frame
period (the people walking walk on meanwhile: the simulation's clock runs), a room under the
thesis's model turns to its second marker, and with anywhere=True the robot turns by search
steps, and after a full turn with no usable view drives
a leg toward open space and turns again (Drive: along the heading the plan chose from the
scans, stopping short of the world's walls, not the map's); without it a trial stays at its
view, never turning or driving.

Every trial draws its pose (and the scan taken there) from its own generator seeded with
(seed, campaign, trial), so the mcl campaign sees exactly the random campaign's poses and scans,
and a campaign's figures do not depend on which other campaigns ran.
"""
import functools
import math
import os
import tempfile
import time

import numpy as np

from .. import quality, yamlfile
from ..footprint import ROBOT_RADIUS
from ..localizer import Localizer, LocalizerConfig
from ..marking import planned_distances
from ..policy.params import RecoveryParams
from ..policy.leg import BAND
from ..policy.search import Drive, Finish, Look, SearchPlan, Survey
from ..pose2d import wrap
from ..recovery import Recoverer, Scan
from ..sim.robot import random_free_pose, wander
from . import fiducial
from .realistic import Profile
from .scoring import STAGES, angle_deg, mcl_outcome, score, symmetric_turns
from .views import (Case, Cover, EvaluationError, adversarial_cases, answerable, covered_cases,
                    hidden_pictures, is_thesis_library, offcentre_places, place_case,
                    sample_in_view, sees_case, triggers_in_view, twinned_places)

CAMPAIGNS = ("random", "offcentre", "covered", "adversarial", "mcl", "fiducial")
OFFCENTRE = {"thesis_place": "B", "distance": 8.0, "offsets": (0.0, 0.2, 0.5, 1.0),
             "rotation_deg": (5.7, 8.2)}  # Table 13's offsets (212, 543, 1035 mm) and rotations
# a trial searches up to this many distances for a pose viewing its case (sample_in_view), where
# the check that the case is viewed at all (_unseen) tries 200: a case seen from a few poses only
# (a place in a shallow alcove) is then not lost to one trial's draws; a trial that finds its pose
# within 200, as nearly all do, draws the same pose as with 200
TRIAL_TRIES = 2000
MCL_TIME_S = 60.0  # simulated seconds of driving before MCL is said not to have converged


# the package's tuned amcl parameters (config/localizer.yaml, in a checkout or the catkin share)
LOCALIZER_PARAMS = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                                 "config", "localizer.yaml"))


def mcl_params(path=LOCALIZER_PARAMS):
    """(LocalizerConfig, where it came from): config/localizer.yaml, else amcl's defaults (an
    installed package without the file)."""
    if not os.path.isfile(path):
        return LocalizerConfig(), "amcl's defaults"
    data = yamlfile.read(path, lambda message: EvaluationError(f"{path}: {message}"))
    if not isinstance(data, dict):
        raise EvaluationError(f"{path}: expected a mapping of amcl parameters")
    return LocalizerConfig.from_amcl_params(data), path


class Evaluation:
    """Runs campaigns in one world with one library; trial records are flat dicts."""

    def __init__(self, world, library, seed=0, camera=None, pose_model="pnp", asset_dir=None,
                 mcl_config=None, mcl_time=MCL_TIME_S, distance=(2.0, 10.0), gridmap=None,
                 params=None, profile=None):
        """gridmap: the map the robot localizes against (scan check, refinement, MCL) and
        kidnaps land in; default the world's own, else the user's map the world was made from,
        so that the difference between the building and its map is part of what is measured.
        params: the recovery node's policy parameters (default config/recovery.yaml).
        profile: a realistic.Profile (default ideal).
        asset_dir: where the pictures the campaigns make (stray triggers, look-alikes, tags)
        are written; default a new temporary directory, not the working one."""
        self.library, self.seed = library, int(seed)
        self.params = params or RecoveryParams.load()  # the recovery node's
        self.camera = camera or world.camera
        asset_dir = asset_dir or tempfile.mkdtemp(prefix="kidnap_recovery_")
        self.pose_model, self.asset_dir = pose_model, asset_dir
        self.mcl_config = mcl_config or mcl_params()[0]
        self.mcl_time, self.distance = mcl_time, distance
        # each place's kidnaps at the distances its plan promised (`mark` records them in the
        # library); `distance` for the places it has none for
        self.planned = planned_distances(library)
        # the profile's troubles (realistic.py): the robot's world has its obstacles, the
        # recovery gets a surveyed library and a miscalibrated camera; a map given is used as is
        self.profile = profile or Profile.named("ideal")
        self.setup = self.profile.apply(world, library, self.camera, self.seed, asset_dir)
        self.world = self.setup.world
        own = self.world.to_gridmap()
        self.gridmap = gridmap if gridmap is not None else self.setup.gridmap()
        # how far its walls are from the building's, when the evaluation made the map; a user's
        # map is taken as a SLAM map (the ScanMatcher's default)
        self.map_sigma = None if gridmap is not None else self.setup.map_sigma()
        self.floor = own if gridmap is None else gridmap.restricted_to(own)  # kidnaps land here
        self._recognizer = self._scan_matcher = None
        self._sims, self._cases = {}, {}
        self.unviewable = {}  # place -> why no kidnap pose views it (cases: passed over)

    # -- plumbing -----------------------------------------------------------------------------
    def recoverer(self):
        """A fresh Recoverer (its scan matcher's random stream restarts) sharing the described
        library and the scan matcher's tables of the map."""
        p = self.params.publish
        rec = Recoverer(self.setup.library, self.setup.camera, self.setup.mount, self.gridmap,
                        pose_model=self.pose_model, recognizer=self._recognizer,
                        min_confidence=p.min_confidence, min_scan_agreement=p.min_scan_agreement,
                        map_sigma=self.map_sigma, scan_matcher=self._scan_matcher)
        self._recognizer, self._scan_matcher = rec.recognizer, rec.scan_matcher
        return rec

    def sim(self, world, campaign):
        """One simulation per world and campaign: a campaign's camera noise and driving do not
        depend on the campaigns run before it."""
        key = (id(world), campaign)
        if key not in self._sims:  # the world is kept with it, so that its id stays its own
            seed = [self.seed, CAMPAIGNS.index(campaign)]
            self._sims[key] = (world, self.setup.simulation(world, seed))
        return self._sims[key][1]

    @functools.cached_property
    def poor_objects(self):
        """The labels of the objects the library's quality report warns about
        (quality.object_figures; none without a detectability model). A place told apart only
        by one of them is answerable, but barely: summary.json splits its misses out."""
        recognizer = self._recognizer
        if recognizer is None or recognizer.detectability is None:
            return frozenset()
        figures = quality.object_figures(self.setup.library, recognizer.detectability,
                                         recognizer.matcher, self.setup.camera.fx)
        return frozenset(o for o, f in figures.items() if f["warning"])

    @functools.cached_property
    def twinned_places(self):
        """The places a stray trigger at their twin stands in for (views.answerable)."""
        return twinned_places(self.world, self.library, self.gridmap)

    @functools.cached_property
    def twin_turns(self):
        """The building's symmetric turns, where a global localization finds the truth's twin."""
        return symmetric_turns(self.world)

    def rng(self, campaign, trial):
        return np.random.default_rng([self.seed, CAMPAIGNS.index(campaign), trial])

    def scan(self, ranges):
        laser = self.world.laser
        return Scan(ranges, laser.angles, laser.range_min, laser.range_max,
                    (laser.x, laser.y, laser.yaw))

    def run(self, campaign, trials, anywhere=False):
        if campaign not in CAMPAIGNS:
            raise EvaluationError(f"unknown campaign {campaign!r} (expected one of "
                                  f"{', '.join(CAMPAIGNS)})")
        if campaign == "mcl":
            return [self.mcl_trial(i, anywhere) for i in range(trials)]
        if campaign == "fiducial":
            return fiducial.trials(self, trials)
        rec = self.recoverer()
        return [self.trial(campaign, i, rec, anywhere) for i in range(trials)]

    # -- kidnap poses -------------------------------------------------------------------------
    def cases(self, campaign):
        if campaign == "offcentre":
            ids = ([OFFCENTRE["thesis_place"]] if is_thesis_library(self.library) else
                   offcentre_places(self.world, self.library, self.gridmap,
                                    OFFCENTRE["distance"], OFFCENTRE["offsets"]))
            return [place_case(self.world, pid) for pid in ids]
        if campaign in ("random", "mcl"):
            return self._viewed(campaign,
                                [place_case(self.world, pid) for pid in self.library.places])
        if campaign == "covered":
            return self._viewed(campaign, covered_cases(self.world, self.library))
        if campaign == "fiducial":
            return fiducial.cases(self.world, self.library, self.asset_dir)
        return self._viewed(campaign, adversarial_cases(self.world, self.library, self.asset_dir,
                                                        self.gridmap, seen=self._viewable))

    def kidnap(self, campaign, i, anywhere=False):
        """(case, pose, scan ranges, extra record fields) of trial i; deterministic."""
        rng = self.rng("random" if campaign in ("mcl", "fiducial") else campaign, i)
        if anywhere and campaign in ("random", "mcl"):
            pose = random_free_pose(self.floor, rng, clearance=ROBOT_RADIUS + 0.1)
            case, extra = Case("anywhere", self.world, None, None, []), {}
        else:
            if campaign not in self._cases:
                self._cases[campaign] = self.cases(campaign)
            cases = self._cases[campaign]
            case = cases[i % len(cases)]
            sim = self.sim(case.world, campaign)
            if campaign == "offcentre":
                pose, extra = self._offcentre_pose(rng, case, i // len(cases))
            else:
                far = self._band_in(campaign, case)
                pose, extra = sample_in_view(rng, sim, self.gridmap, case, far,
                                             tries=TRIAL_TRIES), {}
        ranges = self.sim(case.world, campaign).scan_at(pose, rng)
        return case, pose, ranges, extra

    @property
    def near(self):
        """The band the covered and adversarial campaigns' kidnaps are sampled in: within 8 m,
        where beyond small objects are lost to distance (A's fire alarm), which would hide what
        the cover does."""
        return self.distance[0], min(8.0, self.distance[1])

    def _band_in(self, campaign, case):
        """The distances a campaign's kidnaps of `case` are sampled in."""
        return self.band(case) if campaign in ("random", "mcl", "fiducial") else self.near

    def _viewed(self, campaign, cases):
        """The cases a kidnap pose views, each other one passed over and kept in `unviewable`
        by its place (summary.json's settings; `kidnap_recovery evaluate` says so): a place the
        plan counts but the camera cannot view from the band its kidnaps are sampled in (in
        ipa320's apartment a trigger the map's one-cell wall stub hung on a corner, where the
        wall it meets hides it) has no recognition to measure, in the random campaign nor with
        an object covered in the adversarial one, and the other places still have theirs."""
        kept = []
        for case in cases:
            why = self._unseen(case, self.sim(case.world, campaign), self._band_in(campaign, case))
            if why is None:
                kept.append(case)
                continue
            self.unviewable.setdefault(case.place or case.name, why)
        if not kept:
            raise EvaluationError("no place is in view of any kidnap pose: "
                                  + "; ".join(self.unviewable.values()))
        return kept

    def _viewable(self, case):
        """Whether the adversarial campaign finds a pose that views `case` (stray_sites)."""
        return self._unseen(case, self.sim(self.world, "adversarial"), self.near) is None

    def _unseen(self, case, sim, band):
        """Why no pose in `band` views `case` in `sim`, or None: the search the kidnaps make,
        from a stream of its own (the trials' are untouched)."""
        try:
            sample_in_view(np.random.default_rng(0), sim, self.gridmap, case, band)
        except EvaluationError as e:
            return str(e)
        return None

    def band(self, case):
        """(min, max) distances from its trigger a case's kidnaps are sampled in: its place's
        planned band, else the evaluation's `distance`."""
        return self.planned.get(case.place, self.distance)

    def distances(self):
        """summary.json's record of the bands asked for: where they came from, the default and
        each planned place's."""
        return {"source": ("plan (library marking.places[].distance_m)" if self.planned else
                           "default"),
                "default": list(self.distance),
                "planned": {pid: list(b) for pid, b in sorted(self.planned.items())},
                "places_by_default": sorted(set(self.library.places) - set(self.planned))}

    def _offcentre_pose(self, rng, case, k):
        """Table 13's cells in turn: offset from the centre line, rotation 0 or small."""
        offs = OFFCENTRE["offsets"]
        off = offs[(k // 2) % len(offs)]
        rot = 0.0 if k % 2 == 0 else math.radians(rng.uniform(*OFFCENTRE["rotation_deg"]))
        rot *= rng.choice((-1.0, 1.0))
        side = rng.choice((-1.0, 1.0))
        t = case.target
        d = OFFCENTRE["distance"]
        x = t.x + d * math.cos(t.yaw) - side * off * math.sin(t.yaw)
        y = t.y + d * math.sin(t.yaw) + side * off * math.cos(t.yaw)
        yaw = wrap(t.yaw + math.pi + rot)  # rotated from the hallway's axis
        return (x, y, yaw), {"offset_m": off, "rotation_deg": math.degrees(rot)}

    # -- one recovery -------------------------------------------------------------------------
    def trial(self, campaign, i, recoverer, anywhere=False):
        case, pose, ranges, extra = self.kidnap(campaign, i, anywhere)
        sim = self.sim(case.world, campaign)
        sim.kidnap(pose)
        if recoverer.scan_matcher is not None:  # each trial's refinements draw their own
            recoverer.scan_matcher.reseed([self.seed, CAMPAIGNS.index(campaign), i])
        latency, views, in_view, told, trigger_hidden = 0.0, 0, False, False, None
        legs, driven = 0, 0.0  # search legs driven, m driven on them (by odometry)
        approaches, approached = 0, 0.0  # drives to a trigger's head-on view, and their m
        told_well = False  # told apart by an object the quality report does not warn about
        plan = SearchPlan(self.params.search, turns=anywhere)
        action = plan.start()
        frame_period, looked = 1.0 / case.world.camera_rate, False  # looked: at this view
        taken_at = {}  # id(result) -> (result, the pose and the triggers seen of its frame)
        while not isinstance(action, Finish):
            if isinstance(action, Survey):
                action = plan.send(self.scan(ranges))
                continue
            if not isinstance(action, Look):
                looked = False
                if isinstance(action, Drive):
                    leg = self._drive(sim, action.distance)
                    if action.approach:
                        approaches, approached = approaches + 1, approached + leg
                    else:
                        legs, driven = legs + 1, driven + leg
                    action = plan.send(leg)
                else:
                    action = plan.send(self._turn(sim, action.angle))
                ranges = sim.scan()
                continue
            # the node takes a frame (and the scan with it) from now on: another look at this
            # view is the camera's next frame, after the wait asked; the people walk on meanwhile
            wait = action.wait + (frame_period if looked else 0.0)
            if wait > 0:
                sim.step(0.0, 0.0, wait)
                ranges = sim.scan()
            looked = True
            truth = sim.robot.pose  # where the frame is taken
            frame = sim.image()  # first: the people walking are drawn where they are now
            if action.first is None:
                views += 1
                # what the camera looks at: any trigger partly in the picture is a right answer
                seen = triggers_in_view(sim.renderer, truth, threshold=0.01)
                cover = Cover(sim.renderer, truth)
                in_view = in_view or self._in_view(sim, case, seen, truth, cover)
                # a place to name in some frame: its trigger not hidden by a person, ...
                hidden = hidden_pictures(cover, case)
                twinned = self.twinned_places if campaign == "adversarial" else frozenset()
                told = told or answerable(case, self.library, hidden, twinned)
                told_well = told_well or answerable(case, self.library, hidden | {
                    o.id for o in case.objects if o.label in self.poor_objects}, twinned)
                if case.target is not None:
                    trigger_hidden = cover(case.target)
                result = recoverer.recover(frame, self.scan(ranges), action.around)
            else:  # the room's second sighting
                result = recoverer.recover_second(action.first, frame, action.rotation,
                                                  self.scan(ranges))
            latency += result.timings["total"]
            taken_at[id(result)] = result, truth, seen
            action = plan.send(result)
        # the search reports its farthest frame, not always its last: scored where it was taken
        result, truth, seen = taken_at[id(action.result)]
        true_places = {o.place for o in seen if o.place}
        if case.place is not None:
            true_places.add(case.place)
        (cx, cy, _), _ = sim.renderer.camera_pose(truth)
        rec = result.recognition
        vote = rec.vote if rec is not None else None
        record = {
            "campaign": campaign, "trial": i, "case": case.name,
            "true_place": (case.place or "") if case.target is not None else
            (sorted(true_places)[0] if true_places else ""),
            "places_in_view": ";".join(sorted(true_places)),
            "true_x": truth[0], "true_y": truth[1], "true_yaw": truth[2],
            "trigger_distance_m": (math.hypot(case.target.x - cx, case.target.y - cy)
                                   if case.target is not None else None),
            "in_view": in_view,
            "answerable": told,
            "answerable_by_detectable": told_well,
            "trigger_hidden": trigger_hidden,
            "views": views,
            "drive_legs": legs, "driven_m": driven,
            "approaches": approaches, "approached_m": approached,
            "weight": vote.weight if vote else None,
            "confidence": vote.confidence if vote else None,
            "objects_tested": (vote.tested if vote else 0) + len(rec.confirmations if rec else []),
            "est_x": result.pose.x if result.pose else None,
            "est_y": result.pose.y if result.pose else None,
            "est_yaw": result.pose.yaw if result.pose else None,
            "scan_agreement": result.scan_agreement, "reason": result.reason,
            # the places the camera could not tell apart, and the one the scan told (or none)
            "scan_tiebreak": (None if result.tiebreak is None else
                              f"{' '.join(result.tiebreak['candidates'])} -> "
                              f"{result.tiebreak['place'] or 'none'}"),
            "latency_s": latency,
            **{f"t_{k}": result.timings.get(k) for k in STAGES},
            "offset_m": None, "rotation_deg": None, **extra,
        }
        record.update(score(result, truth, true_places, (cx, cy), self.library))
        return record

    def _in_view(self, sim, case, seen, pose, cover):
        """In the goal population: the case's trigger and objects in view, past the walls and
        the people in the frame (`cover`; anywhere: some place's, within the campaigns'
        distance)."""
        if case.target is not None:
            return sees_case(sim.renderer, case, pose, cover=cover)
        return any(sees_case(sim.renderer, c, pose, self.band(c)[1], cover=cover)
                   for c in (place_case(case.world, o.place) for o in seen if o.place))

    def _turn(self, sim, angle, dt=0.05):
        """Turn in place by `angle` (CCW > 0) at the node's search speed, then stand still as the
        node does (no motion blur in the next frame); the angle turned, by odometry."""
        search = self.params.search
        yaw0 = sim.robot.odom[2]
        t, w = abs(angle) / search.search_speed, math.copysign(search.search_speed, angle)
        while t > 1e-9:
            sim.step(0.0, w, min(dt, t))
            t -= dt
        sim.step(0.0, 0.0, search.settle_time)
        return wrap(sim.robot.odom[2] - yaw0)

    def _drive(self, sim, distance, dt=0.05):
        """Drive straight ahead `distance` m at the node's drive speed, stopping before the robot
        comes within leg.BAND of a wall of the world, or nearer one within it (the building,
        not its map: the node stops on its laser, on what is ahead: a robot kidnapped 0.24 m
        beside a wall drives away from it), then stand still; the distance driven, by
        odometry."""
        search = self.params.search
        x0, y0, _ = sim.robot.odom
        left = distance
        while left > 1e-9:
            step = min(dt, left / search.drive_speed)
            x, y, yaw = sim.robot.pose
            ahead = search.drive_speed * step
            clearance = sim.clearance(x + ahead * math.cos(yaw), y + ahead * math.sin(yaw))
            if clearance < BAND and clearance <= sim.clearance(x, y):
                break
            sim.step(search.drive_speed, 0.0, step)
            left -= ahead
        sim.step(0.0, 0.0, search.settle_time)
        x1, y1, _ = sim.robot.odom
        return math.hypot(x1 - x0, y1 - y0)

    # -- MCL global localization --------------------------------------------------------------
    def mcl_trial(self, i, anywhere=False):
        """The random campaign's kidnap i for MCL: particles uniform over the free space, the same
        first scan, then the robot wanders (forward, turning away from what is close) until
        the filter settles or mcl_time passes (amcl too needs motion to converge)."""
        case, pose, ranges, _ = self.kidnap("mcl", i, anywhere)
        sim = self.sim(self.world, "mcl")
        sim.kidnap(pose)
        laser = self.world.laser
        loc = Localizer(self.gridmap, self.mcl_config, rng=self.rng("mcl", i))
        loc.global_localization()
        lp = (laser.x, laser.y, laser.yaw)
        t, streak, est, settled_at, compute = 0.0, 0, None, None, 0.0
        while True:
            c0 = time.perf_counter()
            updated = loc.update(sim.robot.odom, ranges, laser.angles, lp, laser.range_min,
                                 laser.range_max)
            if updated:
                est = loc.estimate()
                streak = streak + 1 if est.settled else 0
            compute += time.perf_counter() - c0
            if streak >= 3:
                settled_at = t
                break
            if t >= self.mcl_time:
                break
            sim.step(*wander(ranges, laser), laser.scan_time)
            t += laser.scan_time
            ranges = sim.scan()
        truth = sim.robot.pose
        outcome = ("none" if settled_at is None
                   else mcl_outcome(est.pose, truth, self.twin_turns))
        return {"campaign": "mcl", "trial": i, "case": case.name, "true_place": case.place or "",
                "true_x": pose[0], "true_y": pose[1], "true_yaw": pose[2],
                "mcl_outcome": outcome, "mcl_time_s": settled_at if settled_at is not None else t,
                "mcl_updates": loc.updates, "mcl_compute_s": compute,
                "mcl_position_error_m": math.hypot(est.pose[0] - truth[0], est.pose[1] - truth[1])
                if est is not None else None,
                "mcl_heading_error_deg": (angle_deg(est.pose[2] - truth[2])
                                          if est is not None else None)}
