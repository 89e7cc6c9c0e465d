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
    from kidnap_recovery.evaluation.campaigns import mcl_params
    from kidnap_recovery.ros.bag import record
    from kidnap_recovery.sim.drive import Route

    d = tmp_path_factory.mktemp("bags")
    (d / "route.yaml").write_text(ROUTE)
    route = Route.load(str(d / "route.yaml"))
    out = {}
    for compressed in (False, True):
        path = str(d / f"drive_{'jpeg' if compressed else 'raw'}.bag")
        out[compressed] = (path, record(world, route, path, camera_hz=2.0, compressed=compressed,
                                        seed=3, localizer_config=mcl_params()[0]))
    return out


def test_the_recording_holds_the_topics_of_rosbag_record(recorded):
    import rosbag

    for compressed, (path, summary) in recorded.items():
        with rosbag.Bag(path) as bag:
            topics = bag.get_type_and_topic_info().topics
        image = "/camera/image_raw/compressed" if compressed else "/camera/image_raw"
        assert set(topics) == {image, "/camera/camera_info", "/scan", "/tf", "/tf_static",
                               "/amcl_pose", "/ground_truth"}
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
