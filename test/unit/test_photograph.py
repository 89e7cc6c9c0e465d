"""`kidnap_recovery photograph`: library photos taken with the simulated camera are photos of
the world's pictures (found by SIFT, the picture's aspect ratio), reproducible for a seed."""
import dataclasses
import os

import cv2
import numpy as np
import pytest
import yaml

from kidnap_recovery.cli import main
from kidnap_recovery.errors import InputError
from kidnap_recovery.sim.photograph import (CRAMPED_STAND_OFF_M, DISTANCE_M, STAND_OFF_M,
                                            distance_range, take)
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = os.path.join(REPO, "config", "atrium_hall", "world.yaml")
OBJECTS = {"astronaut": (0.6, 0.6), "page": (0.6, 0.3)}


def small_library(tmp_path, objects=OBJECTS):
    lib = {"triggers": {"trigger": {"image": "t.png", "width": 0.3, "height": 0.6}},
           "objects": {k: {"image": f"images/{k}.png", "width": w, "height": h}
                       for k, (w, h) in objects.items()},
           "places": {"p": {"trigger": "trigger", "kind": "hallway",
                            "marker": {"x": 4.0, "y": 0.0, "yaw": 1.5708},
                            "objects": list(objects)}}}
    path = tmp_path / "library.yaml"
    path.write_text(yaml.safe_dump(lib))
    return str(path)


def test_photos_are_of_the_worlds_pictures_and_reproducible(tmp_path, capsys):
    lib = small_library(tmp_path)
    args = ["photograph", "--world", WORLD, "--library", lib, "--seed", "4"]
    assert main(args + ["--out", str(tmp_path / "a")]) == 0
    assert main(args + ["--out", str(tmp_path / "b")]) == 0
    assert "SIFT keypoints" in capsys.readouterr().out
    world = World.load(WORLD)
    sift = cv2.SIFT_create()
    for oid, (w, h) in OBJECTS.items():
        a = cv2.imread(str(tmp_path / "a" / f"{oid}.png"))
        assert np.array_equal(a, cv2.imread(str(tmp_path / "b" / f"{oid}.png")))
        assert a.shape[1] / a.shape[0] == pytest.approx(w / h, rel=0.02)
        tex = cv2.imread(next(o.texture for o in world.objects if o.label == oid), 0)
        kp_t, des_t = sift.detectAndCompute(tex, None)
        kp_p, des_p = sift.detectAndCompute(cv2.cvtColor(a, cv2.COLOR_BGR2GRAY), None)
        good = [m for m, n in cv2.BFMatcher().knnMatch(des_p, des_t, k=2)
                if m.distance < 0.75 * n.distance]
        src = np.float32([kp_p[m.queryIdx].pt for m in good])
        dst = np.float32([kp_t[m.trainIdx].pt for m in good]) * a.shape[1] / tex.shape[1]
        hom, inliers = cv2.findHomography(src, dst, cv2.RANSAC, 3.0)
        assert inliers.sum() >= 20
        # rectified and cropped: the photo's corners land near the picture's
        corners = np.float32([[0, 0], [a.shape[1], 0], [a.shape[1], a.shape[0]],
                              [0, a.shape[0]]]).reshape(-1, 1, 2)
        moved = cv2.perspectiveTransform(corners, hom).reshape(-1, 2) - corners.reshape(-1, 2)
        assert np.abs(moved).max() < 0.05 * max(a.shape[:2])


def test_photos_go_over_the_library_images_by_default(tmp_path):
    lib = small_library(tmp_path, {"page": (0.6, 0.3)})
    os.makedirs(tmp_path / "images")
    assert main(["photograph", "--world", WORLD, "--library", lib]) == 0
    assert cv2.imread(str(tmp_path / "images" / "page.png")) is not None


def test_a_person_steps_back_from_a_picture_that_would_not_fit():
    world = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
    door = next(o for o in world.objects if o.id == "B_door")  # 0.9 x 2.0 m, down a hallway
    near, far = distance_range(door, world.camera)
    assert near > DISTANCE_M[1] and far == near
    photo, (x, y, z), d, _ = take(world, door, np.random.default_rng(0))
    assert d == pytest.approx(near) and abs(z - door.z) <= 0.1 + 1e-9
    assert photo.shape[0] > photo.shape[1]


def test_a_person_steps_in_to_frame_a_small_picture():
    world = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
    sign = next(o for o in world.objects if o.label == "fire_alarm")  # 0.2 x 0.3 m
    near, far = distance_range(sign, world.camera)
    assert near == DISTANCE_M[0] and near <= far < DISTANCE_M[1]
    photo, _, d, _ = take(world, sign, np.random.default_rng(0))
    assert near <= d <= far and photo.shape[0] >= 0.4 * world.camera.height - 5


def test_no_room_to_step_back_is_one_clear_error():
    world = World.load(WORLD)
    door = next(o for o in world.objects if o.id == "door_w_s")  # across a 3 m corridor
    with pytest.raises(InputError, match=r"objects\[\d+\] \(door_w_s\): no pose 3.4-3.4 m"):
        take(world, door, np.random.default_rng(0), tries=5)


def with_shelf(world, y):
    """Atrium Hall with a shelf along the south wall, y m in front of it (x 1-5): the astronaut
    at (3.1, 0) is then at the end of a narrow aisle."""
    return dataclasses.replace(world, segments=np.vstack([world.segments, [[1.0, y, 5.0, y]]]),
                               segment_colors=np.vstack([world.segment_colors,
                                                         world.segment_colors[:1]]))


def test_in_a_narrow_aisle_a_person_steps_in_with_their_back_to_the_shelf():
    world = with_shelf(World.load(WORLD), 1.2)
    astronaut = next(o for o in world.objects if o.id == "SW_astronaut")
    near, _ = distance_range(astronaut, world.camera)
    assert near > 1.2 - STAND_OFF_M  # no room to stand where a person usually would
    photo, (x, y, z), d, _ = take(world, astronaut, np.random.default_rng(0))
    assert d < near and y <= 1.2 - CRAMPED_STAND_OFF_M + 1e-9
    assert photo.shape[1] / photo.shape[0] == pytest.approx(1.0, rel=0.02)


def test_an_object_nothing_frames_is_said_and_the_others_photographed(tmp_path, capsys):
    data = yaml.safe_load(open(WORLD))
    data["walls"].append({"points": [[1.0, 0.5], [5.0, 0.5]]})  # 0.5 m in front of it
    for o in data["objects"]:
        if o.get("texture"):
            o["texture"] = os.path.join(os.path.dirname(WORLD), o["texture"])
    world = tmp_path / "world.yaml"
    world.write_text(yaml.safe_dump(data))
    lib = small_library(tmp_path)
    assert main(["photograph", "--world", str(world), "--library", lib, "--out",
                 str(tmp_path / "photos")]) == 2
    err = capsys.readouterr().err
    assert "(SW_astronaut): no pose" in err and "1 of 2 objects not photographed (astronaut" in err
    assert os.listdir(tmp_path / "photos") == ["page.png"]


def test_an_object_the_world_does_not_hang_is_refused(tmp_path, capsys):
    lib = small_library(tmp_path, {"unicorn": (0.5, 0.5)})
    assert main(["photograph", "--world", WORLD, "--library", lib, "--out",
                 str(tmp_path)]) == 2
    assert "objects.unicorn: no picture labelled 'unicorn'" in capsys.readouterr().err


def test_an_output_that_cannot_be_written_is_one_clear_error(tmp_path, capsys):
    lib = small_library(tmp_path, {"page": (0.6, 0.3)})
    (tmp_path / "file").write_text("")
    assert main(["photograph", "--world", WORLD, "--library", lib, "--out",
                 str(tmp_path / "file" / "sub")]) == 2
    assert "cannot create the directory" in capsys.readouterr().err
