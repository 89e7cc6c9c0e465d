#!/usr/bin/env python3
"""End-to-end checks of the recovery node on the simulator (recovery.test): kidnap the robot
in front of each place and to seeded random poses in a trigger's view, facing a wall, and where
no trigger can be recognised; the pose must come back within limits of the simulator's truth,
and no /initialpose may ever be far from the truth at its stamp."""
import math
import random
import struct
import unittest

import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from sensor_msgs.msg import Image
from visualization_msgs.msg import MarkerArray

from kidnap_recovery.ros.conversions import xy_yaw_from_pose
from sim_truth import POSE_LIMIT, Recorder, angle_diff, error, wait_for

LOCALIZER_LIMIT = (0.15, math.radians(3.0))
FIRST_POSE_WITHIN = 3.0  # s from the first frame showing the trigger to /initialpose
LOCALIZER_WITHIN = 10.0  # s from /initialpose to the localizer within its limit
# A kidnap pose in front of each place (facing its trigger marker)
PLACES = {"A": (5.0, 1.5, math.pi), "B": (25.0, 1.5, 0.0), "C": (1.5, 15.0, math.pi / 2),
          "D": (28.5, 15.0, math.pi / 2), "E": (15.0, 14.0, math.pi / 2),
          "F": (24.0, 12.0, math.pi / 2)}
HALLWAY_MARKERS = {"A": (0.0, 1.5, 0.0), "B": (30.0, 1.5, math.pi),
                   "C": (1.5, 20.0, -math.pi / 2), "D": (28.5, 20.0, -math.pi / 2),
                   "E": (15.0, 20.0, -math.pi / 2)}
FACING_WALL = (28.5, 14.5, 0.0)  # east hallway, facing its east wall: no trigger in sight
NOWHERE = (15.0, 1.5, math.pi / 2)  # mid south hallway: every trigger too far to recognise
SETTLE = 0.3  # s after a turn's last cmd_vel: the simulator has stopped
RECEIPT_SLACK = 0.5  # s: messages on two topics, received in either order (test_g)


def random_views(n, seed=6):
    """Seeded poses 3-6.5 m in front of a hallway trigger, off its axis by up to 0.6 m, facing
    it within 15°: the trigger is in the camera's view (HFOV 62°)."""
    rng = random.Random(seed)
    for _ in range(n):
        place = rng.choice(sorted(HALLWAY_MARKERS))
        mx, my, myaw = HALLWAY_MARKERS[place]
        d, side = rng.uniform(3.0, 6.5), rng.uniform(-0.6, 0.6)
        x = mx + d * math.cos(myaw) - side * math.sin(myaw)
        y = my + d * math.sin(myaw) + side * math.cos(myaw)
        yaw = math.atan2(my - y, mx - x) + math.radians(rng.uniform(-15.0, 15.0))
        yield place, (x, y, yaw)


def header_stamp(raw):
    """An Image's header stamp from its serialized bytes (seq, secs, nsecs lead), without
    deserialising megabytes of pixels."""
    secs, nsecs = struct.unpack_from("<II", raw._buff, 4)
    return rospy.Time(secs, nsecs)


class RecoveryChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_checks")
        cls.rec = Recorder()
        cls.localizer = None
        cls.frame_stamps = []
        cls.frames = {}  # the last few camera frames, serialized, by stamp (ns)
        cls.cmd_vel = []  # (receipt time, angular.z, linear.x) of every cmd_vel
        rospy.Subscriber("cmd_vel", Twist, lambda m: cls.cmd_vel.append(
            (rospy.Time.now(), m.angular.z, m.linear.x)), queue_size=50)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, cls._on_localizer,
                         queue_size=1)
        # buff_size: room for the queue's frames, or rospy drops them before the queue
        rospy.Subscriber("camera/image_raw", rospy.AnyMsg, cls._on_frame, queue_size=10,
                         buff_size=2 ** 26)
        wait_for(lambda: cls.localizer is not None, 60, "the localizer")
        # the start-up recovery (place A in sight) must be over before kidnapping
        wait_for(lambda: cls.rec.status and cls.rec.status.message.startswith("recovered"), 60,
                 "the start-up recovery")

    @staticmethod
    def search_step():
        """The node's search step, as launch/broun_hall.launch loads it from
        config/recovery.yaml."""
        return math.radians(rospy.get_param("/kidnap_recovery/search_step_deg"))

    def search_turns(self, since, until=None):
        """The turns in place the node made since `since` (and before `until`), each as the
        simulator's truth turned from just before its first cmd_vel to SETTLE s after its
        stop."""
        turns, start = [], None
        for t, w, _ in [c for c in self.cmd_vel if c[0] >= since and (until is None
                                                                       or c[0] < until)]:
            if w != 0.0 and start is None:
                start = t
            elif w == 0.0 and start is not None:
                end = t + rospy.Duration(SETTLE)
                wait_for(lambda: self.rec.truth_t[-1] >= end.to_sec(), 5, "the truth")
                turns.append(angle_diff(self.rec.truth_at(end)[2],
                                        self.rec.truth_at(start - rospy.Duration(0.1))[2]))
                start = None
        return turns

    def legs(self, since):
        """(start time, m the truth moved) of each leg driven straight ahead since `since`."""
        legs, start = [], None
        for t, _, v in [c for c in self.cmd_vel if c[0] >= since]:
            if v != 0.0 and start is None:
                start = t
            elif v == 0.0 and start is not None:
                end = t + rospy.Duration(SETTLE)
                wait_for(lambda: self.rec.truth_t[-1] >= end.to_sec(), 5, "the truth")
                a, b = self.rec.truth_at(start - rospy.Duration(0.1)), self.rec.truth_at(end)
                legs.append((start, math.hypot(b[0] - a[0], b[1] - a[1])))
                start = None
        return legs

    @classmethod
    def _on_localizer(cls, msg):
        cls.localizer = xy_yaw_from_pose(msg.pose.pose)

    @classmethod
    def _on_frame(cls, raw):
        stamp = header_stamp(raw)
        cls.frame_stamps.append(stamp)
        cls.frames[stamp.to_nsec()] = raw._buff
        if len(cls.frames) > 30:
            del cls.frames[min(cls.frames)]

    def check_recovery(self, label, pose, call=True, in_sight=True):
        """Kidnap to `pose`, recover (asked on ~recover if `call`); check the first
        /initialpose and the localizer against the truth and their deadlines (the pose's only
        if a trigger is `in_sight` at `pose`)."""
        kidnapped = self.rec.kidnap(pose)
        wait_for(lambda: self.frame_stamps and self.frame_stamps[-1] >= kidnapped, 10,
                      "a camera frame after the kidnap")
        first_frame = min(s for s in self.frame_stamps if s >= kidnapped)
        if call:
            res = self.rec.recover()
            self.assertTrue(res.success, f"{label}: ~recover failed: {res.message}")
        # the service's answer can overtake the topic's message
        wait_for(lambda: self.rec.poses_since(kidnapped), 2 if call else 20,
                      f"{label}: /initialpose after the kidnap")
        rx, stamp, p = self.rec.poses_since(kidnapped)[0]
        dist, ang = error(p, self.rec.truth_at(stamp))
        self.assertLessEqual(dist, POSE_LIMIT[0], f"{label}: /initialpose {p} off by {dist:.3f} m")
        self.assertLessEqual(ang, POSE_LIMIT[1],
                             f"{label}: /initialpose {p} off by {math.degrees(ang):.2f}°")
        if call and in_sight:
            late = (rx - first_frame).to_sec()
            self.assertLessEqual(late, FIRST_POSE_WITHIN,
                                 f"{label}: /initialpose {late:.2f} s after the first frame")
        deadline = rx + rospy.Duration(LOCALIZER_WITHIN)
        while True:
            ldist, lang = error(self.localizer, self.rec.truth[-1])
            if ldist <= LOCALIZER_LIMIT[0] and lang <= LOCALIZER_LIMIT[1]:
                break
            self.assertLess(rospy.Time.now(), deadline,
                            f"{label}: localizer still off by {ldist:.3f} m, "
                            f"{math.degrees(lang):.2f}° {LOCALIZER_WITHIN:.0f} s after the pose")
            rospy.sleep(0.1)
        rospy.loginfo(f"{label}: /initialpose error {dist:.3f} m {math.degrees(ang):.2f}°, "
                      f"localizer {ldist:.3f} m {math.degrees(lang):.2f}°")
        return stamp

    # -- tests (run in name order) -----------------------------------------------------------
    def test_a_places_are_published_from_the_library(self):
        markers = rospy.wait_for_message("kidnap_recovery/places", MarkerArray, timeout=10)
        with open(rospy.get_param("kidnap_recovery/library_file")) as f:
            places = yaml.safe_load(f)["places"]
        arrows = {m.id: m for m in markers.markers if m.ns == "places"}
        names = [m.text for m in markers.markers if m.ns == "place_names"]
        self.assertEqual(len(arrows), len(places))
        for pid, place in places.items():
            self.assertIn(f"{pid} ({place['kind']})", names)
            self.assertTrue(any(abs(a.pose.position.x - place["marker"]["x"]) < 1e-6
                                and abs(a.pose.position.y - place["marker"]["y"]) < 1e-6
                                for a in arrows.values()), f"no arrow at place {pid}")

    def test_b_each_place(self):
        for place, pose in PLACES.items():
            before = len(self.rec.results)
            self.check_recovery(f"place {place}", pose)
            wait_for(lambda: len(self.rec.results) > before, 2, "~result")
            self.assertEqual(self.rec.results[before]["place"], place)
            wait_for(lambda: self.rec.status_values().get("place") == place, 2, "~status")
            s = self.rec.status
            self.assertEqual(s.level, DiagnosticStatus.OK, s.message)
            values = self.rec.status_values()
            for name in ("camera", "camera_info", "laser", "tf", "odometry", "localizer"):
                self.assertEqual(values[name], "ok", f"{name}: {values[name]}")

    def test_c_random_views_of_a_trigger(self):
        for place, pose in random_views(3):
            before = len(self.rec.results)
            self.check_recovery(f"random view of {place} at "
                                f"({pose[0]:.2f}, {pose[1]:.2f}, {math.degrees(pose[2]):.0f}°)",
                                pose)
            wait_for(lambda: len(self.rec.results) > before, 2, "~result")
            self.assertEqual(self.rec.results[before]["place"], place)

    def test_d_debug_image_when_subscribed(self):
        debug = []
        sub = rospy.Subscriber("kidnap_recovery/debug_image", Image, debug.append, queue_size=5,
                               buff_size=2 ** 25)
        try:
            wait_for(lambda: sub.get_num_connections(), 10, "a debug_image connection")
            stamp = self.check_recovery("place E, watched", PLACES["E"])
            wait_for(lambda: any(m.header.stamp == stamp for m in debug), 5,
                          "the debug image of the recovering frame")
        finally:
            sub.unregister()
        img = next(m for m in debug if m.header.stamp == stamp)
        raw = Image().deserialize(self.frames[stamp.to_nsec()])
        self.assertEqual((img.width, img.height, img.encoding, img.header.frame_id),
                         (raw.width, raw.height, "bgr8", raw.header.frame_id))
        self.assertNotEqual(img.data, raw.data, "the debug image is not annotated")

    def test_e_noticed_without_being_asked(self):
        self.check_recovery("place B, unasked", PLACES["B"], call=False)

    def test_f_facing_a_wall_it_turns_and_recovers(self):
        yaw0 = FACING_WALL[2]
        stamp = self.check_recovery("facing a wall", FACING_WALL, in_sight=False)
        turned = abs(angle_diff(self.rec.truth_at(stamp)[2], yaw0))
        self.assertGreater(turned, math.radians(20), "recovered without turning")

    def test_g_nothing_recognisable_here_it_searches_then_recovers_or_fails_without_a_pose(self):
        before = len(self.rec.results)
        kidnapped = self.rec.kidnap(NOWHERE)
        res = self.rec.recover()
        # the search, either way: steps of config/recovery.yaml's search_step_deg to a full
        # turn, as the evaluation's (test_evaluation.py's
        # test_an_anywhere_search_turns_as_the_node_does); then a turn to the most open heading
        # and a leg of drive_leg_length at most, drive_legs times at most
        # A trigger seen far off without a pose is approached: once at most, toward its
        # head-on view (not a leg: as far as it is)
        step = self.search_step()
        spot = math.ceil(2 * math.pi / step)
        drives = self.legs(kidnapped)
        # the status saying so is published just before the drive's first command, but on
        # another topic: received up to RECEIPT_SLACK later on a loaded machine (14 ms seen)
        approaches = [d for d in drives if (self.rec.said_last_before(
            d[0] + rospy.Duration(RECEIPT_SLACK)) or "").startswith(
            "approaching the trigger: driving")]
        legs = [d for d in drives if d not in approaches]
        param = rospy.get_param
        self.assertLessEqual(len(approaches), param("/kidnap_recovery/approach_legs"), drives)
        self.assertLessEqual(len(legs), param("/kidnap_recovery/drive_legs"), drives)
        for _, moved in legs:
            self.assertGreater(moved, 0.1, legs)
            self.assertLessEqual(moved, param("/kidnap_recovery/drive_leg_length") + 0.1, legs)
        turns = self.search_turns(kidnapped, drives[0][0] if drives else None)
        if approaches and drives[0] is approaches[0]:
            turns = turns[:-1]  # the turn toward the head-on view: not a search step
        for turn in turns[:spot - 1]:  # the spot's last turn is what remains of the full turn
            self.assertAlmostEqual(turn, step, delta=math.radians(5), msg=turns)
        if res.success:  # a far trigger was recognised after all: its pose must be right
            wait_for(lambda: self.rec.poses_since(kidnapped), 2, "/initialpose")
            rx, stamp, p = self.rec.poses_since(kidnapped)[0]
            dist, ang = error(p, self.rec.truth_at(stamp))
            self.assertLessEqual(dist, POSE_LIMIT[0])
            self.assertLessEqual(ang, POSE_LIMIT[1])
            return
        wait_for(lambda: len(self.rec.results) > before, 2, "the failure on ~result")
        self.assertEqual(self.rec.poses_since(kidnapped), [], "a pose published by a failure")
        self.assertEqual(len(legs), param("/kidnap_recovery/drive_legs"), legs)  # an open hall
        if not approaches or drives[0] is not approaches[0]:  # a full turn before the first leg
            self.assertIn(len(turns), (spot, spot + 1), turns)  # and the turn to the open heading
            self.assertAlmostEqual(sum(turns[:spot]), 2 * math.pi, delta=step / 2, msg=turns)
        result = self.rec.results[-1]
        self.assertIn(result["status"], ("no_trigger", "not_recognised", "no_pose",
                                         "scan_rejected"))
        # ~status follows ~result (recovery_node: result, then status): wait for it
        wait_for(lambda: self.rec.status.level == DiagnosticStatus.ERROR, 2,
                 f"ERROR on ~status (last: {self.rec.status.message})")
        self.assertIn("full turn", self.rec.status.message)

    def test_h_idle_it_takes_no_camera_frames(self):
        """Localized and standing still, the node unsubscribes from the camera (idle CPU) and
        subscribes again for a recovery."""
        import rosgraph

        master = rosgraph.Master(rospy.get_name())
        image = rospy.resolve_name("camera/image_raw")

        def subscribed():
            _, subs, _ = master.getSystemState()
            return "/kidnap_recovery" in next((nodes for topic, nodes in subs if topic == image),
                                              [])
        self.check_recovery("place C, then idle", PLACES["C"])
        wait_for(lambda: not subscribed(), 15, f"the node to leave {image} while idle")
        samples = []
        for _ in range(10):  # the camera check opens it for a frame every ~verify_idle_period s
            samples.append(subscribed())
            rospy.sleep(0.5)
        self.assertLessEqual(sum(samples), 2, f"on {image} in {sum(samples)} of 10 samples "
                                              "over 5 s of idling")
        self.check_recovery("place A, from idle", PLACES["A"])

    def test_z_no_pose_was_ever_wrong(self):
        self.assertGreaterEqual(len(self.rec.poses), len(PLACES) + 3)
        self.assertEqual(self.rec.wrong_poses(), [])


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_checks", RecoveryChecks)
