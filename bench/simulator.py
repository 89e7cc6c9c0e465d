"""Simulator speed: camera frames per second (goal: >= 10 at 1280x720 on 2 cores) and laser scans
per second (goal: far above the URG-04LX's 10 Hz). Prints a markdown table."""
import math
import os
import time

import numpy as np

from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World

WORLD = os.path.join(os.path.dirname(__file__), "..", "config", "broun_hall", "world.yaml")
# a walk through the hallway and the room, turning: near and far pictures, open and closed views
POSES = [(x, 1.5, math.pi + 0.3 * math.sin(x)) for x in np.linspace(3, 27, 10)] + \
        [(28.5, y, math.pi / 2 + 0.2 * math.cos(y)) for y in np.linspace(3, 17, 6)] + \
        [(23.5, 12.0, a) for a in np.linspace(0, 2 * math.pi, 8, endpoint=False)]


def rate(fn, seconds=3.0):
    n, t0 = 0, time.perf_counter()
    while True:
        fn(POSES[n % len(POSES)])
        n += 1
        dt = time.perf_counter() - t0
        if dt >= seconds and n >= len(POSES):
            return n / dt


def main():
    world = World.load(WORLD)
    rows = []
    for w, h in ((1280, 720), (1920, 1080)):
        r = Renderer(world, camera=world.camera_model(w, h), rng=np.random.default_rng(0))
        r.render(POSES[0])  # warm the caches (noise fields, vignette)
        rows.append((f"camera frame {w}x{h} (with webcam effects)",
                     rate(lambda p: r.render(p, yaw_rate=0.5)), 10))
        rows.append((f"camera frame {w}x{h} (clean)", rate(r.render_clean), 10))
    rng = np.random.default_rng(0)
    rows.append(("laser scan, 513 beams",
                 rate(lambda p: world.laser.scan(world.segments, p, rng)), 10))
    print("| what | per second | goal |\n|---|---:|---:|")
    for name, per_s, goal in rows:
        print(f"| {name} | {per_s:.1f} | {goal} |")


if __name__ == "__main__":
    main()
