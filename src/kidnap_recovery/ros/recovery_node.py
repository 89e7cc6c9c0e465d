"""The recovery node: a thin rospy shell around the core's Recoverer.

Subscribes: camera `image_raw` (latest frame only, and only while frames are needed: see
camera_feed.py) + `camera_info`, `scan`, the localizer's `amcl_pose`, `map` (latched; for the
scan check). Publishes: `/initialpose`
(PoseWithCovarianceStamped in `map`, stamped with the image's time), `~result` (std_msgs/String,
JSON of RecoveryResult.to_dict()), `~status` (diagnostic_msgs/DiagnosticStatus, latched),
`~debug_image`, `~places` (MarkerArray, latched), `cmd_vel` while searching. Service `~recover`
(std_srvs/Trigger): runs a recovery and answers with its outcome. Optional map->odom TF
(`~publish_tf`, off by default: amcl owns it, REP 105).

It recovers at start-up (`~recover_on_start`), on `~recover`, and on its own when the robot looks
kidnapped: the localizer's position covariance grows past `~kidnap_covariance`, or the scan stops
agreeing with the map at the localizer's pose for `~kidnap_scans` scans in a row.

Faults: every `~health_period` s it checks its inputs (camera frames and their lag, camera_info,
scan, the sensors' TF, the localizer) and says on ~status what is missing (one KeyValue per input:
"ok" or the problem). A recovery waits while an input it needs is missing (answering ~recover with
the problem), never uses a frame older than `~max_image_lag` or a scan taken more than
`~max_scan_offset` from the frame, and resumes by itself when the input returns. Time moving
backwards (a bag restarted) drops every message of the old timeline and starts a recovery.
"""
import ctypes
import ctypes.util
import json
import math
import sys
import threading

import cv2
import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_msgs.msg import String
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import Marker, MarkerArray

from ..camera import CameraModel, CameraMount
from ..errors import InputError
from ..library import Library
from ..recognition import annotate
from ..pose2d import compose, inverse, wrap
from ..recovery import NEEDS_SECOND, NO_TRIGGER, Recoverer, RecoveryResult, Scan, scans_alike
from .camera_feed import CameraFeed
from .convergence import Convergence
from .conversions import (gridmap_from_msg, ImageError, bgr_to_image, check_image, image_to_bgr, pose_from_xy_yaw,
                          pose_with_covariance, quaternion_from_yaw, transform_from_xy_yaw,
                          xy_yaw_from_transform)

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
STATUS_COLORS = {OK: (0.3, 1.0, 0.3), WARN: (1.0, 0.85, 0.0), ERROR: (1.0, 0.3, 0.3)}
M_MMAP_THRESHOLD = -3  # glibc's mallopt parameter (malloc.h)
FAILED = "failed"  # a RecoveryResult status: an input the recovery needs was missing


class InputFault(Exception):
    """An input the recovery needs (a fresh frame, a scan taken with it) is missing or unusable."""


def thumbnail(image):
    """A 64x36 gray thumbnail less its mean: a view's signature, blind to exposure drift."""
    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    small = cv2.resize(gray, (64, 36), interpolation=cv2.INTER_AREA).astype(np.float32)
    return small - small.mean()


def mount_from_transform(t):
    """CameraMount from TF base_frame -> camera optical frame (translation + rotation)."""
    q = t.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    forward = rot[:, 2]  # the optical axis in the base frame
    yaw = math.atan2(forward[1], forward[0])
    pitch = math.atan2(-forward[2], math.hypot(forward[0], forward[1]))
    tr = t.translation
    return CameraMount(tr.x, tr.y, tr.z, yaw, pitch)


class RecoveryNode:
    def __init__(self):
        p = lambda name, default: rospy.get_param("~" + name, default)  # noqa: E731
        self.map_frame = p("map_frame", "map")
        self.odom_frame = p("odom_frame", "odom")
        self.base_frame = p("base_frame", "base_footprint")
        self.pose_model = p("pose_model", "pnp")
        self.min_confidence = float(p("min_confidence", 0.9))
        self.min_scan_agreement = float(p("min_scan_agreement", 0.6))
        self.vote_threshold = p("vote_threshold", None)
        self.search_step = math.radians(float(p("search_step_deg", 40.0)))
        self.search_speed = float(p("search_speed", 0.8))  # rad/s
        self.settle_time = float(p("settle_time", 0.4))
        self.frame_timeout = float(p("frame_timeout", 3.0))
        self.attempts_per_view = int(p("attempts_per_view", 2))
        self.kidnap_covariance = float(p("kidnap_covariance", 1.0))  # m², xx + yy
        self.kidnap_scan_agreement = float(p("kidnap_scan_agreement", 0.35))
        self.kidnap_scans = int(p("kidnap_scans", 5))
        self.quiet_after_recovery = float(p("quiet_after_recovery", 5.0))
        self.publish_tf = bool(p("publish_tf", False))
        self.verify_period = float(p("verify_period", 2.0))
        self.verify_distance = float(p("verify_distance", 1.0))
        self.verify_angle = math.radians(float(p("verify_angle_deg", 15.0)))
        self.verify_view_change = float(p("verify_view_change", 6.0))
        self.verify_idle_period = float(p("verify_idle_period", 10.0))
        self.health_period = float(p("health_period", 1.0))
        self.input_timeout = float(p("input_timeout", 2.0))
        self.max_image_lag = float(p("max_image_lag", 1.0))
        self.max_scan_offset = float(p("max_scan_offset", 1.0))

        self.refused = False  # set when the library does not fit the map: exit code 2
        self.library = self._load_library(p("library_dir", "."))
        self.lock = threading.Lock()
        self.scan_msg = self.scan_rx = None  # the latest scan, when it arrived (ROS time)
        self.feed = CameraFeed("image_raw")
        self.camera_verdict = f"no {self.feed.name} yet"  # of the frames the feed last took
        self.camera = None
        self.camera_frame = self.info_rx = None  # camera_info's frame, when the latest came
        self.camera_key = None  # the calibration of self.camera, to skip repeats cheaply
        self.camera_info_error = None
        self.gridmap = None
        self.recoverer = None
        self.request = threading.Event()
        self.request_reason = ""
        self.done = threading.Condition()
        self.last_result = None
        # recoveries started, results, and the recovery last_result came from (None: a failure
        # to start): ~recover is not answered by a recovery that was under way at the call
        # (refining its pose, say), whose frames predate it
        self.started = self.results = 0
        self.result_from = None
        self.busy = False
        self.quiet_until = rospy.Time(0)
        self.bad_scans = 0
        # (ranges, agreement, when, recoverer) of the last scan checked against the map
        self.scan_checked = None
        self.localizer_rx = rospy.Time(0)  # when the localizer's pose last changed
        self.map_to_odom = None
        self.next_verify = rospy.Time(0)
        self.verify_since = None  # a camera check waits for a frame taken since then
        # (localizer pose, scan ranges, view thumbnail, when) of the last check that agreed
        self.verified = None
        self.last_now = rospy.Time.now()
        self.state = (OK, "starting", {})
        self.health = {}
        self.fault_reported = False  # the pending request's caller was told why it waits
        self.blocked_since = None  # since when the pending request waits for its inputs
        self.callers = 0  # ~recover calls waiting for an outcome
        self.last_status = None

        self.tf = tf2_ros.Buffer(rospy.Duration(30))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.tf_broadcaster = tf2_ros.TransformBroadcaster()

        self.pub_initialpose = rospy.Publisher("initialpose", PoseWithCovarianceStamped,
                                               queue_size=1, latch=True)
        self.pub_result = rospy.Publisher("~result", String, queue_size=5, latch=True)
        self.pub_status = rospy.Publisher("~status", DiagnosticStatus, queue_size=5, latch=True)
        self.pub_status_marker = rospy.Publisher("~status_marker", Marker, queue_size=1,
                                                 latch=True)
        self.pub_debug = rospy.Publisher("~debug_image", Image, queue_size=1)
        self.pub_places = rospy.Publisher("~places", MarkerArray, queue_size=1, latch=True)
        self.pub_cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.convergence = Convergence()  # the localizer's refinement after each publication
        self.pub_places.publish(self._place_markers())

        self.feed.open()  # the camera is checked at start-up, then taken only when needed
        rospy.Subscriber("camera_info", CameraInfo, self._on_camera_info, queue_size=1)
        rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=1)
        self.sub_localizer = rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped,
                                              self._on_localizer_pose, queue_size=1)
        rospy.Subscriber("map", OccupancyGrid, self._on_map, queue_size=1)
        rospy.Service("~recover", Trigger, self._on_recover)
        # reset=True: a timer whose clock jumps back restarts instead of dying
        if self.publish_tf:
            rospy.Timer(rospy.Duration(0.05), self._broadcast_map_to_odom, reset=True)
        if p("recover_on_start", True):
            self._ask("start-up: no pose known yet")
        self._status(OK, "waiting for a recovery request")
        if self.health_period > 0:
            rospy.Timer(rospy.Duration(self.health_period), self._check_health, reset=True)

    # -- set-up ------------------------------------------------------------------------------
    def _load_library(self, library_dir):
        source = rospy.resolve_name("~library")
        data = rospy.get_param("~library", None)
        try:
            if data is None:
                raise InputError(f"{source}: missing (load config/<building>/library.yaml "
                                 "there with <rosparam command=\"load\" ns=\"library\">)")
            return Library.from_dict(data, source=source, base_dir=library_dir)
        except InputError as e:
            rospy.logfatal(str(e))
            sys.exit(2)

    def _ensure_recoverer(self):
        """The Recoverer needs the camera's intrinsics and mount: built on first use, and again
        when the camera_info changes."""
        with self.lock:
            camera, camera_frame = self.camera, self.camera_frame
        if self.recoverer is not None and self.recoverer.camera is camera:
            return True
        if camera is None:
            return False
        try:
            t = self.tf.lookup_transform(self.base_frame, camera_frame, rospy.Time(0),
                                         rospy.Duration(1.0))
        except tf2_ros.TransformException:
            return False  # the health check says which
        self.recoverer = Recoverer(self.library, camera, mount_from_transform(t.transform),
                                   self.gridmap, pose_model=self.pose_model,
                                   min_confidence=self.min_confidence,
                                   min_scan_agreement=self.min_scan_agreement,
                                   threshold=self.vote_threshold)
        return True

    # -- callbacks ---------------------------------------------------------------------------
    def _on_camera_info(self, msg):
        with self.lock:
            self.camera_frame, self.info_rx = msg.header.frame_id, rospy.Time.now()
        key = (msg.width, msg.height, tuple(msg.K), tuple(msg.D))
        if key == self.camera_key and self.camera_info_error is None:
            return  # the same calibration as every frame's
        try:
            camera = CameraModel.from_camera_info(msg)
        except InputError as e:
            # a driver that lost its calibration: no pose from it until a good one returns
            with self.lock:
                self.camera, self.camera_info_error = None, f"refused: {e}"
            return
        with self.lock:
            self.camera, self.camera_key, self.camera_info_error = camera, key, None

    def _on_map(self, msg):
        try:
            gridmap = gridmap_from_msg(msg)
            # a marker off this map, or facing a wall, is a typo or the wrong map: refuse it
            self.library.check_against(gridmap)
        except InputError as e:
            rospy.logfatal(f"{e} (map {rospy.resolve_name('map')})")
            self.refused = True
            rospy.signal_shutdown("the library does not fit the map")
            return
        self.gridmap = gridmap
        self.last_status = None  # the status marker moves above the new map
        self._publish_status()
        self.recoverer = None  # rebuilt with the new map's scan check

    def _on_scan(self, msg):
        with self.lock:
            self.scan_msg, self.scan_rx = msg, rospy.Time.now()
        recoverer = self.recoverer
        if (self.busy or recoverer is None or recoverer.scan_matcher is None
                or msg.header.stamp < self.quiet_until):
            return
        ranges = np.asarray(msg.ranges, dtype=float)
        last = self.scan_checked
        if (last is not None and last[2] >= self.localizer_rx and last[3] is recoverer
                and scans_alike(ranges, last[0])):
            agreement = last[1]  # neither the scan nor the localizer moved: as last time
        else:
            try:
                t = self.tf.lookup_transform(self.map_frame, self.base_frame, msg.header.stamp,
                                             rospy.Duration(0.2))
            except tf2_ros.TransformException:
                return  # no localizer pose to check against
            scan = self._scan(msg)
            if scan is None:
                return
            agreement = recoverer.scan_matcher.agreement(xy_yaw_from_transform(t.transform),
                                                         scan)
            if agreement is None:
                return
            self.scan_checked = (ranges, agreement, rospy.Time.now(), recoverer)
        self.bad_scans = self.bad_scans + 1 if agreement < self.kidnap_scan_agreement else 0
        if self.bad_scans >= self.kidnap_scans:
            self.bad_scans = 0
            self._ask(f"kidnapped? the scan agrees {100 * agreement:.0f} % with the map at the "
                      "localizer's pose")

    def _on_localizer_pose(self, msg):
        self.localizer_rx = rospy.Time.now()
        cov = msg.pose.covariance
        if self.busy or msg.header.stamp < self.quiet_until:
            return
        if cov[0] + cov[7] > self.kidnap_covariance:
            self._ask(f"kidnapped? the localizer's covariance grew to {cov[0] + cov[7]:.2f} m²")

    def _on_recover(self, _req):
        with self.done:
            before, running = self.results, self.started if self.busy else 0  # 0: none
            self.fault_reported = False  # this caller, too, is told what is missing
            self.callers += 1
            self._ask("requested on ~recover")
            ok = self.done.wait_for(lambda: self.results > before
                                    and self.result_from != running,
                                    timeout=float(rospy.get_param("~recover_timeout", 60.0)))
            self.callers -= 1
            result = self.last_result if ok else None
        if result is None:
            return TriggerResponse(False, "recovery timed out")
        return TriggerResponse(result.ok, result.reason)

    def _ask(self, reason):
        if not self.request.is_set():
            rospy.loginfo(f"recovery: {reason}")
        self.request_reason = reason
        self.request.set()
        self.feed.open()  # the first frame is on its way while the recovery gets ready

    # -- the recovery ------------------------------------------------------------------------
    def spin(self):
        while not rospy.is_shutdown():
            try:
                self._step()
            except rospy.ROSTimeMovedBackwardsException:
                self._time_jumped()
            except rospy.ROSInterruptException:
                break

    def _step(self):
        if not self.request.wait(0.2):
            self._watch()
            return
        faults = self._blocking_faults()
        if faults or not self._ensure_recoverer():
            if faults:
                self._wait_for_inputs(faults)
            rospy.sleep(0.5)
            return
        with self.done:
            self.request.clear()
            self.started += 1
            self.busy = True
        self.fault_reported, self.blocked_since = False, None
        try:
            result = self._recover()
        finally:
            self.busy = False
        self._finished(result, self.started)

    def _finished(self, result, recovery=None):
        with self.done:
            self.last_result, self.result_from = result, recovery
            self.results += 1
            self.done.notify_all()

    def _wait_for_inputs(self, faults):
        """A recovery is pending but an input it needs is missing: say so, report a failure
        once (at once to a ~recover caller; otherwise after a start-up's grace, so that drivers
        coming up late are no failure), and keep the request to resume when the input returns."""
        now = rospy.Time.now()
        self.blocked_since = self.blocked_since or now
        waited = (now - self.blocked_since).to_sec()
        if not self.fault_reported and (self.callers
                                        or waited > self.input_timeout + self.frame_timeout):
            self.fault_reported = True
            self._finished(self._fail(f"waiting for {faults}", retry="resumes by itself"))
        self._status(ERROR if self.fault_reported else WARN,
                     "recovery waiting for its inputs (resumes when they return)")

    def _recover(self):
        """Look, and turn by steps until a place is recognised or a full turn is done (§3.2)."""
        turned, result = 0.0, None
        self.feed.open()
        while not rospy.is_shutdown():
            for _ in range(self.attempts_per_view):
                try:
                    stamp, result = self._attempt()
                    room = result.status == NEEDS_SECOND
                    if room:
                        stamp, result = self._second_sighting(result)
                except InputFault as e:
                    self.request.set()  # resumed when the input returns
                    self.fault_reported = True
                    return self._fail(str(e), retry="resumes by itself")
                if result.ok:
                    self._publish(stamp, result)
                    return result
                if room:  # a full turn is done already
                    return self._fail(f"{result.reason} (the thesis's room model needs it)",
                                      result)
                if result.status == NO_TRIGGER:
                    break
            if turned + 1e-6 >= 2 * math.pi:
                return self._fail(f"no usable view after a full turn: {result.reason}", result)
            self._status(WARN, f"searching: {result.reason}; turning "
                               f"({math.degrees(turned):.0f}° of 360° so far)")
            turned += self._turn(min(self.search_step, 2 * math.pi - turned))

    def _watch(self):
        """Between recoveries: the periodic camera check, and the camera feed closed while
        nothing needs it (a frame coming in costs CPU even when it is not looked at)."""
        now = rospy.Time.now()
        if self.verify_since is not None:
            msg = self.feed.fresh()
            if msg is not None and msg.header.stamp >= self.verify_since:
                self.verify_since = None
                self._verify(msg, now)
            elif (now - self.verify_since).to_sec() > self.frame_timeout:
                self.verify_since = None  # no frame: the health check says so
        elif self.verify_period > 0 and now >= self.next_verify and now >= self.quiet_until:
            self.next_verify = now + rospy.Duration(self.verify_period)
            if not self._settled(now):
                self.verify_since = now
                self.feed.open()
        if self.health.get("camera_info"):
            self.feed.open()  # the camera itself may be gone: its frames tell
        elif (self.verify_since is None and self.feed.is_open and not self.request.is_set()
              and self.feed.fresh() is not None and self._camera_fault(now) is None):
            self.feed.close()

    def _settled(self, now):
        """Whether the last check that agreed still stands without a frame: the localizer's
        pose and the scan are as they were then (a robot standing still), and it was less than
        ~verify_idle_period ago (a kidnap the scan cannot tell, into a twin pose, still shows)."""
        if self.verified is None or (now - self.verified[3]).to_sec() >= self.verify_idle_period:
            return False
        try:
            t = self.tf.lookup_transform(self.map_frame, self.base_frame, rospy.Time(0))
        except tf2_ros.TransformException:
            return False
        with self.lock:
            scan = self.scan_msg
        return scan is not None and self._unchanged(xy_yaw_from_transform(t.transform),
                                                    np.asarray(scan.ranges, dtype=float))

    def _verify(self, msg, now):
        """While localized, check the camera against the localizer: a trigger in sight whose
        pose disagrees with the localizer's is a kidnap the scan alone can miss where hallways
        look alike. Costs one ORB pass when no trigger is in sight, and next to nothing while
        the view, the scan and the localizer's pose are those of the last check that agreed."""
        if ((now - msg.header.stamp).to_sec() > self.max_image_lag
                or not self._ensure_recoverer()):
            return  # the health check reports a late frame
        try:
            t = self.tf.lookup_transform(self.map_frame, self.base_frame, msg.header.stamp,
                                         rospy.Duration(0.2))
            image = image_to_bgr(msg)
            scan = self._fresh_scan(msg.header.stamp)
        except (tf2_ros.TransformException, ImageError, InputFault):
            return  # the health check reports it
        x, y, yaw = pose = xy_yaw_from_transform(t.transform)
        ranges = None if scan is None else scan.ranges
        view = thumbnail(image)
        if self.verified is not None and self._unchanged(pose, ranges, view):
            self.verified = self.verified[:3] + (now,)
            return
        self.verified = None
        result = self.recoverer.recover(image, scan)
        p = result.pose
        off = math.hypot(p.x - x, p.y - y) if result.ok else 0.0
        turn = abs(wrap(p.yaw - yaw)) if result.ok else 0.0
        if off <= self.verify_distance and turn <= self.verify_angle:
            self.verified = (pose, ranges, view, now)  # agrees, or nothing to tell
        else:
            self.request_reason = (f"kidnapped? the camera sees place {result.place} "
                                   f"{off:.1f} m / {math.degrees(turn):.0f}° from the "
                                   "localizer's pose")
            rospy.loginfo(f"recovery: {self.request_reason}")
            self._publish(msg.header.stamp, result)
            self._publish_debug(image, result, msg)

    def _unchanged(self, pose, ranges, view=None):
        """Whether the localizer's pose, the scan and (when given) the view are those of the
        last check that agreed."""
        (x, y, yaw), last_ranges, last_view, _ = self.verified
        return (math.hypot(pose[0] - x, pose[1] - y) < 0.1
                and abs(wrap(pose[2] - yaw)) < math.radians(3)
                and (ranges is None or last_ranges is None or scans_alike(ranges, last_ranges))
                and (view is None or float(np.abs(view - last_view).mean())
                     < self.verify_view_change))

    def _second_sighting(self, first):
        """The thesis's room model (§3.4.2): turn toward the room's second marker, then on by
        search steps until a frame shows it or a full turn is done; the rotation between the
        sightings from odometry. (stamp, result) of the last frame."""
        rotation, step, stamp, result = 0.0, first.turn, None, first
        while abs(rotation) + 1e-6 < 2 * math.pi and not rospy.is_shutdown():
            self._status(WARN, f"place {first.place} is a room: turning "
                               f"{math.degrees(step):.0f}° to its second marker")
            rotation += self._turn(step)
            for _ in range(self.attempts_per_view):
                stamp, result = self._attempt(
                    lambda image, scan: self.recoverer.recover_second(first, image, rotation, scan))
                if result.status != NEEDS_SECOND:
                    return stamp, result
            step = math.copysign(self.search_step, first.turn)
        return stamp, result

    def _attempt(self, recover=None):
        """One frame taken from now on through the Recoverer (or `recover(image, scan)`): (its
        stamp, the result). InputFault when no fresh, timely, convertible frame (or no scan
        taken with it) comes."""
        since = rospy.Time.now()
        deadline = since + rospy.Duration(self.frame_timeout)
        late = 0.0
        while True:
            msg, rx = self.feed.latest()
            now = rospy.Time.now()
            # rx <= now: not a frame of a timeline the clock has since jumped back from
            if msg is not None and msg.header.stamp >= since and rx <= now:
                late = (rx - msg.header.stamp).to_sec()
                if late <= self.max_image_lag:
                    break
            if rospy.is_shutdown() or now > deadline:
                if late > self.max_image_lag:
                    raise InputFault(f"camera: frames arrive {late:.1f} s late (over "
                                     f"~max_image_lag {self.max_image_lag:.1f} s)")
                raise InputFault(f"camera: no fresh image for {self.frame_timeout:.1f} s")
            rospy.sleep(0.02)
        try:
            image = image_to_bgr(msg)
        except ImageError as e:
            raise InputFault(f"camera: {e}") from None
        result = (recover or self.recoverer.recover)(image, self._fresh_scan(msg.header.stamp))
        self._publish_debug(image, result, msg)
        return msg.header.stamp, result

    def _fresh_scan(self, stamp):
        """The scan taken with the frame stamped `stamp` (None if there is no map to check a
        pose against); InputFault if there is none: no pose goes out unchecked."""
        if self.recoverer.scan_matcher is None:
            return None
        with self.lock:
            msg = self.scan_msg
        if msg is None or abs((msg.header.stamp - stamp).to_sec()) > self.max_scan_offset:
            raise InputFault(f"laser: no scan within {self.max_scan_offset:.1f} s of the frame")
        scan = self._scan(msg)
        if scan is None:
            raise InputFault(f"tf: no {self.base_frame} -> {msg.header.frame_id}")
        return scan

    def _scan(self, msg):
        try:
            t = self.tf.lookup_transform(self.base_frame, msg.header.frame_id, rospy.Time(0),
                                         rospy.Duration(0.2))
        except tf2_ros.TransformException:
            return None
        n = len(msg.ranges)
        angles = msg.angle_min + msg.angle_increment * np.arange(n)
        return Scan(np.asarray(msg.ranges, dtype=float), angles, msg.range_min, msg.range_max,
                    xy_yaw_from_transform(t.transform))

    # -- faults ------------------------------------------------------------------------------
    def _check_health(self, _event):
        now = rospy.Time.now()
        if now < self.last_now:
            self._time_jumped()
        self.last_now = now
        before, self.health = self.health, self._inputs()
        for name, problem in self.health.items():
            if problem and not before.get(name):
                rospy.logwarn(f"{name}: {problem}")
            elif before.get(name) and not problem:
                rospy.loginfo(f"{name}: ok again")
        self._publish_status()

    def _blocking_faults(self):
        """The problems of the inputs a recovery needs, in one line ('' if none)."""
        self.health = self._inputs()
        needed = ["camera", "camera_info", "tf"] + (["laser"] if self.gridmap is not None else [])
        return "; ".join(f"{k}: {self.health[k]}" for k in needed if self.health[k])

    def _inputs(self):
        """{input: its problem, or None when it is fine}."""
        now = rospy.Time.now()
        with self.lock:
            scan, scan_rx, info_rx = self.scan_msg, self.scan_rx, self.info_rx
            camera_frame, info_error = self.camera_frame, self.camera_info_error
        health = {"camera": self._camera_fault(now),
                  "camera_info": info_error or self._stream_fault("camera_info", info_rx, now),
                  "laser": self._stream_fault("scan", scan_rx, now)}
        mounts = {f for f in (camera_frame, scan and scan.header.frame_id) if f}
        health["tf"] = "; ".join(f"no {self.base_frame} -> {f}" for f in sorted(mounts)
                                 if not self.tf.can_transform(self.base_frame, f, rospy.Time(0)))
        health["odometry"] = self._tf_fault(self.odom_frame, now)
        health["localizer"] = self._tf_fault(self.map_frame, now)
        if self.sub_localizer.get_num_connections() == 0:
            health["localizer"] = (f"not running (no {rospy.resolve_name('amcl_pose')} "
                                   "publisher): nothing refines a recovered pose")
        return {k: v or None for k, v in health.items()}

    def _camera_fault(self, now):
        """The camera's problem, judged on the frames that came since the feed was opened; while
        it is closed, the verdict on the last ones stands (and camera_info says the driver is
        still there)."""
        feed = self.feed
        if not feed.is_open:
            return self.camera_verdict
        img, rx = feed.fresh(), feed.rx
        age = (now - (feed.opened if img is None else rx)).to_sec()
        if age > self.input_timeout:
            self.camera_verdict = f"no {feed.name} for {age:.1f} s"
        elif img is not None:
            self.camera_verdict = None
            with self.lock:
                camera = self.camera
            try:
                check_image(img)
                lag = (rx - img.header.stamp).to_sec()
                if lag > self.max_image_lag:
                    self.camera_verdict = f"frames arrive {lag:.1f} s late"
                elif camera and (img.width, img.height) != (camera.width, camera.height):
                    self.camera_verdict = (f"image {img.width}x{img.height} but camera_info "
                                           f"{camera.width}x{camera.height}")
            except ImageError as e:
                self.camera_verdict = str(e)
        return self.camera_verdict

    def _stream_fault(self, topic, rx, now):
        name = rospy.resolve_name(topic)
        if rx is None:
            return f"no {name} yet"
        age = (now - rx).to_sec()
        return f"no {name} for {age:.1f} s" if age > self.input_timeout else None

    def _tf_fault(self, parent, now):
        """Whether TF parent -> base frame is there and recent."""
        try:
            t = self.tf.lookup_transform(parent, self.base_frame, rospy.Time(0))
        except tf2_ros.TransformException:
            return f"no TF {parent} -> {self.base_frame}"
        age = (now - t.header.stamp).to_sec()
        return f"TF {parent} -> {self.base_frame} {age:.1f} s old" if age > self.input_timeout \
            else None

    def _time_jumped(self):
        """The clock went back (a bag restarted): what came before is of another timeline."""
        with self.lock:
            self.scan_msg = self.scan_rx = self.info_rx = None
        self.feed.clear()
        self.verify_since = None
        # the listener clears its buffer too, static transforms included: a new subscription
        # gets the latched /tf_static again
        self.tf_listener.unregister()
        self.tf.clear()
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.quiet_until = self.next_verify = rospy.Time(0)
        self.bad_scans, self.blocked_since, self.verified = 0, None, None
        self.scan_checked = None
        self.last_now = rospy.Time.now()
        rospy.logwarn("time moved backwards (a bag restarted?): old messages dropped")
        self._ask("time moved backwards (a bag restarted?): the pose is unknown")

    def _turn(self, angle):
        """Turn in place by `angle` (CCW > 0, under half a turn) over cmd_vel; returns the angle
        turned (odometry if any)."""
        start = self._odom_yaw()
        rate = rospy.Rate(20)
        t_end = rospy.Time.now() + rospy.Duration(abs(angle) / self.search_speed)
        cmd = Twist()
        cmd.angular.z = math.copysign(self.search_speed, angle)
        try:
            while not rospy.is_shutdown() and rospy.Time.now() < t_end:
                self.pub_cmd.publish(cmd)
                rate.sleep()
        finally:  # stopped even when the clock jumps mid-turn
            self.pub_cmd.publish(Twist())
        rospy.sleep(self.settle_time)
        end = self._odom_yaw()
        if start is None or end is None:
            return angle
        turned = wrap(end - start)
        return turned if abs(turned) > 1e-3 else angle

    def _odom_yaw(self):
        try:
            t = self.tf.lookup_transform(self.odom_frame, self.base_frame, rospy.Time(0),
                                         rospy.Duration(0.2))
        except tf2_ros.TransformException:
            return None
        return xy_yaw_from_transform(t.transform)[2]

    # -- outputs -----------------------------------------------------------------------------
    def _publish(self, stamp, result):
        p = result.pose
        self.pub_initialpose.publish(pose_with_covariance(self.map_frame, stamp, p.x, p.y, p.yaw,
                                                          p.covariance))
        self.quiet_until = rospy.Time.now() + rospy.Duration(self.quiet_after_recovery)
        self.bad_scans = 0
        if self.publish_tf:
            try:
                t = self.tf.lookup_transform(self.odom_frame, self.base_frame, stamp,
                                             rospy.Duration(0.5))
                self.map_to_odom = compose((p.x, p.y, p.yaw),
                                           inverse(xy_yaw_from_transform(t.transform)))
            except tf2_ros.TransformException as e:
                rospy.logwarn(f"publish_tf: no {self.odom_frame} -> {self.base_frame}: {e}")
        d = result.to_dict()
        rec = result.recognition
        recovered = (f"recovered: place {d['place']} (confidence "
                     f"{100 * rec.vote.confidence:.1f} %), pose ({p.x:.2f}, {p.y:.2f}, "
                     f"{math.degrees(p.yaw):.1f}°) in {result.timings['total']:.2f} s")
        values = dict(place=d["place"], x=p.x, y=p.y, yaw=p.yaw)
        self._status(OK, recovered, refinement="under way", **values)
        refinement = self.convergence.refine((p.x, p.y, p.yaw), self.request.is_set)
        # quiet from the refinement's end: the localizer has only just taken the pose
        self.quiet_until = rospy.Time.now() + rospy.Duration(self.quiet_after_recovery)
        if refinement is not None:
            d["refinement"] = refinement.to_dict()
        self.pub_result.publish(String(json.dumps(d)))
        self._status(OK, recovered, refinement=refinement.summary() if refinement else "off",
                     **values)
        rospy.loginfo(f"recovery: {self.request_reason} -> place {d['place']}, "
                      f"({p.x:.2f}, {p.y:.2f}, {math.degrees(p.yaw):.1f}°)"
                      + (f"; {refinement.summary()}" if refinement else ""))

    def _fail(self, reason, result=None, retry="call ~recover to retry"):
        result = result or RecoveryResult(FAILED, reason)
        self.pub_result.publish(String(json.dumps(result.to_dict())))
        self._status(ERROR, f"failed: {reason} ({retry})")
        rospy.logwarn(f"recovery failed: {reason}")
        return result

    def _publish_debug(self, image, result, msg):
        if self.pub_debug.get_num_connections() == 0:
            return
        self.pub_debug.publish(bgr_to_image(annotate(image, result.recognition),
                                            msg.header.stamp, msg.header.frame_id))

    def _status(self, level, message, **values):
        """The node's state; ~status adds each input's health to it."""
        self.state = (level, message, values)
        self._publish_status()

    def _publish_status(self):
        level, message, values = self.state
        problems = [f"{k}: {v}" for k, v in self.health.items() if v]
        if problems:
            level = max(level, WARN)
            message = f"{message} | {'; '.join(problems)}"
        s = DiagnosticStatus(level=level, name=rospy.get_name(), message=message)
        s.hardware_id = "camera+laser"
        s.values = ([KeyValue(k, str(v)) for k, v in values.items()]
                    + [KeyValue(k, v or "ok") for k, v in self.health.items()])
        key = (s.level, s.message, tuple((v.key, v.value) for v in s.values))
        if key != self.last_status:  # latched: only changes go out
            self.last_status = key
            self.pub_status.publish(s)
            self._publish_status_marker(s)

    def _publish_status_marker(self, status):
        """~status as text above the map, for rviz (which has no display for diagnostics)."""
        gm = self.gridmap
        marker = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=0, ns="status",
                        text=status.message)
        marker.header.frame_id = self.map_frame
        if gm is not None:
            marker.pose.position.x = gm.origin[0] + gm.width * gm.resolution / 2
            marker.pose.position.y = gm.origin[1] + gm.height * gm.resolution + 0.8
        marker.pose.orientation = quaternion_from_yaw(0.0)
        marker.scale.z = 0.6
        marker.color.r, marker.color.g, marker.color.b = STATUS_COLORS.get(status.level,
                                                                           (0.7, 0.7, 0.7))
        marker.color.a = 1.0
        self.pub_status_marker.publish(marker)

    def _broadcast_map_to_odom(self, _event):
        if self.map_to_odom is None:
            return
        t = TransformStamped()
        t.header.stamp = rospy.Time.now() + rospy.Duration(0.2)  # as amcl's transform_tolerance
        t.header.frame_id, t.child_frame_id = self.map_frame, self.odom_frame
        t.transform = transform_from_xy_yaw(*self.map_to_odom)
        self.tf_broadcaster.sendTransform(t)

    def _place_markers(self):
        markers = MarkerArray()
        for i, place in enumerate(self.library.places.values()):
            m = place.marker
            arrow = Marker(type=Marker.ARROW, action=Marker.ADD, id=2 * i, ns="places")
            arrow.header.frame_id = self.map_frame
            arrow.pose = pose_from_xy_yaw(m.x, m.y, m.yaw)
            arrow.pose.position.z = m.z or 0.0
            arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.8, 0.12, 0.12
            arrow.color.r, arrow.color.g, arrow.color.b, arrow.color.a = 1.0, 0.5, 0.0, 1.0
            text = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=2 * i + 1,
                          ns="place_names", text=f"{place.id} ({place.kind})")
            text.header.frame_id = self.map_frame
            # into the hallway, in dark letters: the floor is drawn white
            text.pose.position.x = m.x + 0.7 * math.cos(m.yaw)
            text.pose.position.y = m.y + 0.7 * math.sin(m.yaw)
            text.pose.position.z = (m.z or 0.0) + 0.6
            text.pose.orientation = quaternion_from_yaw(0.0)
            text.scale.z = 0.5
            text.color.r = text.color.g = text.color.b = 0.1
            text.color.a = 1.0
            markers.markers.extend([arrow, text])
        return markers


def hand_frames_back():
    """Frames (2.7 MB at 1280x720) allocated from mmap, not the heap: glibc otherwise serves
    them from the arena of each connection's thread and keeps the memory after they are freed,
    so RSS grew some 20 MB over five idle minutes of camera feeds opened and closed
    (bench/soak_node.py); with this it stays flat."""
    name = ctypes.util.find_library("c")
    libc = ctypes.CDLL(name) if name else None
    if libc is not None and hasattr(libc, "mallopt"):  # glibc (musl has none)
        libc.mallopt(M_MMAP_THRESHOLD, 1 << 20)


def main():
    hand_frames_back()
    rospy.init_node("kidnap_recovery")
    node = RecoveryNode()
    node.spin()
    sys.exit(2 if node.refused else 0)
