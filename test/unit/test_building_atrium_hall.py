"""config/atrium_hall, the second shipped building: its files load and agree with each other,
its library photos are photos of the prints (not the prints), and the evaluation runs there."""
import csv
import json
import os

import cv2
import numpy as np
import pytest

from kidnap_recovery.camera import CameraModel
from kidnap_recovery.cli import main
from kidnap_recovery.gridmap import GridMap
from kidnap_recovery.library import Library
from kidnap_recovery.marking import Candidates
from kidnap_recovery.sim.world import World

from conftest import REPO

BASE = os.path.join(REPO, "config", "atrium_hall")
WORLD, LIB, MAP = (os.path.join(BASE, f) for f in ("world.yaml", "library.yaml", "map.yaml"))


@pytest.fixture(scope="module")
def world():
    return World.load(WORLD)


@pytest.fixture(scope="module")
def library():
    return Library.load(LIB)


def test_library_validates_against_the_map(capsys):
    assert main(["library", "show", LIB, "--map", MAP]) == 0
    assert "8 places, 9 objects" in capsys.readouterr().out


def test_map_is_the_worlds(tmp_path):
    out = tmp_path / "map.yaml"
    assert main(["map", "--world", WORLD, "-o", str(out)]) == 0
    assert np.array_equal(GridMap.load(str(out)).data, GridMap.load(MAP).data), \
        "map.pgm is stale: run `kidnap_recovery map --world config/atrium_hall/world.yaml " \
        "-o config/atrium_hall/map.yaml`"


def test_camera_file_is_the_worlds_camera(world):
    cam = CameraModel.load_yaml(os.path.join(BASE, "camera.yaml"))
    assert (cam.width, cam.height) == (world.camera.width, world.camera.height)
    assert np.allclose(cam.K, world.camera.K)


def test_world_hangs_each_place_as_the_library_says(world, library):
    for pid, place in library.places.items():
        pics = [o for o in world.objects if o.place == pid]
        trig = next(o for o in pics if o.label == "trigger")
        m = place.marker
        assert (trig.x, trig.y, trig.z, trig.yaw) == pytest.approx((m.x, m.y, m.z, m.yaw))
        labels = sorted(o.label for o in pics if o.label not in ("trigger", "room_marker"))
        assert labels == sorted(place.objects), pid
        for o in pics:  # the sizes are the library's
            p = library.objects.get(o.label) or library.triggers.get(o.label) \
                or library.room_marker
            assert (o.width, o.height) == (p.width, p.height), o.id
    room = library.places["room_201"]
    rm = next(o for o in world.objects if o.label == "room_marker")
    assert (rm.x, rm.y, rm.yaw) == pytest.approx((room.second_marker.x, room.second_marker.y,
                                                  room.second_marker.yaw))


def test_candidates_hold_the_library_places(library):
    c = Candidates.load(os.path.join(BASE, "candidates.yaml"))
    for pid, place in library.places.items():
        assert tuple(c.candidates[pid].objects) == tuple(place.objects)
    assert any(not v.objects for v in c.candidates.values())  # bare walls to choose from


def _gray(path):
    return cv2.imread(path, cv2.IMREAD_GRAYSCALE)


OBJECTS = sorted(Library.load(LIB, check_images=False).objects)


@pytest.mark.parametrize("oid", OBJECTS)
def test_library_photos_are_photos_of_the_prints(world, library, oid):
    """A photo of the print, not the print lightly warped: SIFT finds the print in it, the
    whole print with a strip of wall around it (a hand crop; artwork.photograph crops inside),
    seen in perspective (opposite sides of unequal length)."""
    photo = _gray(library.objects[oid].image)
    tex = _gray(next(o.texture for o in world.objects if o.label == oid))
    sift = cv2.SIFT_create()
    kp_p, des_p = sift.detectAndCompute(photo, None)
    kp_t, des_t = sift.detectAndCompute(tex, None)
    pairs = [m for m, n in cv2.BFMatcher().knnMatch(des_t, des_p, k=2)
             if m.distance < 0.75 * n.distance]
    src = np.float32([kp_t[m.queryIdx].pt for m in pairs])
    dst = np.float32([kp_p[m.trainIdx].pt for m in pairs])
    hom, inliers = cv2.findHomography(src, dst, cv2.RANSAC, 3.0)
    assert inliers.sum() >= 15
    h, w = tex.shape
    corners = np.float32([[0, 0], [w, 0], [w, h], [0, h]]).reshape(-1, 1, 2)
    seen = cv2.perspectiveTransform(corners, hom).reshape(-1, 2) / photo.shape[::-1]
    assert seen.min() > 0.005 and seen.max() < 0.995, seen  # the wall shows on every side
    sides = np.diff(np.vstack([seen, seen[:1]]) * photo.shape[::-1], axis=0)
    lengths = np.hypot(sides[:, 0], sides[:, 1])
    assert max(abs(lengths[0] - lengths[2]) / lengths[0],
               abs(lengths[1] - lengths[3]) / lengths[1]) > 0.02


def test_two_objects_have_little_texture(library):
    sift = cv2.SIFT_create()
    counts = {k: len(sift.detect(_gray(p.image))) for k, p in library.objects.items()}
    assert sum(n < 250 for n in counts.values()) >= 2, counts
    assert sum(n > 500 for n in counts.values()) >= 4, counts


def test_evaluation_in_atrium_hall_is_complete(tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["evaluate", "--world", WORLD, "--library", LIB, "--trials", "3", "--seed", "3",
                 "--out", str(out), "--campaign", "random", "offcentre", "adversarial",
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(summary["campaigns"]) == {"random", "offcentre", "adversarial"}
    assert summary["settings"]["thesis_building"] is False
    rows = list(csv.DictReader((out / "trials.csv").open()))
    assert len(rows) == 9
    offcentre = [r for r in rows if r["campaign"] == "offcentre"]
    assert all(r["true_place"] in summary["per_place"] for r in offcentre)
    report = (out / "report.md").read_text()
    for heading in ("## Goals", "as Table 11", "as Table 13", "## Adversarial", "## Plots"):
        assert heading in report
    # the thesis's figures belong to its building, not this one
    assert "Thesis" not in report and "§4.3.1" not in report and "| B |" not in report
    for png in ("error_vs_distance.png", "map.png"):
        assert (out / png).stat().st_size > 1000


def test_mark_warns_of_the_photos_with_little_texture(tmp_path, capsys):
    out = tmp_path / "marked.yaml"
    assert main(["mark", "--map", MAP, "--candidates", os.path.join(BASE, "candidates.yaml"),
                 "--fov", "2,10", "--angle", "60", "--start", "4,6", "-o", str(out),
                 "--prefer-detectable", "--camera", os.path.join(BASE, "camera.yaml")]) == 0
    said = capsys.readouterr()
    warned = {line.split()[1].rstrip(":") for line in said.out.splitlines()
              if line.startswith("warning: ") and "keypoints" in line}
    assert warned == {"moon", "retina"}
    assert "measured" not in said.err  # the shipped cache beside the candidates serves
    assert Library.load(str(out)).places


def test_places_laid_out_alike_share_a_match_in_the_ideal_vote_too(world, library):
    """west_corridor_end's coffee hangs, relative to the trigger, within the landing tolerance
    of north_wall_east's and south_corridor_end's (0.87-0.97 m to a side): a match counts for
    all three, and so it does in V_binary; counted only for equal outlines there, the place's
    confidence was capped at about 0.76 and it was never named."""
    import math

    from kidnap_recovery.recognition import Recognizer
    from kidnap_recovery.sim.renderer import Renderer
    renderer = Renderer(world)
    rec = Recognizer(library, camera=renderer.camera, mount=renderer.mount,
                     gridmap=world.to_gridmap())
    m = library.places["west_corridor_end"].marker
    r = rec.recognize(renderer.render((m.x + 4.3, m.y, math.pi)))
    coffee = next(x for x in r.vote.reports + r.confirmations if x.object == "coffee")
    assert coffee.matched and {"north_wall_east", "west_corridor_end"} <= coffee.counts_for
    assert r.place is not None and r.place.id == "west_corridor_end"
    assert r.vote.confidence >= 0.9
