"""When the localizer has refined a recovered pose without the robot moving, and whether it agrees.

amcl only updates its filter after update_min_d / update_min_a of motion, so a robot that stands
still after a recovery keeps the recovered pose as it was. Its users ask for filter updates by
hand with the request_nomotion_update service; ConvergencePolicy decides that dialogue: one call
per scan (amcl takes at most one forced update per scan) until the localizer's published poses
have stopped moving, or a deadline, or the laser stops, or a new recovery is asked for, then
compares the localizer's pose with the recovered one.
amcl publishes amcl_pose only when it resamples (every resample_interval updates), so the
policy counts poses, not calls.
"""
import math
from dataclasses import asdict, dataclass

from ..pose2d import wrap

SETTLED = "settled"  # the localizer's poses stopped moving
UNSETTLED = "unsettled"  # still moving at the deadline
NO_LOCALIZER = "no_localizer"  # no pose from the localizer at all
INTERRUPTED = "interrupted"  # a new recovery was asked for meanwhile

@dataclass
class Refinement:
    """What came of it: ~result's "refinement"."""
    status: str  # SETTLED, UNSETTLED, NO_LOCALIZER or INTERRUPTED
    agrees: bool  # the localizer's last pose is within agree_distance / agree_angle
    x: float = None  # the localizer's last pose (None: none came)
    y: float = None
    yaw: float = None
    covariance_xy: float = None  # its xx + yy, m²
    distance: float = None  # m from the recovered pose
    angle: float = None  # rad from the recovered pose
    nomotion_updates: int = 0  # request_nomotion_update calls
    poses: int = 0  # localizer poses received
    time: float = 0.0  # s from publishing to the verdict

    def to_dict(self):
        return {k: (round(v, 4) if isinstance(v, float) else v) for k, v in asdict(self).items()}

    def summary(self):
        if self.x is None:
            return f"no pose from the localizer in {self.time:.1f} s"
        return (f"localizer {self.status} at ({self.x:.2f}, {self.y:.2f}, "
                f"{math.degrees(self.yaw):.1f}°), {self.distance:.3f} m / "
                f"{math.degrees(self.angle):.2f}° from the recovered pose "
                f"({'agrees' if self.agrees else 'DISAGREES'}) after {self.nomotion_updates} "
                f"nomotion updates in {self.time:.1f} s")


class ConvergencePolicy:
    """One refinement: feed it the scans (on_scan: whether to call request_nomotion_update now)
    and the localizer's poses (on_pose); it is done() when settled or out of time."""

    def __init__(self, config, recovered, start):
        self.config = config  # policy.params.ConvergeParams
        self.recovered = tuple(recovered)  # x, y, yaw
        self.start = start  # s, when the pose was published
        self.poses = []  # (x, y, yaw, xx + yy)
        self.calls = 0
        self.last_scan = start
        self.finished_at = None
        self.interrupted = False

    def on_scan(self, now):
        """A scan arrived at time `now` (s): True if request_nomotion_update should be called."""
        if self.done(now):
            return False
        self.last_scan = now
        self.calls += 1
        return True

    def on_pose(self, pose, covariance_xy, now):
        """A localizer pose (x, y, yaw) with its covariance xx + yy, received at `now`."""
        if not self.done(now):
            self.poses.append((*pose, covariance_xy))
            if self.settled():
                self.finished_at = now

    def settled(self):
        c = self.config
        if len(self.poses) < c.window:
            return False
        last = self.poses[-c.window:]
        x, y, yaw, cov = last[-1]
        return (cov < c.max_covariance
                and all(math.hypot(p[0] - x, p[1] - y) <= c.settle_distance
                        and abs(wrap(p[2] - yaw)) <= c.settle_angle for p in last))

    def interrupt(self, now):
        """A new recovery was asked for: the pose being refined is in question; stop."""
        if self.finished_at is None:
            self.finished_at, self.interrupted = now, True

    def done(self, now):
        c = self.config
        return (self.finished_at is not None or now - self.start >= c.timeout
                or now - self.last_scan >= c.idle_timeout  # the laser has stopped
                or (not self.poses and now - self.start >= c.idle_timeout))

    def verdict(self, now):
        elapsed = (self.finished_at if self.finished_at is not None else now) - self.start
        if not self.poses:
            return Refinement(INTERRUPTED if self.interrupted else NO_LOCALIZER, False,
                              nomotion_updates=self.calls, time=elapsed)
        x, y, yaw, cov = self.poses[-1]
        rx, ry, ryaw = self.recovered
        distance, angle = math.hypot(x - rx, y - ry), abs(float(wrap(yaw - ryaw)))
        c = self.config
        status = INTERRUPTED if self.interrupted else SETTLED if self.settled() else UNSETTLED
        return Refinement(status,
                          distance <= c.agree_distance and angle <= c.agree_angle,
                          x, y, yaw, cov, distance, angle, self.calls, len(self.poses), elapsed)
