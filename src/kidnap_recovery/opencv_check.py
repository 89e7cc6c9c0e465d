"""The OpenCV features the package needs, checked where it starts rather than at the first frame.

`rosdep install` on Ubuntu 20.04 (ROS Noetic) brings python3-opencv, OpenCV 4.2: SIFT is in the
main module only since 4.4 (cv2.SIFT_create), USAC since 4.5 (cv2.USAC_MAGSAC) and the ArUco API
used here (generateImageMarker, ArucoDetector) since 4.7. A node started with that OpenCV would
look fine until its first frame, then die of an AttributeError; require_opencv() refuses instead,
in one line with the version found and the command that installs requirements.txt's pins into
the interpreter running (MissingDependency: exit 2 in the CLI and the nodes).
"""
import os
import sys
import sysconfig

from .errors import MissingDependency

# requirements.txt's pins (test/unit/test_dependencies.py checks that they agree)
OPENCV_PIN = "opencv-python-headless>=4.8,<4.12"
NUMPY_PIN = "numpy>=1.21,<2"

# the package's source folder (src/kidnap_recovery/..), where `make setup` builds its venv
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

RECOGNITION = ("SIFT_create", "USAC_MAGSAC")  # matching.py, recognition.py, detectability.py
MARKER_IMAGES = ("aruco.getPredefinedDictionary", "aruco.generateImageMarker")  # artwork.py
TAG_DETECTION = MARKER_IMAGES + ("aruco.DetectorParameters", "aruco.ArucoDetector")  # the peer


def fix_command():
    """The command that puts the pinned OpenCV and numpy under this interpreter."""
    pins = f'"{OPENCV_PIN}" "{NUMPY_PIN}"'
    if sys.prefix != sys.base_prefix:  # a venv (the package's: `make setup`)
        return f"{sys.executable} -m pip install {pins}"
    if os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")):
        # PEP 668 (Debian 12): pip may not touch the system's Python; the package's venv has them
        folder = PACKAGE_DIR if os.path.isfile(os.path.join(PACKAGE_DIR, "Makefile")) \
            else "<the package's source folder>"  # an install space has no Makefile
        return (f"`make -C {folder} setup`, then `source {folder}/setup.bash` "
                "(or catkin_make again: the package's scripts then run in its venv)")
    return f"{sys.executable} -m pip install --user {pins}"  # Ubuntu 20.04's Python 3.8


def _has(module, dotted):
    for name in dotted.split("."):
        module = getattr(module, name, None)
        if module is None:
            return False
    return True


def require_opencv(features=RECOGNITION):
    """MissingDependency unless this interpreter's cv2 imports and has every feature named."""
    try:
        import cv2
    except ImportError as e:  # e.g. the system's cv2, built for numpy 1, under numpy 2
        raise MissingDependency(f"OpenCV does not import for {sys.executable} ({e}); "
                                f"fix: {fix_command()}") from None
    missing = [f"cv2.{f}" for f in features if not _has(cv2, f)]
    if missing:
        raise MissingDependency(
            f"OpenCV {getattr(cv2, '__version__', '(no version)')} at {cv2.__file__} has no "
            f"{', '.join(missing)} (kidnap_recovery needs {OPENCV_PIN}); fix: {fix_command()}")
