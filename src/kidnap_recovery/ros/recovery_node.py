"""The recovery node: a rospy adapter around the core's Recoverer and recovery policies.

Subscribes: camera `image_raw` (latest frame only, and only while frames are needed: see
camera_feed.py) + `camera_info`, `scan`, the localizer's `amcl_pose`, `map` (latched).
Publishes (recovery_outputs.py): `/initialpose` (PoseWithCovarianceStamped in `map`, stamped
with the image's time), `~result` (JSON of RecoveryResult.to_dict()), `~status`
(DiagnosticStatus, latched, with each input's health), `~status_marker`, `~debug_image`,
`~places`, `cmd_vel` while searching (turns; legs straight ahead when a full turn shows no
usable view, stopped by the laser), map -> odom with `~publish_tf` (off: amcl owns it, REP
105). Service `~recover` (std_srvs/Trigger): runs a recovery and answers with its outcome.
Parameters: config/recovery.yaml (policy/params.py reads them).

What it decides lives in the policies (src/kidnap_recovery/policy/): when the robot looks
kidnapped (KidnapWatch), which inputs are missing and when a waiting recovery is reported
(InputHealth, PendingRequest), how it looks, retries, turns and drives on (SearchPlan),
whether a pose goes out (PublicationGate). This module turns messages into their inputs and
their answers into messages, frames, turns and legs.

Threads: rospy's callbacks store what arrives (recovery_inputs.Inputs) and wake the main loop;
the health timer reports the inputs on ~status; ~recover asks and waits for the outcome. The
main loop alone recognises, turns, publishes poses and owns the Recoverer, the map in use and
the KidnapWatch, so no callback can change them mid-recovery (a new map is taken between
recoveries; a pose checked against a map replaced meanwhile is not published). What more than
one thread touches (Inputs, InputHealth, PendingRequest, Outputs, the last result, the ~recover
callers) is touched only under `self.lock`, never held across a frame, a turn or a recognition
(the Condition's waits release it).
"""
import os
import sys
import threading

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, LaserScan
from std_srvs.srv import Trigger, TriggerResponse

from ..errors import InputError, MissingDependency
from ..library import Library
from ..opencv_check import require_opencv
from ..policy.health import InputHealth, PendingRequest
from ..policy.kidnap import TIME_JUMPED, KidnapWatch
from ..policy.params import RecoveryParams
from ..policy.publish import MAP_CHANGED, PublicationGate
from ..policy.search import Drive, Finish, Look, SearchPlan, Survey
from ..recovery import Recoverer, RecoveryResult
from .camera_feed import CameraFeed, hand_frames_back
from .convergence import Convergence
from .conversions import gridmap_from_msg
from .recovery_inputs import Frames, Inputs, map_digest
from .recovery_outputs import ERROR, OK, WARN, Outputs
from .recovery_robot import InputFault, Robot
from .recovery_watch import Watching

FAILED = "failed"  # a RecoveryResult status: an input the recovery needs was missing


class RecoveryNode:
    def __init__(self):
        self.refused = False  # set when the library does not fit the map: exit code 2
        try:
            self.params = p = RecoveryParams.from_mapping(rospy.get_param("~", {}),
                                                          rospy.get_name(), strict=False)
            self.library = self._load_library()
        except InputError as e:
            rospy.logfatal(str(e))
            sys.exit(2)
        self.lock = threading.RLock()  # the one lock (module docstring)
        self.wake = threading.Condition(self.lock)  # new input, a request, a result
        self.feed = CameraFeed("image_raw")
        names = {"image": self.feed.name, "map_frame": p.node.map_frame,
                 "odom_frame": p.node.odom_frame, "base_frame": p.node.base_frame,
                 **{t: rospy.resolve_name(t) for t in ("camera_info", "scan", "amcl_pose", "map")}}
        self.health = InputHealth(p.health, names)
        self.request = PendingRequest(p.health)
        self.inputs = Inputs(self.lock, self.health, self.wake)
        self.outputs = Outputs(self.library, p.node.map_frame, p.node.odom_frame, self.lock,
                               p.node.publish_tf)
        self.frames = Frames(p.node.map_frame, p.node.odom_frame, p.node.base_frame)
        self.last_result, self.callers = None, 0  # ~recover calls waiting for an outcome
        # recoveries started and outcomes given; the recovery under way (0: none) and the one the
        # last outcome came from (None: a failure to start). A ~recover call is not answered by
        # a recovery already under way when it came (refining its pose, say): its frames are older
        self.started = self.outcomes = self.running = 0
        self.outcome_from = None
        # the main thread's alone
        self.watch = KidnapWatch(p.kidnap, p.health.frame_timeout, p.health.max_image_lag)
        self.gate = PublicationGate(p.publish, p.health.require_map)
        self.recoverer = self.recognizer = self.gridmap = self.map_id = None
        self.robot = Robot(p, self.feed, self.frames, self.inputs)
        self.watching = Watching(self)
        self.convergence = Convergence(p.converge)  # the localizer's refinement after publishing

        self.feed.open()  # the camera is checked at start-up, then taken only when needed
        rospy.Subscriber("camera_info", CameraInfo, self.inputs.on_camera_info, queue_size=1)
        rospy.Subscriber("scan", LaserScan, self.inputs.on_scan, queue_size=1)
        self.sub_localizer = rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped,
                                              self.inputs.on_localizer_pose, queue_size=1)
        rospy.Subscriber("map", OccupancyGrid, self._on_map, queue_size=1)
        rospy.Service("~recover", Trigger, self._on_recover)
        if p.node.recover_on_start:
            self.ask("start-up: no pose known yet")
        self.outputs.status(OK, "waiting for a recovery request")
        if p.health.health_period > 0:
            rospy.Timer(rospy.Duration(p.health.health_period), self._check_health, reset=True)

    def _load_library(self):
        """From the file ~library_file names (its errors name the file and key; the photos and
        the detectability cache beside it), else from ~library on the parameter server (its
        images relative to ~library_dir)."""
        path = rospy.get_param("~library_file", "")
        if path:
            return Library.load(os.path.expanduser(path))
        source = rospy.resolve_name("~library")
        data = rospy.get_param("~library", None)
        if data is None:
            raise InputError(f"{source}: missing (set ~library_file to config/<building>/"
                             "library.yaml, or load the file there with <rosparam "
                             "command=\"load\" ns=\"library\">)")
        return Library.from_dict(data, source=source,
                                 base_dir=rospy.get_param("~library_dir", "."))

    # -- callbacks and timers: store, wake, answer -------------------------------------------
    def _on_map(self, msg):
        digest = map_digest(msg)
        if digest == self.inputs.map_id:
            return  # the same map republished
        try:
            gridmap = gridmap_from_msg(msg)
            # a marker off this map, or facing a wall, is a typo or the wrong map: refuse it
            self.library.check_against(gridmap)
        except InputError as e:
            rospy.logfatal(f"{e} (map {rospy.resolve_name('map')})")
            self.refused = True
            rospy.signal_shutdown("the library does not fit the map")
            return
        self.inputs.new_map(gridmap, digest)

    def _on_recover(self, _req):
        with self.lock:
            before, running = self.outcomes, self.running
            self.request.caller()  # this caller, too, is told what is missing
            self.callers += 1
            self.ask("requested on ~recover")
            ok = self.wake.wait_for(lambda: self.outcomes > before
                                    and self.outcome_from != running,
                                    timeout=self.params.node.recover_timeout)
            self.callers -= 1
            result = self.last_result if ok else None
        if result is None:
            return TriggerResponse(False, "recovery timed out")
        return TriggerResponse(result.ok, result.reason)

    def ask(self, reason):
        """Start a recovery for `reason` (None: nothing to do)."""
        if reason is None:
            return
        with self.lock:
            if self.request.ask(reason):
                rospy.loginfo(f"recovery: {reason}")
            self.wake.notify_all()

    def _check_health(self, _event):
        with self.lock:
            before, report = self.outputs.health, self._health_report()
            for name, problem in report.items():
                if problem and not before.get(name):
                    rospy.logwarn(f"{name}: {problem}")
                elif before.get(name) and not problem:
                    rospy.loginfo(f"{name}: ok again")
            self.outputs.inputs(report)

    def _health_report(self):
        return self.inputs.report(self.feed, self.frames,
                                  self.sub_localizer.get_num_connections() > 0)

    # -- the main loop -----------------------------------------------------------------------
    def spin(self):
        while not rospy.is_shutdown():
            try:
                self._step()
            except rospy.ROSTimeMovedBackwardsException:
                self.watch.forget(rospy.Time.now().to_sec())
                self._time_jumped()
            except rospy.ROSInterruptException:
                break

    def _step(self):
        with self.lock:
            self.wake.wait_for(lambda: self.request.pending or self.watching.news(), 0.2)
            pending = self.request.pending
        now = rospy.Time.now().to_sec()
        if self.watch.clock(now):
            return self._time_jumped()
        self._take_map()
        if not pending:
            return self.watching.step(now)
        self.feed.open()  # the first frame is on its way while the recovery gets ready
        faults = self.health.blocking(self._health_report())
        if faults or not self.ensure_recoverer():
            if faults:
                self._wait_for_inputs(faults)
            rospy.sleep(0.5)
            return
        with self.lock:
            self.request.start()
            reason = self.request.reason
            self.started += 1
            self.running = self.started
        self._finished(self._recover(reason), self.running)
        self.inputs.take_localizer_poses()  # what the localizer said meanwhile is no sign

    def _finished(self, result, recovery=None):
        """The outcome the ~recover callers wait for, of `recovery` (None: it could not start)."""
        with self.lock:
            self.last_result, self.outcome_from = result, recovery
            self.outcomes += 1
            if recovery is not None:
                self.running = 0
            self.wake.notify_all()

    def _take_map(self):
        """A new map is taken between recoveries, never during one."""
        with self.lock:
            latest = self.inputs.map
        if latest is not None and latest[1] != self.map_id:
            self.gridmap, self.map_id = latest
            self.recoverer = None  # rebuilt with the new map's scan check
            self.outputs.new_map(self.gridmap)

    def ensure_recoverer(self):
        """The Recoverer needs the camera's intrinsics and mount: built on first use, and again
        when camera_info or the map changes."""
        with self.lock:
            camera, camera_frame = self.inputs.camera, self.inputs.camera_frame
        if self.recoverer is not None and self.recoverer.camera is camera:
            return True
        mount = self.frames.mount(camera_frame) if camera is not None else None
        if mount is None:
            return False  # the health check says which
        p = self.params
        self.recoverer = Recoverer(self.library, camera, mount, self.gridmap,
                                   pose_model=p.node.pose_model,
                                   min_confidence=p.publish.min_confidence,
                                   min_scan_agreement=p.publish.min_scan_agreement,
                                   threshold=p.node.vote_threshold, map_sigma=p.node.map_sigma,
                                   recognizer=self.recognizer)
        self.recognizer = self.recoverer.recognizer  # the library described once
        return True

    def _wait_for_inputs(self, faults):
        with self.lock:
            report = self.request.blocked(rospy.Time.now().to_sec(), self.callers)
            reported = self.request.reported
        if report:
            self._finished(self._fail(f"waiting for {faults}", retry="resumes by itself"))
        what = "the map (resumes when it comes)" if faults.startswith("map:") else \
            "its inputs (resumes when they return)"
        self.outputs.status(ERROR if reported else WARN, f"recovery waiting for {what}")

    def _time_jumped(self):
        """The clock went back (a bag restarted): what came before is of another timeline."""
        self.inputs.forget()
        self.feed.clear()
        self.frames.restart()
        with self.lock:
            self.request.blocked_since = None
        rospy.logwarn("time moved backwards (a bag restarted?): old messages dropped")
        self.ask(TIME_JUMPED)

    # -- a recovery --------------------------------------------------------------------------
    def _recover(self, reason):
        """The SearchPlan run with the robot: frames, turns, legs; the outcome published or
        not."""
        plan = SearchPlan(self.params.search)
        action, stamp = plan.start(), None
        try:
            while not isinstance(action, Finish):
                if rospy.is_shutdown():
                    return self._fail("shutting down")
                if isinstance(action, Look):
                    stamp, result = self._look(action)
                    action = plan.send(result)
                elif isinstance(action, Survey):
                    action = plan.send(self.robot.latest_scan())
                else:
                    rospy.loginfo(f"recovery: {action.status}")
                    self.outputs.status(WARN, action.status)
                    action = plan.send(self.robot.drive(action.distance)
                                       if isinstance(action, Drive) else
                                       self.robot.turn(action.angle))
        except InputFault as e:
            with self.lock:
                self.request.resume_later()
            return self._fail(str(e), retry="resumes by itself")
        if action.reason is not None:
            return self._fail(action.reason, action.result)
        return self.publish(stamp, action.result, reason)

    def _look(self, look: Look):
        """One frame taken from now on (after standing still look.wait s) through the Recoverer:
        (its stamp, the result)."""
        if look.wait > 0:
            rospy.sleep(look.wait)
        msg, image = self.robot.frame()
        stamp = msg.header.stamp
        scan = self.robot.scan_at(stamp) if self.gridmap is not None else None
        if look.first is None:
            result = self.recoverer.recover(image, scan, look.around)
        else:
            result = self.recoverer.recover_second(look.first, image, look.rotation, scan)
        self.outputs.debug(image, result, msg)
        return stamp, result

    def publish(self, stamp, result, reason):
        """The result as /initialpose if the PublicationGate lets it through."""
        refusal = self.gate.refusal(result, self.map_id, self.inputs.map_id)
        if refusal == MAP_CHANGED:
            self.ask(refusal)
            return self._fail(refusal, retry="retrying with the new map")
        if refusal is not None:
            return self._fail(refusal, result)
        node, odom = self.params.node, None
        if node.publish_tf:
            odom = self.frames.pose(node.odom_frame, stamp, timeout=0.5)
            if odom is None:
                rospy.logwarn(f"publish_tf: no {node.odom_frame} -> {node.base_frame}")
        refine = self.params.converge.timeout > 0
        self.outputs.pose(stamp, result, reason, odom, refining=refine)
        refinement = (self.convergence.refine((result.pose.x, result.pose.y, result.pose.yaw),
                                              self._asked) if refine else None)
        self.outputs.refined(result, refinement)
        # quiet from the refinement's end: the localizer has only just taken the pose
        self.watch.recovered(rospy.Time.now().to_sec())
        return result

    def _asked(self):
        """Whether a new recovery was asked for (it interrupts the refinement)."""
        with self.lock:
            return self.request.pending

    def _fail(self, reason, result=None, retry="call ~recover to retry"):
        result = result or RecoveryResult(FAILED, reason)
        self.outputs.result(result)
        self.outputs.status(ERROR, f"failed: {reason} ({retry})")
        rospy.logwarn(f"recovery failed: {reason}")
        return result


def main():
    hand_frames_back()
    try:  # before start-up: an OpenCV without SIFT or USAC would fail at the first frame
        require_opencv()
    except MissingDependency as e:
        print(f"kidnap_recovery: {e}", file=sys.stderr)
        sys.exit(2)
    rospy.init_node("kidnap_recovery")
    node = RecoveryNode()
    node.spin()
    sys.exit(2 if node.refused else 0)
