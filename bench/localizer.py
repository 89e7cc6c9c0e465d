"""Built-in localizer against the simulator's ground truth in config/broun_hall (no ROS).

Tracking: start 0.3 m and 5 degrees off with RViz's default covariance, drive 5 m, report the
error (goal: <= 5 cm and <= 1 degree). Global localization: particles uniform over free space,
a wall-avoiding wander until the filter settles, then whether it settled on the true pose or a
wrong one (the ring of hallways is symmetric under a half turn on purpose), with the updates
and time it took. Filter parameters: config/localizer.yaml; map: config/broun_hall/map.yaml.
Prints markdown tables.

    python3 bench/localizer.py [--tracking-runs N] [--global-runs N]
"""
import argparse
import dataclasses
import math
import os
import sys
import time

import numpy as np
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from kidnap_recovery.gridmap import GridMap  # noqa: E402
from kidnap_recovery.localizer import DEFAULT_COV, Localizer, LocalizerConfig  # noqa: E402
from kidnap_recovery.pose2d import compose, inverse, wrap  # noqa: E402
from kidnap_recovery.evaluation.scoring import mcl_outcome, symmetric_turns  # noqa: E402
from kidnap_recovery.sim.robot import Robot, random_free_pose, wander  # noqa: E402
from kidnap_recovery.sim.world import World  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
WORLD = os.path.join(ROOT, "config", "broun_hall", "world.yaml")
MAP = os.path.join(ROOT, "config", "broun_hall", "map.yaml")  # what the map server serves
PARAMS = os.path.join(ROOT, "config", "localizer.yaml")


class Run:
    """The simulated robot, its laser and a localizer, stepped one scan at a time."""

    def __init__(self, world, gridmap, config, start, seed):
        self.world, self.rng = world, np.random.default_rng(seed)
        self.robot = Robot(start, world.odometry, self.rng, world.max_v, world.max_w)
        self.laser = world.laser
        self.loc = Localizer(gridmap, config, np.random.default_rng(seed + 1000))
        self.dt = world.laser.scan_time
        self.ranges = None
        self.compute = 0.0  # seconds spent in the filter

    def step(self, v, w):
        self.robot.step(v, w, self.dt)
        self.ranges = self.laser.scan(self.world.segments, self.robot.pose, self.rng)
        lp = (self.laser.x, self.laser.y, self.laser.yaw)
        t0 = time.perf_counter()
        updated = self.loc.update(self.robot.odom, self.ranges, self.laser.angles, lp,
                                  self.laser.range_min, self.laser.range_max)
        est = self.loc.estimate() if updated else None
        self.compute += time.perf_counter() - t0
        return est

    def now(self, est):
        """The localizer's pose of the robot now (map -> odom -> base, as TF reads)."""
        return compose(compose(est.pose, inverse(self.loc.odom)), self.robot.odom)

    def error(self, est):
        """Position and heading error of the current pose."""
        now, truth = self.now(est), self.robot.pose
        return math.hypot(now[0] - truth[0], now[1] - truth[1]), abs(float(wrap(now[2] - truth[2])))


def tracking(world, gridmap, config, runs, distance=5.0, v=0.3):
    errs = []
    for seed in range(runs):
        start = world.start
        run = Run(world, gridmap, config, start, seed)
        off = math.radians(72 * seed)
        guess = (start[0] + 0.3 * math.cos(off), start[1] + 0.3 * math.sin(off),
                 start[2] + math.radians(5) * (1 if seed % 2 == 0 else -1))
        run.loc.set_pose(guess, DEFAULT_COV)
        est, driven, t = None, 0.0, 0.0
        while driven < distance:
            # a gentle S-curve down the hallway
            est = run.step(v, 0.15 * math.cos(0.5 * t)) or est
            driven += v * run.dt
            t += run.dt
        errs.append(run.error(est) + (run.loc.updates, run.compute))
    return np.array(errs)


def global_localization(world, gridmap, config, runs, max_time=90.0, settle=3):
    """Per run: outcome (true, twin, wrong, none), sim time to settle, updates, compute."""
    rows, turns = [], symmetric_turns(world)
    for seed in range(runs):
        start = random_free_pose(gridmap, np.random.default_rng(100 + seed), clearance=0.5)
        run = Run(world, gridmap, config, start, 100 + seed)
        run.loc.global_localization()
        t, streak, last, settled_at = 0.0, 0, None, None
        run.step(0.0, 0.0)
        while t < max_time:
            est = run.step(*wander(run.ranges, run.laser))
            t += run.dt
            if est is None:
                continue
            last = est
            streak = streak + 1 if est.settled else 0
            if streak >= settle:
                settled_at = t
                break
        outcome = ("none" if settled_at is None
                   else mcl_outcome(run.now(last), run.robot.pose, turns))
        rows.append((outcome, settled_at or t, run.loc.updates, run.compute))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tracking-runs", type=int, default=20)
    ap.add_argument("--global-runs", type=int, default=10)
    args = ap.parse_args()
    world = World.load(WORLD)
    gridmap = GridMap.load(MAP)
    with open(PARAMS) as f:
        config = LocalizerConfig.from_amcl_params(yaml.safe_load(f))

    e = tracking(world, gridmap, config, args.tracking_runs)
    print("## Tracking: 0.3 m / 5 deg off, RViz covariance, 5 m driven "
          f"({args.tracking_runs} runs)\n")
    print("| metric | mean | max | goal |\n|---|---|---|---|")
    print(f"| position error (cm) | {100 * e[:, 0].mean():.1f} | {100 * e[:, 0].max():.1f} "
          "| <= 5 |")
    print(f"| heading error (deg) | {math.degrees(e[:, 1].mean()):.2f} | "
          f"{math.degrees(e[:, 1].max()):.2f} | <= 1 |")
    print(f"| filter updates | {e[:, 2].mean():.0f} | {e[:, 2].max():.0f} | |")
    print(f"| compute per update (ms) | {1000 * (e[:, 3] / e[:, 2]).mean():.1f} | "
          f"{1000 * (e[:, 3] / e[:, 2]).max():.1f} | |")

    if args.global_runs < 1:
        return
    print(f"\n## Global localization in broun_hall ({args.global_runs} random starts, "
          "wandering up to 90 s until the filter settles)\n")
    print("Settled: heaviest cluster > 90 % of the weight, sd(x, y) < 0.22 m, sd(yaw) < 13 deg, "
          "3 updates running. True: within 0.5 m and 11 deg of the truth; twin: of its half-turn "
          "image (the ring looks the same turned about its centre).\n")
    print("| max particles | true | twin | other wrong | not settled | mean time to settle (s) "
          "| mean updates to settle | compute per update (ms) |")
    print("|---|---|---|---|---|---|---|---|")
    for n in (config.max_particles, 4 * config.max_particles):
        cfg = dataclasses.replace(config, max_particles=n)
        rows = global_localization(world, gridmap, cfg, args.global_runs)
        count = {k: sum(r[0] == k for r in rows) for k in ("true", "twin", "wrong", "none")}
        done = [r for r in rows if r[0] != "none"]
        t = f"{np.mean([r[1] for r in done]):.1f}" if done else "-"
        u = f"{np.mean([r[2] for r in done]):.0f}" if done else "-"
        ms = 1000 * sum(r[3] for r in rows) / sum(r[2] for r in rows)
        print(f"| {n} | {count['true']} | {count['twin']} | {count['wrong']} | {count['none']} "
              f"| {t} | {u} | {ms:.0f} |")


if __name__ == "__main__":
    main()
