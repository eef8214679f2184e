"""The configuration as the nodes see it: config/hri_assembly_task.yaml loaded on the parameter
server under /hri_assembly_task by the launch files, or the file itself when it is not there."""

from __future__ import annotations

from typing import Any

import rospy

from ..config import load_config

CONFIG_NAMESPACE = "/hri_assembly_task"


def node_config() -> dict[str, Any]:
    """The package configuration from the parameter server (the launch files load it), else the file."""
    if rospy.has_param(CONFIG_NAMESPACE + "/robot"):
        return dict(rospy.get_param(CONFIG_NAMESPACE))
    path = rospy.get_param("~config", None)
    return load_config(path)
