"""The simulator node: a TurtleBot with a Hokuyo URG-04LX and a Logitech C920 in a world file.

Publishes (relative names, so a namespace or remaps place it):
  scan                 sensor_msgs/LaserScan, frame `laser`, ~scan_rate (10 Hz)
  camera/image_raw     sensor_msgs/Image bgr8, frame `camera_optical_frame`, ~camera_rate (10 Hz),
                       rendered only while subscribed
  camera/camera_info   sensor_msgs/CameraInfo, same stamp and frame
  odom                 nav_msgs/Odometry odom -> base_footprint (drifting), ~odom_rate (50 Hz)
  /tf                  odom -> base_footprint;  /tf_static: base_footprint -> laser,
                       base_footprint -> camera_link -> camera_optical_frame (REP 103/105)
  ~ground_truth        nav_msgs/Odometry map -> base_footprint, the true pose: for tests and
                       evaluation only, never for the recovery node
  /clock               when /use_sim_time is true (the node is then the clock, ~time_factor)
Subscribes: cmd_vel (geometry_msgs/Twist; the robot stops ~cmd_vel_timeout s after the last),
  ~kidnap_to (geometry_msgs/PoseStamped in `map`: teleport there).
Service: ~kidnap_random (std_srvs/Trigger: teleport to a random free pose; message "x y yaw"),
  free in ~map (a map_server YAML; default the world's own map) and clear of the world's walls.
Odometry is never told about a kidnap.
"""
import math
import os
import queue
import sys
import threading
import time

import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_srvs.srv import Trigger, TriggerResponse

from ..errors import InputError
from ..gridmap import GridMap
from ..sim.simulation import Simulation
from ..sim.world import World
from .conversions import (bgr_to_image, camera_info_msg, laser_scan_msg, odometry_msg,
                          planar_transform, sensor_transforms, xy_yaw_from_pose)

def _default_world():
    import rospkg

    return os.path.join(rospkg.RosPack().get_path("kidnap_recovery"), "config", "broun_hall",
                        "world.yaml")


class SimulatorNode:
    def __init__(self):
        try:
            world = World.load(rospy.get_param("~world", None) or _default_world())
            # the map kidnaps land in: the one the robot localizes against (~map, e.g. the SLAM
            # map the world was made from), else the world's own
            map_path = rospy.get_param("~map", "")
            gridmap = GridMap.load(map_path) if map_path else None
        except InputError as e:
            rospy.logfatal(str(e))
            sys.exit(2)
        width, height = rospy.get_param("~image_width", 0), rospy.get_param("~image_height", 0)
        seed = rospy.get_param("~seed", -1)
        try:
            camera = world.camera_model(width, height) if width or height else world.camera
        except InputError as e:
            rospy.logfatal(f"~image_width/~image_height: {e}")
            sys.exit(2)
        self.sim = Simulation(world, seed=None if seed < 0 else seed, camera=camera,
                              effects=rospy.get_param("~effects", True), gridmap=gridmap)
        start = rospy.get_param("~start", None)  # [x, y, yaw] instead of the world's start
        if start is not None:
            self.sim.robot.kidnap(start)
        self.frames = {k: rospy.get_param(f"~{k}_frame", d) for k, d in (
            ("map", "map"), ("odom", "odom"), ("base", "base_footprint"),
            ("laser", world.laser.frame_id), ("camera", "camera_link"),
            ("optical", camera.frame_id))}
        self.camera_rate = rospy.get_param("~camera_rate", world.camera_rate)
        self.scan_rate = rospy.get_param("~scan_rate", world.laser.rate)
        self.odom_rate = rospy.get_param("~odom_rate", 50.0)
        self.cmd_timeout = rospy.get_param("~cmd_vel_timeout", 0.5)
        self.time_factor = rospy.get_param("~time_factor", 1.0)
        self.sim_time = 0.0 if rospy.get_param("/use_sim_time", False) else None

        self.lock = threading.Lock()
        self.cmd = (0.0, 0.0, -math.inf)  # v, w, node time received
        self.pub_scan = rospy.Publisher("scan", LaserScan, queue_size=2)
        self.pub_image = rospy.Publisher("camera/image_raw", Image, queue_size=1)
        self.pub_info = rospy.Publisher("camera/camera_info", CameraInfo, queue_size=1)
        self.pub_odom = rospy.Publisher("odom", Odometry, queue_size=10)
        self.pub_truth = rospy.Publisher("~ground_truth", Odometry, queue_size=10)
        self.pub_clock = rospy.Publisher("/clock", Clock, queue_size=10) \
            if self.sim_time is not None else None
        self.tf = tf2_ros.TransformBroadcaster()
        self.tf_static = tf2_ros.StaticTransformBroadcaster()
        rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1)
        rospy.Subscriber("~kidnap_to", PoseStamped, self._on_kidnap_to, queue_size=1)
        rospy.Service("~kidnap_random", Trigger, self._on_kidnap_random)
        self.frames_q = queue.Queue(maxsize=1)
        self.camera_info = camera_info_msg(camera, self.frames["optical"])

    # -- time ----------------------------------------------------------------------------------
    def now(self):
        return rospy.Time.from_sec(self.sim_time) if self.sim_time is not None else rospy.Time.now()

    # -- callbacks -----------------------------------------------------------------------------
    def _on_cmd_vel(self, msg):
        with self.lock:
            self.cmd = (msg.linear.x, msg.angular.z, self.now().to_sec())

    def _on_kidnap_to(self, msg):
        if msg.header.frame_id not in ("", self.frames["map"]):
            rospy.logwarn(f"~kidnap_to: pose in frame '{msg.header.frame_id}' ignored "
                          f"(expected '{self.frames['map']}')")
            return
        try:
            with self.lock:
                x, y, yaw = self.sim.kidnap(xy_yaw_from_pose(msg.pose))
        except ValueError as e:
            rospy.logwarn(f"~kidnap_to: {e}")
            return
        rospy.loginfo(f"kidnapped to {x:.2f} {y:.2f} {yaw:.3f}")

    def _on_kidnap_random(self, _req):
        with self.lock:
            x, y, yaw = self.sim.kidnap()
        rospy.loginfo(f"kidnapped to {x:.2f} {y:.2f} {yaw:.3f}")
        return TriggerResponse(success=True, message=f"{x:.3f} {y:.3f} {yaw:.4f}")

    # -- messages ------------------------------------------------------------------------------
    def _publish_static(self):
        self.tf_static.sendTransform(sensor_transforms(self.frames, self.sim.laser,
                                                       self.sim.renderer.mount, self.now()))

    def _publish_motion(self, stamp):
        robot = self.sim.robot
        base = self.frames["base"]
        self.pub_odom.publish(odometry_msg(self.frames["odom"], base, robot.odom, robot.odom_v,
                                           robot.odom_w, stamp))
        self.pub_truth.publish(odometry_msg(self.frames["map"], base, robot.pose, robot.v,
                                            robot.w, stamp))
        self.tf.sendTransform(planar_transform(self.frames["odom"], base, robot.odom, stamp))

    def _publish_scan(self, stamp):
        ranges = self.sim.scan()
        self.pub_scan.publish(laser_scan_msg(self.sim.laser, ranges, stamp, self.frames["laser"],
                                             self.scan_rate))

    # -- the camera thread ---------------------------------------------------------------------
    def _camera_loop(self):
        while not rospy.is_shutdown():
            try:
                stamp, pose, dt, yaw_rate = self.frames_q.get(timeout=0.5)
            except queue.Empty:
                continue
            if self.pub_image.get_num_connections():  # rendered only when someone looks
                img = self.sim.image(pose=pose, dt=dt, yaw_rate=yaw_rate)
                self.pub_image.publish(bgr_to_image(img, stamp, self.frames["optical"]))
            self.camera_info.header.stamp = stamp
            self.pub_info.publish(self.camera_info)

    # -- the main loop -------------------------------------------------------------------------
    def run(self):
        self._publish_static()
        threading.Thread(target=self._camera_loop, daemon=True).start()
        tick = 1.0 / self.odom_rate
        wall_tick = tick / self.time_factor if self.sim_time is not None else tick
        next_scan = next_image = t_prev = self.now().to_sec()
        last_image = t_prev
        wall_next = time.monotonic()
        while not rospy.is_shutdown():
            if self.sim_time is not None:
                self.sim_time += tick
                self.pub_clock.publish(Clock(clock=self.now()))
            stamp = self.now()
            t = stamp.to_sec()
            # One tick under the lock: a kidnap lands between ticks, never between the truth,
            # the scan and the frame pose that share this tick's stamp.
            with self.lock:
                v, w, t_cmd = self.cmd
                if t - t_cmd > self.cmd_timeout:
                    v = w = 0.0
                self.sim.step(v, w, t - t_prev)
                self._publish_motion(stamp)
                if t >= next_scan:
                    self._publish_scan(stamp)
                    next_scan = max(next_scan + 1.0 / self.scan_rate, t)
                if t >= next_image:
                    try:  # a frame still rendering is dropped, as a busy USB bus does
                        self.frames_q.put_nowait((stamp, self.sim.robot.pose, t - last_image,
                                                  self.sim.robot.w))
                        last_image = t
                    except queue.Full:
                        pass
                    next_image = max(next_image + 1.0 / self.camera_rate, t)
            t_prev = t
            wall_next += wall_tick
            delay = wall_next - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                wall_next = time.monotonic()  # running late: do not try to catch up in a burst


def main():
    rospy.init_node("simulator")
    SimulatorNode().run()
