"""The recovery node's outputs: /initialpose, ~result, ~status (+ ~status_marker for rviz),
~debug_image, ~places, and map -> odom when ~publish_tf.

Called from the node's main thread and its health timer: every method takes the node's lock,
so ~status is composed from one state at a time.
"""
import json
import math

import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from sensor_msgs.msg import Image
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from ..pose2d import compose, inverse
from ..recognition import annotate
from .conversions import (bgr_to_image, pose_from_xy_yaw, pose_with_covariance,
                          quaternion_from_yaw, transform_from_xy_yaw)

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
STATUS_COLORS = {OK: (0.3, 1.0, 0.3), WARN: (1.0, 0.85, 0.0), ERROR: (1.0, 0.3, 0.3)}
TF_PERIOD = 0.05  # s between map -> odom broadcasts (~publish_tf)


class Outputs:
    def __init__(self, library, map_frame, odom_frame, lock, publish_tf=False):
        self.map_frame, self.odom_frame, self.lock = map_frame, odom_frame, lock
        self.state = (OK, "starting", {})
        self.health = {}
        self.gridmap = None  # where the status marker goes: above the map
        self.last_status = None
        self.map_to_odom = None
        self.pub_initialpose = rospy.Publisher("initialpose", PoseWithCovarianceStamped,
                                               queue_size=1, latch=True)
        self.pub_result = rospy.Publisher("~result", String, queue_size=5, latch=True)
        self.pub_status = rospy.Publisher("~status", DiagnosticStatus, queue_size=5, latch=True)
        self.pub_status_marker = rospy.Publisher("~status_marker", Marker, queue_size=1,
                                                 latch=True)
        self.pub_debug = rospy.Publisher("~debug_image", Image, queue_size=1)
        self.pub_places = rospy.Publisher("~places", MarkerArray, queue_size=1, latch=True)
        self.pub_places.publish(place_markers(library, map_frame))
        if publish_tf:
            self.tf_broadcaster = tf2_ros.TransformBroadcaster()
            # reset=True: a timer whose clock jumps back restarts instead of dying
            rospy.Timer(rospy.Duration(TF_PERIOD), self._broadcast_map_to_odom, reset=True)

    def pose(self, stamp, result, why, odom_to_base=None, refining=False):
        """The recovered pose on /initialpose and ~status; odom_to_base (x, y, yaw at `stamp`)
        places map -> odom when ~publish_tf. ~result follows with refined(), once the
        localizer's refinement (`refining`) is over."""
        p = result.pose
        with self.lock:
            self.pub_initialpose.publish(pose_with_covariance(self.map_frame, stamp, p.x, p.y,
                                                              p.yaw, p.covariance))
            if odom_to_base is not None:
                self.map_to_odom = compose((p.x, p.y, p.yaw), inverse(odom_to_base))
            self._recovered(result, "under way" if refining else "off")
        rospy.loginfo(f"recovery: {why} -> place {result.place}, {self._where(p)}")

    def refined(self, result, refinement=None):
        """~result (with the localizer's refinement, if any) and the status saying how it went."""
        with self.lock:
            self.result(result, refinement=refinement.to_dict() if refinement else None)
            self._recovered(result, refinement.summary() if refinement else "off")
        if refinement is not None:
            rospy.loginfo(f"recovery: {refinement.summary()}")

    def _recovered(self, result, refinement):
        p = result.pose
        # the reason is "place X", or says the scan told X apart from places the camera could not
        self.status(OK, f"recovered: {result.reason} (confidence "
                        f"{100 * result.recognition.vote.confidence:.1f} %), pose "
                        f"{self._where(p)} in {result.timings['total']:.2f} s",
                    place=result.place, x=p.x, y=p.y, yaw=p.yaw, refinement=refinement)

    @staticmethod
    def _where(p):
        return f"({p.x:.2f}, {p.y:.2f}, {math.degrees(p.yaw):.1f}°)"

    def result(self, result, **extra):
        with self.lock:
            self.pub_result.publish(String(json.dumps({**result.to_dict(), **extra})))

    def debug(self, image, result, msg):
        """The annotated frame on ~debug_image, only when someone looks."""
        if self.pub_debug.get_num_connections() == 0:
            return
        self.pub_debug.publish(bgr_to_image(annotate(image, result.recognition),
                                            msg.header.stamp, msg.header.frame_id))

    def status(self, level, message, **values):
        """The node's state; ~status adds each input's health to it."""
        with self.lock:
            self.state = (level, message, values)
            self._publish_status()

    def inputs(self, health):
        """Each input's problem (or None): on ~status with the state."""
        with self.lock:
            self.health = health
            self._publish_status()

    def new_map(self, gridmap):
        with self.lock:
            self.gridmap, self.last_status = gridmap, None  # the marker moves above it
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
            self.pub_status_marker.publish(status_marker(s, self.gridmap, self.map_frame))

    def _broadcast_map_to_odom(self, _event):
        with self.lock:
            map_to_odom = self.map_to_odom
        if map_to_odom is None:
            return
        t = TransformStamped()
        t.header.stamp = rospy.Time.now() + rospy.Duration(0.2)  # as amcl's transform_tolerance
        t.header.frame_id, t.child_frame_id = self.map_frame, self.odom_frame
        t.transform = transform_from_xy_yaw(*map_to_odom)
        self.tf_broadcaster.sendTransform(t)


def status_marker(status, gridmap, map_frame):
    """~status as text above the map, for rviz (which has no display for diagnostics)."""
    marker = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=0, ns="status",
                    text=status.message)
    marker.header.frame_id = map_frame
    if gridmap is not None:
        marker.pose.position.x = gridmap.origin[0] + gridmap.width * gridmap.resolution / 2
        marker.pose.position.y = gridmap.origin[1] + gridmap.height * gridmap.resolution + 0.8
    marker.pose.orientation = quaternion_from_yaw(0.0)
    marker.scale.z = 0.6
    marker.color.r, marker.color.g, marker.color.b = STATUS_COLORS.get(status.level,
                                                                       (0.7, 0.7, 0.7))
    marker.color.a = 1.0
    return marker


def place_markers(library, map_frame):
    """The library's places: an arrow at each trigger marker, facing out, and its name."""
    markers = MarkerArray()
    for i, place in enumerate(library.places.values()):
        m = place.marker
        arrow = Marker(type=Marker.ARROW, action=Marker.ADD, id=2 * i, ns="places")
        arrow.header.frame_id = map_frame
        arrow.pose = pose_from_xy_yaw(m.x, m.y, m.yaw)
        arrow.pose.position.z = m.z or 0.0
        arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.8, 0.12, 0.12
        arrow.color.r, arrow.color.g, arrow.color.b, arrow.color.a = 1.0, 0.5, 0.0, 1.0
        text = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, id=2 * i + 1,
                      ns="place_names", text=f"{place.id} ({place.kind})")
        text.header.frame_id = map_frame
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
