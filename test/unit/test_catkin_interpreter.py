"""Issue 21: run the catkin way, the nodes get an OpenCV with SIFT and USAC, or refuse to start.

On Noetic, /usr/bin/python3 has Ubuntu 20.04's OpenCV 4.2 (no cv2.SIFT_create, no USAC). This
machine's system cv2 (Debian 12's 4.6) has both, so "an OpenCV without SIFT/USAC" is a stand-in
`cv2` package placed first on PYTHONPATH in a temp dir: a version string and the constants the
modules read at import, nothing else. The half where the node starts uses the real venv that
`make setup` builds: catkin_make in a temp workspace, `source devel/setup.bash` in a clean
environment (no venv on PATH), roslaunch, and the node's process is checked for the venv's
interpreter and the venv's cv2.
"""
import os
import random
import signal
import socket
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
VENV_PYTHON = os.path.join(REPO, ".venv", "bin", "python3")
SYSTEM_PYTHON = "/usr/bin/python3"
NOETIC = "/opt/ros/noetic/setup.bash"

STAND_IN = '''"""Stand-in for Ubuntu 20.04's OpenCV 4.2 (test_catkin_interpreter.py): no SIFT_create
in the main module (4.4) and no USAC (4.5); any other upper-case name is a constant (0)."""
__version__ = "4.2.0"


def __getattr__(name):
    if name.isupper() and name != "USAC_MAGSAC":
        return 0
    raise AttributeError(name)
'''


def clean_env(home, **extra):
    """A login-like environment: no venv on PATH, no PYTHONPATH, ROS's set-up only if sourced."""
    env = {"HOME": str(home), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8",
           "ROS_HOME": str(home / "ros")}
    env.update(extra)
    return env


@pytest.fixture
def old_opencv(tmp_path):
    (tmp_path / "cv2").mkdir()
    (tmp_path / "cv2" / "__init__.py").write_text(STAND_IN)
    return tmp_path


@pytest.mark.skipif(not os.path.exists(SYSTEM_PYTHON), reason="no /usr/bin/python3")
@pytest.mark.parametrize("argv, prefix", [
    (["scripts/recovery_node"], "kidnap_recovery: "),
    (["-m", "kidnap_recovery.cli", "library", "show", "config/broun_hall/library.yaml"],
     "kidnap_recovery library: "),
], ids=["node", "cli"])
def test_the_system_python_with_opencv_4_2_refuses_in_one_line(old_opencv, argv, prefix):
    env = clean_env(old_opencv, PYTHONPATH=f"{old_opencv}:{REPO}/src")
    # no master: the node refuses before rospy.init_node, which would wait for one
    out = subprocess.run([SYSTEM_PYTHON] + argv, cwd=REPO, env=env, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.splitlines()
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith(prefix + "OpenCV 4.2.0 at "), lines[0]
    assert "has no cv2.SIFT_create, cv2.USAC_MAGSAC" in lines[0]
    assert "; fix: " in lines[0] and "opencv-python-headless>=4.8,<4.12" in lines[0]
    assert out.stdout == ""


def _bash(script, env, **kw):
    return subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True, **kw)


def _ros_setup():
    return f"source {NOETIC} && " if os.path.exists(NOETIC) else ""


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """A catkin workspace holding this package (a symlink), built after `make setup`."""
    if not os.access(VENV_PYTHON, os.X_OK):
        pytest.skip("no .venv: `make setup` builds it")
    ws = tmp_path_factory.mktemp("catkin_ws")
    (ws / "src").mkdir()
    (ws / "src" / "kidnap_recovery").symlink_to(REPO)
    env = clean_env(ws)
    if not _bash(f"{_ros_setup()}command -v catkin_make", env).stdout:
        pytest.skip("catkin_make not found")
    built = _bash(f"{_ros_setup()}cd {ws} && catkin_make -j1 -DCATKIN_ENABLE_TESTING=OFF", env,
                  timeout=300)
    assert built.returncode == 0, built.stdout[-2000:] + built.stderr[-2000:]
    return ws


def test_catkin_make_gives_the_scripts_the_venvs_interpreter(workspace):
    venv_python = workspace / "src" / "kidnap_recovery" / ".venv" / "bin" / "python3"
    scripts = sorted(os.listdir(os.path.join(REPO, "scripts")))
    assert scripts
    for name in scripts:
        relay = workspace / "devel" / "lib" / "kidnap_recovery" / name
        assert relay.read_text().splitlines()[0] == f"#!{venv_python}", name


LAUNCH = """<launch>
  <node pkg="kidnap_recovery" type="recovery_node" name="kidnap_recovery" required="true">
    <rosparam command="load" file="$(find kidnap_recovery)/config/recovery.yaml"/>
    <rosparam command="load" file="$(find kidnap_recovery)/config/broun_hall/library.yaml"
              ns="library"/>
    <param name="library_dir" value="$(find kidnap_recovery)/config/broun_hall"/>
  </node>
</launch>
"""


def _free_port():
    """A free port below the kernel's ephemeral range. A port the kernel hands out for port 0
    and takes back is soon handed out again, here to roslaunch's own XML-RPC server, which it
    starts before the master: "port 44571 is already in use", and the master never came up."""
    with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
        ephemeral = int(f.read().split()[0])
    for port in random.Random().sample(range(20000, min(ephemeral, 30000)), 200):
        with socket.socket() as s:
            try:
                s.bind(("localhost", port))
            except OSError:
                continue
            return port
    raise RuntimeError("no free port in 20000-30000")


def test_roslaunch_from_the_devel_space_starts_the_node_with_the_pinned_opencv(workspace):
    launch = workspace / "node.launch"
    launch.write_text(LAUNCH)
    port = _free_port()
    env = clean_env(workspace, ROS_MASTER_URI=f"http://localhost:{port}")
    sourced = f"{_ros_setup()}source {workspace}/devel/setup.bash && "
    roslaunch = subprocess.Popen(["bash", "-c", f"{sourced}exec roslaunch -p {port} {launch}"],
                                 env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 text=True, start_new_session=True)
    try:
        # ~status (latched) is published at the end of start-up; first the master must be up
        wait = (f"{sourced}for i in $(seq 60); do rostopic list >/dev/null 2>&1 && break; "
                "sleep 1; done; rostopic echo -n 1 /kidnap_recovery/status/message")
        status = _bash(wait, env, timeout=120)
        # "waiting for a recovery request", then what it waits for (the map: none here)
        assert status.returncode == 0 and "waiting" in status.stdout, status.stdout + status.stderr
        info = _bash(f"{sourced}rosnode info /kidnap_recovery", env, timeout=30).stdout
        pid = int(next(line.split()[-1] for line in info.splitlines()
                       if line.startswith("Pid:")))
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            interpreter = f.read().split(b"\0")[0].decode()
        assert interpreter == str(workspace / "src" / "kidnap_recovery" / ".venv" / "bin" /
                                  "python3")
        venv_cv2 = subprocess.run([VENV_PYTHON, "-c", "import cv2, os; "
                                   "print(os.path.realpath(os.path.dirname(cv2.__file__)))"],
                                  capture_output=True, text=True, check=True).stdout.strip()
        with open(f"/proc/{pid}/maps") as f:
            loaded = {os.path.realpath(line.split()[-1]) for line in f if "cv2" in line}
        assert any(p.startswith(venv_cv2 + os.sep) for p in loaded), (venv_cv2, loaded)
    finally:
        os.killpg(roslaunch.pid, signal.SIGINT)
        try:
            roslaunch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(roslaunch.pid, signal.SIGKILL)
            roslaunch.wait()
