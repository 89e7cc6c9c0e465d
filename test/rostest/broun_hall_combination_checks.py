#!/usr/bin/env python3
"""broun_hall.launch with one localizer:= / map_server:= choice (broun_hall_combination.xml):
the node each choice names is the one publishing map and amcl_pose, and the start-up recovery
is refined by that localizer (settled, agreeing)."""
import unittest
from xmlrpc.client import ServerProxy

import rosgraph
import roslib.packages
import rosnode
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

from sim_truth import Recorder, wait_for


def publishers(topic):
    state = rosgraph.Master(rospy.get_name()).getSystemState()
    return next((nodes for name, nodes in state[0] if name == topic), [])


class BrounHallCombinationChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("broun_hall_combination_checks")
        cls.rec = Recorder()

    def test_the_chosen_nodes_publish(self):
        rospy.wait_for_message("map", OccupancyGrid, timeout=30)
        self.assertEqual(publishers("/map"), ["/map_server"])
        # /map_server runs the executable of the package the choice names
        master = rosgraph.Master(rospy.get_name())
        pid = ServerProxy(rosnode.get_api_uri(master, "/map_server")).getPid(rospy.get_name())[2]
        cmdline = open(f"/proc/{pid}/cmdline").read().split("\0")
        package = rospy.get_param("~map_server_package")
        executable = roslib.packages.find_node(package, "map_server")
        self.assertTrue(executable and executable[0] in cmdline, (package, cmdline))
        wait_for(lambda: publishers("/amcl_pose"), 30, "an amcl_pose publisher")
        self.assertEqual(publishers("/amcl_pose"), [rospy.get_param("~localizer_node")])

    def test_the_start_up_recovery_is_refined_by_the_localizer(self):
        wait_for(lambda: self.rec.results, 90, "the start-up recovery's result")
        result = self.rec.results[0]
        self.assertEqual(result["status"], "recovered", result.get("reason"))
        self.assertEqual(result["refinement"]["status"], "settled", result["refinement"])
        self.assertTrue(result["refinement"]["agrees"], result["refinement"])


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "broun_hall_combination_checks",
                   BrounHallCombinationChecks)
