"""The survey (issue 20) in Broun Hall: accuracy against the drive's length, its cost, and the
evaluation's recovery figures with the surveyed library.

Per seed: the simulator records two laps of config/broun_hall/route.yaml (about 6.5 minutes,
2 frames a second, localized by the built-in localizer) into a bag; the survey starts from the
library with every pose moved 0.3 m and turned 5 degrees and reads the bag once, twice over:
with the localizer's poses refined by each frame's scan on the map (what a user gets) and with
the simulator's true poses (what the survey itself adds). After 1, 2 and 5 minutes of the bag:
the markers' and objects' errors against the world (mean and max over those surveyed) and the
survey's time per minute of bag. Then `kidnap_recovery evaluate` (random campaign) with the
shipped library (the world's truth: a perfect tape measure), a tape-measure library 5 cm / 2
degrees off, and the 5-minute survey. Prints markdown tables: mean and min-max over seeds.

    nice -n 10 python3 bench/survey.py [--seeds 0 1] [--trials 60] [--minutes 1 2 5]
                                       [--out DIR] [--no-evaluate]
"""
import argparse
import math
import os
import sys
import tempfile
import time
from types import SimpleNamespace

import numpy as np
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from kidnap_recovery.cli import main as cli  # noqa: E402
from kidnap_recovery.evaluation.campaigns import mcl_params  # noqa: E402
from kidnap_recovery.gridmap import GridMap  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402
from kidnap_recovery.pose2d import wrap  # noqa: E402
from kidnap_recovery.ros.bag import read_frames, record  # noqa: E402
from kidnap_recovery.sim.drive import Route  # noqa: E402
from kidnap_recovery.sim.world import World  # noqa: E402
from kidnap_recovery.survey import Surveyor, perturbed_library, surveyed_library, \
    world_truth  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CONFIG = os.path.join(ROOT, "config", "broun_hall")
WORLD = os.path.join(CONFIG, "world.yaml")
MAP = os.path.join(CONFIG, "map.yaml")
LIBRARY = os.path.join(CONFIG, "library.yaml")
ROUTE = os.path.join(CONFIG, "route.yaml")
MARKERS = ("marker", "second_marker")


def two_laps(out_dir):
    with open(ROUTE) as f:
        route = yaml.safe_load(f)
    route["waypoints"] = route["waypoints"] * 2
    path = os.path.join(out_dir, "route_two_laps.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(route, f)
    return Route.load(path)


def errors(result, truth):
    """{"marker": [(m, deg)...], "object": [...]} of everything surveyed."""
    out = {"marker": [], "object": []}
    for (place, key), e in result.estimates.items():
        if e.surveyed and (place, key) in truth:
            x, y, z, yaw = truth[(place, key)]
            out["marker" if key in MARKERS else "object"].append(
                (math.hypot(e.pose[0] - x, e.pose[1] - y),
                 abs(math.degrees(wrap(e.pose[3] - yaw)))))
    return out


def survey_seed(seed, minutes, out_dir, lib, truth, grid, world):
    bag = os.path.join(out_dir, f"drive_seed{seed}.bag")
    t0 = time.perf_counter()
    summary = record(world, two_laps(out_dir), bag, camera_hz=2.0, compressed=True, seed=seed,
                     localizer_config=mcl_params()[0])
    print(f"seed {seed}: recorded {summary.frames} frames in {time.perf_counter() - t0:.0f} s",
          file=sys.stderr)
    start = perturbed_library(lib, 0.3, math.radians(5.0), seed=seed)
    surveyors = {"localizer + scan": Surveyor(start, gridmap=grid), "truth": Surveyor(start)}
    cost = {k: 0.0 for k in surveyors}
    rows, first, pending = [], None, sorted(minutes)
    frames = read_frames(bag)
    for frame in frames:
        first = frame.stamp if first is None else first
        while pending and frame.stamp - first > 60 * pending[0]:
            rows += snapshot(seed, pending.pop(0), surveyors, cost, truth, out_dir, start)
        if not pending:
            break
        for name, sv in surveyors.items():
            f = frame if name != "truth" else SimpleNamespace(
                **{**vars(frame), "robot_pose": frame.truth_pose, "robot_covariance": None})
            t = time.perf_counter()
            sv.add(f)
            cost[name] += time.perf_counter() - t
    frames.close()
    for m in pending:  # a drive shorter than asked: its whole length
        rows += snapshot(seed, m, surveyors, cost, truth, out_dir, start)
    return rows


def snapshot(seed, minutes, surveyors, cost, truth, out_dir, start):
    rows = []
    for name, sv in surveyors.items():
        result = sv.result()
        err = errors(result, truth)
        rows.append({"seed": seed, "minutes": minutes, "poses": name,
                     "markers": len(err["marker"]), "objects": len(err["object"]),
                     "marker_m": [e[0] for e in err["marker"]],
                     "marker_deg": [e[1] for e in err["marker"]],
                     "object_m": [e[0] for e in err["object"]],
                     "object_deg": [e[1] for e in err["object"]],
                     "s_per_min": cost[name] / minutes})
        if name != "truth":
            path = os.path.join(out_dir, f"surveyed_seed{seed}_{minutes}min.yaml")
            surveyed_library(start, result).save(path)
    return rows


def _agg(values, fn):
    return fn(values) if values else float("nan")


def accuracy_table(rows, minutes):
    print("| drive | poses | markers surveyed | marker error mean / max (cm) | marker yaw mean / "
          "max (°) | objects surveyed | object error mean / max (cm) | object yaw mean / max (°) "
          "| survey s per bag minute |")
    print("|---|---|---|---|---|---|---|---|---|")
    for m in minutes:
        for poses in ("localizer + scan", "truth"):
            rs = [r for r in rows if r["minutes"] == m and r["poses"] == poses]
            if not rs:
                continue

            def cell(key, scale):
                means = [scale * _agg(r[key], np.mean) for r in rs]
                maxes = [scale * _agg(r[key], np.max) for r in rs]
                return (f"{np.mean(means):.1f} ({min(means):.1f}–{max(means):.1f}) / "
                        f"{np.mean(maxes):.1f} ({min(maxes):.1f}–{max(maxes):.1f})")

            counts = [r["markers"] for r in rs]
            objs = [r["objects"] for r in rs]
            cost = [r["s_per_min"] for r in rs]
            print(f"| {m} min | {poses} | {min(counts)}–{max(counts)} of 7 | "
                  f"{cell('marker_m', 100)} | {cell('marker_deg', 1)} | {min(objs)}–{max(objs)} "
                  f"of 16 | {cell('object_m', 100)} | {cell('object_deg', 1)} | "
                  f"{np.mean(cost):.0f} ({min(cost):.0f}–{max(cost):.0f}) |")


def evaluate(seeds, trials, out_dir, lib, longest):
    libraries = {"shipped (the world's truth)": lambda s: LIBRARY}

    def tape(s):
        path = os.path.join(out_dir, f"tape_seed{s}.yaml")
        perturbed_library(lib, 0.05, math.radians(2.0), seed=100 + s).save(path)
        return path
    libraries["tape measure, 5 cm / 2° off"] = tape
    libraries[f"surveyed ({longest} min drive)"] = (
        lambda s: os.path.join(out_dir, f"surveyed_seed{s}_{longest}min.yaml"))
    print("\n| library | recovered (%) | wrong place (%) | position error mean (cm) | "
          "heading error mean (°) | marker-only position error mean (cm) |")
    print("|---|---|---|---|---|---|")
    for k, (name, path_of) in enumerate(libraries.items()):
        summaries = []
        for s in seeds:
            d = os.path.join(out_dir, f"eval_library{k}_seed{s}")
            code = cli(["evaluate", "--world", WORLD, "--library", path_of(s), "--trials",
                        str(trials), "--seed", str(s), "--out", d])
            if code not in (0, 1):
                raise SystemExit(f"evaluate failed ({code}) on {path_of(s)}")
            with open(os.path.join(d, "summary.json")) as f:
                summaries.append(yaml.safe_load(f))

        def cell(get, scale):
            v = [scale * get(x) for x in summaries]
            return f"{np.mean(v):.1f} ({min(v):.1f}–{max(v):.1f})"
        print(f"| {name} | {cell(lambda x: x['recovery_rate'], 100)} | "
              f"{cell(lambda x: x['wrong_place_rate'], 100)} | "
              f"{cell(lambda x: x['position_error_m']['mean'], 100)} | "
              f"{cell(lambda x: x['heading_error_deg']['mean'], 1)} | "
              f"{cell(lambda x: x['marker_position_error_m']['mean'], 100)} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--minutes", type=float, nargs="+", default=[1, 2, 5])
    ap.add_argument("--trials", type=int, default=60)
    ap.add_argument("--out", help="keep the bags, libraries and evaluations here")
    ap.add_argument("--no-evaluate", action="store_true")
    args = ap.parse_args()
    out_dir = args.out or tempfile.mkdtemp(prefix="kr_bench_survey_")
    os.makedirs(out_dir, exist_ok=True)
    world, lib = World.load(WORLD), Library.load(LIBRARY)
    truth, grid = world_truth(world, lib), GridMap.load(MAP)
    rows = []
    for seed in args.seeds:
        rows += survey_seed(seed, args.minutes, out_dir, lib, truth, grid, world)
    print(f"Seeds {' '.join(map(str, args.seeds))}; mean (min–max over seeds) of each seed's "
          "mean and max; start: every pose 0.3 m / 5° off\n")
    accuracy_table(rows, sorted(args.minutes))
    if not args.no_evaluate:
        evaluate(args.seeds, args.trials, out_dir, lib, max(args.minutes))
    print(f"\n(files in {out_dir})", file=sys.stderr)


if __name__ == "__main__":
    main()
