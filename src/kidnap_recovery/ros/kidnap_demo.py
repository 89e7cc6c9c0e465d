"""The scripted kidnapping of `roslaunch kidnap_recovery broun_hall.launch demo:=true`.

The simulated robot starts lost and recovers; it is then kidnapped twice (once facing away from
every trigger, so that it has to turn to find one, once facing a place) and recovers each time
on its own: to the world's `robot.kidnaps`, or to two poses drawn from the world
(evaluation/demo.py). Each result is printed with its error against the simulator's ground
truth, then the localizer's error once it has refined the pose. Exits 0 when every recovery
succeeded within its limits, 2 on a world or map it cannot kidnap in.

Parameters: ~world (the simulator's world file), ~map (the map_server YAML the robot localizes
against; default the world's own), ~seed (of the drawn kidnaps; -1: a fresh one).
"""
import json
import math
import sys

import rospy
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import String
from std_srvs.srv import Trigger

from ..errors import InputError
from ..evaluation.demo import demo_kidnaps
from ..gridmap import GridMap
from ..pose2d import wrap
from ..sim.world import World
from .conversions import pose_from_xy_yaw, xy_yaw_from_pose

POSE_LIMIT = (0.5, math.radians(5.0))  # what /initialpose must be within (m, rad)
SETTLE = 8.0  # s the localizer gets to refine the pose


class Demo:
    def __init__(self, scenario):
        """scenario: [(label, kidnap pose (x, y, yaw), or None for the start pose)]."""
        self.scenario = scenario
        self.truth = self.localizer_pose = None
        self.results = []
        rospy.Subscriber("simulator/ground_truth", Odometry, self._on_truth, queue_size=1)
        rospy.Subscriber("amcl_pose", PoseWithCovarianceStamped, self._on_localizer, queue_size=1)
        rospy.Subscriber("kidnap_recovery/result", String, self._on_result, queue_size=10)
        self.kidnap = rospy.Publisher("simulator/kidnap_to", PoseStamped, queue_size=1, latch=True)

    def _on_truth(self, msg):
        self.truth = xy_yaw_from_pose(msg.pose.pose)

    def _on_localizer(self, msg):
        self.localizer_pose = xy_yaw_from_pose(msg.pose.pose)

    def _on_result(self, msg):
        self.results.append(json.loads(msg.data))

    def error(self, pose):
        t = self.truth
        return math.hypot(pose[0] - t[0], pose[1] - t[1]), abs(wrap(pose[2] - t[2]))

    def wait_result(self, since, timeout):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            if len(self.results) > since:
                return self.results[since]
            rospy.sleep(0.05)
        return None

    def run(self):
        ok = True
        while self.truth is None and not rospy.is_shutdown():
            rospy.sleep(0.1)
        for label, pose in self.scenario:
            since = len(self.results)
            t0 = rospy.Time.now()
            if pose is not None:
                msg = PoseStamped()
                msg.header.frame_id, msg.header.stamp = "map", t0
                msg.pose = pose_from_xy_yaw(*pose)
                self.kidnap.publish(msg)
            print(f"\n== {label}", flush=True)
            result = self.wait_result(since, 20.0)
            if result is None:
                # The node did not notice on its own: ask it, as a user would.
                print("   not noticed in 20 s: calling ~recover", flush=True)
                rospy.ServiceProxy("kidnap_recovery/recover", Trigger)()
                result = self.wait_result(since, 60.0)
            ok &= self.report(result, (rospy.Time.now() - t0).to_sec())
        print(f"\n{'all recoveries succeeded' if ok else 'a recovery FAILED'}", flush=True)
        return ok

    def report(self, result, elapsed):
        if result is None or result.get("status") != "recovered":
            why = result.get("reason") if result else "no result"
            print(f"   FAILED: {why}", flush=True)
            return False
        p = result["pose"]
        dist, ang = self.error((p["x"], p["y"], p["yaw"]))
        print(f"   place {result['place']} (weight {result['weight']:.3f}, confidence "
              f"{100 * result['confidence']:.1f} %), {result['objects_tested']} objects tested",
              flush=True)
        print(f"   /initialpose ({p['x']:.2f}, {p['y']:.2f}, {math.degrees(p['yaw']):.1f}°): "
              f"error {dist:.3f} m, {math.degrees(ang):.2f}°; {elapsed:.1f} s after the "
              f"kidnap, {result['timings']['total']:.2f} s of computing", flush=True)
        rospy.sleep(SETTLE)
        if self.localizer_pose is not None:
            ldist, lang = self.error(self.localizer_pose)
            print(f"   localizer after {SETTLE:.0f} s: error {ldist:.3f} m, "
                  f"{math.degrees(lang):.2f}°", flush=True)
        return dist <= POSE_LIMIT[0] and ang <= POSE_LIMIT[1]


def scenario():
    """The start, then the kidnaps of the world and map the parameters name."""
    seed = rospy.get_param("~seed", -1)
    map_path = rospy.get_param("~map", "")
    world_path = rospy.get_param("~world", "")
    if not world_path:
        raise InputError("~world is not set: the simulator's world file")
    world = World.load(world_path)
    gridmap = GridMap.load(map_path) if map_path else None
    return [("start-up, lost", None)] + demo_kidnaps(world, gridmap,
                                                     None if seed < 0 else seed)


def main():
    rospy.init_node("kidnap_demo")
    try:
        demo = Demo(scenario())
    except InputError as e:
        rospy.logfatal(f"kidnap_demo: {e}")
        sys.exit(2)
    sys.exit(0 if demo.run() else 1)
