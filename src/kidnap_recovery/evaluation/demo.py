"""The scripted demo's kidnaps (ros/kidnap_demo.py), in any world.

A world may list them (`robot.kidnaps`, docs/world_format.md); otherwise two are drawn from it,
as a person would carry the robot: once to a free spot facing away from every trigger, so that
the robot must turn to find one (a place it can recognise lies at least AWAY_DEG from where it
faces, within SEEN_WITHIN_M), and once to a spot facing a place, FACING_M from its trigger.
"""
import math

import numpy as np

from ..errors import InputError
from ..footprint import ROBOT_RADIUS
from ..pose2d import wrap
from ..sim.robot import random_free_pose
from ..sim.simulation import Simulation
from .views import free_pose, place_case, sample_in_view, sees_case, triggers_in_view

HEADINGS = 36  # headings tried at a spot (every 10°)
AWAY_DEG = 90.0
SEEN_WITHIN_M = 8.0
FACING_M = (3.0, 6.0)
NOT_IN_VIEW = 0.05  # share of a trigger in the frame that the detector could already use
TRIES = 300


class DemoError(InputError):
    pass


def demo_kidnaps(world, gridmap=None, seed=0):
    """[(label, (x, y, yaw))]: the world's `robot.kidnaps`, checked to stand on its floor, or
    the two drawn from it (module docstring; deterministic for a seed, None: a fresh one).
    gridmap: the map the robot localizes against, whose floor they land on (default the
    world's own)."""
    sim = Simulation(world, seed=0, effects=False, gridmap=gridmap)
    if world.kidnaps:
        for i, (_, (x, y, _)) in enumerate(world.kidnaps):
            if not free_pose(sim, sim.gridmap, x, y):
                raise DemoError(f"{world.source}: robot.kidnaps[{i}]: ({x:g}, {y:g}) is not "
                                f"free floor at least {ROBOT_RADIUS + 0.05:g} m from any wall")
        return list(world.kidnaps)
    cases = [place_case(world, o.place) for o in world.objects
             if o.label == "trigger" and o.place is not None]
    if not cases:
        raise DemoError(f"{world.source}: no place's trigger hangs in the world to recover by")
    rng = np.random.default_rng(seed)
    away = _facing_away(rng, sim, cases)
    case = cases[int(rng.integers(len(cases)))]
    facing = sample_in_view(rng, sim, sim.gridmap, case, FACING_M)
    d = math.hypot(facing[0] - case.target.x, facing[1] - case.target.y)
    return [away, (f"kidnapped {d:.1f} m in front of place {case.place}'s trigger", facing)]


def _facing_away(rng, sim, cases):
    headings = np.linspace(-math.pi, math.pi, HEADINGS, endpoint=False)
    for _ in range(TRIES):
        x, y, _ = random_free_pose(sim.gridmap, rng, clearance=ROBOT_RADIUS + 0.1)
        # the cheaper test first: a spot where every heading shows a trigger is passed over
        # before its places' views are worked out
        blind = [a for a in headings
                 if not triggers_in_view(sim.renderer, (x, y, a), NOT_IN_VIEW)]
        if not blind:
            continue
        seeing = [a for a in headings if any(
            sees_case(sim.renderer, c, (x, y, a), SEEN_WITHIN_M) for c in cases)]
        if not seeing:
            continue
        yaw = max(blind, key=lambda a: min(abs(wrap(a - s)) for s in seeing))
        if min(abs(wrap(yaw - s)) for s in seeing) >= math.radians(AWAY_DEG):
            return (f"kidnapped to ({x:.1f}, {y:.1f}), facing away from every trigger",
                    (float(x), float(y), float(wrap(yaw))))
    raise DemoError(f"{sim.world.source}: no free spot found (of {TRIES}) from which a place "
                    f"is in view within {SEEN_WITHIN_M:g} m only after a turn of "
                    f"{AWAY_DEG:g}° or more")
