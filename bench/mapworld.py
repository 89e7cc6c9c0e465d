"""`kidnap_recovery world` on a user's map, and the simulator's speed in the world it makes:
seconds to trace, boundary points traced and segments after simplification, camera frames per
second at 1280x720 and laser scans per second (bench/simulator.py's measures), one process.
Prints a markdown table row per map.

    python3 bench/mapworld.py MAP.yaml [MAP.yaml ...] [--seconds 3]

The README's figures: Willow Garage's willow-full.pgm from ros-simulation/stage_ros (BSD, kept
out of this repository: 540 x 587 px for 54.0 x 58.7 m, so 0.1 m/px; 206 is unknown: give its
YAML free_thresh 0.1), at 0.1 m and upsampled to 0.05 m (the cell size gmapping gives).
"""
import argparse
import os
import tempfile
import time

import numpy as np
import yaml

from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.mapworld import build
from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World
from simulator import free_poses, rate


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("maps", nargs="+", help="map_server YAML files")
    ap.add_argument("--seconds", type=float, default=3.0, help="per measurement")
    args = ap.parse_args()
    print("| map | cells | size (m) | world (s) | traced points | segments | frames/s 1280x720 "
          "(clean) | scans/s |")
    print("|---|---|---|---:|---:|---:|---:|---:|")
    rng = np.random.default_rng(0)
    for path in args.maps:
        grid = GridMap.load(path)
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            made = build(grid, out_dir=out)
            seconds = time.perf_counter() - t0
            world_path = os.path.join(out, "world.yaml")
            with open(world_path, "w") as f:
                yaml.safe_dump(made.data, f)
            world = World.load(world_path)
        poses = free_poses(world, rng)
        r = Renderer(world, camera=world.camera_model(1280, 720), rng=np.random.default_rng(0))
        frames = rate(r.render_clean, poses, args.seconds)
        scans = rate(lambda p: world.laser.scan(world.segments, p, rng), poses, args.seconds)
        h, w = grid.data.shape
        print(f"| {os.path.basename(path)} | {w} x {h} at {grid.resolution:g} m "
              f"| {w * grid.resolution:.0f} x {h * grid.resolution:.0f} | {seconds:.2f} "
              f"| {made.walls.traced_points} | {len(world.segments)} | {frames:.1f} "
              f"| {scans:.0f} |")


if __name__ == "__main__":
    main()
