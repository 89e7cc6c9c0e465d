"""InputHealth: which of the recovery's inputs are fine; PendingRequest: a recovery waiting.

The recovery node tells InputHealth when each input arrives (plain values: times in seconds,
frame ids, a frame's stamp and size, which transforms are there) and asks `report(now, ...)`
for {input: its problem, or None}: camera (frames, their lag, their size against camera_info),
camera_info (stale, or refused), laser, tf (the sensors' mounts), odometry and localizer (TF
age; no amcl_pose publisher), map (none yet while one is required: `require_map`).
`blocking(report)` is what a recovery cannot do without, in one line.

FrameWait decides which frame a recovery may use (taken since it began looking, arrived no
later than max_image_lag after its stamp) and when to give up (frame_timeout);
`scan_fault(...)` whether the latest scan was taken with the frame (max_scan_offset).
`camera_feed(...)` says when the camera's frames are to be taken: rospy spends CPU on every
frame received, so the node takes them only while a recovery or a camera check needs them, or
while the camera is in doubt.

PendingRequest holds the one pending recovery request while its inputs are missing: it says
when to report that as a failure (at once to a ~recover caller; after a start-up's grace
otherwise, so that drivers coming up late are no failure) and keeps the request so that the
recovery resumes by itself when the inputs return.
"""
from dataclasses import dataclass
from typing import Optional

from .params import HealthParams


@dataclass(frozen=True)
class Frame:
    """The camera feed's latest frame: its stamp, when it came, its size, what is wrong with its
    encoding (None: it converts)."""

    stamp: float
    rx: float
    width: int
    height: int
    problem: Optional[str] = None


@dataclass(frozen=True)
class Transforms:
    """What TF holds now: mount frames with no transform from the base frame, and the stamps
    of odom -> base and map -> base (None: missing)."""

    missing_mounts: tuple = ()
    odometry: Optional[float] = None
    localizer: Optional[float] = None


class InputHealth:
    def __init__(self, params: HealthParams, names):
        """names: the resolved topics ('image', 'camera_info', 'scan', 'amcl_pose', 'map') and
        frames ('base_frame', 'odom_frame', 'map_frame')."""
        self.p, self.names = params, names
        self.scan_rx = self.info_rx = None
        self.info_problem = None
        self.has_map = False
        self.camera_verdict = f"no {names['image']} yet"  # of the frames the feed last took

    def scan(self, now):
        self.scan_rx = now

    def camera_info(self, now, problem=None):
        """problem: why the calibration was refused (None: it is used)."""
        self.info_rx, self.info_problem = now, problem

    def map_received(self):
        self.has_map = True

    def forget(self):
        """The clock jumped back: what arrived belongs to another timeline."""
        self.scan_rx = self.info_rx = None

    def camera(self, now, is_open, opened, frame: Optional[Frame], size=None):
        """The camera's problem, judged on the frames since the feed was opened (`opened`);
        while it is closed the verdict on the last ones stands (camera_info says meanwhile
        that the driver is there). size: camera_info's (width, height)."""
        if not is_open:
            return self.camera_verdict
        age = now - (opened if frame is None else frame.rx)
        if age > self.p.input_timeout:
            self.camera_verdict = f"no {self.names['image']} for {age:.1f} s"
        elif frame is not None:
            lag = frame.rx - frame.stamp
            if frame.problem:
                self.camera_verdict = frame.problem
            elif lag > self.p.max_image_lag:
                self.camera_verdict = f"frames arrive {lag:.1f} s late"
            elif size and (frame.width, frame.height) != tuple(size):
                self.camera_verdict = (f"image {frame.width}x{frame.height} but camera_info "
                                       f"{size[0]}x{size[1]}")
            else:
                self.camera_verdict = None
        return self.camera_verdict

    def report(self, now, camera, tf: Transforms, localizer_running):
        """{input: its problem, or None}; camera: camera()'s verdict."""
        n = self.names
        report = {"camera": camera,
                  "camera_info": self.info_problem or self._stream("camera_info", self.info_rx,
                                                                    now),
                  "laser": self._stream("scan", self.scan_rx, now),
                  "tf": "; ".join(f"no {n['base_frame']} -> {f}" for f in sorted(tf.missing_mounts)),
                  "odometry": self._transform(n["odom_frame"], tf.odometry, now),
                  "localizer": self._transform(n["map_frame"], tf.localizer, now)}
        if not localizer_running:
            report["localizer"] = (f"not running (no {n['amcl_pose']} publisher): nothing "
                                   "refines a recovered pose")
        report["map"] = (f"waiting for {n['map']} (require_map: no pose goes out unchecked)"
                         if self.p.require_map and not self.has_map else None)
        return {k: v or None for k, v in report.items()}

    def blocking(self, report):
        """The problems of the inputs a recovery needs, in one line ('' if none)."""
        needed = ["map", "camera", "camera_info", "tf"] + (["laser"] if self.has_map else [])
        return "; ".join(f"{k}: {report[k]}" for k in needed if report.get(k))

    def _stream(self, topic, rx, now):
        name = self.names[topic]
        if rx is None:
            return f"no {name} yet"
        age = now - rx
        return f"no {name} for {age:.1f} s" if age > self.p.input_timeout else None

    def _transform(self, parent, stamp, now):
        base = self.names["base_frame"]
        if stamp is None:
            return f"no TF {parent} -> {base}"
        age = now - stamp
        return f"TF {parent} -> {base} {age:.1f} s old" if age > self.p.input_timeout else None


class FrameWait:
    def __init__(self, params: HealthParams, since):
        self.p, self.since, self.late = params, since, 0.0

    def offer(self, now, stamp=None, rx=None):
        """The latest frame (its stamp and when it arrived; None: none yet): "use" it, None to
        wait for another, or the fault that ends the wait."""
        if stamp is not None and stamp >= self.since and rx <= now:
            # rx <= now: not a frame of a timeline the clock has since jumped back from
            self.late = rx - stamp
            if self.late <= self.p.max_image_lag:
                return "use"
        if now - self.since <= self.p.frame_timeout:
            return None
        if self.late > self.p.max_image_lag:
            return (f"camera: frames arrive {self.late:.1f} s late (over ~max_image_lag "
                    f"{self.p.max_image_lag:.1f} s)")
        return f"camera: no fresh image for {self.p.frame_timeout:.1f} s"


def scan_fault(params: HealthParams, frame_stamp, scan_stamp):
    """Why the latest scan cannot check a pose from the frame stamped `frame_stamp` (None: it
    can): a pose is checked with the scan taken with it, or not published."""
    if scan_stamp is None or abs(scan_stamp - frame_stamp) > params.max_scan_offset:
        return f"laser: no scan within {params.max_scan_offset:.1f} s of the frame"
    return None


def camera_feed(is_open, needed, info_problem, verdict, fresh):
    """"open", "close" or None (leave it): needed (a recovery or a camera check waits for
    frames); info_problem: camera_info's (the camera itself may be gone: its frames tell);
    verdict: the camera's problem on the frames taken; fresh: a frame came since it opened."""
    if info_problem:
        return "open"
    if is_open and not needed and fresh and verdict is None:
        return "close"
    return None


class PendingRequest:
    """The pending recovery request (at most one: asking again while one waits changes only its
    reason) and whether its wait for inputs was reported."""

    def __init__(self, params: HealthParams):
        self.grace = params.input_timeout + params.frame_timeout
        self.reason, self.pending = "", False
        self.reported = False  # the wait was reported (as a failure, on ~result)
        self.blocked_since = None

    def ask(self, reason):
        """Returns whether this is a new request (not one already waiting)."""
        new = not self.pending
        self.reason, self.pending = reason, True
        return new

    def caller(self):
        """A ~recover caller arrived: it, too, is told what is missing."""
        self.reported = False

    def start(self):
        """The recovery starts: the request is taken."""
        self.pending, self.reported, self.blocked_since = False, False, None

    def blocked(self, now, callers):
        """Its inputs are missing: whether to report that now (once per wait)."""
        self.blocked_since = now if self.blocked_since is None else self.blocked_since
        if self.reported or not (callers or now - self.blocked_since > self.grace):
            return False
        self.reported = True
        return True

    def resume_later(self):
        """A recovery stopped for a missing input, reported: it resumes when the input does."""
        self.pending, self.reported = True, True
