#!/usr/bin/env python3
"""Starts the real recovery node against this master with libraries it must refuse."""
import copy
import os
import subprocess
import tempfile
import unittest

import rospy
import rostest
import yaml

NODE = "refused_recovery"


class RefusalChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("recovery_refusal_checks")
        with open(rospy.get_param("~library_file")) as f:
            cls.library = yaml.safe_load(f)
        cls.library_dir = os.path.dirname(rospy.get_param("~library_file"))

    def tearDown(self):
        for key in ("library", "library_dir", "library_file"):
            if rospy.has_param(f"/{NODE}/{key}"):
                rospy.delete_param(f"/{NODE}/{key}")

    def library_file(self, library):
        """`library` written to a file of its own, its photos named by absolute path."""
        lib = copy.deepcopy(library)
        for group in ("triggers", "objects"):
            for pattern in lib[group].values():
                pattern["image"] = os.path.join(self.library_dir, pattern["image"])
        lib["room_marker"]["image"] = os.path.join(self.library_dir, lib["room_marker"]["image"])
        f = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
        with f:
            yaml.safe_dump(lib, f)
        self.addCleanup(os.unlink, f.name)
        return f.name

    def run_node(self, library=None, timeout=60):
        """The node's exit code and what it logged, with `library` on the parameter server
        (None: ~library_file set beforehand)."""
        if library is not None:
            rospy.set_param(f"/{NODE}/library", library)
            rospy.set_param(f"/{NODE}/library_dir", self.library_dir)
        proc = subprocess.run(["rosrun", "kidnap_recovery", "recovery_node", f"__name:={NODE}"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=timeout)
        return proc.returncode, proc.stdout

    def assert_refused(self, library, message):
        """The node exits 2 with one fatal line naming the key path, and no traceback."""
        code, out = self.run_node(library)
        self.assertEqual(code, 2, out)
        fatal = [line for line in out.splitlines() if "[FATAL]" in line]
        self.assertEqual(len(fatal), 1, out)
        self.assertIn(f"/{NODE}/library: {message}", fatal[0])
        self.assertNotIn("Traceback", out)

    def test_unknown_object_is_refused_with_its_key_path(self):
        lib = copy.deepcopy(self.library)
        lib["places"]["B"]["objects"][1] = "piano"
        self.assert_refused(lib, "places.B.objects[1]: unknown object 'piano'")

    def test_marker_facing_a_wall_is_refused_once_the_map_is_in(self):
        lib = copy.deepcopy(self.library)
        lib["places"]["A"]["marker"]["yaw"] = 3.14159265  # A's marker turned to face its wall
        # the node returns: it shut itself down once the map came in
        self.assert_refused(lib, "places.A.marker: faces no free space")

    def test_a_library_file_is_refused_naming_the_file_and_key(self):
        lib = copy.deepcopy(self.library)
        lib["places"]["B"]["objects"][1] = "piano"
        path = self.library_file(lib)
        rospy.set_param(f"/{NODE}/library_file", path)
        code, out = self.run_node()
        self.assertEqual(code, 2, out)
        fatal = [line for line in out.splitlines() if "[FATAL]" in line]
        self.assertEqual(len(fatal), 1, out)
        self.assertIn(f"{path}: places.B.objects[1]: unknown object 'piano'", fatal[0])
        self.assertNotIn("Traceback", out)

    def test_the_shipped_library_is_accepted(self):
        # the control: the same launch with the shipped library keeps running
        rospy.set_param(f"/{NODE}/library", self.library)
        rospy.set_param(f"/{NODE}/library_dir", self.library_dir)
        self.assert_keeps_running()

    def test_a_library_file_with_nulls_is_accepted(self):
        """A null, which the parameter server cannot hold (an older `mark` wrote
        `min_distance: null`), is read from a file as any other value."""
        lib = copy.deepcopy(self.library)
        lib["marking"] = {"min_distance": None, "places": []}
        rospy.set_param(f"/{NODE}/library_file", self.library_file(lib))
        self.assert_keeps_running()

    def assert_keeps_running(self):
        proc = subprocess.Popen(["rosrun", "kidnap_recovery", "recovery_node", f"__name:={NODE}"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with self.assertRaises(subprocess.TimeoutExpired):
                proc.wait(timeout=8)
        finally:
            proc.terminate()
            proc.wait(timeout=20)


if __name__ == "__main__":
    rostest.rosrun("kidnap_recovery", "recovery_refusals", RefusalChecks)
