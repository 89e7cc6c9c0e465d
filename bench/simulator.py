"""Simulator speed against the size of the building: camera frames per second at 1280x720 and
laser scans per second, one process (goals: >= 20 frames/s and >= 200 scans/s on a 60 x 50 m
building with thousands of wall segments; Broun Hall no slower than before). Prints a markdown
table.

The buildings: Broun Hall (config/broun_hall, 30 x 20 m, 132 segments); "2x" and "60 x 50 m
class": Broun Hall tiled 2 and 4 times with every wall cut into pieces of at most 0.25 m and
jittered by 1 cm, as a world traced from a SLAM map is; and, with --world, any world file (e.g.
one `kidnap_recovery world` made from a real map), walked at random free poses.

    python3 bench/simulator.py [--world WORLD.yaml ...] [--seconds 3]
"""
import argparse
import dataclasses
import math
import os
import time

import numpy as np

from kidnap_recovery.gridmap import FREE
from kidnap_recovery.sim.geometry import point_segment_distance
from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World

WORLD = os.path.join(os.path.dirname(__file__), "..", "config", "broun_hall", "world.yaml")
# a walk through Broun Hall's hallway and room, turning: near and far pictures, open and closed
POSES = [(x, 1.5, math.pi + 0.3 * math.sin(x)) for x in np.linspace(3, 27, 10)] + \
        [(28.5, y, math.pi / 2 + 0.2 * math.cos(y)) for y in np.linspace(3, 17, 6)] + \
        [(23.5, 12.0, a) for a in np.linspace(0, 2 * math.pi, 8, endpoint=False)]
PIECE = 0.25  # m: longest piece of a traced wall
JITTER = 0.01  # m


def traced(world, tiles, rng):
    """Broun Hall tiled at the offsets `tiles` (metres), each wall cut into jittered pieces."""
    segs, colors, objects = [], [], []
    for k, (dx, dy) in enumerate(tiles):
        for (x1, y1, x2, y2), c in zip(world.segments, world.segment_colors):
            n = max(1, int(math.ceil(math.hypot(x2 - x1, y2 - y1) / PIECE)))
            u = np.linspace(0, 1, n + 1)[:, None]
            pts = np.array([x1 + dx, y1 + dy]) * (1 - u) + np.array([x2 + dx, y2 + dy]) * u
            pts[1:-1] += rng.normal(0, JITTER, pts[1:-1].shape)
            segs.append(np.hstack([pts[:-1], pts[1:]]))
            colors.append(np.repeat(c[None], n, axis=0))
        objects += [dataclasses.replace(o, id=f"{o.id}@{k}", x=o.x + dx, y=o.y + dy)
                    for o in world.objects]
    return dataclasses.replace(world, segments=np.vstack(segs), segment_colors=np.vstack(colors),
                               objects=objects)


def free_poses(world, rng, n=24):
    """Random poses at least 0.4 m from every wall in the world's free space."""
    grid = world.to_gridmap()
    rows, cols = np.nonzero(grid.data == FREE)
    poses = []
    while len(poses) < n:
        i = rng.integers(len(rows))
        x, y = grid.cell_to_world(rows[i], cols[i])
        if np.min(point_segment_distance(x, y, world.segments.T)) >= 0.4:
            poses.append((float(x), float(y), float(rng.uniform(-math.pi, math.pi))))
    return poses


def rate(fn, poses, seconds):
    n, t0 = 0, time.perf_counter()
    while True:
        fn(poses[n % len(poses)])
        n += 1
        dt = time.perf_counter() - t0
        if dt >= seconds and n >= len(poses):
            return n / dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", action="append", default=[], help="another world to measure")
    ap.add_argument("--seconds", type=float, default=3.0, help="per measurement")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    base = World.load(WORLD)
    buildings = [("Broun Hall", base, POSES),
                 ("2x (traced)", traced(base, [(0, 0), (30.5, 0)], rng), POSES),
                 ("60 x 50 m class (traced)",
                  traced(base, [(0, 0), (30.5, 0), (0, 25), (30.5, 25)], rng), POSES)]
    for path in args.world:
        world = World.load(path)
        buildings.append((os.path.basename(path), world, free_poses(world, rng)))
    print("| building | size (m) | segments | objects | frames/s 1280x720 (clean) "
          "| frames/s (webcam effects) | scans/s (513 beams) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for name, world, poses in buildings:
        r = Renderer(world, camera=world.camera_model(1280, 720), rng=np.random.default_rng(0))
        r.render(poses[0])  # warm the caches (noise fields, vignette)
        clean = rate(r.render_clean, poses, args.seconds)
        webcam = rate(lambda p: r.render(p, yaw_rate=0.5), poses, args.seconds)
        scans = rate(lambda p: world.laser.scan(world.segments, p, rng), poses, args.seconds)
        x0, y0, x1, y1 = world.bounds
        print(f"| {name} | {x1 - x0:.0f} x {y1 - y0:.0f} | {len(world.segments)} "
              f"| {len(world.objects)} | {clean:.1f} | {webcam:.1f} | {scans:.0f} |")


if __name__ == "__main__":
    main()
