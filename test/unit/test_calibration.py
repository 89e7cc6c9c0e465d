"""Fitting the thesis's distance model and the `calibrate` command."""
import math
import os

import numpy as np
import pytest

from conftest import REPO
from kidnap_recovery import calibration as calib
from kidnap_recovery.camera import CameraModel
from kidnap_recovery.cli import main

CAM = CameraModel.from_sensor_geometry()
DIST = [2, 4, 6, 8, 10, 12, 14]
ANGLES = [-30, -20, -10, -5, 0, 5, 10, 20, 30]


def test_exact_samples_recover_the_focal_length_and_the_arctangent():
    cal = calib.fit(calib.synthetic_samples(CAM, 0.6, DIST, ANGLES, quantise=False), 1280)
    assert cal.r == pytest.approx(CAM.fy, rel=1e-6)
    for x in (80, 200, 639, 640, 900, 1200):  # within the samples' ±30°
        assert cal.bearing(x) == pytest.approx(-math.atan((x - 640) / CAM.fx), abs=5e-4)
    assert cal.sigma_distance < 1e-6


def test_pixel_counting_gives_a_residual_like_the_thesis():
    cal = calib.fit(calib.synthetic_samples(CAM, 0.6, DIST, ANGLES), 1280)
    assert cal.r == pytest.approx(CAM.fy, rel=2e-3)
    assert 0.01 < cal.sigma_distance < 0.1  # thesis: 43.4 mm
    assert cal.residuals["max_relative_distance_error"] < 0.012


def test_distance_is_the_thesis_formula():
    cal = calib.ThesisCalibration(1000.0, (-0.5,), (-0.5,), 1280)
    assert cal.distance(0.6, 100.0, math.radians(60)) == pytest.approx(12.0)
    assert cal.bearing(960) == pytest.approx(-0.25) and cal.bearing(320) == pytest.approx(0.25)


def test_too_few_samples_are_refused():
    samples = calib.synthetic_samples(CAM, 0.6, [5], [-10, 0, 10])
    with pytest.raises(calib.CalibrationError, match="at least 4"):
        calib.fit(samples, 1280)
    only_angles = [dict(s, distance_m=math.nan) for s in
                   calib.synthetic_samples(CAM, 0.6, [5], ANGLES)]
    with pytest.raises(calib.CalibrationError, match="r needs at least 2"):
        calib.fit(only_angles, 1280)


def test_csv_round_trip_and_bad_csv(tmp_path):
    samples = calib.synthetic_samples(CAM, 0.6, DIST, ANGLES)
    samples[0]["angle_deg"] = math.nan
    path = str(tmp_path / "s.csv")
    calib.write_samples(path, samples)
    back = calib.read_samples(path)
    assert math.isnan(back[0]["angle_deg"]) and back[1] == samples[1]
    (tmp_path / "bad.csv").write_text("x_px,distance_m\n1,2\n")
    with pytest.raises(calib.CalibrationError, match="missing column"):
        calib.read_samples(str(tmp_path / "bad.csv"))


def test_calibrate_command_writes_what_it_prints(tmp_path, capsys):
    csv_path, out = str(tmp_path / "s.csv"), str(tmp_path / "cal.yaml")
    calib.write_samples(csv_path, calib.synthetic_samples(CAM, 0.6, DIST, ANGLES))
    assert main(["calibrate", csv_path, "-o", out]) == 0
    text = capsys.readouterr().out
    cal = calib.ThesisCalibration.load(out)
    assert f"r = {cal.r:.3f}" in text and "residual sigma" in text
    assert cal.to_dict() == calib.fit(calib.read_samples(csv_path), 1280).to_dict()


def test_calibrate_command_bad_input_exits_2(tmp_path, capsys):
    (tmp_path / "bad.csv").write_text("nothing\n")
    assert main(["calibrate", str(tmp_path / "bad.csv")]) == 2
    assert "missing column" in capsys.readouterr().err
    assert main(["calibrate"]) == 2


def test_the_configured_calibration_fits_the_simulated_c920():
    cal = calib.ThesisCalibration.load(os.path.join(REPO, "config", "broun_hall",
                                                    "calibration.yaml"))
    assert cal.r == pytest.approx(CAM.fy, rel=2e-3) and cal.image_width == 1280
    x = np.linspace(0, 1279, 50)
    err = [abs(cal.bearing(v) + math.atan((v - 640) / CAM.fx)) for v in x]
    assert max(err) < math.radians(0.1)


def test_calibrate_from_photos_of_the_trigger(tmp_path, capsys):
    """The second form: photos at known distances and bearings, the trigger found by ORB."""
    import cv2
    from kidnap_recovery.camera import CameraMount
    from kidnap_recovery.geometry import marker_corners, project_marker
    from kidnap_recovery.library import Library, MarkerPose

    lib_path = os.path.join(REPO, "config", "broun_hall", "library.yaml")
    trigger = Library.load(lib_path).triggers["trigger"]
    picture = cv2.imread(trigger.image)
    h, w = picture.shape[:2]
    mount = CameraMount()
    marker = MarkerPose(0.0, 0.0, 0.0, mount.z)  # at camera height, as for the thesis's samples
    rng = np.random.default_rng(3)
    rows = ["image,distance_m,angle_deg"]
    views = [(d, a) for d in (2.0, 3.0) for a in (-20, -12, -5, 5, 12, 20)]
    for k, (dist, ang) in enumerate(views):
        # camera `dist` in front of the marker, turned so the marker is `ang` to its left
        yaw = math.pi - math.radians(ang)
        pose = (dist - mount.x * math.cos(yaw), -mount.x * math.sin(yaw), yaw)
        quad = project_marker(marker_corners(trigger), marker, marker.z, pose, CAM, mount)
        src = np.float32([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]])
        hom = cv2.getPerspectiveTransform(src, np.float32(quad))
        frame = rng.integers(90, 140, (720, 1280, 3), dtype=np.uint8)
        cv2.warpPerspective(picture, hom, (1280, 720), frame, borderMode=cv2.BORDER_TRANSPARENT)
        cv2.imwrite(str(tmp_path / f"{k}.png"), frame)
        rows.append(f"{k}.png,{dist},{ang}")
    (tmp_path / "samples.csv").write_text("\n".join(rows) + "\n")
    out = str(tmp_path / "cal.yaml")
    assert main(["calibrate", "--images", str(tmp_path), "--library", lib_path, "--degree", "2",
                 "-o", out]) == 0
    cal = calib.ThesisCalibration.load(out)
    assert cal.r == pytest.approx(CAM.fy, rel=0.02)
    assert cal.bearing(300) == pytest.approx(-math.atan(-340 / CAM.fx), abs=math.radians(0.5))
    assert cal.residuals["max_relative_distance_error"] < 0.03
