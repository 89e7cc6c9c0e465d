"""bench/slam_building.py's candidates, which stand for what a user would list on a SLAM map:
a wall too short for a place's pictures side by side takes the first that does not fit above
the trigger, and `world` hangs it there."""
import importlib.util
import os

import numpy as np
import yaml

from kidnap_recovery import cli
from kidnap_recovery.gridmap import FREE, OCCUPIED, GridMap

BENCH = os.path.join(os.path.dirname(__file__), "..", "..", "bench", "slam_building.py")
RES = 0.05


def _bench():
    spec = importlib.util.spec_from_file_location("slam_building", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _room_with_a_pillar():
    """A 12 x 8 m room (walls a cell thick) with a 0.9 x 0.9 m pillar in its middle: the
    pillar's faces hold a trigger and one picture side by side, the room's walls more."""
    data = np.full((180, 260), OCCUPIED, dtype=np.int8)  # 9 x 13 m, origin (-0.5, -0.5)
    data[10:170, 10:250] = FREE
    data[81:99, 121:139] = OCCUPIED  # the pillar: x 5.55-6.45, y 3.55-4.45
    return GridMap(data, RES, (-0.5, -0.5, 0.0), "<room with a pillar>")


def test_a_short_wall_hangs_the_picture_that_does_not_fit_above_the_trigger(tmp_path):
    bench = _bench()
    grid = _room_with_a_pillar()
    cands = bench.candidates(grid)
    places = cands["candidates"]
    on_pillar = {pid: c for pid, c in places.items()
                 if 5.4 < c["marker"]["x"] < 6.6 and 3.4 < c["marker"]["y"] < 4.6}
    on_walls = {pid: c for pid, c in places.items() if pid not in on_pillar}
    assert on_pillar and on_walls
    for pid, c in on_pillar.items():
        # one picture beside the trigger, the next above it: two, where there were one
        assert len(c["objects"]) == 2, (pid, c)
        (above, pose), = c["layout"].items()
        assert above == c["objects"][1]
        height = cands["objects"][above]["height"]
        assert pose["z"] == round(bench.MARKER_Z + bench.TRIGGER[1] / 2 + 0.1 + height / 2, 3)
        assert (pose["x"], pose["y"], pose["yaw"]) == (
            c["marker"]["x"], c["marker"]["y"], c["marker"]["yaw"])
    assert all("layout" not in c and len(c["objects"]) >= 2 for c in on_walls.values())

    map_yaml = str(tmp_path / "map.yaml")
    grid.save(map_yaml)
    library = tmp_path / "library.yaml"
    with open(tmp_path / "candidates.yaml", "w") as f:
        yaml.safe_dump(cands, f, sort_keys=False)
    # every candidate as a place, as `mark` writes them, and `world` hangs them
    with open(library, "w") as f:
        yaml.safe_dump({"name": "pillar", "triggers": cands["triggers"],
                        "objects": cands["objects"],
                        "places": places}, f, sort_keys=False)
    world = tmp_path / "world.yaml"
    assert cli.main(["world", "--map", map_yaml, "--library", str(library),
                     "-o", str(world)]) == 0
    hung = {o["id"]: o for o in yaml.safe_load(open(world))["objects"]}
    for pid, c in on_pillar.items():
        trigger, above = hung[f"{pid}_trigger"], hung[f"{pid}_{c['objects'][1]}"]
        assert above["z"] - above["height"] / 2 >= trigger["z"] + trigger["height"] / 2
        assert abs(above["x"] - trigger["x"]) < 1e-3 and abs(above["y"] - trigger["y"]) < 1e-3
