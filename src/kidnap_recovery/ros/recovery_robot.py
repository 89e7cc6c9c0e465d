"""What a recovery takes from the robot: a fresh frame, the scan taken with it, a turn in place,
a leg driven straight ahead.

The main loop's alone (recovery_node.py). InputFault when a frame or its scan does not come in
time: no pose is made from stale data.
"""
import math

import rospy
from geometry_msgs.msg import Twist

from ..policy.health import FrameWait, scan_fault
from ..policy.leg import clear_ahead
from ..pose2d import wrap
from .conversions import ImageError, image_to_bgr

TURN_RATE_HZ = 20  # cmd_vel while turning or driving
DRIVE_TIME_SLACK = 1.5  # a leg stops after this many times its time at drive_speed at most


class InputFault(Exception):
    """An input the recovery needs (a fresh frame, a scan taken with it) is missing or unusable."""


class Robot:
    def __init__(self, params, feed, frames, inputs):
        self.p, self.feed, self.frames, self.inputs = params, feed, frames, inputs
        self.pub_cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)

    def frame(self):
        """(message, BGR image) of a frame taken from now on, timely and convertible."""
        wait = FrameWait(self.p.health, rospy.Time.now().to_sec())
        while True:
            msg, rx = self.feed.latest()
            verdict = wait.offer(rospy.Time.now().to_sec(), *(
                (msg.header.stamp.to_sec(), rx.to_sec()) if msg is not None else ()))
            if verdict == "use":
                break
            if verdict is not None or rospy.is_shutdown():
                raise InputFault(verdict or "shutting down")
            rospy.sleep(0.02)
        try:
            return msg, image_to_bgr(msg)
        except ImageError as e:
            raise InputFault(f"camera: {e}") from None

    def scan_at(self, stamp):
        """The Scan taken with the frame stamped `stamp`; InputFault if there is none."""
        with self.inputs.lock:
            msg = self.inputs.scan
        fault = scan_fault(self.p.health, stamp.to_sec(),
                           msg.header.stamp.to_sec() if msg is not None else None)
        if fault:
            raise InputFault(fault)
        scan = self.frames.scan(msg)
        if scan is None:
            raise InputFault(f"tf: no {self.frames.base_frame} -> {msg.header.frame_id}")
        return scan

    def turn(self, angle):
        """Turn in place by `angle` (CCW > 0, under a full turn) over cmd_vel, then settle;
        returns the angle turned (by odometry, when there is odometry)."""
        s = self.p.search
        start = self.frames.odom_yaw()
        rate = rospy.Rate(TURN_RATE_HZ)
        t_end = rospy.Time.now() + rospy.Duration(abs(angle) / s.search_speed)
        cmd = Twist()
        cmd.angular.z = math.copysign(s.search_speed, angle)
        try:
            while not rospy.is_shutdown() and rospy.Time.now() < t_end:
                self.pub_cmd.publish(cmd)
                rate.sleep()
        finally:  # stopped even when the clock jumps mid-turn
            self.pub_cmd.publish(Twist())
        rospy.sleep(s.settle_time)
        end = self.frames.odom_yaw()
        if start is None or end is None:
            return angle
        turned = wrap(end - start)
        return turned if abs(turned) > 1e-3 else angle

    def latest_scan(self):
        """The latest Scan, or None (none yet, or no TF to the laser): the search does not drive
        without one."""
        with self.inputs.lock:
            msg = self.inputs.scan
        return None if msg is None else self.frames.scan(msg)

    def drive(self, distance):
        """Drive straight ahead `distance` m over cmd_vel at drive_speed, stopping early when the
        latest scan shows something within leg.BAND ahead (or there is no scan), then settle;
        returns the distance driven, by odometry (without it, by time at drive_speed)."""
        s = self.p.search
        start, t0 = self.frames.pose(self.frames.odom_frame, timeout=0.2), rospy.Time.now()

        def driven():
            now = self.frames.pose(self.frames.odom_frame) if start else None
            if now is None:
                return (rospy.Time.now() - t0).to_sec() * s.drive_speed
            return math.hypot(now[0] - start[0], now[1] - start[1])

        rate = rospy.Rate(TURN_RATE_HZ)
        t_end = t0 + rospy.Duration(distance / s.drive_speed * DRIVE_TIME_SLACK)
        cmd = Twist()
        cmd.linear.x = s.drive_speed
        try:
            while not rospy.is_shutdown() and rospy.Time.now() < t_end and driven() < distance:
                scan = self.latest_scan()
                if scan is None or clear_ahead(scan) < s.drive_speed / TURN_RATE_HZ:
                    rospy.loginfo("recovery: leg stopped short: something ahead, or no scan")
                    break
                self.pub_cmd.publish(cmd)
                rate.sleep()
            moved = driven()
        finally:  # stopped even when the clock jumps mid-leg
            self.pub_cmd.publish(Twist())
        rospy.sleep(s.settle_time)
        return moved
