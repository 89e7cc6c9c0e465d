"""The library quality report: poor objects, places lost with their weakest object, look-alike
objects across places, a proposed voting order."""
import os
from types import SimpleNamespace

import cv2
import numpy as np

from conftest import REPO
from kidnap_recovery import artwork, cli, quality
from kidnap_recovery.library import Library
from kidnap_recovery.matching import ObjectMatcher

SHIPPED = os.path.join(REPO, "config", "broun_hall", "library.yaml")


def test_show_reports_findability_of_the_shipped_library(capsys):
    assert cli.main(["library", "show", SHIPPED]) == 0
    out = capsys.readouterr().out
    # A = {fiducial 1, fire alarm}: without its fire alarm it is C's fiducial alone
    assert "warning: place A is not told apart when its weakest object (fire_alarm)" in out
    assert "place F is not told apart" not in out  # four objects: one missed is no loss
    assert "has one object" not in out  # every place has two or more
    order = out.split("proposed voting order (most telling first): ")[1].split("\n")[0]
    # the fire alarm (3 of the 6 places) and the door (4 of 6) split the places most evenly and
    # are found far; which comes first is the detectability model's figures
    assert order.split(", ")[0] in ("fire_alarm", "door")


def _library(tmp_path, pictures):
    for name, img in pictures.items():
        cv2.imwrite(str(tmp_path / f"{name}.png"), img)
    return Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {n: {"image": f"{n}.png", "width": 0.5, "height": 0.7} for n in pictures},
        "places": {f"P{i}": {"trigger": "t", "kind": "hallway",
                             "marker": {"x": 0, "y": 0, "yaw": 0}, "objects": [n]}
                   for i, n in enumerate(pictures)}}, source=str(tmp_path / "lib.yaml"),
        base_dir=str(tmp_path))


def test_two_crops_of_one_photo_are_look_alikes(tmp_path):
    big = artwork.poster(600, 840, 77)
    lib = _library(tmp_path, {"left": big[:600, :420], "right": big[240:, 180:],
                              "other": artwork.road_block(420, 600)})
    pairs = quality.lookalikes(lib, ObjectMatcher(lib))
    assert ("left", "right") in pairs or ("right", "left") in pairs
    assert not any("other" in p for p in pairs)


def test_a_plain_object_gets_a_warning(tmp_path):
    disc = np.full((480, 480, 3), 200, np.uint8)
    cv2.circle(disc, (240, 240), 150, (40, 40, 160), -1)
    cv2.putText(disc, "EXIT", (150, 260), cv2.FONT_HERSHEY_SIMPLEX, 2, (255, 255, 255), 5)
    lib = _library(tmp_path, {"disc": disc, "poster": artwork.poster(420, 600, 5)})
    model = SimpleNamespace(limits=lambda o, r=0.5: (200, 30) if o == "disc" else (40, 75),
                            rate=lambda o, s, a: 0.2 if o == "disc" else 1.0)
    figures = quality.object_figures(lib, model, ObjectMatcher(lib), 1000.0)
    assert figures["disc"]["warning"].startswith("disc: ") and "beyond 4 m in 20% of views" in \
        figures["disc"]["warning"]
    assert figures["poster"]["warning"] is None and figures["poster"]["reach_m"] > 10


def test_a_place_of_one_object_is_warned_of(capsys):
    from kidnap_recovery.commands.library import print_findability
    print_findability({"objects": {"poster": {"keypoints": 900, "reach_m": 9.0,
                                              "max_angle_deg": 60, "warning": None}},
                       "without_weakest": {"P": {"weakest": "poster", "told_apart": False}},
                       "lookalikes": [], "one_picture": ["P"], "proposed_order": ["poster"],
                       "triggers": {"trigger": 13.0, "exit_sign": 8.5},
                       "beyond_reach": {"Q": {"band_m": 14.0, "trigger": "trigger",
                                              "reach_m": 13.0}}})
    out = capsys.readouterr().out
    assert ("warning: the planned bands of 1 place end beyond the 13 m at which their trigger "
            "'trigger' is found head-on (Q 14 m)") in out
    assert "'exit_sign' is found head-on" not in out
    assert "warning: place P has one object: a stray trigger beside a copy of its picture" in out
    assert "triggers: found head-on up to (m; detectability.trigger_reach): trigger 13, " \
        "exit_sign 8.5" in out


def test_a_planned_band_beyond_the_triggers_reach_is_found():
    """The marked building's bands end at its trigger's 13 m (`mark --reach`); a camera mode
    that finds the trigger only to 12 m leaves the places planned past it, and only those."""
    from kidnap_recovery.commands.library import beyond_reach
    lib = Library.load(os.path.join(REPO, "config", "broun_hall_marked", "world_library.yaml"))
    assert beyond_reach(lib, {"trigger": 13.0}) == {}
    short = beyond_reach(lib, {"trigger": 12.0})
    # A to 12.2 m, G and F2 to 13; B and K to 10.1, F to 8.7
    assert {"A", "G", "F2"} <= set(short) and not {"B", "K", "F"} & set(short)
    assert short["A"] == {"band_m": 12.2, "trigger": "trigger", "reach_m": 12.0}
    unplanned = Library.load(os.path.join(REPO, "config", "broun_hall", "library.yaml"))
    assert beyond_reach(unplanned, {"trigger": 1.0}) == {}  # no plan, no band
