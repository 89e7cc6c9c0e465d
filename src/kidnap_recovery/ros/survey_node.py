"""The live survey node: the survey core (survey.py) on the robot's camera while it drives
localized; `kidnap_recovery survey --bag` is the same on a recorded drive.

Subscribes: `image_raw` (sensor_msgs/Image), `camera_info`, `amcl_pose` (the localizer's
covariance), `scan` and `map` (the latest scan refines the localizer's pose on the map); TF map
-> base at each image's stamp, base -> the camera's and the laser's frames.
Service: `~save` (std_srvs/Trigger) writes `~output` (the surveyed library), its report beside it
(`~report`) and, with `~photos`, the photos; so does shutdown.
Parameters: `~library` and `~output` (paths, required), `~report`, `~photos` (a directory),
`~min_sightings`, `~map_frame`, `~odom_frame`, `~base_frame`.
The survey takes a frame when it is done with the last: the frames in between are dropped.
"""
import threading
from types import SimpleNamespace

import numpy as np
import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from std_srvs.srv import Trigger, TriggerResponse

from ..camera import CameraModel
from ..errors import InputError
from ..library import Library
from ..survey import SurveyConfig, Surveyor, write
from .conversions import ImageError, gridmap_from_msg, image_to_bgr
from .recovery_inputs import Frames

PLANAR = [0, 1, 5]  # x, y, yaw in a 6x6 pose covariance


class SurveyNode:
    def __init__(self):
        self.library = Library.load(rospy.get_param("~library"))
        self.output = rospy.get_param("~output")
        self.report_file = rospy.get_param("~report", "") or None
        self.photos = rospy.get_param("~photos", "") or None
        self.config = SurveyConfig(min_sightings=int(rospy.get_param(
            "~min_sightings", SurveyConfig.min_sightings)))
        self.surveyor = Surveyor(self.library, self.config, photos=self.photos is not None)
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.frames = Frames(self.map_frame, rospy.get_param("~odom_frame", "odom"),
                             rospy.get_param("~base_frame", "base_footprint"))
        self.wake = threading.Condition()
        self.survey_lock = threading.Lock()
        self.image = self.camera = self.covariance = self.scan = None
        rospy.Subscriber("camera_info", CameraInfo, self.on_camera_info, queue_size=1)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self.on_localizer, queue_size=5)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1)
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        rospy.Subscriber("image_raw", Image, self.on_image, queue_size=1, buff_size=2 ** 25)
        rospy.Service("~save", Trigger, self.on_save)
        rospy.on_shutdown(lambda: self.save(log_warnings=True))

    def on_camera_info(self, msg):
        try:
            camera = CameraModel.from_camera_info(msg)
        except InputError as e:
            rospy.logwarn_throttle(10, f"survey: camera_info refused: {e}")
            camera = None
        with self.wake:
            self.camera = camera

    def on_localizer(self, msg):
        cov = np.asarray(msg.pose.covariance, float).reshape(6, 6)[np.ix_(PLANAR, PLANAR)]
        with self.wake:
            self.covariance = cov

    def on_scan(self, msg):
        with self.wake:
            self.scan = msg

    def on_map(self, msg):
        try:
            gridmap = gridmap_from_msg(msg)
        except InputError as e:
            rospy.logwarn(f"survey: map refused: {e}")
            return
        with self.survey_lock:
            self.surveyor.set_map(gridmap)

    def on_image(self, msg):
        with self.wake:
            self.image = msg
            self.wake.notify()

    def spin(self):
        while not rospy.is_shutdown():
            with self.wake:
                self.wake.wait_for(lambda: self.image is not None or rospy.is_shutdown(), 1.0)
                msg, self.image = self.image, None
                camera, covariance, scan = self.camera, self.covariance, self.scan
            if msg is not None:
                self.survey(msg, camera, covariance, scan)

    def survey(self, msg, camera, covariance, scan):
        mount = self.frames.mount(msg.header.frame_id or (camera and camera.frame_id))
        if camera is None or mount is None:
            rospy.logwarn_throttle(10, "survey: waiting for camera_info and the camera's TF")
            return
        try:
            image = image_to_bgr(msg)
        except ImageError as e:
            rospy.logwarn_throttle(10, f"survey: image refused: {e}")
            return
        pose = self.frames.pose(self.map_frame, msg.header.stamp, timeout=0.2)
        frame = SimpleNamespace(stamp=msg.header.stamp.to_sec(), image=image, camera=camera,
                                mount=mount, scan=scan and self.frames.scan(scan),
                                robot_pose=pose,
                                robot_covariance=covariance, truth_pose=None)
        with self.survey_lock:
            self.surveyor.add(frame)

    def save(self, log_warnings=False):
        """Write the library, the report and the photos; returns the report. `log_warnings`:
        name each thing too rarely seen in the log (the report lists them anyway)."""
        with self.survey_lock:
            rep = write(self.library, self.surveyor.result(), self.config, self.output,
                        self.report_file, self.photos)
        for w in rep["warnings"] if log_warnings else ():
            rospy.logwarn(f"survey: {w}")
        rospy.loginfo(f"survey: {rep['frames_used']} of {rep['frames']} frames used; wrote "
                      f"{self.output}")
        return rep

    def on_save(self, _request):
        try:
            rep = self.save()
        except InputError as e:
            return TriggerResponse(False, str(e))
        surveyed = sum(1 for e in rep["surveyed"] if "pose" in e)
        return TriggerResponse(True, f"{surveyed} poses surveyed, {len(rep['warnings'])} kept; "
                                     f"wrote {self.output}")


def main():
    rospy.init_node("survey")
    try:
        node = SurveyNode()
    except InputError as e:
        rospy.logfatal(f"survey: {e}")
        raise SystemExit(2) from None
    node.spin()
