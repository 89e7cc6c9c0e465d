"""The camera's frames, received only while someone wants them.

rospy spends about 4 % of a core receiving 1280x720 bgr8 frames at 10 Hz, even when every
frame is dropped at once (bench/soak_node.py, the README's soak table). The recovery node needs
frames only during a recovery and for its periodic camera check, so it opens this feed for those
and closes it in between; camera_info, from the same driver, tells meanwhile that the camera is
alive. Opening costs about 10 ms of CPU, and the first frame arrives within one frame period.
"""
import ctypes
import ctypes.util
import threading

import rospy
from sensor_msgs.msg import Image

M_MMAP_THRESHOLD = -3  # glibc's mallopt parameter (malloc.h)


class CameraFeed:
    def __init__(self, topic="image_raw"):
        self.topic = topic
        self.name = rospy.resolve_name(topic)
        self.lock = threading.Lock()
        self.sub = None
        self.opened = None  # when the subscription was last opened (ROS time)
        self.msg = self.rx = None  # the latest frame and when it arrived (ROS time)

    @property
    def is_open(self):
        return self.sub is not None

    def open(self):
        with self.lock:
            if self.sub is None:
                self.opened = rospy.Time.now()
                self.sub = rospy.Subscriber(self.topic, Image, self._on_image, queue_size=1,
                                            buff_size=2 ** 25)

    def close(self):
        with self.lock:
            sub, self.sub = self.sub, None
        if sub is not None:
            sub.unregister()

    def latest(self):
        """(the latest frame, when it arrived): (None, None) before the first."""
        with self.lock:
            return self.msg, self.rx

    def fresh(self):
        """The latest frame if it came since the feed was last opened, else None."""
        with self.lock:
            if self.sub is None or self.msg is None or self.rx < self.opened:
                return None
            return self.msg

    def clear(self):
        """Forget every frame (the clock jumped back: they are of another timeline)."""
        with self.lock:
            self.msg = self.rx = None
            if self.opened is not None:
                self.opened = rospy.Time.now()

    def _on_image(self, msg):
        with self.lock:
            if self.sub is not None:  # a frame still in flight when it was closed is dropped
                self.msg, self.rx = msg, rospy.Time.now()


def hand_frames_back():
    """Frames (2.7 MB at 1280x720) allocated from mmap, not the heap: glibc otherwise serves
    them from the arena of each connection's thread and keeps the memory after they are freed,
    so RSS grew some 20 MB over five idle minutes of camera feeds opened and closed
    (bench/soak_node.py); with this it stays flat."""
    name = ctypes.util.find_library("c")
    libc = ctypes.CDLL(name) if name else None
    if libc is not None and hasattr(libc, "mallopt"):  # glibc (musl has none)
        libc.mallopt(M_MMAP_THRESHOLD, 1 << 20)
