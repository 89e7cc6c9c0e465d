"""Speed of the marking planner (kidnap_recovery.marking.plan), as a markdown table.

Goals: the thesis's map size (about 600 x 400 cells at 0.05 m) well under 5 s; a generated
200 m x 200 m floor at 0.05 m (4000 x 4000 cells) under a minute.
"""
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))

from kidnap_recovery.gridmap import GridMap  # noqa: E402
from kidnap_recovery.marking import Candidates, FieldOfView, plan  # noqa: E402

RES = 0.05
FOV = FieldOfView(2.0, 14.0, math.radians(60))
E, N, W, S = 0.0, math.pi / 2, math.pi, -math.pi / 2


def carve(g, x0, y0, x1, y1, value=0):
    g[round(y0 / RES):round(y1 / RES), round(x0 / RES):round(x1 / RES)] = value


def candidates_file(spec, n_fiducials):
    rng = np.random.default_rng(7)
    pool = [f"object_{i}" for i in range(40)]
    cands = {}
    for k, (x, y, yaw, extra) in spec.items():
        objs = list(rng.choice(pool, size=int(rng.integers(1, 4)), replace=False))
        cands[k] = {"kind": "hallway", "marker": {"x": x, "y": y, "yaw": yaw}, "objects": objs,
                    **extra}
    return Candidates.from_dict({
        "triggers": {"hall": {"width": 0.3, "height": 0.6}},
        "room_marker": {"width": 0.3, "height": 0.3},
        "objects": {o: {"width": 0.3, "height": 0.3} for o in pool},
        "fiducials": {f"fiducial_{i}": {"width": 0.3, "height": 0.3} for i in range(n_fiducials)},
        "candidates": cands}, source="bench")


def thesis_floor():
    """30 m x 20 m ring of 2 m corridors (600 x 400 cells) with a room: Figure 18's shape."""
    g = np.full((400, 600), 100, np.int8)
    carve(g, 0.1, 0.1, 29.9, 19.9)
    carve(g, 2.1, 2.1, 27.9, 17.9, 100)
    carve(g, 18.0, 10.0, 25.0, 16.0)  # room
    carve(g, 21.0, 16.0, 22.0, 17.9)  # its door
    lo, x1, y1 = 0.1, 29.9, 19.9
    spec = {"A": (lo, 1.1, E, {}), "B": (1.1, lo, N, {}), "C": (x1, 1.1, W, {}),
            "D": (28.9, lo, N, {}), "E": (x1, 18.9, W, {}), "F": (28.9, y1, S, {}),
            "G": (lo, 18.9, E, {}), "H": (1.1, y1, S, {}),
            "R": (24.0, 10.0, N, {"kind": "room",
                                   "second_marker": {"x": 18.0, "y": 13.0, "yaw": E}})}
    return GridMap(g, RES, (0.0, 0.0, 0.0), "thesis"), candidates_file(spec, 8), (1.0, 1.0)


def big_floor():
    """200 m x 200 m: 2.5 m corridors every 20 m, a 14 m room with a door in every block;
    four candidates by every crossing (on the corridors' walls, facing across them), one per
    room."""
    size, pitch, wide = 200.0, 20.0, 2.5
    n = round(size / RES)
    g = np.full((n, n), 100, np.int8)
    lines = np.arange(0.0, size, pitch)
    for p in lines:
        carve(g, p + 0.1, 0.1, p + wide, size - 0.1)
        carve(g, 0.1, p + 0.1, size - 0.1, p + wide)
    spec = {}
    for i, px in enumerate(lines):
        for j, py in enumerate(lines):
            # on the corridors' walls just past the crossing at (px, py): a marker hangs on a
            # wall, not in the crossing's open sides
            lo, hi = 0.1, wide
            spec[f"c{i}_{j}e"] = (px + lo, py + hi + 1.0, E, {})
            spec[f"c{i}_{j}n"] = (px + hi + 1.0, py + lo, N, {})
            spec[f"c{i}_{j}w"] = (px + hi, py + hi + 1.4, W, {})
            spec[f"c{i}_{j}s"] = (px + hi + 1.4, py + hi, S, {})
            rx, ry = px + wide + 2.0, py + wide + 2.0  # room: 14 m square, door on the west
            carve(g, rx, ry, rx + 14.0, ry + 14.0)
            carve(g, px + wide, ry + 6.0, rx, ry + 7.0)
            spec[f"r{i}_{j}"] = (rx + 14.0, ry + 7.0, W, {
                "kind": "room", "second_marker": {"x": rx + 7.0, "y": ry, "yaw": N}})
    return GridMap(g, RES, (0.0, 0.0, 0.0), "big"), candidates_file(spec, 40), (1.0, 1.0)


def main():
    rows = []
    for name, make, goal in (("thesis floor 30 x 20 m", thesis_floor, 5.0),
                             ("generated 200 x 200 m", big_floor, 60.0)):
        grid, cands, start = make()
        t = time.perf_counter()
        m = plan(grid, cands, FOV, 0.6, start)
        dt = time.perf_counter() - t
        r = m.report
        rows.append((name, f"{grid.width} x {grid.height}", len(cands.candidates), len(r.places),
                     len(r.fiducials_used), f"{100 * r.coverage:.1f}%", f"{dt:.2f}",
                     f"< {goal:g}", "ok" if dt < goal else "SLOW"))
    print("| map | cells | candidates | places | fiducials | coverage | plan s | goal s | |")
    print("|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        print("| " + " | ".join(str(v) for v in row) + " |")
    return 0 if all(row[-1] == "ok" for row in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
