"""Every CLI command given bad arguments or bad files: exit 2 and one line on stderr, never a
traceback (cli.main lets anything but InputError through, so a crash fails these tests)."""
import os
import subprocess
import sys

import cv2
import numpy as np
import pytest
import yaml

from conftest import REPO
from fuzz import parsed
from kidnap_recovery.cli import build_parser, main

CONFIG = os.path.join(REPO, "config", "broun_hall")
LIB = os.path.join(CONFIG, "library.yaml")
WORLD = os.path.join(CONFIG, "world.yaml")
MAP = os.path.join(CONFIG, "map.yaml")
CANDS = os.path.join(CONFIG, "candidates.yaml")
SAMPLES = os.path.join(CONFIG, "calibration_samples.csv")
REPORTS = os.path.join(REPO, "test", "data", "reports_place_b.yaml")


def run(argv, capfd):
    """Exit code and stderr of the CLI; capfd also catches what OpenCV's C++ writes there."""
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's usage errors
        code = e.code
    captured = capfd.readouterr()
    return code, captured.err


@pytest.fixture(scope="module")
def bad(tmp_path_factory):
    """A folder of bad inputs, by name."""
    d = tmp_path_factory.mktemp("bad")
    (d / "invalid.yaml").write_text("a: [\n")
    (d / "badcols.csv").write_text("x,y\n1,2\n")
    with open(SAMPLES) as f:
        lines = f.read().splitlines()
    (d / "inf.csv").write_text("\n".join([lines[0], "inf,350,0.6,2,-33"] + lines[2:]) + "\n")
    (d / "absurd.csv").write_text("\n".join(
        [lines[0]] + [f"{line.split(',')[0]},1e-300,1e300,1e300,{line.split(',')[4]}"
                      for line in lines[1:]]) + "\n")
    with open(os.path.join(CONFIG, "images", "door.png"), "rb") as f:
        (d / "truncated.png").write_bytes(f.read()[:300])
    (d / "empty.png").write_bytes(b"")
    (d / "text.png").write_text("not a picture")
    cv2.imwrite(str(d / "tiny.png"), np.zeros((5, 5), np.uint8))
    cv2.imwrite(str(d / "gray.png"), np.full((64, 64), 128, np.uint8))
    (d / "dir").mkdir()
    data = parsed(LIB)
    data["places"]["A"]["marker"]["yaw"] = 3.14159265  # faces out of the building
    os.symlink(os.path.join(CONFIG, "images"), d / "images")
    (d / "flipped.yaml").write_text(yaml.safe_dump(data))
    (d / "bad_map.yaml").write_text("image: map.pgm\nresolution: -1\norigin: [0, 0, 0]\n")
    (d / "text_map.yaml").write_text("image: text.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    (d / "far_map.yaml").write_text(f"image: {CONFIG}/map.pgm\nresolution: 0.05\n"
                                    "origin: [1e300, 0, 0]\n")
    cv2.imwrite(str(d / "solid.pgm"), np.zeros((40, 40), np.uint8))
    (d / "solid_map.yaml").write_text("image: solid.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    data = parsed(LIB)
    data["places"]["A"]["marker"]["x"] = 5.0  # in the middle of the hallway
    (d / "floating.yaml").write_text(yaml.safe_dump(data))
    for name, text in ROUTES.items():
        (d / f"{name}.yaml").write_text(text)
    return d


ROUTES = {  # route files for `record`, each with one mistake (the last has none)
    "no_speed": "waypoints: [{x: 5, y: 1.5}]\n",
    "slow": "speed: -0.3\nwaypoints: [{x: 5, y: 1.5}]\n",
    "no_points": "speed: 0.3\nwaypoints: []\n",
    "no_y": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5}, {x: 4}]\n",
    "text_x": "speed: 0.3\nwaypoints: [{x: five, y: 1.5}]\n",
    "typo": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5, yaw_deg: 90}]\n",
    "pause": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5, pause: -1}]\n",
    "in_wall": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5}, {x: 5, y: 3.25}]\n",
    "at_wall": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5}, {x: 5, y: 2.9}]\n",
    "corner": "speed: 0.5\nwaypoints: [{x: 5, y: 1.5}, {x: 1.6, y: 10}]\n",
    "route": "speed: 0.3\nwaypoints: [{x: 5, y: 1.5}, {x: 4.5, y: 1.5}]\n",
}


def _subcommands():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return sorted(sub.choices)


# argv (with {bad} for the folder above), what the one line must say
CASES = [
    ([], "required: command"),
    (["bogus"], "invalid choice"),
    (["library"], "required: action"),
    (["library", "show", "{bad}/absent.yaml"], "cannot read"),
    (["library", "show", "{bad}/invalid.yaml"], "not valid YAML at line 2"),
    (["library", "show", "{bad}/dir"], "cannot read"),
    (["library", "show", LIB, "--map", "{bad}/absent.yaml"], "cannot read"),
    (["library", "show", LIB, "--map", "{bad}/bad_map.yaml"], "resolution: expected a positive"),
    (["library", "show", "{bad}/flipped.yaml", "--map", MAP], "places.A.marker: faces no free"),
    (["vote", LIB], "required: reports"),
    (["vote", LIB, "{bad}/invalid.yaml"], "not valid YAML"),
    (["vote", LIB, REPORTS, "--trigger", "nope"], "--trigger: unknown trigger"),
    (["vote", LIB, REPORTS, "--threshold", "nan"], "--threshold"),
    (["vote", LIB, REPORTS, "--threshold", "x"], "invalid float value"),
    (["vote", LIB, REPORTS, "--min-confidence", "nan"], "--min-confidence"),
    (["recognize", "{bad}/gray.png"], "required: --library"),
    (["recognize", "{bad}/absent.png", "--library", LIB], "cannot read image"),
    (["recognize", "{bad}/truncated.png", "--library", LIB], "cannot read image"),
    (["recognize", "{bad}/empty.png", "--library", LIB], "cannot read image"),
    (["recognize", "{bad}/text.png", "--library", LIB], "cannot read image"),
    (["recognize", "{bad}/dir", "--library", LIB], "cannot read image"),
    (["recognize", "{bad}/tiny.png", "--library", LIB], "image too small"),
    (["recognize", "{bad}/gray.png", "--library", "{bad}/invalid.yaml"], "not valid YAML"),
    (["recognize", "{bad}/gray.png", "--library", LIB, "--threshold", "0"], "--threshold"),
    (["recognize", "{bad}/gray.png", "--library", LIB, "--min-confidence", "nan"],
     "--min-confidence"),
    (["recognize", "{bad}/gray.png", "--library", LIB, "--annotate", "{bad}/no/x.png"],
     "cannot write image"),
    (["calibrate"], "give either"),
    (["calibrate", "{bad}/absent.csv"], "cannot read"),
    (["calibrate", "{bad}/badcols.csv"], "missing column"),
    (["calibrate", "{bad}/inf.csv"], "line 2: not a finite number"),
    (["calibrate", "{bad}/absurd.csv"], "no usable r"),
    (["calibrate", SAMPLES, "--degree", "0"], "--degree"),
    (["calibrate", SAMPLES, "--width", "0"], "--width"),
    (["calibrate", SAMPLES, "--outlier-ratio", "-1"], "--outlier-ratio"),
    (["calibrate", SAMPLES, "-o", "{bad}/no/cal.yaml"], "cannot write"),
    (["calibrate", "--images", "{bad}/dir"], "needs --library"),
    (["calibrate", "--images", "{bad}/dir", "--library", LIB], "samples.csv: cannot read"),
    (["map", "--world", "{bad}/absent.yaml", "-o", "{bad}/m.yaml"], "cannot read"),
    (["map", "--world", WORLD, "-o", "{bad}/m.yaml", "--resolution", "0"], "must be positive"),
    (["map", "--world", WORLD, "-o", "{bad}/m.yaml", "--resolution", "1e-6"], "too many"),
    (["map", "--world", WORLD, "-o", "{bad}/no/m.yaml", "--resolution", "0.5"], "cannot write"),
    (["render", "--world", WORLD, "--pose", "1,2", "-o", "{bad}/r.png"], "expected X,Y,YAW"),
    (["render", "--world", WORLD, "--pose", "nan,1,0", "-o", "{bad}/r.png"], "finite"),
    (["render", "--world", WORLD, "--pose", "2,1.5,0", "-o", "{bad}/r.png", "--resolution",
      "0x0"], "positive size"),
    (["render", "--world", WORLD, "--pose", "2,1.5,0", "-o", "{bad}/r.png", "--resolution",
      "100000x100000"], "does not fit"),
    (["render", "--world", WORLD, "--pose", "2,1.5,0", "-o", "{bad}/r.xyz", "--resolution",
      "64x36"], "cannot write"),
    (["world", "--map", "{bad}/text_map.yaml", "-o", "{bad}/w.yaml"], "image: cannot read"),
    (["world", "--map", "{bad}/bad_map.yaml", "-o", "{bad}/w.yaml"], "resolution: expected"),
    (["world", "--map", "{bad}/far_map.yaml", "-o", "{bad}/w.yaml"], "origin: expected"),
    (["world", "--map", "{bad}/solid_map.yaml", "-o", "{bad}/w.yaml"], "no free space"),
    (["world", "--map", MAP, "--library", "{bad}/floating.yaml", "-o", "{bad}/w.yaml"],
     "floating.yaml: places.A.marker: no wall within"),
    (["world", "--map", MAP, "--start", "0,0", "-o", "{bad}/w.yaml"], "--start"),
    (["world", "--map", MAP, "-o", "{bad}/no/w.yaml"], "does not exist"),
    (["evaluate", "--world", WORLD, "--library", LIB, "--map", "{bad}/bad_map.yaml", "--trials",
      "1", "--seed", "0", "--out", "{bad}/ev"], "bad_map.yaml: resolution: expected"),
    (["recognize", "--library", LIB], "expected an IMAGE or --bag BAG"),
    (["recognize", "{bad}/gray.png", "--bag", "{bad}/x.bag", "--library", LIB],
     "expected an IMAGE or --bag BAG"),
    (["recognize", "{bad}/gray.png", "--every", "2", "--library", LIB], "need --bag"),
    (["recognize", "--bag", "{bad}/x.bag", "--every", "0", "--library", LIB],
     "--every: expected a positive integer"),
    (["replay", "--bag", "{bad}/x.bag", "--library", LIB], "required: --map"),
    (["record", "--world", WORLD, "--route", "{bad}/absent.yaml", "-o", "{bad}/r.bag"],
     "absent.yaml: cannot read"),
    (["record", "--world", WORLD, "--route", "{bad}/invalid.yaml", "-o", "{bad}/r.bag"],
     "invalid.yaml: not valid YAML"),
    (["record", "--world", WORLD, "--route", "{bad}/no_speed.yaml", "-o", "{bad}/r.bag"],
     "no_speed.yaml: speed: missing"),
    (["record", "--world", WORLD, "--route", "{bad}/slow.yaml", "-o", "{bad}/r.bag"],
     "slow.yaml: speed: expected a positive number"),
    (["record", "--world", WORLD, "--route", "{bad}/no_points.yaml", "-o", "{bad}/r.bag"],
     "no_points.yaml: waypoints: expected a non-empty list"),
    (["record", "--world", WORLD, "--route", "{bad}/no_y.yaml", "-o", "{bad}/r.bag"],
     "no_y.yaml: waypoints[1].y: missing"),
    (["record", "--world", WORLD, "--route", "{bad}/text_x.yaml", "-o", "{bad}/r.bag"],
     "text_x.yaml: waypoints[0].x: expected a number"),
    (["record", "--world", WORLD, "--route", "{bad}/typo.yaml", "-o", "{bad}/r.bag"],
     "typo.yaml: waypoints[0].yaw_deg: unknown key"),
    (["record", "--world", WORLD, "--route", "{bad}/pause.yaml", "-o", "{bad}/r.bag"],
     "pause.yaml: waypoints[0].pause: expected at least 0"),
    (["record", "--world", WORLD, "--route", "{bad}/in_wall.yaml", "-o", "{bad}/r.bag"],
     "in_wall.yaml: waypoints[1]: (5, 3.25) is not on the floor"),
    (["record", "--world", WORLD, "--route", "{bad}/at_wall.yaml", "-o", "{bad}/r.bag"],
     "at_wall.yaml: waypoints[1]: (5, 2.9) is 0.10 m from a wall"),
    (["record", "--world", WORLD, "--route", "{bad}/corner.yaml", "-o", "{bad}/r.bag",
      "--camera-hz", "0.1", "--resolution", "320x180"], "corner.yaml: waypoints[1]: (1.6, 10) "
                                                        "not reached: stuck at"),
    (["record", "--world", WORLD, "--route", "{bad}/route.yaml", "-o", "{bad}/r.bag",
      "--camera-hz", "0"], "--camera-hz: expected a positive number"),
    (["record", "--world", WORLD, "--route", "{bad}/route.yaml", "-o", "{bad}/r.bag",
      "--jpeg-quality", "0"], "--jpeg-quality: expected 1-100"),
    (["record", "--world", WORLD, "--route", "{bad}/route.yaml", "-o", "{bad}/no/r.bag"],
     "r.bag: cannot write"),
    (["record", "--world", WORLD, "--route", "{bad}/route.yaml", "-o", "{bad}/r.bag",
      "--map", "{bad}/bad_map.yaml"], "bad_map.yaml: resolution: expected"),
    (["mark", "--map", "{bad}/absent.yaml", "--candidates", CANDS, "--fov", "2,14", "--angle",
      "60", "--start", "2.2,1.5", "-o", "{bad}/lib.yaml"], "cannot read"),
    (["mark", "--map", MAP, "--candidates", "{bad}/invalid.yaml", "--fov", "2,14", "--angle",
      "60", "--start", "2.2,1.5", "-o", "{bad}/lib.yaml"], "not valid YAML"),
    (["mark", "--map", MAP, "--candidates", CANDS, "--fov", "5,2", "--angle", "60", "--start",
      "2.2,1.5", "-o", "{bad}/lib.yaml"], "field of view"),
    (["mark", "--map", MAP, "--candidates", CANDS, "--fov", "2,inf", "--angle", "60",
      "--start", "2.2,1.5", "-o", "{bad}/lib.yaml"], "finite"),
    (["mark", "--map", MAP, "--candidates", CANDS, "--fov", "2,14", "--angle", "nan",
      "--start", "2.2,1.5", "-o", "{bad}/lib.yaml"], "angle limit"),
    (["mark", "--map", MAP, "--candidates", CANDS, "--fov", "2,14", "--angle", "60",
      "--threshold", "nan", "--start", "2.2,1.5", "-o", "{bad}/lib.yaml"], "threshold"),
    (["mark", "--map", MAP, "--candidates", CANDS, "--fov", "2,14", "--angle", "60",
      "--start", "1e9,0", "-o", "{bad}/lib.yaml"], "off the map"),
]


@pytest.mark.filterwarnings("error")  # a warning is a second line on stderr
@pytest.mark.parametrize("argv, message", CASES, ids=[" ".join(
    os.path.basename(a) for a in c[0]) or "(none)" for c in CASES])
def test_bad_arguments_and_files_exit_2_with_one_line(bad, capfd, argv, message):
    code, err = run([a.replace("{bad}", str(bad)) for a in argv], capfd)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("kidnap_recovery"), err
    assert message in err, err


@pytest.mark.parametrize("command", _subcommands())
def test_every_command_refuses_an_unknown_option_in_one_line(capfd, command):
    code, err = run([command, "--no-such-option"], capfd)
    assert code == 2 and err.count("\n") == 1, err


def test_a_closed_pipe_is_no_traceback():
    """`kidnap_recovery library show ... | head -1`: the reader has gone. Unbuffered (-u) and
    closed before the child's first line, so its first print meets the closed pipe."""
    cmd = [sys.executable, "-u", "-c", "import sys; from kidnap_recovery.cli import main; "
                                       "sys.exit(main())", "library", "show", LIB, "--no-images"]
    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "src"))
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env) as p:
        p.stdout.close()
        err = p.stderr.read().decode()
    assert p.returncode == 141 and err == "", err
