"""config/localizer.yaml (the built-in localizer) and config/amcl.yaml (ROS navigation's amcl)
against each other and against amcl's own parameters and defaults, so that swapping
localizer:=builtin for localizer:=amcl changes nothing else (docs/turtlebot.md)."""
import math
import os

import pytest
import yaml

from kidnap_recovery.localizer import AMCL_PARAMS, LocalizerConfig

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# What ROS navigation's amcl reads, with its defaults: amcl/src/amcl_node.cpp, noetic-devel
# (1.17.3), the private_nh_.param calls (None: a default not worth restating here).
AMCL_DEFAULTS = {
    "min_particles": 100, "max_particles": 5000, "kld_err": 0.01, "kld_z": 0.99,
    "update_min_d": 0.2, "update_min_a": math.pi / 6, "resample_interval": 2,
    "laser_z_hit": 0.95, "laser_z_rand": 0.05, "laser_sigma_hit": 0.2,
    "laser_likelihood_max_dist": 2.0, "laser_max_beams": 30, "laser_min_range": -1.0,
    "laser_max_range": -1.0, "odom_alpha1": 0.2, "odom_alpha2": 0.2, "odom_alpha3": 0.2,
    "odom_alpha4": 0.2, "recovery_alpha_slow": 0.001, "recovery_alpha_fast": 0.1,
    "odom_model_type": "diff", "laser_model_type": "likelihood_field",
    "odom_frame_id": "odom", "base_frame_id": "base_link", "global_frame_id": "map",
    "transform_tolerance": 0.1, "tf_broadcast": True, "use_map_topic": False,
    "first_map_only": False, "initial_pose_x": 0.0, "initial_pose_y": 0.0,
    "initial_pose_a": 0.0, "initial_cov_xx": 0.25, "initial_cov_yy": 0.25,
    "initial_cov_aa": (math.pi / 12) ** 2,
    "odom_alpha5": None, "laser_z_short": None, "laser_z_max": None, "laser_lambda_short": None,
    "gui_publish_rate": None, "save_pose_rate": None, "selective_resampling": None,
    "do_beamskip": None, "beam_skip_distance": None, "beam_skip_threshold": None,
    "beam_skip_error_threshold": None, "force_update_after_initialpose": None,
    "force_update_after_set_map": None, "bag_scan_period": None, "std_warn_level_x": None,
    "std_warn_level_y": None, "std_warn_level_yaw": None,
}
# What the built-in node reads besides the filter's parameters (ros/localizer.py)
NODE_PARAMS = {"odom_frame_id", "base_frame_id", "global_frame_id", "transform_tolerance",
               "tf_broadcast", "use_map_topic", "first_map_only", "initial_pose_x",
               "initial_pose_y", "initial_pose_a", "initial_cov_xx", "initial_cov_yy",
               "initial_cov_aa"}


def config(name):
    with open(os.path.join(REPO, "config", name)) as f:
        return yaml.safe_load(f)


def test_both_files_hold_only_amcl_parameters():
    for name in ("localizer.yaml", "amcl.yaml"):
        unknown = set(config(name)) - set(AMCL_DEFAULTS)
        assert not unknown, f"config/{name}: not amcl parameters: {sorted(unknown)}"


def test_the_built_in_reads_every_key_of_its_file():
    unread = set(config("localizer.yaml")) - set(AMCL_PARAMS) - NODE_PARAMS
    assert not unread, sorted(unread)


def test_the_files_agree_on_every_parameter_both_localizers_read():
    ours, amcl = config("localizer.yaml"), config("amcl.yaml")
    assert set(ours) <= set(amcl), "amcl.yaml lacks " + str(sorted(set(ours) - set(amcl)))
    assert {k: amcl[k] for k in ours} == ours
    # what amcl.yaml has beyond: parameters the built-in does not read
    assert not (set(amcl) - set(ours)) & (set(AMCL_PARAMS) | NODE_PARAMS)


@pytest.mark.parametrize("param", sorted(AMCL_PARAMS))
def test_the_built_ins_defaults_are_amcls(param):
    default = getattr(LocalizerConfig(), AMCL_PARAMS[param])
    if isinstance(default, str):
        assert default == AMCL_DEFAULTS[param]
    else:
        assert default == pytest.approx(AMCL_DEFAULTS[param])
