"""Camera intrinsics, calibration files and the mount transform."""
import math
import os

import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery.camera import CameraError, CameraModel, CameraMount


def test_c920_from_sensor_geometry_takes_the_pixel_pitch_from_the_width():
    cam = CameraModel.from_sensor_geometry()
    assert cam.fx == cam.fy == pytest.approx(3.67 / (4.80 / 1280))  # 978.67 px
    assert (cam.cx, cam.cy, cam.width, cam.height) == (640.0, 360.0, 1280, 720)
    # the 4:3 mode of the same sensor has the same angular pixel size per width
    vga = CameraModel.from_sensor_geometry(width=640, height=480)
    assert vga.fx == pytest.approx(cam.fx / 2)
    with pytest.raises(CameraError, match="does not fit"):
        CameraModel.from_sensor_geometry(width=1280, height=1280)


def test_project_is_the_pinhole():
    cam = CameraModel.from_sensor_geometry()
    px = cam.project([[1.0, -0.5, 4.0], [0.0, 0.0, 2.0]])
    assert px == pytest.approx(np.array([[640 + cam.fx / 4, 360 - cam.fy / 8], [640, 360]]))


def test_distortion_moves_points():
    pts = np.array([[0.5, 0.3, 1.0]])
    ideal = CameraModel(640, 480, 500.0, 500.0, 320.0, 240.0).project(pts)
    seen = CameraModel(640, 480, 500.0, 500.0, 320.0, 240.0, [-0.2, 0.05, 0, 0, 0]).project(pts)
    r_ideal, r_seen = np.linalg.norm(ideal - [320, 240]), np.linalg.norm(seen - [320, 240])
    assert r_seen < r_ideal - 5  # barrel distortion pulls points in


def test_camera_info_round_trip_and_refusals():
    cam = CameraModel.from_sensor_geometry(width=640, height=480)
    info = cam.to_camera_info_dict()
    assert info["P"][:3] == info["K"][:3] and len(info["P"]) == 12
    back = CameraModel.from_camera_info(info)
    assert back.K == pytest.approx(cam.K) and back.frame_id == cam.frame_id
    with pytest.raises(CameraError, match="uncalibrated"):
        CameraModel.from_camera_info({"K": [0.0] * 9, "D": [], "width": 640, "height": 480})
    with pytest.raises(CameraError, match="9 values"):
        CameraModel.from_camera_info({"K": [1.0] * 4, "D": [], "width": 640, "height": 480})


def test_yaml_round_trip_and_bad_files(tmp_path):
    cam = CameraModel(800, 600, 610.5, 612.0, 401.2, 299.7, [0.1, -0.02, 0.001, 0.0, 0.0])
    path = str(tmp_path / "cam.yaml")
    cam.save_yaml(path, camera_name="test")
    back = CameraModel.load_yaml(path)
    assert back.K == pytest.approx(cam.K) and back.distortion == pytest.approx(cam.distortion)
    assert (back.width, back.height) == (800, 600)
    (tmp_path / "bad.yaml").write_text("image_width: 640\n")
    with pytest.raises(CameraError, match="missing"):
        CameraModel.load_yaml(str(tmp_path / "bad.yaml"))
    with pytest.raises(CameraError, match="cannot read"):
        CameraModel.load_yaml(str(tmp_path / "absent.yaml"))


def test_the_configured_camera_is_the_simulated_c920():
    cam = CameraModel.load_yaml(os.path.join(REPO, "config", "broun_hall", "camera.yaml"))
    ref = CameraModel.from_sensor_geometry()
    assert cam.K == pytest.approx(ref.K) and not np.any(cam.distortion)


def test_mount_maps_the_optical_axes_to_the_robot():
    mount = CameraMount()  # x 0.10, z 0.45, level
    # optical z (forward) is base x, optical x (right) is base -y, optical y (down) is base -z
    assert mount.to_base([[0, 0, 1]]) == pytest.approx(np.array([[1.10, 0.0, 0.45]]))
    assert mount.to_base([[1, 0, 0]]) == pytest.approx(np.array([[0.10, -1.0, 0.45]]))
    assert mount.to_base([[0, 1, 0]]) == pytest.approx(np.array([[0.10, 0.0, -0.55]]))
    turned = CameraMount(yaw=math.pi / 2, pitch=math.radians(30))  # left, tilted down
    axis = turned.to_base([[0, 0, 1]])[0] - turned.translation
    assert axis == pytest.approx([0.0, math.cos(math.radians(30)), -0.5], abs=1e-12)
    pts = np.random.default_rng(1).normal(size=(5, 3))
    assert turned.to_camera(turned.to_base(pts)) == pytest.approx(pts)
    t = turned.matrix
    assert t[:3, :3] @ pts[0] + t[:3, 3] == pytest.approx(turned.to_base(pts[:1])[0])


def test_undistort_inverts_the_lens():
    cam = CameraModel(1280, 720, 900.0, 900.0, 640.0, 360.0, [-0.2, 0.05, 0.0, 0.0, 0.0])
    ideal = np.array([[100.0, 80.0], [640.0, 360.0], [1200.0, 700.0]])
    seen = cam.project(np.column_stack([(ideal - [640.0, 360.0]) / 900.0, np.ones(3)]))
    assert np.abs(seen - ideal).max() > 20  # the lens moves the corners
    assert cam.undistort(seen) == pytest.approx(ideal, abs=0.05)


def test_a_camera_with_distortion_renders():
    from kidnap_recovery.sim.renderer import Renderer
    from kidnap_recovery.sim.world import World
    world = World.load(os.path.join(REPO, "config", "broun_hall", "world.yaml"))
    pose = (6.5, 1.5, math.pi)
    straight = Renderer(world).render_clean(pose).astype(int)
    lens = CameraModel(**{**vars(world.camera),
                          "distortion": np.array([-0.04, 0.015, 0.0, 0.0, 0.0])})
    bent = Renderer(world, camera=lens).render_clean(pose).astype(int)
    assert bent.shape == straight.shape
    h, w = straight.shape[:2]
    centre = (slice(h // 2 - 20, h // 2 + 20), slice(w // 2 - 20, w // 2 + 20))
    assert np.abs(bent[centre] - straight[centre]).mean() < 2  # the lens leaves the centre
    assert np.abs(bent - straight).mean() > 5 * np.abs(bent[centre] - straight[centre]).mean()
