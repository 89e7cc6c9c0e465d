"""Decisions of the recovery node, without ROS."""
