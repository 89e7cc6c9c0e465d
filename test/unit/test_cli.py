"""The CLI's contract: JSON shapes and exit codes (0 ok, 1 no recognition, 2 bad input)."""
import json
import os

import yaml

from kidnap_recovery.cli import build_parser, main

from conftest import REPO

LIB = os.path.join(REPO, "config/broun_hall/library.yaml")


def write_reports(tmp_path, reports):
    path = tmp_path / "reports.yaml"
    path.write_text(yaml.safe_dump(reports))
    return str(path)


def test_vote_json(tmp_path, capsys):
    reports = write_reports(tmp_path, [
        {"object": "fiducial_1", "matched": False, "confidence": 0.95},
        {"object": "fire_alarm", "matched": True, "confidence": 0.9},
        {"object": "fire_extinguisher", "matched": True, "confidence": 0.9},
        {"object": "door", "matched": True, "confidence": 0.9},  # never reached
    ])
    assert main(["vote", LIB, reports, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["winner"] == "B" and out["tested"] == 3 and out["stopped_early"]
    assert out["recognizer"]["place"] == "B"  # the door confirms it
    assert set(out) >= {"steps", "winner", "weight", "confidence", "stopped_early", "tested"}
    assert set(out["steps"][0]) >= {"object", "votes", "weights"}
    assert set(out["steps"][0]["weights"]) == set("ABCDEF")


def test_vote_says_what_the_recognizer_makes_of_the_thesis_vote(tmp_path, capsys):
    """A frame of A whose fire alarm is missed: the thesis's vote crowns C without testing its
    door; the recognizer's confirmation tests it, and C loses."""
    fiducial_seen = [{"object": "fiducial_1", "matched": True, "confidence": 0.9},
                     {"object": "fire_alarm", "matched": False, "confidence": 0.9}]
    reports = write_reports(tmp_path, fiducial_seen + [
        {"object": "door", "matched": False, "confidence": 0.9}])
    assert main(["vote", LIB, reports, "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["winner"] == "C" and out["recognizer"]["place"] is None
    assert [c["object"] for c in out["recognizer"]["confirmations"]] == ["door"]
    assert main(["vote", LIB, reports]) == 1
    text = capsys.readouterr().out
    assert "the thesis's vote" in text and "winner C" in text
    assert "not recognised: C lost its lead on confirmation" in text
    # without the door's report the confirmation cannot be replayed
    assert main(["vote", LIB, write_reports(tmp_path, fiducial_seen), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["recognizer"]["missing"] == ["door"]


def test_vote_applies_the_minimum_confidence(tmp_path, capsys):
    reports = write_reports(tmp_path, [
        {"object": "door", "matched": True, "confidence": 0.9},
        {"object": "chair_2", "matched": False, "confidence": 0.6},
        {"object": "fiducial_1", "matched": True, "confidence": 0.9}])
    assert main(["vote", LIB, reports, "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["winner"] == "F" and out["confidence"] < 0.9
    assert out["recognizer"]["place"] is None and "under 90%" in out["recognizer"]["why"]
    assert main(["vote", LIB, reports, "--min-confidence", "0.3", "--json"]) == 1
    assert "no report for" in json.loads(capsys.readouterr().out)["recognizer"]["why"]


def test_vote_without_winner_exits_1(tmp_path, capsys):
    reports = write_reports(tmp_path, [{"object": "door", "matched": True, "confidence": 0.9}])
    assert main(["vote", LIB, reports, "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["winner"] is None


def test_vote_bad_reports_exit_2_with_one_line(tmp_path, capsys):
    reports = write_reports(tmp_path, [{"object": "piano", "matched": True, "confidence": 0.9}])
    assert main(["vote", LIB, reports]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "[0].object: unknown object 'piano'" in err
    reports = write_reports(tmp_path, [{"object": "door", "matched": "yes", "confidence": 0.9}])
    assert main(["vote", LIB, reports]) == 2
    assert "[0].matched" in capsys.readouterr().err


def test_library_show(capsys):
    assert main(["library", "show", LIB, "--no-images", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["matrix"]["door"] == {"A": 0, "B": 1, "C": 1, "D": 1, "E": 0, "F": 1}
    assert out["quality"]["min"] >= 0.6


def test_library_show_stays_readable_with_many_places_and_long_ids(tmp_path, capsys):
    """45 places with long ids: the summary first, then one place a line (no matrix wider than
    the page); a small library keeps its matrix."""
    import yaml

    from kidnap_recovery.commands.library import WIDTH

    ids = [f"north_wing_corridor_place_{i:02d}" for i in range(45)]
    places = {p: {"trigger": "trigger", "kind": "hallway", "marker": {"x": i, "y": 0, "yaw": 0},
                  "objects": [f"poster_{i}", f"poster_{(i + 1) % 45}"]}
              for i, p in enumerate(ids)}
    lib = tmp_path / "lib.yaml"
    lib.write_text(yaml.safe_dump({
        "triggers": {"trigger": {"width": 0.3, "height": 0.6}},
        "objects": {f"poster_{i}": {"width": 0.4, "height": 0.5} for i in range(45)},
        "places": places}))
    assert main(["library", "show", str(lib), "--no-images"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(len(line) for line in lines) <= WIDTH
    assert lines[1].startswith("quality: mean pairwise distance 0.9")
    assert "smallest 0.6667" in lines[1]
    row = next(i for i, line in enumerate(lines) if line.split()[:2] == [ids[7], "trigger:"])
    assert lines[row].split() == [ids[7], "trigger:", "poster_7,", "poster_8"]
    nearest = " ".join(lines[row + 1:row + 3]).split()  # wrapped under the place's objects
    assert nearest == ["nearest:", ids[6], "0.6667,", ids[8], "0.6667"]
    assert main(["library", "show", LIB, "--no-images"]) == 0
    small = capsys.readouterr().out.splitlines()
    assert small[2].split() == ["A", "B", "C", "D", "E", "F"]  # the matrix, as before


def test_a_negative_point_is_a_value_not_an_option(tmp_path, capsys):
    """Most maps' origins are negative: `--pose -1.5,-2,0` is the pose, not an unknown option
    (argparse's own test for a negative number takes one number only)."""
    out = tmp_path / "view.png"
    world = os.path.join(REPO, "config/atrium_hall/world.yaml")
    assert main(["render", "--world", world, "--pose", "-1.5,-2,0.3", "-o", str(out),
                 "--resolution", "160x120"]) == 0
    assert out.is_file()
    args = build_parser().parse_args(["mark", "--map", "m.yaml", "--candidates", "c.yaml", "--fov",
                               "2,10", "--start", "-3.5,-.5", "-o", "out.yaml"])
    assert args.start == (-3.5, -0.5)
