#!/usr/bin/env python3
"""Pose accuracy of the thesis model and PnP against distance and off-axis angle.

Simulated C920 (1280x720) on a TurtleBot mount (camera 0.45 m high) looking at the 0.30 x 0.60 m
trigger centred 1.2 m high. The robot stands `d` from the marker at `off-axis` degrees from its
normal (off the hallway's centre line by d·sin), heading at the marker ± 5° (uniform). 60 matched
points on the marker, those inside the frame kept, each with Gaussian pixel noise (σ 0.5 px); the
homography and corners are fitted to the noisy points as the matcher does. The thesis model uses
config/broun_hall/calibration.yaml. Errors are means over the trials; "in 95 %" is the share of
trials whose (x, y, yaw) error lies inside the estimate's own 95 % covariance ellipsoid.

    python3 bench/pose_accuracy.py [--trials N] [--noise PX] [--seed S]
"""
import argparse
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from kidnap_recovery.calibration import ThesisCalibration  # noqa: E402
from kidnap_recovery.camera import CameraModel, CameraMount  # noqa: E402
from kidnap_recovery.geometry import (PoseError, SecondSighting, estimate_pose,  # noqa: E402
                                      synthetic_detection, wrap)
from kidnap_recovery.library import MarkerPose, Pattern, Place  # noqa: E402

CHI2_3_95 = 7.815
DISTANCES = (2, 4, 6, 8, 10, 12, 14)
OFF_AXIS = (0, 10, 20, 30)
MODELS = ("thesis", "pnp")


def trial(rng, d, off_deg, cam, mount, place, pattern, cal, noise):
    m = place.marker
    a = m.yaw + math.radians(off_deg) * rng.choice((-1, 1))
    x, y = m.x + d * math.cos(a), m.y + d * math.sin(a)
    yaw = wrap(math.atan2(m.y - y, m.x - x) + math.radians(rng.uniform(-5, 5)))
    pts = rng.uniform([0, 0], [300, 600], (60, 2))
    det = synthetic_detection(m, pattern, (x, y, yaw), cam, mount, pts, (300, 600), noise, rng)
    cx, cy = x + mount.x * math.cos(yaw), y + mount.x * math.sin(yaw)
    true_d = math.hypot(m.x - cx, m.y - cy)
    out = {}
    for model in MODELS:
        t0 = time.perf_counter()
        try:
            est = estimate_pose(place, det, pattern, cam, mount, model, cal, sigma_px=noise)
        except PoseError:
            out[model] = None
            continue
        e = np.array([est.x - x, est.y - y, wrap(est.yaw - yaw)])
        cov = np.array(est.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        out[model] = (abs(est.distance - true_d) / true_d * 100, math.hypot(e[0], e[1]),
                      math.degrees(abs(e[2])), float(e @ np.linalg.solve(cov, e)) < CHI2_3_95,
                      time.perf_counter() - t0)
    return out


def room_trial(rng, cam, mount, place, trigger, room_marker, cal, noise):
    """A robot in room F: sees the trigger, turns to the second marker (the pose sought)."""
    m1, m2 = place.marker, place.second_marker
    x, y = rng.uniform(23.0, 25.0), rng.uniform(10.0, 12.5)
    yaw1 = math.atan2(m1.y - y, m1.x - x) + math.radians(rng.uniform(-5, 5))
    yaw2 = math.atan2(m2.y - y, m2.x - x) + math.radians(rng.uniform(-5, 5))
    pts = rng.uniform([0, 0], [300, 600], (60, 2))
    det1 = synthetic_detection(m1, trigger, (x, y, yaw1), cam, mount, pts, (300, 600), noise, rng)
    det2 = synthetic_detection(m2, room_marker, (x, y, yaw2), cam, mount, pts / [1, 2],
                               (300, 300), noise, rng)
    out = {}
    for model in MODELS:
        try:
            if model == "pnp":  # the trigger alone, at the first sighting
                est, truth = estimate_pose(place, det1, trigger, cam, mount, model, cal,
                                           sigma_px=noise), yaw1
            else:  # both markers; the pose at the second sighting
                est, truth = estimate_pose(place, det1, trigger, cam, mount, model, cal,
                                           SecondSighting(det2, room_marker, wrap(yaw2 - yaw1)),
                                           noise), yaw2
        except PoseError:
            out[model] = None
            continue
        out[model] = (math.hypot(est.x - x, est.y - y), math.degrees(abs(wrap(est.yaw - truth))))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=30)
    ap.add_argument("--noise", type=float, default=0.5, help="pixel noise σ (px)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    cam, mount = CameraModel.from_sensor_geometry(), CameraMount()
    pattern = Pattern("trigger", 0.30, 0.60)
    place = Place("B", "trigger", "hallway", MarkerPose(29.95, 1.2, math.pi, 1.2), ())
    cal = ThesisCalibration.load(os.path.join(HERE, "..", "config", "broun_hall",
                                              "calibration.yaml"))
    print(f"Pose error, {args.trials} trials per row, σ = {args.noise} px, seed {args.seed} "
          "(means; dist = distance error %, pos = m, head = deg)\n")
    print("| d (m) | off-axis | off line (m) | thesis dist % | thesis pos | thesis head "
          "| thesis in 95 % | pnp dist % | pnp pos | pnp head | pnp in 95 % |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    totals = {m: [] for m in MODELS}
    on_line = {m: [] for m in MODELS}
    for d in DISTANCES:
        for off in OFF_AXIS:
            rows = [trial(rng, d, off, cam, mount, place, pattern, cal, args.noise)
                    for _ in range(args.trials)]
            cells = [f"{d}", f"{off}°", f"{d * math.sin(math.radians(off)):.2f}"]
            for model in MODELS:
                ok = [r[model] for r in rows if r[model] is not None]
                totals[model] += ok
                if off == 0:
                    on_line[model] += ok
                if not ok:
                    cells += ["fail"] * 4
                    continue
                a = np.array(ok, float)
                fails = len(rows) - len(ok)
                cells += [f"{a[:, 0].mean():.2f}", f"{a[:, 1].mean():.3f}",
                          f"{a[:, 2].mean():.2f}",
                          f"{100 * a[:, 3].mean():.0f} %" + (f" ({fails} fail)" if fails else "")]
            print("| " + " | ".join(cells) + " |")
    print()
    print("| model | rows | dist % | pos (m) | head (°) | max pos (m) | in 95 % | ms / estimate |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for label, sets in (("all", totals), ("on the centre line", on_line)):
        for model in MODELS:
            a = np.array(sets[model], float)
            print(f"| {model} | {label} | {a[:, 0].mean():.2f} | {a[:, 1].mean():.3f} | "
                  f"{a[:, 2].mean():.2f} | {a[:, 1].max():.2f} | {100 * a[:, 3].mean():.0f} % | "
                  f"{1000 * a[:, 4].mean():.1f} |")
    room = Place("F", "trigger", "room", MarkerPose(24.0, 15.0, -math.pi / 2, 1.2), (),
                 MarkerPose(20.5, 12.0, 0.0, 1.2))
    room_marker = Pattern("room_marker", 0.30, 0.30)
    rows = [room_trial(rng, cam, mount, room, pattern, room_marker, cal, args.noise)
            for _ in range(args.trials)]
    print(f"\nRoom F (trigger 2.5-5 m away, second marker 2.5-4.5 m), {args.trials} random "
          "poses:\n")
    print("| model | pos (m) | head (°) | max pos (m) | failures |")
    print("|---|---:|---:|---:|---:|")
    for model in MODELS:
        a = np.array([r[model] for r in rows if r[model] is not None], float)
        print(f"| {model} | {a[:, 0].mean():.3f} | {a[:, 1].mean():.2f} | {a[:, 0].max():.2f} | "
              f"{len(rows) - len(a)} |")
    print("\nThesis (real robot, Table 11): distance < 1 %, position 0.31 m mean, heading < 3.5°.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
