"""The whole user path on a real SLAM map: map -> `mark` -> `world` -> `evaluate --map`.

Candidates stand for what a user would list: one per traced wall segment at least LONG_WALL_M
long and SPACING_M from the others (its middle, facing the free side, 1.2 m high), each with two
objects of its own and one shared with the previous candidate (so places are alike, as real
ones are); all pictures are drawn by `world`. The planner marks from the largest room's seed; the evaluation kidnaps the robot in
front of each place (random campaign; with --anywhere at any free pose, turning to search) and
localizes against the map itself.

    python3 bench/slam_building.py MAP.yaml --out DIR [--trials 40] [--seeds 1 2 3]
        [--fov 2,10] [--angle 50] [--anywhere]

Prints the planner's figures and one row per seed (recognition, wrong places, position error).
"""
import argparse
import json
import math
import os

import numpy as np
import yaml

from kidnap_recovery import cli
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.mapworld import rooms_from, trace_walls

LONG_WALL_M = 1.2
SPACING_M = 3.0
OBJECT_SIZES = ((0.3, 0.4), (0.4, 0.5), (0.25, 0.3), (0.35, 0.45))


def candidates(grid):
    walls = trace_walls(grid)
    spec, objects, shared = {}, {}, None
    for x1, y1, x2, y2 in walls.segments:
        length = math.hypot(x2 - x1, y2 - y1)
        if length < LONG_WALL_M:
            continue
        mx, my = (x1 + x2) / 2, (y1 + y2) / 2
        if any(math.hypot(mx - m["marker"]["x"], my - m["marker"]["y"]) < SPACING_M
               for m in spec.values()):
            continue
        nx, ny = -(y2 - y1) / length, (x2 - x1) / length
        r, c = grid.world_to_cell(mx + 0.3 * nx, my + 0.3 * ny)
        if not (grid.inside(r, c) and walls.free[r, c]):
            nx, ny = -nx, -ny
        k = len(spec)
        own = [f"obj_{k}_{i}" for i in range(2)]
        for i, o in enumerate(own):
            w, h = OBJECT_SIZES[(k + i) % len(OBJECT_SIZES)]
            objects[o] = {"width": w, "height": h}
        spec[f"P{k}"] = {"kind": "hallway", "objects": own + ([shared] if shared else []),
                         "marker": {"x": round(float(mx), 3), "y": round(float(my), 3),
                                    "z": 1.2, "yaw": round(math.atan2(ny, nx), 4)}}
        shared = own[0]
    return {"name": os.path.splitext(os.path.basename(grid.source))[0],
            "triggers": {"trigger": {"width": 0.3, "height": 0.6}},
            "fiducials": {f"fiducial_{i}": {"width": 0.3, "height": 0.3} for i in range(2, 12)},
            "objects": objects, "candidates": spec}


def run(argv):
    code = cli.main(argv)
    if code != 0:
        raise SystemExit(f"{' '.join(argv)}: exit {code}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("map", help="map_server YAML")
    ap.add_argument("--out", required=True, help="folder for the candidates, library, world")
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--fov", default="2,10")
    ap.add_argument("--anywhere", action="store_true", help="evaluate --anywhere")
    ap.add_argument("--angle", default="50",
                    help="degrees: the evaluation's own off-axis limit (views.MAX_OFF_AXIS); a "
                         "place accepted at 60 may have no pose the evaluation counts as seeing it")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    grid = GridMap.load(args.map)
    cands = os.path.join(args.out, "candidates.yaml")
    with open(cands, "w") as f:
        yaml.safe_dump(candidates(grid), f, sort_keys=False)
    start = next(iter(rooms_from(grid, trace_walls(grid).free).values()))
    marked = os.path.join(args.out, "marked.yaml")
    run(["mark", "--map", args.map, "--candidates", cands, "--fov", args.fov, "--angle",
         args.angle, "--start", f"{start[0]},{start[1]}", "-o", marked,
         "--plot", os.path.join(args.out, "marking.png")])
    world = os.path.join(args.out, "world.yaml")
    run(["world", "--map", args.map, "--library", marked, "-o", world])
    library = os.path.join(args.out, "world_library.yaml")
    print("| seed | trials | recognised | wrong place | position error mean (m) | "
          "heading error mean (°) |")
    print("|---|---:|---:|---:|---:|---:|")
    for seed in args.seeds:
        out = os.path.join(args.out, f"eval_{seed}")
        run(["evaluate", "--world", world, "--library", library, "--map", args.map,
             "--trials", str(args.trials), "--seed", str(seed), "--out", out, "--json"]
            + (["--anywhere"] if args.anywhere else []))
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        pos, head = s["position_error_m"]["mean"], s.get("heading_error_deg", {}).get("mean")
        print(f"| {seed} | {s['trials']} | {s['recognition_rate']:.1%} | "
              f"{s['wrong_place_rate']:.1%} | {pos if pos is None else f'{pos:.3f}'} | "
              f"{head if head is None else f'{head:.2f}'} |")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
