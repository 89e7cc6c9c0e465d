"""The CLI's contract: JSON shapes and exit codes (0 ok, 1 no recognition, 2 bad input)."""
import json
import os

import yaml

from kidnap_recovery.cli import main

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
    assert set(out) >= {"steps", "winner", "weight", "confidence", "stopped_early", "tested"}
    assert set(out["steps"][0]) >= {"object", "votes", "weights"}
    assert set(out["steps"][0]["weights"]) == set("ABCDEF")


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
