"""The whole user path on a real SLAM map: map -> `mark` -> `world` -> `evaluate --map`.

Candidates stand for what a user would list: a spot about every SPACING_M metres along every
straight stretch of the traced walls that can hold a trigger and an object (mapworld.wall_spots:
a SLAM wall is jagged, so its traced segments are short but its straight stretches are not),
facing the floor, MARKER_Z high; each with two objects of its own and one shared with the
previous candidate (so places are alike, as real ones are), as many of them as fit beside the
trigger, the group centred on the spot; where only one fits, the next hangs above the trigger
(a `layout` entry), as a user with a short wall would hang it, so that no place rests on one
picture; all pictures are drawn by `world`. The planner marks
from the largest room's seed; the evaluation kidnaps the robot in front of each place within
the distances the plan recorded for it (random campaign; with --anywhere at any free pose,
turning to search) and localizes against the map itself.

    python3 bench/slam_building.py MAP.yaml --out DIR [--trials 40] [--seeds 1 2 3]
        [--fov MIN,MAX] [--angle DEG] [--anywhere] [--jobs 1] [--triggers 1]
    python3 bench/slam_building.py --willow willow-full.pgm --out DIR ...

--willow: Willow Garage's map from ros-simulation/stage_ros (world/willow-full.pgm, BSD; kept
out of this repository): `git --git-dir /work/.mirror/ros-simulation+stage_ros/repo show
HEAD:world/willow-full.pgm > willow-full.pgm`, or from GitHub. 540 x 587 px for 54.0 x 58.7 m
(willow-erratic.world's floorplan size), so 0.1 m per pixel. It is a probability image, not a
trinary map_saver one: unknown is grey 206 (p = 0.19), walls are every shade darker, free space
white. The bench writes DIR/willow.pgm upsampled to 0.05 m (the cell size gmapping gives) and
DIR/willow.yaml with free_thresh 0.1 and occupied_thresh 0.2, so that every pixel darker than
unknown is an obstacle (at map_server's default 0.65 the grey walls are unknown: the scan check
then finds 35 % of the laser's beams off the map, on walls `world` made of unknown regions).

Real map_saver maps the package was not tuned on (README, "Real SLAM maps never used while
designing"): maps/turtlebot3_waffle_pi/map.yaml and map.pgm of
aws-robotics/aws-robomaker-small-house-world and aws-robotics/aws-robomaker-bookstore-world, and
maps/002/map.yaml of aws-robotics/aws-robomaker-small-warehouse-world (MIT-0), passed as MAP.yaml
as they are.

Prints the planner's figures and one row per seed.
"""
import argparse
import dataclasses
import json
import math
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import yaml

from kidnap_recovery import cli
from kidnap_recovery.detectability import Detectability
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.library import Library
from kidnap_recovery.matching import ObjectMatcher
from kidnap_recovery.mapworld import (OBJECT_GAP_M, WALL_END_MARGIN_M, MapWorldError,
                                      layout_along_wall, overhang, rooms_from, trace_walls,
                                      wall_at, wall_spots)

SPACING_M = 3.0
TRIGGER = (0.3, 0.6)
MARKER_Z = 0.8
OBJECT_SIZES = ((0.3, 0.4), (0.4, 0.5), (0.3, 0.3), (0.35, 0.45))
# a trigger and one object side by side (mapworld's layout rule)
MIN_WALL_M = TRIGGER[0] + OBJECT_GAP_M + min(w for w, _ in OBJECT_SIZES) + 2 * WALL_END_MARGIN_M


def trigger_ids(n):
    """The ids of n trigger designs: the shipped "trigger" first (one design: as before)."""
    return ["trigger"] + [f"trigger_{i}" for i in range(2, n + 1)]


def candidates(grid, triggers=1):
    walls = trace_walls(grid)
    ids = trigger_ids(triggers)
    spec, objects, shared = {}, {}, None
    for k, spot in enumerate(wall_spots(grid, walls, SPACING_M, MIN_WALL_M)):
        own = [f"obj_{k}_{i}" for i in range(2)]
        sizes = {o: OBJECT_SIZES[(k + i) % len(OBJECT_SIZES)] for i, o in enumerate(own)}
        if shared is not None:
            sizes[shared] = (objects[shared]["width"], objects[shared]["height"])
        beside = list(sizes)  # as many of its objects as fit beside the trigger, its own first
        while beside and not fits(walls, spot, [sizes[o][0] for o in beside]):
            beside.pop()
        if not beside:
            continue
        x, y = centred(spot, [sizes[o][0] for o in beside])
        for o in own:
            objects[o] = {"width": sizes[o][0], "height": sizes[o][1]}
        marker = {"x": x, "y": y, "z": MARKER_Z, "yaw": round(spot.yaw, 4)}
        spec[f"P{k}"] = {"kind": "hallway", "objects": beside, "trigger": ids[k % len(ids)],
                         "marker": marker}
        above = next((o for o in sizes if o not in beside), None)
        if len(beside) == 1 and above is not None and fits_above(walls, marker, sizes[above][0]):
            # a wall too short for a second picture beside the trigger takes it above the trigger
            # (not a third: a picture up there is out of frame within about 3.4 m, and a place
            # in a shallow alcove would be lost for it)
            spec[f"P{k}"]["objects"] = beside + [above]
            spec[f"P{k}"]["layout"] = {above: dict(marker, z=round(
                MARKER_Z + TRIGGER[1] / 2 + OBJECT_GAP_M + sizes[above][1] / 2, 3))}
        shared = own[0]
    return {"name": os.path.splitext(os.path.basename(grid.source))[0],
            "triggers": {t: {"width": TRIGGER[0], "height": TRIGGER[1]} for t in ids},
            "fiducials": {f"fiducial_{i}": {"width": 0.3, "height": 0.3} for i in range(2, 12)},
            "objects": objects, "candidates": spec}


def fits(walls, spot, widths):
    x, y = centred(spot, widths)
    try:
        wall = wall_at(walls.segments, x, y, spot.yaw, "", "")
    except MapWorldError:  # centred onto a jog of the stretch, no straight wall under it
        return False
    return layout_along_wall(wall, TRIGGER[0], widths) is not None


def fits_above(walls, marker, width):
    """Whether a picture `width` wide centred above the marker stays on its straight wall."""
    wall = wall_at(walls.segments, marker["x"], marker["y"], marker["yaw"], "", "")
    return overhang(wall, width) is None


def centred(spot, widths):
    """The marker's point that centres it and its objects (laid out as `world` does) on the
    spot, kept on the spot's straight wall."""
    free = dataclasses.replace(spot, left=math.inf, right=math.inf)
    offsets = layout_along_wall(free, TRIGGER[0], widths)
    lo = min([-TRIGGER[0] / 2] + [o - w / 2 for o, w in zip(offsets, widths)])
    hi = max([TRIGGER[0] / 2] + [o + w / 2 for o, w in zip(offsets, widths)])
    margin = WALL_END_MARGIN_M
    shift = float(np.clip(-(lo + hi) / 2, -spot.left + margin - lo, spot.right - margin - hi))
    x, y = np.array([spot.x, spot.y]) + shift * spot.along
    # as the candidates file writes it: fits() must judge the point `world` will hang it at
    return round(float(x), 3), round(float(y), 3)


def run(argv):
    code = cli.main(argv)
    if code != 0:
        raise SystemExit(f"{' '.join(argv)}: exit {code}")


def willow_map(pgm, out_dir):
    """DIR/willow.yaml (and .pgm) from stage_ros's willow-full.pgm (the module's notes)."""
    import cv2

    image = cv2.imread(pgm, cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise SystemExit(f"{pgm}: cannot read the image")
    cv2.imwrite(os.path.join(out_dir, "willow.pgm"),
                cv2.resize(image, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST))
    path = os.path.join(out_dir, "willow.yaml")
    with open(path, "w") as f:
        yaml.safe_dump({"image": "willow.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0],
                        "negate": 0, "occupied_thresh": 0.2, "free_thresh": 0.1}, f)
    return path


def measure_detectability(path):
    """The library's detectability model, measured and cached beside it once, before the seeds'
    evaluations: each would otherwise measure it for itself, as none finds a cache (Willow's 347
    objects, about 2.9 CPU-s each: 17 CPU-minutes per evaluation)."""
    library = Library.load(path)
    Detectability.for_library(library, ObjectMatcher(library))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("map", nargs="?", help="map_server YAML")
    ap.add_argument("--willow", metavar="PGM", help="stage_ros's willow-full.pgm instead of a map")
    ap.add_argument("--out", required=True, help="folder for the candidates, library, world")
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--anywhere", action="store_true", help="evaluate --anywhere")
    ap.add_argument("--jobs", type=int, default=1, help="seeds evaluated at once")
    ap.add_argument("--triggers", type=int, default=1,
                    help="trigger designs, given to the wall spots in turn (default 1): each is "
                         "its own branch of places (thesis §3.1.4), so a vote weighs fewer")
    ap.add_argument("--fov", help="the planner's MIN,MAX (m), which the random campaign "
                                  "then samples; default 2,10, with --anywhere 1.8,12")
    ap.add_argument("--angle", help="the planner's angle limit (degrees); default mark's: the "
                                    "trigger detector's (matching.TRIGGER_MAX_OFF_AXIS_DEG)")
    args = ap.parse_args()
    if (args.map is None) == (args.willow is None):
        ap.error("give a map YAML or --willow PGM")
    fov = args.fov or ("1.8,12" if args.anywhere else "2,10")
    os.makedirs(args.out, exist_ok=True)
    map_path = args.map or willow_map(args.willow, args.out)
    grid = GridMap.load(map_path)
    cands = os.path.join(args.out, "candidates.yaml")
    with open(cands, "w") as f:
        yaml.safe_dump(candidates(grid, args.triggers), f, sort_keys=False)
    start = next(iter(rooms_from(grid, trace_walls(grid).free).values()))
    marked = os.path.join(args.out, "marked.yaml")
    run(["mark", "--map", map_path, "--candidates", cands, "--fov", fov,
         *(["--angle", args.angle] if args.angle else []), "--start", f"{start[0]},{start[1]}",
         "-o", marked,
         "--plot", os.path.join(args.out, "marking.png")])
    world = os.path.join(args.out, "world.yaml")
    run(["world", "--map", map_path, "--library", marked, "-o", world])
    library = os.path.join(args.out, "world_library.yaml")
    measure_detectability(library)
    outs = [os.path.join(args.out, f"eval_{seed}") for seed in args.seeds]
    commands = [["evaluate", "--world", world, "--library", library, "--map", map_path,
                 "--trials", str(args.trials), "--seed", str(seed), "--out", out]
                + (["--anywhere"] if args.anywhere else []) for seed, out in zip(args.seeds, outs)]
    for c in commands:
        print("kidnap_recovery " + " ".join(c), flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(run, commands))
    print("| seed | trials | recovered | recognised | confidently wrong | wrong places | "
          "position error mean (m) | heading error mean (°) | distances sampled (m) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for seed, out in zip(args.seeds, outs):
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)["campaigns"]["random"]
        pos, head = s["position_error_m"]["mean"], s["heading_error_deg"]["mean"]
        d = s["distance_sampled_m"]
        band = "anywhere" if d is None else f"{d['min']:.2f}-{d['max']:.2f}"
        print(f"| {seed} | {s['trials']} | {s['recovery_rate']:.1%} | "
              f"{s['recognition_rate']:.1%} | {s['confidently_wrong']} | {s['wrong_places']} | "
              f"{pos if pos is None else f'{pos:.3f}'} | "
              f"{head if head is None else f'{head:.2f}'} | {band} |")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
