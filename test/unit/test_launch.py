"""The launch files, loaded as roslaunch loads them (no master): every combination of their
choices loads; package.xml declares every package they start (so `rosdep install` brings them on
Noetic); sim:=false sets only parameters its drivers read; `roslaunch --nodes / --args` answer
for sim:=false (roslaunch-check style: each node's executable where its package is installed,
skipped with the reason where it is not). Needs ROS's Python (setup.bash), not a master."""
import itertools
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest
import yaml

roslaunch = pytest.importorskip("roslaunch", reason="ROS's Python not found: source setup.bash")
import rospkg  # noqa: E402
import roslib.packages  # noqa: E402
import roslaunch.config  # noqa: E402
import roslaunch.xmlloader  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
LAUNCH = os.path.join(REPO, "launch")
# every value of each choice a launch file offers (the others keep their defaults)
CHOICES = {"sim": ["true", "false"], "localizer": ["builtin", "amcl"],
           "map_server": ["builtin", "ros"], "map_server_pkg": ["kidnap_recovery", "map_server"],
           "demo": ["false", "true"], "rviz": ["false", "true"]}

# The parameters the Noetic releases of the drivers read, from their sources:
# ros-drivers/urg_node melodic-devel (0.1.18, Noetic's): src/urg_node_driver.cpp's pnh_.param
# calls and cfg/URG.cfg (dynamic_reconfigure, which reads its initial values from ~).
URG_NODE_PARAMS = {"ip_address", "ip_port", "serial_port", "serial_baud", "calibrate_time",
                   "synchronize_time", "publish_intensity", "publish_multiecho", "error_limit",
                   "diagnostics_tolerance", "diagnostics_window_time", "get_detailed_status",
                   "tf_prefix", "frame_id", "time_offset", "angle_min", "angle_max", "cluster",
                   "skip"}
# ros-drivers/usb_cam 0.3.7 (Noetic's): nodes/usb_cam_node.cpp's node_.param calls.
USB_CAM_PARAMS = {"video_device", "brightness", "contrast", "saturation", "sharpness",
                  "io_method", "image_width", "image_height", "framerate", "pixel_format",
                  "color_format", "autofocus", "focus", "autoexposure", "exposure", "gain",
                  "auto_white_balance", "white_balance", "camera_frame_id", "camera_name",
                  "camera_info_url"}
USB_CAM_PIXEL_FORMATS = {"yuyv", "uyvy", "mjpeg", "yuvmono10", "rgb24", "grey"}


def declared_args(path):
    """The args a launch file takes (those with a default: the rest are its internals)."""
    return [a.get("name") for a in ET.parse(path).getroot().iter("arg")
            if a.get("default") is not None]


def combinations(path):
    names = [n for n in declared_args(path) if n in CHOICES]
    for values in itertools.product(*(CHOICES[n] for n in names)):
        yield [f"{n}:={v}" for n, v in zip(names, values)]


def load(path, argv=()):
    cfg = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(path, cfg, argv=["test"] + list(argv), verbose=False)
    return cfg


def exec_depends():
    root = ET.parse(os.path.join(REPO, "package.xml")).getroot()
    return {e.text.strip() for e in root.findall("exec_depend")}, \
        {e.text.strip() for e in root.findall("test_depend")}


LAUNCH_FILES = sorted(f for f in os.listdir(LAUNCH) if f.endswith(".launch"))
BROUN_HALL = os.path.join(LAUNCH, "broun_hall.launch")


@pytest.mark.parametrize("name", LAUNCH_FILES)
def test_exec_depends_cover_every_package_the_launch_files_start(name):
    exec_deps, _ = exec_depends()
    started = set()
    for argv in combinations(os.path.join(LAUNCH, name)):
        # nested includes are followed by the loader, their args substituted
        started |= {n.package for n in load(os.path.join(LAUNCH, name), argv).nodes}
    assert started, name
    missing = started - exec_deps - {"kidnap_recovery"}
    assert not missing, f"package.xml lacks <exec_depend> on {sorted(missing)} ({name})"


def test_the_rostests_start_only_declared_packages():
    exec_deps, test_deps = exec_depends()
    tests = os.path.join(REPO, "test", "rostest")
    started = set()
    for name in sorted(f for f in os.listdir(tests) if f.endswith(".test")):
        cfg = load(os.path.join(tests, name))
        started |= {n.package for n in cfg.nodes + cfg.tests}
    assert started - exec_deps - test_deps - {"kidnap_recovery"} == set()


def test_broun_hall_starts_what_each_choice_names():
    def nodes(*argv):
        return {(n.namespace + n.name, n.package) for n in load(BROUN_HALL, argv).nodes}
    for localizer, pkg in (("builtin", "kidnap_recovery"), ("amcl", "amcl")):
        for map_server, map_pkg in (("builtin", "kidnap_recovery"), ("ros", "map_server")):
            for sim in ("true", "false"):
                got = nodes(f"sim:={sim}", f"localizer:={localizer}", f"map_server:={map_server}")
                assert (("/localizer" if localizer == "builtin" else "/amcl"), pkg) in got
                assert ("/map_server", map_pkg) in got
    robot = {name for name, _ in nodes("sim:=false", "rviz:=false")}
    assert robot == {"/urg_node", "/camera", "/map_server", "/laser_mount", "/camera_mount",
                     "/camera_optical", "/localizer", "/kidnap_recovery"}
    assert "/simulator" in {name for name, _ in nodes("sim:=true")}


@pytest.mark.parametrize("argv", [["map_server:=rosmap"], ["localizer:=gmapping"]])
def test_an_unknown_choice_is_refused_by_name(argv):
    with pytest.raises(roslaunch.core.RLException):
        load(BROUN_HALL, argv)


def test_the_drivers_get_only_parameters_their_releases_read():
    cfg = load(BROUN_HALL, ["sim:=false"])
    params = {k: v.value for k, v in cfg.params.items()}
    urg = {k.split("/")[-1] for k in params if k.startswith("/urg_node/")}
    cam = {k.split("/")[-1] for k in params if k.startswith("/camera/")}
    assert urg and urg <= URG_NODE_PARAMS, urg - URG_NODE_PARAMS
    assert cam and cam <= USB_CAM_PARAMS, cam - USB_CAM_PARAMS
    assert params["/camera/pixel_format"] in USB_CAM_PIXEL_FORMATS
    # the frames the recovery node and the localizer look up in TF
    assert params["/urg_node/frame_id"] == "laser"
    assert params["/camera/camera_frame_id"] == "camera_optical_frame"


def test_the_mounts_are_arguments_with_the_simulated_robots_defaults():
    world = yaml.safe_load(open(os.path.join(REPO, "config", "broun_hall", "world.yaml")))
    mount, laser = world["camera"]["mount"], world["laser"]
    cfg = load(BROUN_HALL, ["sim:=false"])
    args = {n.name: n.args.split() for n in cfg.nodes}
    assert [float(v) for v in args["laser_mount"][:3]] == [laser["x"], laser["y"], laser["z"]]
    assert float(args["laser_mount"][3]) == laser["yaw"]
    assert [float(v) for v in args["camera_mount"][:5]] == [mount[k] for k in
                                                            ("x", "y", "z", "yaw", "pitch")]
    moved = {n.name: n.args.split() for n in load(
        BROUN_HALL, ["sim:=false", "camera_z:=0.6", "camera_pitch:=0.1", "laser_roll:=3.1416"]
    ).nodes}
    assert moved["camera_mount"][2] == "0.6" and moved["camera_mount"][4] == "0.1"
    assert moved["laser_mount"][5] == "3.1416"


def test_the_calibration_file_is_what_camera_calibration_writes():
    # camera_calibration's ost.yaml / camera_info_manager's file (camera_calibration_parsers)
    cal = yaml.safe_load(open(os.path.join(REPO, "config", "broun_hall", "camera.yaml")))
    assert set(cal) == {"image_width", "image_height", "camera_name", "camera_matrix",
                        "distortion_model", "distortion_coefficients", "rectification_matrix",
                        "projection_matrix"}
    for key, (rows, cols) in {"camera_matrix": (3, 3), "rectification_matrix": (3, 3),
                              "projection_matrix": (3, 4)}.items():
        assert (cal[key]["rows"], cal[key]["cols"]) == (rows, cols), key
        assert len(cal[key]["data"]) == rows * cols, key
    assert cal["distortion_model"] == "plumb_bob"
    assert cal["distortion_coefficients"]["rows"] == 1
    assert len(cal["distortion_coefficients"]["data"]) == cal["distortion_coefficients"]["cols"]


def roslaunch_cli(*argv):
    return subprocess.run(["roslaunch", *argv], capture_output=True, text=True, timeout=60)


def test_roslaunch_nodes_lists_the_robots_nodes():
    out = roslaunch_cli("--nodes", "kidnap_recovery", "broun_hall.launch", "sim:=false",
                        "localizer:=amcl", "map_server:=ros")
    assert out.returncode == 0, out.stderr
    assert set(out.stdout.split()) == {"/urg_node", "/camera", "/map_server", "/laser_mount",
                                       "/camera_mount", "/camera_optical", "/amcl",
                                       "/kidnap_recovery", "/rviz"}


# the nodes sim:=false adds (the others run in the rostests)
ROBOT_NODES = [(n.namespace + n.name, n.package, n.type)
               for n in load(BROUN_HALL, ["sim:=false", "localizer:=amcl", "map_server:=ros"]).nodes
               if n.name not in {"amcl", "kidnap_recovery", "rviz"}]


@pytest.mark.parametrize("node,package,node_type", ROBOT_NODES, ids=[n[0] for n in ROBOT_NODES])
def test_each_robot_node_resolves_to_an_executable(node, package, node_type):
    """roslaunch-check's question, per node: is its package installed, its executable there?"""
    try:
        rospkg.RosPack().get_path(package)
    except rospkg.ResourceNotFound:
        pytest.skip(f"package {package} is not installed here (Noetic: rosdep install "
                    "--from-paths . -y, or tools/setup.sh)")
    assert roslib.packages.find_node(package, node_type), f"{package}/{node_type}"
    out = roslaunch_cli("--args", node, "kidnap_recovery", "broun_hall.launch", "sim:=false",
                        "localizer:=amcl", "map_server:=ros")
    assert out.returncode == 0 and node_type in out.stdout, out.stdout + out.stderr


# the launch files that start broun_hall.launch in another shipped building: its folder, library
BUILDING_LAUNCHES = {"atrium_hall.launch": ("atrium_hall", "library.yaml"),
                     "broun_hall_marked.launch": ("broun_hall_marked", "world_library.yaml")}


@pytest.mark.parametrize("name", sorted(BUILDING_LAUNCHES))
def test_a_building_launch_file_runs_everything_in_its_building(name):
    folder, library = BUILDING_LAUNCHES[name]
    base = os.path.realpath(os.path.join(REPO, "config", folder))
    params = {k: p.value for k, p in load(os.path.join(LAUNCH, name), ["demo:=true"]).params.items()}

    def path(key):
        return os.path.realpath(params[key])
    assert path("/simulator/world") == path("/kidnap_demo/world") == f"{base}/world.yaml"
    assert path("/simulator/map") == path("/kidnap_demo/map") == f"{base}/map.yaml"
    assert path("/kidnap_recovery/library_file") == f"{base}/{library}"


@pytest.mark.parametrize("name", LAUNCH_FILES)
def test_no_parameter_is_null(name):
    """roslaunch cannot set a null parameter (XML-RPC has none): a library with `key: null`
    stopped the launch before any node started (the marking planner wrote min_distance: null)."""
    def nulls(value, key):
        if isinstance(value, dict):
            return [n for k, v in value.items() for n in nulls(v, f"{key}/{k}")]
        if isinstance(value, list):
            return [n for i, v in enumerate(value) for n in nulls(v, f"{key}[{i}]")]
        return [key] if value is None else []
    for argv in combinations(os.path.join(LAUNCH, name)):
        cfg = load(os.path.join(LAUNCH, name), argv)
        assert [n for k, p in cfg.params.items() for n in nulls(p.value, k)] == [], argv
