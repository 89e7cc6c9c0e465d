import cv2
import numpy as np

from kidnap_recovery.cli import main
from kidnap_recovery.gridmap import GridMap

WORLD = "config/broun_hall/world.yaml"


def test_render_writes_the_view_and_the_scan(tmp_path):
    view, scan = tmp_path / "view.png", tmp_path / "scan.png"
    assert main(["render", "--world", WORLD, "--pose", "8,1.5,3.1416", "-o", str(view),
                 "--scan", str(scan), "--resolution", "1920x1080"]) == 0
    assert cv2.imread(str(view)).shape == (1080, 1920, 3)
    assert cv2.imread(str(scan)).shape[2] == 3


def test_render_refuses_bad_input(tmp_path, capsys):
    assert main(["render", "--world", str(tmp_path / "none.yaml"), "--pose", "0,0,0",
                 "-o", str(tmp_path / "v.png")]) == 2
    assert "none.yaml" in capsys.readouterr().err
    assert main(["render", "--world", WORLD, "--pose", "8,1.5,0", "-o",
                 str(tmp_path / "v.unknown")]) == 2


def test_map_command_regenerates_the_committed_map(tmp_path):
    out = tmp_path / "map.yaml"
    assert main(["map", "--world", WORLD, "-o", str(out)]) == 0
    fresh, committed = GridMap.load(str(out)), GridMap.load("config/broun_hall/map.yaml")
    assert (committed.resolution, committed.origin) == (0.05, fresh.origin)
    assert np.array_equal(fresh.data, committed.data), \
        "map.pgm is stale: run `kidnap_recovery map --world config/broun_hall/world.yaml " \
        "-o config/broun_hall/map.yaml`"
