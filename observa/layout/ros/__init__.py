"""robot_localization parameter files: read with their lines
(:mod:`~observa.layout.ros.config`), checked by the node's own rules
(:mod:`~observa.layout.ros.rules`)."""

from observa.layout.ros.config import FilterNode, Input, RosConfig, Skipped, describe_problem, read_ros, ros_from_text

__all__ = ["FilterNode", "Input", "RosConfig", "Skipped", "describe_problem", "read_ros", "ros_from_text"]
