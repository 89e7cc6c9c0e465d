"""What a recovery takes from the robot: a fresh frame, the scan taken with it, a turn in place.

The main loop's alone (recovery_node.py). InputFault when a frame or its scan does not come in
time: no pose is made from stale data.
"""
import math

import rospy
from geometry_msgs.msg import Twist

from ..policy.health import FrameWait, scan_fault
from ..pose2d import wrap
from .conversions import ImageError, image_to_bgr

TURN_RATE_HZ = 20  # cmd_vel while turning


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
