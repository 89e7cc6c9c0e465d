"""package.xml's rosdep keys are what the code imports (issue 21): each third-party import of
src/ and scripts/ has its <exec_depend>, each of test/ its <exec_depend> or <test_depend>, and
nothing is declared that neither an import nor a launch file needs; bench/ and tools/ import
only those or the optional tools' packages (requirements-tools.txt). The core's OpenCV pins are
requirements.txt's."""
import ast
import importlib.util
import os
import sys
import sysconfig
import xml.etree.ElementTree as ET

from kidnap_recovery import opencv_check

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# import name -> rosdep key. A ROS package's key is its name; Python packages have rosdistro's
# rosdep/python.yaml keys. rosbag is a catkin package of ros_comm on Noetic (key `rosbag`;
# python.yaml has no python3-rosbag).
ROSDEP_KEYS = {
    "cv2": "python3-opencv", "numpy": "python3-numpy", "yaml": "python3-yaml",
    "scipy": "python3-scipy", "rospkg": "python3-rospkg", "pytest": "python3-pytest",
    **{name: name for name in (
        "rospy", "rosbag", "cv_bridge", "tf2_ros", "tf2_py", "tf2_msgs", "std_msgs", "sensor_msgs",
        "geometry_msgs", "nav_msgs", "std_srvs", "visualization_msgs", "rosgraph_msgs",
        "diagnostic_msgs", "rostest", "rosgraph", "rosnode", "roslib", "roslaunch", "genpy")},
}
# declared though nothing imports them: what the launch files start (test_launch.py checks
# those) and what the tests run
NOT_IMPORTED = {"rviz", "amcl", "map_server", "urg_node", "usb_cam",
                "xvfb"}  # rviz.test runs rviz under xvfb-run
OPTIONAL_TOOLS = {"skimage"}  # tools/make_atrium_hall.py: requirements-tools.txt


def declared(kind):
    root = ET.parse(os.path.join(REPO, "package.xml")).getroot()
    return {e.text.strip() for e in root.findall(kind)}


def _is_stdlib(name):
    if hasattr(sys, "stdlib_module_names"):  # Python 3.10+
        return name in sys.stdlib_module_names
    spec = importlib.util.find_spec(name)
    return spec is not None and (spec.origin in ("built-in", "frozen") or
                                 spec.origin.startswith(sysconfig.get_paths()["stdlib"]))


def _python_files(folder):
    for root, _, files in os.walk(os.path.join(REPO, folder)):
        for f in files:
            path = os.path.join(root, f)
            if f.endswith(".py") or os.path.basename(root) == "scripts":
                yield path


def third_party_imports(*folders):
    """{top-level module: a file importing it} of the folders, without the standard library,
    this package and modules next to the importer (bench's, the tests' helpers)."""
    found = {}
    for folder in folders:
        for path in _python_files(folder):
            for node in ast.walk(ast.parse(open(path).read(), path)):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0:
                    names = [node.module]
                elif (isinstance(node, ast.Call) and getattr(node.func, "attr", "") ==
                      "importorskip" and isinstance(node.args[0], ast.Constant)):
                    names = [node.args[0].value]
                else:
                    continue
                for name in (n.split(".")[0] for n in names):
                    here = os.path.dirname(path)
                    local = os.path.exists(os.path.join(here, name + ".py")) or \
                        os.path.isdir(os.path.join(here, name))
                    if not (local or _is_stdlib(name) or name == "kidnap_recovery"):
                        found.setdefault(name, os.path.relpath(path, REPO))
    return found


def keys(imports):
    unknown = {n: f for n, f in imports.items() if n not in ROSDEP_KEYS}
    assert not unknown, f"imports without a rosdep key in ROSDEP_KEYS: {unknown}"
    return {ROSDEP_KEYS[n]: f for n, f in imports.items()}


def test_exec_depends_are_what_src_and_scripts_import():
    imported = keys(third_party_imports("src", "scripts"))
    exec_deps = declared("exec_depend")
    missing = {k: f for k, f in imported.items() if k not in exec_deps}
    assert not missing, f"package.xml lacks <exec_depend> on {missing} (key: an importer)"
    unused = exec_deps - set(imported) - NOT_IMPORTED
    assert not unused, f"package.xml declares {sorted(unused)}, which nothing imports"


def test_test_depends_cover_what_the_tests_import():
    imported = keys(third_party_imports("test"))
    deps = declared("exec_depend") | declared("test_depend")
    missing = {k: f for k, f in imported.items() if k not in deps}
    assert not missing, f"package.xml lacks <test_depend> on {missing}"
    unused = declared("test_depend") - set(imported) - NOT_IMPORTED
    assert not unused, f"package.xml's <test_depend> {sorted(unused)}: nothing imports them"


def test_bench_and_tools_import_only_declared_or_optional_packages():
    imported = third_party_imports("bench", "tools")
    optional = {n: f for n, f in imported.items() if n in OPTIONAL_TOOLS}
    deps = declared("exec_depend") | declared("test_depend")
    missing = {k: f for k, f in keys({n: f for n, f in imported.items()
                                      if n not in optional}).items() if k not in deps}
    assert not missing, f"bench/tools import undeclared {missing}"
    tools = open(os.path.join(REPO, "requirements-tools.txt")).read()
    assert "scikit-image" in tools and set(optional) <= OPTIONAL_TOOLS


def test_the_scanner_sees_imports_of_each_kind():
    found = third_party_imports("src")
    assert {"cv2", "numpy", "yaml", "rospy", "rospkg"} <= set(found)  # import, from, lazy
    assert "os" not in found and "kidnap_recovery" not in found
    assert "roslaunch" in third_party_imports("test")  # pytest.importorskip("roslaunch")


def test_the_opencv_check_pins_are_requirements_txt():
    lines = {line.split("#")[0].strip() for line in
             open(os.path.join(REPO, "requirements.txt"))}
    assert opencv_check.OPENCV_PIN in lines and opencv_check.NUMPY_PIN in lines
