"""opencv_check: the features the package needs, the one line naming what is missing, and the
fix for the interpreter running (issue 21). The node and CLI halves, with /usr/bin/python3 and
catkin, are in test_catkin_interpreter.py."""
import os
import subprocess
import sys

import pytest

from kidnap_recovery import opencv_check
from kidnap_recovery.errors import InputError, MissingDependency
from kidnap_recovery.opencv_check import (MARKER_IMAGES, RECOGNITION, TAG_DETECTION,
                                          fix_command, require_opencv)

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PINS = '"opencv-python-headless>=4.8,<4.12" "numpy>=1.21,<2"'


def test_the_pinned_opencv_has_every_feature():
    for features in (RECOGNITION, MARKER_IMAGES, TAG_DETECTION):
        require_opencv(features)


def test_a_missing_feature_is_named_with_the_version_and_the_fix():
    import cv2

    with pytest.raises(MissingDependency) as e:
        require_opencv(("SIFT_create", "aruco.NoSuchDetector"))
    msg = str(e.value)
    assert isinstance(e.value, InputError) and "\n" not in msg
    assert msg.startswith(f"OpenCV {cv2.__version__} at {cv2.__file__} has no "
                          "cv2.aruco.NoSuchDetector (")  # SIFT_create is there
    assert msg.endswith(f"fix: {fix_command()}")


@pytest.mark.parametrize("venv, managed, expected", [
    (True, False, f"{sys.executable} -m pip install {PINS}"),
    (False, False, f"{sys.executable} -m pip install --user {PINS}"),  # Ubuntu 20.04
    (False, True, f"`make -C {REPO} setup`, then `source {REPO}/setup.bash`"),  # PEP 668
])
def test_the_fix_is_for_the_interpreter_running(monkeypatch, tmp_path, venv, managed, expected):
    monkeypatch.setattr(sys, "base_prefix", "/elsewhere" if venv else sys.prefix)
    monkeypatch.setattr(opencv_check.sysconfig, "get_path", lambda name: str(tmp_path))
    if managed:
        (tmp_path / "EXTERNALLY-MANAGED").write_text("[externally-managed]\n")
    assert fix_command().startswith(expected)


def _system_cv2_lacks_the_aruco_api():
    probe = "import cv2; print(hasattr(cv2, 'aruco') and hasattr(cv2.aruco, 'ArucoDetector'))"
    try:
        out = subprocess.run(["/usr/bin/python3", "-c", probe], capture_output=True, text=True,
                             env={"PATH": "/usr/bin:/bin"}, timeout=30)
    except FileNotFoundError:
        return False
    return out.returncode == 0 and out.stdout.strip() == "False"


@pytest.mark.skipif(not _system_cv2_lacks_the_aruco_api(),
                    reason="the system Python has no cv2 older than 4.7 (Debian 12's is 4.6)")
def test_a_real_older_opencv_is_refused_for_the_tag_peer():
    """Debian 12's system cv2 (4.6) has SIFT and USAC but not the ArUco API of 4.7."""
    code = ("from kidnap_recovery.opencv_check import *\nrequire_opencv()\n"
            "require_opencv(TAG_DETECTION)")
    out = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                         env={"PATH": "/usr/bin:/bin", "PYTHONPATH": os.path.join(REPO, "src")},
                         timeout=30)
    assert out.returncode == 1
    last = out.stderr.splitlines()[-1]
    assert last.startswith("kidnap_recovery.errors.MissingDependency: OpenCV 4.")
    assert "has no cv2.aruco.generateImageMarker, cv2.aruco.ArucoDetector (" in last
