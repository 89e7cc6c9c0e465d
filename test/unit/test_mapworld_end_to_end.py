"""A user's building from their own SLAM-made map, end to end through the CLI: map (dotted
walls, an unmapped block, a laser streak; slam_map.py) -> `mark` -> `world` (the planner's
places hung on the traced walls, pictures drawn for the objects without one) -> `render` and
`evaluate --map` (the robot localizes against the user's map, not the world's)."""
import csv
import json
import os

import yaml

from kidnap_recovery import cli
from slam_map import slam_map

E, N, W, S = 0.0, 1.57079633, 3.14159265, -1.57079633
CANDIDATES = {
    "name": "slam_room",
    "triggers": {"trigger": {"width": 0.3, "height": 0.6}},
    "objects": {k: {"width": w, "height": h} for k, w, h in (
        ("notice_board", 0.6, 0.8), ("clock", 0.3, 0.3), ("door", 0.9, 2.0),
        ("poster_a", 0.6, 0.85), ("fire_alarm", 0.2, 0.3), ("poster_b", 0.6, 0.85),
        ("exit_sign", 0.4, 0.2), ("calendar", 0.4, 0.5), ("map_board", 0.8, 0.6),
        ("plant", 0.4, 0.5))},
    "candidates": {
        "W": {"kind": "hallway", "marker": {"x": 0.0, "y": 3.0, "yaw": E},
              "objects": ["notice_board", "clock"]},
        "E": {"kind": "hallway", "marker": {"x": 10.0, "y": 4.5, "yaw": W},
              "objects": ["door", "poster_a"]},
        "S": {"kind": "hallway", "marker": {"x": 3.0, "y": 0.0, "yaw": N},
              "objects": ["fire_alarm", "poster_b"]},
        "N": {"kind": "hallway", "marker": {"x": 2.0, "y": 8.3, "yaw": S},
              "objects": ["exit_sign", "calendar"]},
        # the corridor's 2 m east end cannot hold a trigger, a map board and a plant
        "C": {"kind": "hallway", "marker": {"x": 10.0, "y": 7.3, "yaw": W},
              "objects": ["map_board", "plant"]}}}


def test_slam_map_to_marked_world_to_evaluation(tmp_path, capsys):
    map_yaml = str(tmp_path / "map.yaml")
    slam_map(map_yaml).save(map_yaml)
    (tmp_path / "cands.yaml").write_text(yaml.safe_dump(CANDIDATES))
    marked, world, out = (str(tmp_path / n) for n in ("marked.yaml", "world.yaml", "ev"))

    assert cli.main(["mark", "--map", map_yaml, "--candidates", str(tmp_path / "cands.yaml"),
                     "--fov", "2,10", "--angle", "60", "--start", "1,1", "-o", marked,
                     "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    # (a place covers only where its objects are wholly in view too, so W's comes first)
    assert [p["id"] for p in report["places"]] == ["W", "S", "E", "N"]
    assert "1.80 m along the wall" in report["unfit_candidates"]["C"]
    assert report["not_floor"]  # the streak is no floor

    assert cli.main(["world", "--map", map_yaml, "--library", marked, "-o", world]) == 0
    printed = capsys.readouterr().out
    assert "generated pictures" in printed
    library = str(tmp_path / "world_library.yaml")
    assert os.path.isfile(library) and os.path.isfile(tmp_path / "textures" / "clock.png")

    assert cli.main(["render", "--world", world, "--pose", "3,3,3.1", "-o",
                     str(tmp_path / "v.png")]) == 0
    assert cli.main(["evaluate", "--world", world, "--library", library, "--map", map_yaml,
                     "--trials", "6", "--seed", "0", "--out", out, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["recognition_rate"] >= 0.5, summary["recognition_rate"]
    with open(os.path.join(out, "trials.csv")) as f:
        trials = list(csv.DictReader(f))
    published = [t for t in trials if t["published"] == "True"]
    assert published and all(float(t["position_error_m"]) < 0.3 for t in published)
    assert all(t["place"] == t["true_place"] for t in published)
    with open(os.path.join(out, "summary.json")) as f:
        assert json.load(f)["settings"]["map"] == map_yaml
