"""KidnapWatch: when a localized robot looks kidnapped, so that the node starts a recovery.

Fed by the recovery node between recoveries (times in seconds of the node's clock):

    on_localizer(now, stamp, variance)     the localizer's xx + yy covariance grew past
                                           kidnap_covariance                  -> a reason
    scan_agreement(now, ranges, map_id)    the agreement found last time, when neither the
                                           scan nor the localizer moved since (None: compute)
    scan_checked_now(now, ranges, map_id, agreement)
                                           what the node computed, to reuse
    on_scan(stamp, agreement)              under kidnap_scan_agreement for kidnap_scans scans
                                           in a row                           -> a reason
    check_due(now), camera_check(now, pose, ranges)
                                           every verify_period (verify_idle_period while the
                                           localizer's pose and the scan stay those of the
                                           last check that agreed): True = take a frame
    take_frame(now, stamp)                 "check" the frame | "wait" | "drop" (none came)
    view_unchanged(now, pose, ranges, view)
                                           the last agreeing check stands without recognition
    judge(now, pose, ranges, view, result) the camera's pose against the localizer's: more
                                           than verify_distance / verify_angle off -> a reason
    recovered(now)                         a pose went out: quiet_after_recovery s of quiet
    clock(now)                             time went backwards (a bag restarted) -> a reason

Everything it says is a reason string (recover, and why) or None (nothing to do).
"""
import math

import cv2
import numpy as np

from ..pose2d import wrap
from ..recovery import scans_alike
from .params import KidnapParams

TIME_JUMPED = "time moved backwards (a bag restarted?): the pose is unknown"
SAME_POSITION_M = 0.1  # the localizer's pose is "unchanged" within these (noise, not motion)
SAME_HEADING = math.radians(3)


def view_signature(image):
    """A 64x36 gray thumbnail less its mean: a view's signature, blind to exposure drift."""
    gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    small = cv2.resize(gray, (64, 36), interpolation=cv2.INTER_AREA).astype(np.float32)
    return small - small.mean()


class KidnapWatch:
    def __init__(self, params: KidnapParams, frame_timeout, max_image_lag):
        self.p = params
        self.frame_timeout, self.max_image_lag = frame_timeout, max_image_lag
        self.last_now = None
        self._reset()

    def _reset(self):
        self.quiet_until = -math.inf
        self.bad_scans = 0
        self.localizer_moved = -math.inf  # when the localizer's pose last came
        self.scan_checked = None  # (ranges, agreement, when, map_id) of the last scan checked
        self.next_check = -math.inf
        self.check_since = None  # a camera check waits for a frame taken since then
        self.verified = None  # (pose, ranges, view, when) of the last camera check that agreed

    def quiet(self, stamp):
        return stamp < self.quiet_until

    def recovered(self, now):
        self.quiet_until = now + self.p.quiet_after_recovery
        self.bad_scans = 0

    def clock(self, now):
        """Whether time went backwards since the last call: everything watched is forgotten."""
        jumped = self.last_now is not None and now < self.last_now
        if jumped:
            self.forget(now)
        self.last_now = now
        return TIME_JUMPED if jumped else None

    def forget(self, now):
        """What was watched belongs to another timeline (the clock jumped back)."""
        self._reset()
        self.last_now = now

    # -- the localizer and the scan -----------------------------------------------------------
    def on_localizer(self, now, stamp, variance):
        self.localizer_moved = now
        if self.quiet(stamp) or variance <= self.p.kidnap_covariance:
            return None
        return f"kidnapped? the localizer's covariance grew to {variance:.2f} m²"

    def scan_agreement(self, now, ranges, map_id):
        last = self.scan_checked
        if (last is not None and last[2] >= self.localizer_moved and last[3] == map_id
                and scans_alike(ranges, last[0])):
            return last[1]
        return None

    def scan_checked_now(self, now, ranges, map_id, agreement):
        """The agreement the node computed for this scan: reused while nothing moves."""
        self.scan_checked = (ranges, agreement, now, map_id)

    def on_scan(self, stamp, agreement):
        if self.quiet(stamp):
            return None
        self.bad_scans = self.bad_scans + 1 if agreement < self.p.kidnap_scan_agreement else 0
        if self.bad_scans < self.p.kidnap_scans:
            return None
        self.bad_scans = 0
        return (f"kidnapped? the scan agrees {100 * agreement:.0f} % with the map at the "
                "localizer's pose")

    # -- the camera check ---------------------------------------------------------------------
    def check_due(self, now):
        """Whether camera_check would look at the localizer's pose and the scan now."""
        return not (self.check_since is not None or self.p.verify_period <= 0
                    or now < self.next_check or now < self.quiet_until)

    def camera_check(self, now, pose, ranges):
        """Whether a camera check starts now (then the node opens the camera feed)."""
        if not self.check_due(now):
            return False
        self.next_check = now + self.p.verify_period
        if self._settled(now, pose, ranges):
            return False
        self.check_since = now
        return True

    @property
    def checking(self):
        return self.check_since is not None

    def take_frame(self, now, stamp):
        """A pending check and the latest frame's stamp (None: none yet): "check" it, "wait"
        for one taken since the check began, or "drop" the check (no frame came: the input
        health says why)."""
        if self.check_since is None:
            return "drop"
        if stamp is not None and stamp >= self.check_since:
            self.check_since = None
            return "check" if now - stamp <= self.max_image_lag else "drop"
        if now - self.check_since > self.frame_timeout:
            self.check_since = None
            return "drop"
        return "wait"

    def view_unchanged(self, now, pose, ranges, view):
        if self.verified is not None and self._unchanged(pose, ranges, view):
            self.verified = self.verified[:3] + (now,)
            return True
        self.verified = None
        return False

    def judge(self, now, pose, ranges, view, result):
        """The camera check's RecoveryResult against the localizer's pose: a reason when they
        disagree (publish the camera's pose), None when they agree or it has nothing to say."""
        off = turn = 0.0
        if result.ok:
            off = math.hypot(result.pose.x - pose[0], result.pose.y - pose[1])
            turn = abs(wrap(result.pose.yaw - pose[2]))
        if off <= self.p.verify_distance and turn <= self.p.verify_angle:
            self.verified = (pose, ranges, view, now)
            return None
        return (f"kidnapped? the camera sees place {result.place} {off:.1f} m / "
                f"{math.degrees(turn):.0f}° from the localizer's pose")

    def _settled(self, now, pose, ranges):
        """The last agreeing check stands without a frame: the localizer's pose and the scan
        are as they were then, and it is under verify_idle_period old (a kidnap into a twin
        pose, which the scan cannot tell, still shows)."""
        if (self.verified is None or pose is None or ranges is None
                or now - self.verified[3] >= self.p.verify_idle_period):
            return False
        return self._unchanged(pose, ranges)

    def _unchanged(self, pose, ranges, view=None):
        (x, y, yaw), last_ranges, last_view, _ = self.verified
        return (math.hypot(pose[0] - x, pose[1] - y) < SAME_POSITION_M
                and abs(wrap(pose[2] - yaw)) < SAME_HEADING
                and (ranges is None or last_ranges is None or scans_alike(ranges, last_ranges))
                and (view is None or float(np.abs(view - last_view).mean())
                     < self.p.verify_view_change))
