#!/usr/bin/env python3
"""Recognition time with the layout (predicted views, guided matching) against the plain
recognizer and one SIFT pass over the whole frame, interleaved on the same simulated frames.

    python3 bench/guided_recognition.py [--frames 60] [--seeds 1 2 6] [--building broun_hall]

Frames: the simulated building (config/<building>, default Broun Hall) at the world's camera
(1280x720), the robot 2.5-10 m in front of a random place's trigger (the room included),
facing it within the field of view. Prints the
p50/p95 of each per frame, their ratio to the full-frame SIFT pass, and how often each named
the right place, a wrong one or none. The three run on every frame in turn, the order rotating
from frame to frame, so that the machine's load weighs on all alike; each is timed by the wall
clock and by the process's CPU time (which other load inflates less: the figures to compare on
a shared machine). OpenCV runs on one thread, as on a robot busy with other nodes.
"""
import argparse
import math
import os
import sys
import time


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
import kidnap_recovery  # noqa: E402,F401  before numpy: one BLAS thread (its __init__)
import cv2  # noqa: E402
import numpy as np  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402
from kidnap_recovery.matching import to_gray  # noqa: E402
from kidnap_recovery.recognition import Recognizer  # noqa: E402
from kidnap_recovery.sim.renderer import Renderer  # noqa: E402
from kidnap_recovery.sim.world import World  # noqa: E402

CONFIG = os.path.join(HERE, "..", "config", "broun_hall")  # bench/recognition.py's frames too


def poses(lib, n, seed):
    rng = np.random.default_rng(seed)
    ids = list(lib.places)
    for _ in range(n):
        pid = ids[int(rng.integers(len(ids)))]
        m = lib.places[pid].marker
        d, lat = rng.uniform(2.5, 10.0), rng.uniform(-0.25, 0.25) * rng.uniform(2.5, 10.0)
        x = m.x + d * math.cos(m.yaw) - lat * math.sin(m.yaw)
        y = m.y + d * math.sin(m.yaw) + lat * math.cos(m.yaw)
        yield pid, (x, y, math.atan2(m.y - y, m.x - x) + rng.uniform(-0.2, 0.2))


def pct(values, q):
    return float(np.percentile(values, q)) if values else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=60, help="frames per seed")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 6])
    ap.add_argument("--building", default="broun_hall", help="a folder of config/")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    config = os.path.join(HERE, "..", "config", args.building)
    lib = Library.load(os.path.join(config, "library.yaml"))
    world = World.load(os.path.join(config, "world.yaml"))
    # the webcam's noise drawn from the seeds too: two runs (before and after a change) see
    # the same frames
    renderer = Renderer(world, rng=np.random.default_rng(args.seeds))
    guided = Recognizer(lib, camera=renderer.camera, mount=renderer.mount,
                        gridmap=world.to_gridmap())
    plain = Recognizer(lib, matcher=guided.matcher, detector=guided.detector)
    sift = cv2.SIFT_create()
    names = ("sift", "guided", "plain")
    times = {name: [] for name in names}
    cpu = {name: [] for name in names}
    outcome = {"guided": [0, 0, 0], "plain": [0, 0, 0]}  # right, wrong, none
    for seed in args.seeds:
        for pid, pose in poses(lib, args.frames, seed):
            image = renderer.render(pose)
            if not guided.detector.detect(to_gray(image)):
                continue  # no trigger in sight: nothing to recognise
            turn = len(times["sift"]) % len(names)
            for name in names[turn:] + names[:turn]:
                t0, c0 = time.perf_counter(), time.process_time()
                if name == "sift":
                    sift.detectAndCompute(to_gray(image), None)
                else:
                    r = {"guided": guided, "plain": plain}[name].recognize(image)
                    k = 2 if r.place is None else (0 if r.place.id == pid else 1)
                    outcome[name][k] += 1
                cpu[name].append(time.process_time() - c0)
                times[name].append(time.perf_counter() - t0)
    print(f"{args.building}: {len(times['sift'])} frames with a trigger, seeds {args.seeds}, "
          "1280x720\n")
    print("| | p50 (ms) | p95 (ms) | p50 / SIFT p50 | p95 / SIFT p50 | CPU p50 (ms) | CPU p95 (ms) "
          "| CPU p50 / SIFT | CPU p95 / SIFT | right | wrong | none |")
    print("|---|" + "---:|" * 11)
    for name in names:
        row = outcome.get(name)
        tail = " | ".join(str(v) for v in row) if row else "– | – | –"
        label = {"sift": "one SIFT pass, full frame", "guided": "recognition, layout (guided)",
                 "plain": "recognition, no layout"}[name]
        cells = []
        for clock in (times, cpu):
            t, base = clock[name], pct(clock["sift"], 50)
            cells.append(f"{1000 * pct(t, 50):.0f} | {1000 * pct(t, 95):.0f} | "
                         f"{pct(t, 50) / base:.2f} | {pct(t, 95) / base:.2f}")
        print(f"| {label} | {cells[0]} | {cells[1]} | {tail} |")


if __name__ == "__main__":
    main()
