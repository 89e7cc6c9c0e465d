#!/usr/bin/env python3
"""Recognition time per frame: the Broun Hall library (6 places) against a generated 60-place
one, at 640x480 and 1280x720, in the same run. Prints a markdown table.

    python3 bench/recognition.py [--seeds 3]

The 60-place library keeps A-F and adds 54 hallway places made of 2-4 objects drawn from the
9 Broun Hall objects and 36 generated posters (images in a temporary directory); no place's
set contains another's. Frames are synthetic scenes of A-F (kidnap_recovery.scenes).
The thesis's recovery ran at 1.2 s per frame (§4.3.3). OpenCV runs on one thread; "CPU ms"
is the process time per frame, which other load on the machine inflates less than the wall
time.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
from kidnap_recovery import artwork, scenes  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402
from kidnap_recovery.recognition import Recognizer  # noqa: E402

LIB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "broun_hall",
                   "library.yaml")
FRAMES = {"640x480": (640, 480), "1280x720": (1280, 720)}


def big_library(base, tmp, n_places=60, n_posters=36, seed=0):
    rng = np.random.default_rng(seed)
    data = base.to_dict()
    for i in range(n_posters):
        path = os.path.join(tmp, f"poster_g{i:02d}.png")
        cv2.imwrite(path, artwork.poster(339, 480, 5000 + i))
        data["objects"][f"poster_g{i:02d}"] = {"image": path, "width": 0.6, "height": 0.85}
    pool = list(data["objects"])
    sets = [frozenset(p.objects) for p in base.places.values()]
    template = data["places"]["A"]
    while len(data["places"]) < n_places:
        cand = frozenset(rng.choice(pool, int(rng.integers(2, 5)), replace=False).tolist())
        if any(cand <= s or s <= cand for s in sets):
            continue
        sets.append(cand)
        data["places"][f"G{len(data['places']):02d}"] = {
            **template, "objects": [o for o in pool if o in cand]}
    return Library.from_dict(data, source="<bench 60 places>", base_dir=tmp)


def run(rec, frames):
    times, cpu, tested, correct, stages = [], [], [], 0, {}
    for place, image in frames:
        c0 = time.process_time()
        r = rec.recognize(image)
        cpu.append(time.process_time() - c0)
        times.append(r.timings["total"])
        tested.append((r.vote.tested if r.vote else 0) + len(r.confirmations))
        correct += r.place is not None and r.place.id == place
        for k, v in r.timings.items():
            stages.setdefault(k, []).append(v)
    return times, cpu, tested, correct, {k: statistics.mean(v) for k, v in stages.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=3, help="frames per place and size (default 3)")
    args = ap.parse_args(argv)
    cv2.setNumThreads(1)  # one core, as on a robot busy with other nodes
    base = Library.load(LIB)
    with tempfile.TemporaryDirectory() as tmp:
        libs = {"Broun Hall": base, "generated": big_library(base, tmp)}
        recs = {}
        for name, lib in libs.items():
            t = time.perf_counter()
            recs[name] = Recognizer(lib)
            print(f"{name}: {len(lib.places)} places, {len(lib.objects)} objects, library "
                  f"described in {time.perf_counter() - t:.2f} s")
        print()
        print("| library | places | objects | frame | mean ms | max ms | CPU ms | trigger / "
              "describe / vote+confirm ms | objects matched | correct |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        means = {}
        for label, size in FRAMES.items():
            frames = [(p, scenes.place_scene(base, p, size=size, seed=s).image)
                      for p in base.places for s in range(args.seeds)]
            for name, lib in libs.items():
                times, cpu, tested, correct, st = run(recs[name], frames)
                means[name, label] = statistics.mean(times)
                print(f"| {name} | {len(lib.places)} | {len(lib.objects)} | {label} | "
                      f"{1000 * means[name, label]:.0f} | {1000 * max(times):.0f} | "
                      f"{1000 * statistics.mean(cpu):.0f} | "
                      f"{1000 * st['trigger']:.0f} / {1000 * st.get('describe', 0):.0f} / "
                      f"{1000 * (st.get('vote', 0) + st.get('confirm', 0)):.0f} | "
                      f"{statistics.mean(tested):.1f} | {correct}/{len(frames)} |")
        print()
        for label in FRAMES:
            print(f"{label}: 60-place / 6-place time ratio "
                  f"{means['generated', label] / means['Broun Hall', label]:.2f}")


if __name__ == "__main__":
    main()
