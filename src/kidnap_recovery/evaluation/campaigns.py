"""The campaigns: kidnap the simulated robot, recover from what it sees, score against the truth.

random       poses facing a place's trigger within the field of view (Table 11), places in turn;
             with anywhere=True any free pose, and the robot turns by 40° steps as the recovery
             node does (§3.2) until it recovers or has turned a full turn
offcentre    Table 13: 8 m from the trigger, 0, 0.2, 0.5, 1 m off the centre line, rotated 0 or
             5.7-8.2°; at place B as the thesis in its building, elsewhere at every place with a
             free line there
covered      §4.3.2: each place with one object covered by white paper, every object in turn
adversarial  the covered cases, stray triggers on bare walls and look-alike pictures (issue 10)
mcl          the random campaign's kidnap poses and scans given to MCL global localization

Every trial draws its pose (and the scan taken there) from its own generator seeded with
(seed, campaign, trial), so the mcl campaign sees exactly the random campaign's poses and scans,
and a campaign's figures do not depend on which other campaigns ran.
"""
import math
import os
import time

import numpy as np

from .. import yamlfile
from ..localizer import Localizer, LocalizerConfig
from ..pose2d import wrap
from ..recovery import NEEDS_SECOND, Recoverer, Scan
from ..sim.robot import random_free_pose, wander
from ..sim.simulation import ROBOT_RADIUS, Simulation
from .scoring import STAGES, angle_deg, mcl_outcome, score
from .views import (Case, EvaluationError, adversarial_cases, covered_cases,
                    is_thesis_library, offcentre_places, place_case, sample_in_view, sees_case,
                    triggers_in_view)

CAMPAIGNS = ("random", "offcentre", "covered", "adversarial", "mcl")
SEARCH_STEP = math.radians(40)  # the recovery node's search_step_deg, search_speed, settle_time
SEARCH_SPEED = 0.8
SETTLE_S = 0.4
OFFCENTRE = {"thesis_place": "B", "distance": 8.0, "offsets": (0.0, 0.2, 0.5, 1.0),
             "rotation_deg": (5.7, 8.2)}  # Table 13's offsets (212, 543, 1035 mm) and rotations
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

    def __init__(self, world, library, seed=0, camera=None, pose_model="pnp", asset_dir=".",
                 mcl_config=None, mcl_time=MCL_TIME_S, distance=(2.0, 10.0)):
        self.world, self.library, self.seed = world, library, int(seed)
        self.camera = camera or world.camera
        self.pose_model, self.asset_dir = pose_model, asset_dir
        self.mcl_config = mcl_config or mcl_params()[0]
        self.mcl_time, self.distance = mcl_time, distance
        self.gridmap = world.to_gridmap()
        self._recognizer = None
        self._sims, self._cases = {}, {}

    # -- plumbing -----------------------------------------------------------------------------
    def recoverer(self):
        """A fresh Recoverer (its scan matcher's random stream restarts) sharing the described
        library."""
        rec = Recoverer(self.library, self.camera, self.world.camera_mount, self.gridmap,
                        pose_model=self.pose_model, recognizer=self._recognizer)
        self._recognizer = rec.recognizer
        return rec

    def sim(self, world, campaign):
        """One simulation per world and campaign: a campaign's camera noise and driving do not
        depend on the campaigns run before it."""
        key = (id(world), campaign)
        if key not in self._sims:  # the world is kept with it, so that its id stays its own
            seed = [self.seed, CAMPAIGNS.index(campaign)]
            self._sims[key] = (world, Simulation(world, seed=seed, camera=self.camera))
        return self._sims[key][1]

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
            return [place_case(self.world, pid) for pid in self.library.places]
        if campaign == "covered":
            return covered_cases(self.world, self.library)
        return adversarial_cases(self.world, self.library, self.asset_dir, self.gridmap)

    def kidnap(self, campaign, i, anywhere=False):
        """(case, pose, scan ranges, extra record fields) of trial i; deterministic."""
        rng = self.rng("random" if campaign == "mcl" else campaign, i)
        if anywhere and campaign in ("random", "mcl"):
            pose = random_free_pose(self.gridmap, rng, clearance=ROBOT_RADIUS + 0.1)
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
                # covered and adversarial stay within 8 m: beyond, small objects are lost to
                # distance (A's fire alarm), which would hide what the cover does
                far = self.distance if campaign in ("random", "mcl") else (
                    self.distance[0], min(8.0, self.distance[1]))
                pose, extra = sample_in_view(rng, sim, self.gridmap, case, far), {}
        ranges = case.world.laser.scan(case.world.segments, pose, rng)
        return case, pose, ranges, extra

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
        latency, views, turned, in_view = 0.0, 0, 0.0, False
        while True:
            views += 1
            truth = sim.robot.pose
            # what the camera looks at: any trigger partly in the picture is a right answer
            seen = triggers_in_view(sim.renderer, case.world, truth, threshold=0.01)
            in_view = in_view or self._in_view(sim, case, seen, truth)
            result = recoverer.recover(sim.image(), self.scan(ranges))
            latency += result.timings["total"]
            if result.status == NEEDS_SECOND:
                result, room_latency = self._second_sighting(sim, recoverer, result)
                latency += room_latency
                truth = sim.robot.pose  # where the second frame was taken
            if result.ok or not anywhere or turned + 1e-6 >= 2 * math.pi:
                break
            # the node retries a view with a trigger; one frame here, then turn a step
            step = min(SEARCH_STEP, 2 * math.pi - turned)
            self._turn(sim, step)
            turned += step
            ranges = sim.scan()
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
            "true_x": truth[0], "true_y": truth[1], "true_yaw": truth[2],
            "trigger_distance_m": (math.hypot(case.target.x - cx, case.target.y - cy)
                                   if case.target is not None else None),
            "in_view": in_view,
            "views": views,
            "weight": vote.weight if vote else None,
            "confidence": vote.confidence if vote else None,
            "objects_tested": (vote.tested if vote else 0) + len(rec.confirmations if rec else []),
            "est_x": result.pose.x if result.pose else None,
            "est_y": result.pose.y if result.pose else None,
            "est_yaw": result.pose.yaw if result.pose else None,
            "scan_agreement": result.scan_agreement, "reason": result.reason,
            "latency_s": latency,
            **{f"t_{k}": result.timings.get(k) for k in STAGES},
            "offset_m": None, "rotation_deg": None, **extra,
        }
        record.update(score(result, truth, true_places, (cx, cy), self.library))
        return record

    def _in_view(self, sim, case, seen, pose):
        """In the goal population: the case's trigger and objects in view (anywhere: some
        place's, within the campaigns' distance)."""
        if case.target is not None:
            return sees_case(sim.renderer, case, pose)
        return any(sees_case(sim.renderer, place_case(case.world, o.place), pose,
                             self.distance[1]) for o in seen if o.place)

    def _second_sighting(self, sim, recoverer, first):
        """The thesis's room model, as the node runs it: turn toward the room's second marker,
        then on by search steps until it is seen or a full turn is done; the rotation between
        the sightings from odometry. (result, latency)."""
        latency, rotation, step, result = 0.0, 0.0, first.turn, first
        while abs(rotation) + 1e-6 < 2 * math.pi and result.status == NEEDS_SECOND:
            yaw0 = sim.robot.odom[2]
            self._turn(sim, step)
            rotation += wrap(sim.robot.odom[2] - yaw0)
            result = recoverer.recover_second(first, sim.image(), rotation,
                                              self.scan(sim.scan()))
            latency += result.timings["total"]
            step = math.copysign(SEARCH_STEP, first.turn)
        return result, latency

    @staticmethod
    def _turn(sim, angle, dt=0.05):
        """Turn in place by `angle` (CCW > 0) at the node's search speed."""
        t, w = abs(angle) / SEARCH_SPEED, math.copysign(SEARCH_SPEED, angle)
        while t > 1e-9:
            sim.step(0.0, w, min(dt, t))
            t -= dt
        sim.step(0.0, 0.0, SETTLE_S)  # stopped, as the node waits: no motion blur in the frame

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
                   else mcl_outcome(est.pose, truth, self.world.bounds))
        return {"campaign": "mcl", "trial": i, "case": case.name, "true_place": case.place or "",
                "true_x": pose[0], "true_y": pose[1], "true_yaw": pose[2],
                "mcl_outcome": outcome, "mcl_time_s": settled_at if settled_at is not None else t,
                "mcl_updates": loc.updates, "mcl_compute_s": compute,
                "mcl_position_error_m": math.hypot(est.pose[0] - truth[0], est.pose[1] - truth[1])
                if est is not None else None,
                "mcl_heading_error_deg": (angle_deg(est.pose[2] - truth[2])
                                          if est is not None else None)}
