"""Bags: the simulator records one (made here, at test time), the reader gives back its frames
with what the robot knew, and bad bags are refused in one line."""
import math
import os

import numpy as np
import pytest

from conftest import REPO

pytest.importorskip("rosbag")

WORLD = os.path.join(REPO, "config", "broun_hall", "world.yaml")
ROUTE = """speed: 0.4
waypoints:
  - {x: 5.0, y: 1.5, yaw: 3.1416}
  - {x: 3.5, y: 1.5}
  - {x: 3.5, y: 1.5, yaw: 2.8, pause: 0.5}
"""


@pytest.fixture(scope="module")
def world():
    from kidnap_recovery.sim.world import World

    return World.load(WORLD)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, world):
    """A short drive towards place A: 2 frames a second, raw and compressed."""
    from kidnap_recovery.ros.bag import record
    from kidnap_recovery.sim.drive import Route

    d = tmp_path_factory.mktemp("bags")
    (d / "route.yaml").write_text(ROUTE)
    route = Route.load(str(d / "route.yaml"))
    out = {}
    for compressed in (False, True):
        path = str(d / f"drive_{'jpeg' if compressed else 'raw'}.bag")
        out[compressed] = (path, record(world, route, path, camera_hz=2.0, compressed=compressed,
                                        seed=3))
    return out


def test_the_recording_holds_the_topics_of_rosbag_record(recorded):
    import rosbag

    for compressed, (path, summary) in recorded.items():
        with rosbag.Bag(path) as bag:
            topics = bag.get_type_and_topic_info().topics
        image = "/camera/image_raw/compressed" if compressed else "/camera/image_raw"
        assert set(topics) == {image, "/camera/camera_info", "/scan", "/tf", "/tf_static",
                               "/amcl_pose", "/ground_truth/pose"}
        assert topics[image].message_count == summary.frames
        assert 10 <= summary.frames <= 20  # keep the suite fast: recognition needs full size


def test_frames_carry_the_camera_mount_scan_and_both_poses(recorded, world):
    from kidnap_recovery.ros.bag import read_frames

    path, summary = recorded[False]
    frames = list(read_frames(path))
    assert len(frames) == summary.frames
    stamps = [f.stamp for f in frames]
    assert np.allclose(np.diff(stamps), 0.5)
    for f in frames:
        assert f.image.shape == (720, 1280, 3) and f.image.dtype == np.uint8
        assert (f.camera.width, f.camera.height) == (1280, 720)
        assert np.allclose(f.camera.K, world.camera.K)
        m = world.camera_mount
        assert (f.mount.x, f.mount.y, f.mount.z) == pytest.approx((m.x, m.y, m.z))
        assert (f.mount.yaw, f.mount.pitch) == pytest.approx((m.yaw, m.pitch), abs=1e-9)
        assert f.scan is not None and len(f.scan.ranges) == world.laser.count
        assert f.robot_covariance.shape == (3, 3)
        # the localizer tracks the truth within a few centimetres on this short drive
        assert math.hypot(f.robot_pose[0] - f.truth_pose[0],
                          f.robot_pose[1] - f.truth_pose[1]) < 0.1
    x, y, yaw = frames[0].truth_pose
    assert (x, y, math.cos(yaw)) == pytest.approx((5.0, 1.5, -1.0), abs=1e-3)
    assert frames[-1].truth_pose[2] == pytest.approx(2.8, abs=math.radians(2.5))


def test_every_takes_every_nth_frame_and_compressed_frames_decode(recorded):
    from kidnap_recovery.ros.bag import read_frames

    raw = list(read_frames(recorded[False][0]))
    third = list(read_frames(recorded[False][0], every=3))
    assert [f.stamp for f in third] == [f.stamp for f in raw[::3]]
    jpeg = list(read_frames(recorded[True][0]))
    assert [f.stamp for f in jpeg] == [f.stamp for f in raw]
    # the same seed renders the same frames: JPEG at quality 90 stays close to them
    diff = np.abs(jpeg[0].image.astype(int) - raw[0].image.astype(int)).mean()
    assert 0 < diff < 4


LIB = os.path.join(REPO, "config", "broun_hall", "library.yaml")
MAP = os.path.join(REPO, "config", "broun_hall", "map.yaml")


def _cli(argv, capfd):
    """Exit code, stdout and stderr of the CLI (capfd also catches OpenCV's C++ stderr)."""
    from kidnap_recovery.cli import main

    try:
        code = main(argv)
    except SystemExit as e:
        code = e.code
    out, err = capfd.readouterr()
    return code, out, err


AGREEING = ("place", "best", "weight", "confidence", "stopped_early", "trigger", "reports",
            "confirmations")


@pytest.mark.parametrize("compressed, every", [(False, 2), (True, 5)])
def test_recognize_bag_agrees_with_recognize_on_the_same_frames(recorded, tmp_path, capfd, rec,
                                                                compressed, every):
    """Exactly: each frame saved as a PNG (lossless) gives the same answer, object by object."""
    import json

    import cv2

    from kidnap_recovery.commands.recognize import to_dict
    from kidnap_recovery.ros.bag import read_frames

    path = recorded[compressed][0]
    code, out, err = _cli(["recognize", "--bag", path, "--library", LIB, "--every", str(every),
                           "--json", "--annotate", str(tmp_path / "annotated")], capfd)
    assert code == 0 and err == "", err
    from_bag = json.loads(out)
    frames = list(read_frames(path, every=every))
    assert sorted(os.listdir(tmp_path / "annotated")) == [f"frame_{f.stamp:.3f}.png"
                                                          for f in frames]
    assert [d["stamp"] for d in from_bag] == [round(f.stamp, 6) for f in frames]
    assert sum(d["place"] == "A" for d in from_bag) >= len(frames) - 1
    for i, (d, f) in enumerate(zip(from_bag, frames)):
        png = str(tmp_path / "frame.png")
        cv2.imwrite(png, f.image)
        if i == 0:  # the command itself once; then what it runs, the library described once
            code, out, err = _cli(["recognize", png, "--library", LIB, "--json"], capfd)
            from_png = json.loads(out)
            assert code == (0 if d["place"] else 1)
        else:
            from_png = to_dict(rec.recognize(cv2.imread(png, cv2.IMREAD_COLOR)))
        assert {k: from_png[k] for k in AGREEING} == {k: d[k] for k in AGREEING}
        assert d["robot_pose"] == pytest.approx(list(f.robot_pose), abs=1e-4)


def test_replay_recovers_each_frame_near_the_localizer_and_the_truth(recorded, tmp_path, capfd):
    import json

    out_dir = tmp_path / "replay"
    code, out, err = _cli(["replay", "--bag", recorded[True][0], "--library", LIB, "--map", MAP,
                           "--every", "3", "--out", str(out_dir)], capfd)
    assert code == 0 and err == "", err
    lines = out.splitlines()
    assert sum(line.startswith("t=") for line in lines) == 4
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["frames"] == 4 and summary["recovered"] >= 3
    assert summary["places"] == ["A"]
    # the marker's pose agrees with both within the recovery's usual error (README: ~1-2 cm)
    assert summary["truth_error_m"]["max"] < 0.1 and summary["reference_error_m"]["max"] < 0.15
    assert summary["truth_error_deg"]["max"] < 1.5
    assert (out_dir / "frames.csv").read_text().count("\n") == 5
    assert (out_dir / "map.png").stat().st_size > 0


# -- bad bags ------------------------------------------------------------------------------------
def _rewrite(src, dst, edit):
    """A copy of a bag, each message through edit(topic, msg): a message, or None to drop it."""
    import rosbag

    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, "w") as bag_out:
        for topic, msg, t in bag_in.read_messages():
            msg = edit(topic, msg)
            if msg is not None:
                bag_out.write(topic, msg, t)
    return dst


def _drop(topic):
    return lambda t, msg: None if t == topic else msg


def _drop_frame(frame):
    def edit(topic, msg):
        if topic == "/tf_static":
            msg.transforms = [t for t in msg.transforms if t.child_frame_id != frame]
        return msg
    return edit


def _set(topic, **fields):
    def edit(t, msg):
        if t == topic:
            for k, v in fields.items():
                setattr(msg, k, v(getattr(msg, k)) if callable(v) else v)
        return msg
    return edit


@pytest.fixture(scope="module")
def bad_bags(recorded, tmp_path_factory):
    d = tmp_path_factory.mktemp("bad_bags")
    raw = recorded[False][0]
    bags = {
        "no_info": _rewrite(raw, str(d / "no_info.bag"), _drop("/camera/camera_info")),
        "no_images": _rewrite(raw, str(d / "no_images.bag"), _drop("/camera/image_raw")),
        "no_tf": _rewrite(raw, str(d / "no_tf.bag"), _drop("/tf_static")),
        "no_laser_tf": _rewrite(raw, str(d / "no_laser_tf.bag"), _drop_frame("laser")),
        "info_size": _rewrite(raw, str(d / "info_size.bag"),
                              _set("/camera/camera_info", width=640)),
        "info_zeros": _rewrite(raw, str(d / "info_zeros.bag"),
                               _set("/camera/camera_info", K=[0.0] * 9)),
        "short_image": _rewrite(raw, str(d / "short_image.bag"),
                                _set("/camera/image_raw", data=lambda data: data[:1000])),
        "bad_jpeg": _rewrite(recorded[True][0], str(d / "bad_jpeg.bag"),
                             _set("/camera/image_raw/compressed", data=b"\xff\xd8 not a jpeg")),
    }
    with open(raw, "rb") as f:
        data = f.read()
    for name, size in (("truncated", len(data) // 2), ("header_only", 4000)):
        (d / f"{name}.bag").write_bytes(data[:size])
        bags[name] = str(d / f"{name}.bag")
    (d / "text.bag").write_text("not a bag\n")
    bags["text"] = str(d / "text.bag")
    bags["absent"] = str(d / "absent.bag")
    bags["raw"] = raw
    return bags


BAD_BAGS = [
    ("no_info", [], "/camera/camera_info: no sensor_msgs/CameraInfo"),
    ("no_images", [], "/camera/image_raw: no such topic and no other image topic"),
    ("raw", ["--topic", "/camera/nope"], "/camera/nope: no such topic (image topics: "
                                         "/camera/image_raw)"),
    ("raw", ["--topic", "/scan"], "/scan: holds sensor_msgs/LaserScan, not images"),
    ("no_tf", [], "/tf_static: no transform from the robot's base to the camera's frame "
                  "'camera_optical_frame'"),
    ("no_laser_tf", [], "/tf_static: no transform from the robot's base to the laser's frame "
                        "'laser' of /scan"),
    ("info_size", [], "/camera/camera_info: camera_info is 640x720 but the image"),
    ("info_zeros", [], "/camera/camera_info: camera_info K has zeros"),
    ("short_image", [], "/camera/image_raw: image at 1.000 s: truncated image"),
    ("bad_jpeg", [], "/camera/image_raw/compressed: image at 1.000 s: cannot decode"),
    ("truncated", [], "truncated or unindexed"),
    ("header_only", [], "truncated or unindexed"),
    ("text", [], "not a readable bag"),
    ("absent", [], "no such file"),
    ("raw", ["--every", "0"], "--every: expected a positive integer"),
]


@pytest.mark.filterwarnings("error")  # a warning is a second line on stderr
@pytest.mark.parametrize("command", ["recognize", "replay"])
@pytest.mark.parametrize("name, extra, message", BAD_BAGS,
                         ids=[f"{c[0]} {' '.join(c[1])}".strip() for c in BAD_BAGS])
def test_bad_bags_exit_2_with_one_line_naming_bag_and_topic(bad_bags, capfd, command, name,
                                                            extra, message):
    argv = [command, "--bag", bad_bags[name], "--library", LIB] + extra
    if command == "replay":
        argv += ["--map", MAP]
    code, out, err = _cli(argv, capfd)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith(f"kidnap_recovery {command}"), err
    assert message in err, err
    if not message.startswith("--"):
        assert os.path.basename(bad_bags[name]) in err


def test_fuzzed_bags_read_or_give_one_line(world, tmp_path):
    """Bytes overwritten, zeroed, repeated or cut anywhere in a small bag (raw and JPEG): every
    frame reads, or one InputError line names the bag; never a traceback."""
    from fuzz import binary_variants, check_loader
    from kidnap_recovery.ros.bag import read_frames, record
    from kidnap_recovery.sim.drive import Route

    (tmp_path / "route.yaml").write_text(ROUTE)
    route = Route.load(str(tmp_path / "route.yaml"))
    for compressed in (False, True):
        path = str(tmp_path / "small.bag")
        # reading needs no full-size frames: 160x90 keeps 150 variants quick
        record(world, route, path, camera_hz=1.0, compressed=compressed, seed=0,
               camera=world.camera_model(160, 90))
        with open(path, "rb") as f:
            data = f.read()
        refused = check_loader(lambda p: list(read_frames(p)), str(tmp_path / "fuzzed.bag"),
                               data, 150, seed=int(compressed), make=binary_variants)
        assert 150 // 3 < refused < 150, refused


def test_without_map_to_odom_the_pose_is_amcl_pose_carried_over_odometry(recorded, tmp_path):
    """A bag recorded without the localizer's TF (tf_broadcast false, or /tf filtered) still
    has a reference: the latest amcl_pose moved with odometry since its stamp; without either,
    the frames come without one."""
    from kidnap_recovery.ros.bag import read_frames

    def no_map_to_odom(topic, msg):
        if topic == "/tf":
            msg.transforms = [t for t in msg.transforms if t.header.frame_id != "map"]
            if not msg.transforms:
                return None
        return msg

    raw = recorded[False][0]
    with_tf = list(read_frames(raw))
    carried = list(read_frames(_rewrite(raw, str(tmp_path / "amcl.bag"), no_map_to_odom)))
    for a, b in zip(with_tf, carried):
        assert math.hypot(a.robot_pose[0] - b.robot_pose[0], a.robot_pose[1] - b.robot_pose[1]) \
            < 0.05
        assert abs(math.remainder(a.robot_pose[2] - b.robot_pose[2], math.tau)) < 0.02
    # amcl_pose comes only when the filter resamples: carrying it over odometry is what makes
    # the frames between two of them agree, not the raw message
    assert any(b.robot_pose != _latest_amcl(raw, b.stamp) for b in carried)
    bare = list(read_frames(_rewrite(raw, str(tmp_path / "bare.bag"), lambda t, m: (
        None if t in ("/tf", "/amcl_pose") else m))))
    assert len(bare) == len(with_tf)
    assert all(f.robot_pose is None and f.robot_covariance is None for f in bare)
    assert all(f.truth_pose is not None and f.scan is not None for f in bare)


def _latest_amcl(path, stamp):
    import rosbag

    from kidnap_recovery.ros.conversions import xy_yaw_from_pose

    with rosbag.Bag(path) as bag:
        poses = [m for _, m, _ in bag.read_messages(topics=["/amcl_pose"])
                 if m.header.stamp.to_sec() <= stamp]
    return xy_yaw_from_pose(poses[-1].pose.pose)
