#!/usr/bin/env python3
"""Faults during operation (recovery_faults.test): this node stands between the simulator and
the recovery node (inputs_ns:=faulty/), relaying the camera, camera_info, scan, amcl_pose, /tf,
/tf_static and /clock, and breaks them one at a time: held back, stopped, late, corrupted, or
shifted back in time as a restarted bag. Each fault must show on ~status, no pose may come from
stale data (the robot is kidnapped while its camera or laser is out), and the node must resume
by itself when the input returns."""
import collections
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tf2_msgs.msg import TFMessage

from sim_truth import FACING_B, POSE_LIMIT, START_FACING_A, Recorder, error, wait_for

FAULTY = "faulty/"
BAG_RESTART = 30.0  # s the clock jumps back


class Relay:
    """Republishes `topic` on FAULTY + topic through `edit` (which may drop a message by
    returning None), `delay` s late (wall time) when set; `on` False drops everything, `hold`
    keeps it until released."""

    def __init__(self, topic, cls, edit=lambda m: m, latch=False, buff_size=65536):
        self.topic, self.cls, self.edit, self.latch = topic, cls, edit, latch
        self.on, self.hold, self.delay = True, False, 0.0
        self.queue = collections.deque()
        self.pub = rospy.Publisher(FAULTY + topic, cls, queue_size=5, latch=latch)
        rospy.Subscriber(topic, cls, self._on_msg, queue_size=5, buff_size=buff_size)

    def _on_msg(self, msg):
        if self.on:
            self.queue.append((time.monotonic() + self.delay, msg))

    def pump(self):
        while not self.hold and self.queue and self.queue[0][0] <= time.monotonic():
            msg = self.edit(self.queue.popleft()[1])
            pub = self.pub
            if msg is None or pub is None:
                continue
            try:
                pub.publish(msg)
            except rospy.ROSException:
                # stop_advertising() closed it meanwhile: that message was to be dropped anyway,
                # and the pump thread (which carries /clock) must live on
                continue

    def stop_advertising(self):
        """As if the publishing node went away (not merely silent)."""
        self.pub.unregister()
        self.pub = None

    def advertise(self):
        self.pub = rospy.Publisher(FAULTY + self.topic, self.cls, queue_size=5,
                                   latch=self.latch)


class FaultChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_fault_checks")
        cls.shift = rospy.Duration(0)  # the clock and every stamp, as a bag restarted
        cls.zero_info, cls.localizer_up = False, True
        cls.encoding = None
        cls.relays = {
            "clock": Relay("clock", Clock, cls._shift_clock),
            "image": Relay("camera/image_raw", Image, cls._edit_image, buff_size=2 ** 26),
            "info": Relay("camera/camera_info", CameraInfo, cls._edit_info),
            "scan": Relay("scan", LaserScan, cls._shift_header),
            "amcl_pose": Relay("amcl_pose", PoseWithCovarianceStamped, cls._shift_header),
            "tf": Relay("tf", TFMessage, cls._edit_tf),
            "tf_static": Relay("tf_static", TFMessage, cls._edit_tf, latch=True),
        }
        cls.relays["tf_static"].hold = True  # TF missing at start-up
        threading.Thread(target=cls._pump, daemon=True).start()
        cls.rec = Recorder()

    # -- the relays' edits -------------------------------------------------------------------
    @classmethod
    def _shift_clock(cls, msg):
        return Clock(clock=msg.clock - cls.shift) if cls.shift else msg

    @classmethod
    def _shift_header(cls, msg):
        msg.header.stamp -= cls.shift
        return msg

    @classmethod
    def _edit_image(cls, msg):
        if cls.encoding == "rgb8":  # a camera that sends rgb8: the same picture
            bgr = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
            msg.data, msg.encoding = bgr[:, :, ::-1].tobytes(), "rgb8"
        elif cls.encoding:
            msg.encoding = cls.encoding
        return cls._shift_header(msg)

    @classmethod
    def _edit_info(cls, msg):
        if cls.zero_info:  # a driver without its calibration file
            msg.K, msg.P = [0.0] * 9, [0.0] * 12
        return cls._shift_header(msg)

    @classmethod
    def _edit_tf(cls, msg):
        if not cls.localizer_up:  # the localizer's map -> odom goes with it
            msg.transforms = [t for t in msg.transforms if t.header.frame_id != "map"]
        for t in msg.transforms:
            t.header.stamp -= cls.shift
        return msg if msg.transforms else None

    @classmethod
    def _pump(cls):
        while not rospy.is_shutdown():
            for relay in cls.relays.values():
                relay.pump()
            time.sleep(0.005)

    # -- helpers -----------------------------------------------------------------------------
    def wait_status(self, key, contains, timeout=10):
        """~status with KeyValue `key` containing `contains` ('ok': the input is fine)."""
        wait_for(lambda: contains in self.rec.status_values().get(key, ""), timeout,
                 f"~status {key}: '{contains}' (last: {self.rec.status_values().get(key)})")
        return self.rec.status

    def assert_refused(self, key, contains, fault):
        """With the fault on: reported on ~status; ~recover fails at once, publishing no pose
        (the robot is kidnapped first: a pose from data held from before would be wrong)."""
        status = self.wait_status(key, contains)
        self.assertGreaterEqual(status.level, DiagnosticStatus.WARN, status.message)
        since = self.rec.kidnap(FACING_B if error(self.rec.truth[-1], START_FACING_A)[0] < 1
                                else START_FACING_A)
        res = self.rec.recover()
        self.assertFalse(res.success, f"{fault}: recovered anyway: {res.message}")
        self.assertIn(key, res.message)
        # ~result goes out before the service answers, but may arrive after
        wait_for(lambda: self.rec.results and self.rec.results[-1]["status"] == "failed", 2,
                 f"the failure on ~result (last: {self.rec.results[-1:]})")
        wait_for(lambda: self.rec.status.level == DiagnosticStatus.ERROR, 2, "an ERROR status")
        rospy.sleep(1.0)
        self.assertEqual(self.rec.poses_since(since), [], f"a pose with {fault}")
        return since

    def assert_resumes(self, key, since, what):
        """The input is back: the pending recovery resumes unasked, with the right pose."""
        wait_for(lambda: self.rec.poses_since(since), 20, f"the recovery to resume after {what}")
        _, stamp, p = self.rec.poses_since(since)[0]
        dist, ang = error(p, self.rec.truth_at(stamp))
        self.assertLessEqual(dist, POSE_LIMIT[0], f"after {what}: {p}")
        self.assertLessEqual(ang, POSE_LIMIT[1], f"after {what}: {p}")
        self.wait_status(key, "ok")

    # -- tests (run in name order, one fault at a time) --------------------------------------
    def test_a_tf_missing_at_start_up(self):
        status = self.wait_status("tf", "no base_footprint -> camera_optical_frame", 60)
        self.assertIn("no base_footprint -> laser", self.rec.status_values()["tf"])
        self.assertGreaterEqual(status.level, DiagnosticStatus.WARN)
        # after a start-up's grace the waiting start-up recovery is reported as a failure
        wait_for(lambda: self.rec.results, 15, "the waiting recovery reported on ~result")
        self.assertEqual(self.rec.results[-1]["status"], "failed")
        self.assertIn("tf", self.rec.results[-1]["reason"])
        self.assertEqual(self.rec.poses, [])
        self.relays["tf_static"].hold = False
        self.assert_resumes("tf", rospy.Time(0), "the TF came")

    def test_b_localizer_not_running(self):
        type(self).localizer_up = False
        self.relays["amcl_pose"].stop_advertising()
        status = self.wait_status("localizer", "not running")
        self.assertEqual(status.level, DiagnosticStatus.WARN, status.message)
        since = self.rec.kidnap(FACING_B)
        res = self.rec.recover()  # recovering needs no localizer, only refining does
        self.assertTrue(res.success, res.message)
        self.assert_resumes("camera", since, "a recovery without localizer")
        type(self).localizer_up = True
        self.relays["amcl_pose"].advertise()
        self.wait_status("localizer", "ok")

    def test_c_camera_stops_and_comes_back(self):
        self.relays["image"].on = False
        since = self.assert_refused("camera", "no /faulty/camera/image_raw for", "no camera")
        self.relays["image"].on = True
        self.assert_resumes("camera", since, "the camera came back")

    def test_cc_camera_driver_dies_and_comes_back(self):
        self.relays["image"].on = self.relays["info"].on = False
        self.wait_status("camera_info", "no /faulty/camera/camera_info for")
        since = self.assert_refused("camera", "no /faulty/camera/image_raw for", "no driver")
        self.relays["image"].on = self.relays["info"].on = True
        self.assert_resumes("camera", since, "the driver came back")
        self.wait_status("camera_info", "ok")

    def test_d_camera_lags(self):
        self.relays["image"].delay = 2.5
        since = self.assert_refused("camera", "late", "a lagging camera")
        self.relays["image"].delay = 0.0
        self.assert_resumes("camera", since, "the camera caught up")

    def test_e_laser_stops(self):
        self.relays["scan"].on = False
        since = self.assert_refused("laser", "no /faulty/scan for", "no laser")
        self.relays["scan"].on = True
        self.assert_resumes("laser", since, "the laser came back")

    def test_f_tf_late(self):
        self.relays["tf"].delay = 3.0
        self.wait_status("odometry", "s old")
        self.assertIn("s old", self.rec.status_values()["localizer"])
        since = self.rec.kidnap(START_FACING_A)
        res = self.rec.recover()  # the sensors' mounts are static: a pose still comes
        self.assertTrue(res.success, res.message)
        self.relays["tf"].delay = 0.0
        self.assert_resumes("odometry", since, "a recovery with late TF")

    def test_g_camera_info_zeros(self):
        type(self).zero_info = True
        since = self.assert_refused("camera_info", "zeros", "a camera_info of zeros")
        type(self).zero_info = False
        self.assert_resumes("camera_info", since, "a calibrated camera_info")

    def test_h_unsupported_encoding(self):
        type(self).encoding = "jpeg"
        since = self.assert_refused("camera", "unsupported image encoding 'jpeg'", "jpeg")
        type(self).encoding = "rgb8"  # a supported one other than the simulator's bgr8
        self.assert_resumes("camera", since, "rgb8 frames")
        type(self).encoding = None

    def test_i_time_jumps_back(self):
        n = len(self.rec.poses)
        type(self).shift = rospy.Duration(BAG_RESTART)
        # unasked: a clock going back means the pose is unknown
        wait_for(lambda: len(self.rec.poses) > n, 20, "a recovery after the clock jumped back")
        # this node's clock is the simulator's own: a pose of the restarted timeline is stamped
        # about BAG_RESTART s before it arrives, however long its recovery took (a search)
        for rx, stamp, p in self.rec.poses[n:]:
            self.assertLess(stamp, rx - rospy.Duration(BAG_RESTART / 2),
                            "a pose stamped in the timeline before the jump")
        self.wait_status("camera", "ok")
        self.assertNotEqual(self.rec.status.level, DiagnosticStatus.ERROR,
                            self.rec.status.message)

    def test_z_no_pose_was_ever_wrong(self):
        def shift(rx, stamp):  # poses of the restarted timeline are BAG_RESTART s behind
            return BAG_RESTART if (rx - stamp).to_sec() > BAG_RESTART / 2 else 0.0

        self.assertGreaterEqual(len(self.rec.poses), 6)
        self.assertEqual(self.rec.wrong_poses(shift), [])


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_fault_checks", FaultChecks)
