"""The built-in localizer node: amcl's topics, services, TF and parameter names around the core
kidnap_recovery.localizer.Localizer, so that amcl can replace it on a robot with ROS navigation.

Subscribes scan, initialpose, map (~use_map_topic) or calls static_map; looks up odom ->
base_footprint and base_footprint -> laser in TF; publishes amcl_pose, particlecloud and the
map -> odom transform; offers global_localization and request_nomotion_update.
"""
import sys
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetMap
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty, EmptyResponse

from ..errors import InputError
from ..localizer import AMCL_PARAMS, DEFAULT_COV, Localizer, LocalizerConfig
from ..pose2d import compose, inverse
from .conversions import (gridmap_from_msg, pose_from_xy_yaw, pose_with_covariance, transform_from_xy_yaw,
                          xy_yaw_from_pose, xy_yaw_from_transform)


def beam_directions(tf_base_laser, angles):
    """Laser origin (x, y) in the base frame and each beam's heading there; works for any
    mounting, upside down included (the beam directions are rotated in 3-D, then projected)."""
    t, q = tf_base_laser.translation, tf_base_laser.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)]])
    d = rot @ np.vstack([np.cos(angles), np.sin(angles), np.zeros_like(angles)])
    return (t.x, t.y), np.arctan2(d[1], d[0])


class LocalizerNode:
    def __init__(self):
        self.config = LocalizerConfig.from_amcl_params(
            {k: rospy.get_param("~" + k) for k in AMCL_PARAMS if rospy.has_param("~" + k)})
        self.odom_frame = rospy.get_param("~odom_frame_id", "odom")
        self.base_frame = rospy.get_param("~base_frame_id", "base_link")
        self.global_frame = rospy.get_param("~global_frame_id", "map")
        self.tolerance = rospy.Duration(rospy.get_param("~transform_tolerance", 0.1))
        self.tf_broadcast = rospy.get_param("~tf_broadcast", True)
        self.first_map_only = rospy.get_param("~first_map_only", False)
        self.initial_pose = tuple(rospy.get_param("~initial_pose_" + k, 0.0) for k in "xya")
        self.initial_cov = np.diag([rospy.get_param("~initial_cov_" + k, float(DEFAULT_COV[i, i]))
                                    for i, k in enumerate(("xx", "yy", "aa"))])

        self.lock = threading.Lock()
        self.loc = None
        self.map_to_odom = None
        self.beams = {}  # (frame, count, angle_min, increment) -> laser origin, beam headings
        self.tf = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.pose_pub = rospy.Publisher("amcl_pose", PoseWithCovarianceStamped, queue_size=2,
                                        latch=True)
        self.cloud_pub = rospy.Publisher("particlecloud", PoseArray, queue_size=2, latch=True)
        rospy.Service("global_localization", Empty, self.on_global_localization)
        rospy.Service("request_nomotion_update", Empty, self.on_nomotion_update)
        if rospy.get_param("~use_map_topic", False):
            rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        else:
            self.on_map(self.request_map())
        rospy.Subscriber("initialpose", PoseWithCovarianceStamped, self.on_initial_pose,
                         queue_size=2)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1, buff_size=1 << 20)

    @staticmethod
    def request_map():
        """amcl's behaviour: keep asking static_map until it answers."""
        while not rospy.is_shutdown():
            try:
                rospy.wait_for_service("static_map", timeout=5.0)
                return rospy.ServiceProxy("static_map", GetMap)().map
            except (rospy.ROSException, rospy.ServiceException) as e:
                rospy.logwarn("localizer: waiting for the static_map service: %s", e)
        raise rospy.ROSInterruptException("shutdown while waiting for static_map")

    def on_map(self, msg):
        if self.first_map_only and self.loc is not None:
            return
        try:
            gridmap = gridmap_from_msg(msg)
            with self.lock:
                if self.loc is None:
                    self.loc = Localizer(gridmap, self.config, pose=self.initial_pose,
                                         cov=self.initial_cov)
                else:
                    self.loc.set_map(gridmap)
        except InputError as e:
            rospy.logerr("localizer: map refused: %s", e)
            return
        rospy.loginfo("localizer: map %dx%d at %.3f m/cell", gridmap.width, gridmap.height,
                      gridmap.resolution)

    def lookup(self, target, source, stamp, timeout=0.1):
        t = self.tf.lookup_transform(target, source, stamp, rospy.Duration(timeout))
        return xy_yaw_from_transform(t.transform)

    def on_initial_pose(self, msg):
        frame = msg.header.frame_id.lstrip("/")
        if frame and frame != self.global_frame:
            rospy.logwarn("localizer: ignoring initial pose in frame '%s'; initial poses must be "
                          "in the global frame '%s'", frame, self.global_frame)
            return
        pose = xy_yaw_from_pose(msg.pose.pose)
        cov = np.asarray(msg.pose.covariance, dtype=float).reshape(6, 6)
        with self.lock:  # on_map may be creating the filter from initial_pose right now
            if self.loc is None:
                self.initial_pose, self.initial_cov = pose, cov[np.ix_([0, 1, 5], [0, 1, 5])]
                rospy.loginfo("localizer: initial pose %.3f %.3f %.3f kept for the map", *pose)
                return
        odom_then = None
        if self.loc.odom is not None and not msg.header.stamp.is_zero():
            try:
                odom_then = self.lookup(self.odom_frame, self.base_frame, msg.header.stamp, 0.5)
            except tf2_ros.TransformException as e:
                rospy.logwarn("localizer: initial pose applied without the motion since its "
                              "stamp: %s", e)
        with self.lock:
            if odom_then is not None:
                # The pose holds at the message's stamp; the particles live at the odometry
                # pose of the last filter update: carry the pose over the motion in between.
                pose = compose(pose, compose(inverse(odom_then), tuple(self.loc.odom)))
            try:
                self.loc.set_pose(pose, cov)
            except InputError as e:
                rospy.logwarn("localizer: initial pose refused: %s", e)
                return
        rospy.loginfo("localizer: initial pose %.3f %.3f %.3f", *pose)

    def on_global_localization(self, _req):
        if self.loc is None:
            raise rospy.ServiceException("no map yet")
        with self.lock:
            try:
                self.loc.global_localization()
            except InputError as e:
                raise rospy.ServiceException(str(e))
        rospy.loginfo("localizer: global localization with %d particles",
                      len(self.loc.particles))
        return EmptyResponse()

    def on_nomotion_update(self, _req):
        if self.loc is not None:
            self.loc.request_nomotion_update()
        return EmptyResponse()

    def laser_geometry(self, scan):
        key = (scan.header.frame_id, len(scan.ranges), scan.angle_min, scan.angle_increment)
        if key not in self.beams:
            t = self.tf.lookup_transform(self.base_frame, scan.header.frame_id, rospy.Time(0),
                                         rospy.Duration(0.5))
            angles = scan.angle_min + scan.angle_increment * np.arange(len(scan.ranges))
            self.beams[key] = beam_directions(t.transform, angles)
        return self.beams[key]

    def on_scan(self, scan):
        if self.loc is None:
            rospy.logwarn_throttle(5.0, "localizer: scan ignored: no map yet")
            return
        try:
            origin, angles = self.laser_geometry(scan)
            odom = self.lookup(self.odom_frame, self.base_frame, scan.header.stamp)
        except tf2_ros.TransformException as e:
            rospy.logwarn_throttle(5.0, "localizer: scan ignored: %s", e)
            return
        with self.lock:
            try:
                updated = self.loc.update(odom, np.asarray(scan.ranges, dtype=float), angles,
                                          (origin[0], origin[1], 0.0), scan.range_min,
                                          scan.range_max)
            except InputError as e:
                rospy.logwarn_throttle(5.0, "localizer: scan ignored: %s", e)
                return
            # amcl's rule: amcl_pose (and map -> odom) change when the filter resamples, and
            # on the first update after a reset; particlecloud after every update
            publish = updated and (self.loc.resampled or self.loc.resample_count == 1)
            if publish:
                est = self.loc.estimate()
                self.map_to_odom = compose(tuple(est.pose), inverse(tuple(self.loc.odom)))
            particles = self.loc.particles.copy() if updated else None
        if publish:
            self.pose_pub.publish(pose_with_covariance(self.global_frame, scan.header.stamp,
                                                       *est.pose, est.covariance.ravel()))
        if updated:
            self.publish_cloud(scan.header.stamp, particles)
        if self.tf_broadcast and self.map_to_odom is not None:
            t = TransformStamped()
            # Future-dated by transform_tolerance, as amcl, so lookups up to then succeed.
            t.header.stamp = scan.header.stamp + self.tolerance
            t.header.frame_id, t.child_frame_id = self.global_frame, self.odom_frame
            t.transform = transform_from_xy_yaw(*self.map_to_odom)
            self.tf_pub.sendTransform(t)

    def publish_cloud(self, stamp, particles):
        cloud = PoseArray()
        cloud.header.stamp, cloud.header.frame_id = stamp, self.global_frame
        cloud.poses = [pose_from_xy_yaw(*p) for p in particles]
        self.cloud_pub.publish(cloud)


def main():
    rospy.init_node("localizer")
    try:
        LocalizerNode()
    except InputError as e:
        rospy.logfatal(str(e))
        sys.exit(2)
    except rospy.ROSInterruptException:
        return
    rospy.spin()
