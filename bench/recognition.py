#!/usr/bin/env python3
"""Recognition time per frame: the Broun Hall library (6 places) against a generated 60-place
one, at 640x480 and 1280x720, in the same run. Prints a markdown table.

    python3 bench/recognition.py [--seeds 3] [--layout-frames 60] [--layout-seeds 1 2 3]

The 60-place library keeps A-F and adds 54 hallway places made of 2-4 objects drawn from the
9 Broun Hall objects and 36 generated posters (images in a temporary directory); no place's
set contains another's. Frames are synthetic scenes of A-F (kidnap_recovery.scenes).

With the layout (predicted views, guided matching: the recognizer the node runs): each
generated place copies the marker and the layout slots of one of A-F (in turn), its objects
hung in those slots, so every one of them is predicted in the frame and tested where the early
stop reaches it; the generated posters' detectability is poster_1's. Frames are the simulated
Broun Hall at 1280x720 (bench/guided_recognition.py's poses, one set per --layout-seeds seed),
the same for both; the ratio is given per seed, and the CPU time's mean and min-max over them.
Each row's libraries run interleaved on the same frames, frame by frame (the order alternating),
after one untimed warm-up frame each, so the machine's load weighs on both alike.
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


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # guided_recognition's poses
import kidnap_recovery  # noqa: E402,F401  before numpy: one BLAS thread (its __init__)
import cv2  # noqa: E402
import numpy as np  # noqa: E402
from kidnap_recovery import artwork, scenes  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402
from kidnap_recovery.recognition import Recognizer  # noqa: E402

LIB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "broun_hall",
                   "library.yaml")
FRAMES = {"640x480": (640, 480), "1280x720": (1280, 720)}


def _with_posters(base, tmp, n_posters):
    """base's data with n_posters generated posters added (images in tmp)."""
    data = base.to_dict()
    for i in range(n_posters):
        path = os.path.join(tmp, f"poster_g{i:02d}.png")
        cv2.imwrite(path, artwork.poster(339, 480, 5000 + i))
        data["objects"][f"poster_g{i:02d}"] = {"image": path, "width": 0.6, "height": 0.85}
    return data


def _new_set(rng, pool, n, sets):
    """n objects of pool whose set neither contains nor is contained in any of sets."""
    while True:
        cand = frozenset(rng.choice(pool, n, replace=False).tolist())
        if not any(cand <= s or s <= cand for s in sets):
            sets.append(cand)
            return [o for o in pool if o in cand]


def big_library(base, tmp, n_places=60, n_posters=36, seed=0):
    rng = np.random.default_rng(seed)
    data = _with_posters(base, tmp, n_posters)
    pool = list(data["objects"])
    sets = [frozenset(p.objects) for p in base.places.values()]
    template = {k: v for k, v in data["places"]["A"].items() if k != "layout"}
    while len(data["places"]) < n_places:
        data["places"][f"G{len(data['places']):02d}"] = {
            **template, "objects": _new_set(rng, pool, int(rng.integers(2, 5)), sets)}
    return Library.from_dict(data, source="<bench 60 places>", base_dir=tmp)


def big_layout_library(base, tmp, n_places=60, n_posters=36, seed=0):
    """A-F and places each laid out as one of A-F in turn, their objects hung in its layout's
    slots (module docstring)."""
    rng = np.random.default_rng(seed)
    data = _with_posters(base, tmp, n_posters)
    pool = list(data["objects"])
    sets = [frozenset(p.objects) for p in base.places.values()]
    templates = list(base.places.values())
    while len(data["places"]) < n_places:
        t = templates[len(data["places"]) % len(templates)]
        slots = list(t.layout.values())
        objects = _new_set(rng, pool, len(slots), sets)
        data["places"][f"G{len(data['places']):02d}"] = {
            **data["places"][t.id], "objects": objects,
            "layout": {o: {"x": m.x, "y": m.y, "z": m.z, "yaw": m.yaw}
                       for o, m in zip(objects, slots)}}
    return Library.from_dict(data, source="<bench 60 places, laid out>", base_dir=tmp)


def layout_rows(base, tmp, n_frames, seeds):
    """Guided recognition, 6 against ~60 laid-out places, on the same rendered frames (poses
    and the renderer's noise drawn from each seed): per seed, the 60-place / 6-place ratios of
    the mean wall and CPU times."""
    from guided_recognition import CONFIG, poses
    from kidnap_recovery.detectability import Detectability
    from kidnap_recovery.matching import ObjectMatcher, to_gray
    from kidnap_recovery.sim.renderer import Renderer
    from kidnap_recovery.sim.world import World

    world = World.load(os.path.join(CONFIG, "world.yaml"))
    big = big_layout_library(base, tmp)
    model = Detectability.for_library(base, ObjectMatcher(base))
    table = {o: model.table.get(o, model.table["poster_1"]) for o in big.objects}
    renderer = Renderer(world)
    recs = {name: Recognizer(lib, camera=renderer.camera, mount=renderer.mount,
                             gridmap=world.to_gridmap(), detectability=Detectability(table))
            for name, lib in (("Broun Hall", base), ("generated", big))}
    ratios = {}
    for seed in seeds:
        renderer = Renderer(world, rng=np.random.default_rng(seed))  # the same frames every run
        frames = [(pid, renderer.render(pose)) for pid, pose in poses(base, n_frames, seed)]
        frames = [(p, f) for p, f in frames if recs["generated"].detector.detect(to_gray(f))]
        ratios[seed] = _layout_seed(recs, (base, big), frames, seed)
    return ratios


def _layout_seed(recs, libs, frames, seed):
    means = {}
    for (name, lib), (times, cpu, tested, correct, st) in zip(
            zip(recs, libs), run(list(recs.values()), frames)):
        means[name] = statistics.mean(times), statistics.mean(cpu)
        print(f"| {name}, layout, seed {seed} | {len(lib.places)} | {len(lib.objects)} | "
              f"1280x720 rendered | "
              f"{1000 * means[name][0]:.0f} | {1000 * max(times):.0f} | "
              f"{1000 * means[name][1]:.0f} | "
              f"{1000 * st['trigger']:.0f} / {1000 * st.get('describe', 0):.0f} / "
              f"{1000 * (st.get('vote', 0) + st.get('confirm', 0)):.0f} | "
              f"{statistics.mean(tested):.1f} | {correct}/{len(frames)} |")
    return [g / b for g, b in zip(means["generated"], means["Broun Hall"])]


def run(recs, frames):
    """Each recognizer on every frame, interleaved frame by frame (the order alternating) so
    that the machine's load weighs on all alike, after one untimed frame each (warm-up).
    Per recognizer: wall and CPU times, objects tested, frames right, mean time per stage."""
    for rec in recs:
        rec.recognize(frames[0][1])
    out = [([], [], [], 0, {}) for _ in recs]
    for i, (place, image) in enumerate(frames):
        for k in (range(len(recs)) if i % 2 == 0 else reversed(range(len(recs)))):
            times, cpu, tested, correct, stages = out[k]
            c0 = time.process_time()
            r = recs[k].recognize(image)
            cpu.append(time.process_time() - c0)
            times.append(r.timings["total"])
            tested.append((r.vote.tested if r.vote else 0) + len(r.confirmations))
            out[k] = times, cpu, tested, correct + (r.place is not None
                                                    and r.place.id == place), stages
            for key, v in r.timings.items():
                stages.setdefault(key, []).append(v)
    return [(t, c, n, ok, {k: statistics.mean(v) for k, v in st.items()})
            for t, c, n, ok, st in out]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=3, help="frames per place and size (default 3)")
    ap.add_argument("--layout-frames", type=int, default=60,
                    help="rendered poses per seed for the layout rows (0: none; default 60)")
    ap.add_argument("--layout-seeds", type=int, nargs="+", default=[1, 2, 3],
                    help="seeds of the layout rows' poses and renderer noise (default 1 2 3)")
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
            for (name, lib), (times, cpu, tested, correct, st) in zip(
                    libs.items(), run([recs[n] for n in libs], frames)):
                means[name, label] = statistics.mean(times)
                print(f"| {name} | {len(lib.places)} | {len(lib.objects)} | {label} | "
                      f"{1000 * means[name, label]:.0f} | {1000 * max(times):.0f} | "
                      f"{1000 * statistics.mean(cpu):.0f} | "
                      f"{1000 * st['trigger']:.0f} / {1000 * st.get('describe', 0):.0f} / "
                      f"{1000 * (st.get('vote', 0) + st.get('confirm', 0)):.0f} | "
                      f"{statistics.mean(tested):.1f} | {correct}/{len(frames)} |")
        ratios = (layout_rows(base, tmp, args.layout_frames, args.layout_seeds)
                  if args.layout_frames else {})
        print()
        for label in FRAMES:
            print(f"{label}: 60-place / 6-place time ratio "
                  f"{means['generated', label] / means['Broun Hall', label]:.2f}")
        for seed, (wall, cpu) in ratios.items():
            print(f"1280x720 rendered, layout, seed {seed}: 60-place / 6-place time ratio "
                  f"{wall:.2f} (CPU time {cpu:.2f})")
        if ratios:
            cpu = [c for _, c in ratios.values()]
            print(f"1280x720 rendered, layout: CPU time ratio {statistics.mean(cpu):.2f} "
                  f"({min(cpu):.2f}-{max(cpu):.2f} over seeds {', '.join(map(str, ratios))})")


if __name__ == "__main__":
    main()
