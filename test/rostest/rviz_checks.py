#!/usr/bin/env python3
"""rviz with rviz/broun_hall.rviz, headless: after a kidnap and a recovery, the screenshot shows
the map and the recovered pose (/initialpose, the magenta arrow) where the simulator's ground
truth says.

rviz runs under xvfb-run; Xvfb's `-fbdir` keeps the screen in an XWD file, so the screenshot needs
no X client tool. World -> screen: the view is top-down orthographic (rviz/TopDownOrtho, Angle 0),
centred on (X, Y) at Scale pixels per metre in the middle of the 3D panel; the panel is found in
the screenshot as the extent of the background colour around the map.
"""
import json
import math
import os
import shutil
import signal
import struct
import subprocess
import tempfile
import time
import unittest

import cv2
import numpy as np
import rospkg
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import String
from std_srvs.srv import Trigger

from kidnap_recovery.pose2d import wrap
from kidnap_recovery.ros.conversions import pose_from_xy_yaw, xy_yaw_from_pose

PKG = rospkg.RosPack().get_path("kidnap_recovery")
CONFIG = os.path.join(PKG, "rviz", "broun_hall.rviz")
SCREEN = (1280, 800)
KIDNAP = (15.0, 12.0, math.pi / 2)  # the cross hallway, facing place E
TOLERANCE = (0.3, math.radians(10.0))  # arrow vs truth: recovery error + a pixel or two
DRAW_TIMEOUT = 60.0  # s for rviz to start and draw (llvmpipe on a shared machine)
ARTEFACTS = os.path.join(rospkg.get_ros_home(), "test_results", "kidnap_recovery")

# rviz's "map" colour scheme (map_display.cpp): free 0 -> white, unknown -1 -> (0x70, 0x89, 0x86)
FREE_RGB, UNKNOWN_RGB = (255, 255, 255), (112, 137, 134)


def angle_diff(a, b):
    return wrap(a - b)


def read_xwd(path):
    """The screen in Xvfb's -fbdir file (XWD, 32 bits per pixel, BGRX) as a BGR array."""
    with open(path, "rb") as f:
        data = f.read()
    header_size, = struct.unpack(">I", data[:4])
    width, height = struct.unpack(">2I", data[16:24])
    bits_per_pixel, bytes_per_line = struct.unpack(">2I", data[44:52])
    ncolors, = struct.unpack(">I", data[76:80])
    assert bits_per_pixel == 32, f"XWD with {bits_per_pixel} bits per pixel"
    px = np.frombuffer(data, np.uint8, count=bytes_per_line * height,
                       offset=header_size + 12 * ncolors)
    return px.reshape(height, bytes_per_line // 4, 4)[:, :width, :3].copy()


def near(img, rgb, tol=30):
    """Mask of the BGR pixels within `tol` of colour `rgb` in every channel."""
    return np.all(np.abs(img.astype(int) - np.array(rgb[::-1])) <= tol, axis=-1)


class View:
    """Screen pixels -> world (map frame) for the config's top-down orthographic view."""

    def __init__(self, config, screen):
        with open(config) as f:
            viz = yaml.safe_load(f)["Visualization Manager"]
        v = viz["Views"]["Current"]
        assert v["Class"] == "rviz/TopDownOrtho" and v["Angle"] == 0, v
        self.scale, self.x, self.y = float(v["Scale"]), float(v["X"]), float(v["Y"])
        self.background = tuple(int(c) for c in viz["Global Options"]["Background Color"]
                                .split(";"))
        # the 3D panel: the extent of the large patches of background (the margins around the
        # map); the camera picture may hold a few such pixels by chance
        bg = near(screen, self.background, tol=0).astype(np.uint8)
        _, _, stats, _ = cv2.connectedComponentsWithStats(bg, connectivity=4)
        big = stats[1:][stats[1:, cv2.CC_STAT_AREA] >= 1000]
        if len(big) == 0:
            raise ValueError("no 3D panel (no background colour) on the screen")
        u0, v0 = big[:, cv2.CC_STAT_LEFT].min(), big[:, cv2.CC_STAT_TOP].min()
        u1 = (big[:, cv2.CC_STAT_LEFT] + big[:, cv2.CC_STAT_WIDTH]).max()
        v1 = (big[:, cv2.CC_STAT_TOP] + big[:, cv2.CC_STAT_HEIGHT]).max()
        self.rect = (u0, v0, u1, v1)
        self.cu, self.cv = (u0 + u1) / 2, (v0 + v1) / 2

    def to_world(self, u, v):
        """World point at the centre of pixel (u, v); the inverse of
        u = cu + scale (x - X), v = cv - scale (y - Y)."""
        return (self.x + (u + 0.5 - self.cu) / self.scale,
                self.y - (v + 0.5 - self.cv) / self.scale)

    def panel(self, screen):
        u0, v0, u1, v1 = self.rect
        return screen[v0:v1, u0:u1], u0, v0


def map_error(screen, view, grid, shift=(0.0, 0.0)):
    """None if the map is drawn where `grid` (an OccupancyGrid, its origin moved by `shift`)
    says: pixels over free cells look free, pixels over unknown cells look unknown (cells more
    than 0.2 m from any other kind, so that a pixel's rounding and the overlays do not count)."""
    info = grid.info
    cells = np.asarray(grid.data, np.int8).reshape(info.height, info.width)
    margin = np.ones((2 * int(0.2 / info.resolution) + 1,) * 2, np.uint8)
    panel, u0, v0 = view.panel(screen)
    vs, us = np.mgrid[0:panel.shape[0]:3, 0:panel.shape[1]:3]
    wx, wy = view.to_world(us + u0, vs + v0)
    j = np.floor((wx - info.origin.position.x - shift[0]) / info.resolution).astype(int)
    i = np.floor((wy - info.origin.position.y - shift[1]) / info.resolution).astype(int)
    inside = (i >= 0) & (i < info.height) & (j >= 0) & (j < info.width)
    errors = []
    for name, value, rgb in (("free", 0, FREE_RGB), ("unknown", -1, UNKNOWN_RGB)):
        solid = cv2.erode((cells == value).astype(np.uint8), margin).astype(bool)
        want = np.zeros_like(inside)
        want[inside] = solid[i[inside], j[inside]]
        looks = near(panel[vs[want], us[want]], rgb)
        if want.sum() < 1000 or looks.mean() < 0.97:
            errors.append(f"{name}: {looks.mean() if want.any() else 0:.0%} of "
                          f"{want.sum()} pixels look {name}")
    return "; ".join(errors) or None


def drawn_pose(screen, view):
    """(x, y, yaw) of the magenta /initialpose arrow on the screen, or None if none is drawn.
    Its axis is the pixels' principal axis, its head the wider end, its position the other end."""
    panel, u0, v0 = view.panel(screen)
    b, g, r = (panel[..., k].astype(int) for k in range(3))
    vs, us = np.nonzero((r > 150) & (b > 150) & (g < 60) & (abs(r - b) < 60))
    if len(us) < 40:
        return None
    p = np.stack(view.to_world(us + u0, vs + v0), axis=1)
    mean = p.mean(0)
    axis = np.linalg.eigh(np.cov((p - mean).T))[1][:, -1]
    s, t = (p - mean) @ axis, (p - mean) @ np.array([-axis[1], axis[0]])
    if np.abs(t[s < 0]).mean() > np.abs(t[s > 0]).mean():
        axis, s = -axis, -s
    tail = mean + axis * s.min()
    return tail[0], tail[1], math.atan2(axis[1], axis[0])


def pose_error(screen, view, truth):
    """None if the arrow is drawn at `truth` (x, y, yaw) within TOLERANCE, else why not."""
    pose = drawn_pose(screen, view)
    if pose is None:
        return "no recovered-pose arrow drawn"
    dist = math.hypot(pose[0] - truth[0], pose[1] - truth[1])
    turn = abs(angle_diff(pose[2], truth[2]))
    if dist > TOLERANCE[0] or turn > TOLERANCE[1]:
        return (f"arrow drawn at ({pose[0]:.2f}, {pose[1]:.2f}, {math.degrees(pose[2]):.0f}°), "
                f"truth ({truth[0]:.2f}, {truth[1]:.2f}, {math.degrees(truth[2]):.0f}°)")
    return None


class RvizChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rviz_checks")
        os.makedirs(ARTEFACTS, exist_ok=True)
        cls.fbdir = tempfile.mkdtemp(prefix="rviz_fb_")
        cls.log = open(os.path.join(ARTEFACTS, "rviz.log"), "w")
        xvfb = f"-screen 0 {SCREEN[0]}x{SCREEN[1]}x24 -fbdir {cls.fbdir} -nocursor"
        cls.rviz = subprocess.Popen(["xvfb-run", "-a", "-s", xvfb, "rviz", "-d", CONFIG],
                                    stdout=cls.log, stderr=subprocess.STDOUT,
                                    start_new_session=True)
        cls.kidnap = rospy.Publisher("simulator/kidnap_to", PoseStamped, queue_size=1,
                                     latch=True)
        cls.result = {}
        rospy.Subscriber("kidnap_recovery/result", String, cls._on_result, queue_size=10)
        cls.grid = rospy.wait_for_message("map", OccupancyGrid, timeout=30)

    @classmethod
    def _on_result(cls, msg):
        cls.result = json.loads(msg.data)

    @classmethod
    def tearDownClass(cls):
        os.killpg(cls.rviz.pid, signal.SIGINT)  # xvfb-run, rviz and Xvfb
        try:
            cls.rviz.wait(15)
        except subprocess.TimeoutExpired:
            os.killpg(cls.rviz.pid, signal.SIGKILL)
            cls.rviz.wait()
        cls.log.close()
        shutil.rmtree(cls.fbdir, ignore_errors=True)

    def truth(self):
        msg = rospy.wait_for_message("simulator/ground_truth", Odometry, timeout=10)
        return xy_yaw_from_pose(msg.pose.pose)

    def screen_showing(self, truth, timeout, name):
        """Poll the screen until map and arrow check out (a black or half-drawn frame comes
        first); save the last screenshot as `name`.png; fail with what was wrong."""
        deadline, why = time.time() + timeout, "no screen yet"
        screen = None
        while time.time() < deadline and self.rviz.poll() is None:
            path = os.path.join(self.fbdir, "Xvfb_screen0")
            if os.path.exists(path):
                screen = read_xwd(path)
                try:
                    view = View(CONFIG, screen)
                    why = map_error(screen, view, self.grid) or pose_error(screen, view, truth)
                except ValueError as e:
                    why = str(e)
                if why is None:
                    break
            time.sleep(1.0)
        if screen is not None:
            cv2.imwrite(os.path.join(ARTEFACTS, f"{name}.png"), screen)
        self.assertIsNone(why, f"{name}: {why} (rviz exit code {self.rviz.poll()})")
        return screen, view

    def test_recovered_pose_is_drawn_where_the_truth_is(self):
        # the start-up recovery (the node retries until the camera is up), drawn once rviz is up
        deadline = time.time() + 60
        while self.result.get("status") != "recovered":
            self.assertLess(time.time(), deadline, f"no start-up recovery: {self.result}")
            time.sleep(0.1)
        x, y, yaw = start = self.truth()
        screen, view = self.screen_showing(start, DRAW_TIMEOUT, "rviz_start")
        # The checks can fail: the same screen is wrong for the kidnap pose (what rviz shows
        # until the robot recovers), for the start pose turned around or 0.6 m aside, and for
        # a map 0.5 m off.
        aside = (x - 0.6 * math.sin(yaw), y + 0.6 * math.cos(yaw), yaw)
        for wrong in (KIDNAP, (x, y, yaw + math.pi), aside):
            self.assertIsNotNone(pose_error(screen, view, wrong), wrong)
        self.assertIsNotNone(map_error(screen, view, self.grid, shift=(0.5, 0.0)))

        msg = PoseStamped()
        msg.header.frame_id, msg.header.stamp = "map", rospy.Time.now()
        msg.pose = pose_from_xy_yaw(*KIDNAP)
        self.kidnap.publish(msg)
        deadline = time.time() + 10
        while math.dist(self.truth()[:2], KIDNAP[:2]) > 1e-3:
            self.assertLess(time.time(), deadline, "the simulator did not kidnap the robot")
        rospy.wait_for_service("kidnap_recovery/recover", timeout=10)
        res = rospy.ServiceProxy("kidnap_recovery/recover", Trigger)()
        self.assertTrue(res.success, res.message)
        self.screen_showing(self.truth(), 30.0, "rviz_recovered")


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "rviz_checks", RvizChecks)
