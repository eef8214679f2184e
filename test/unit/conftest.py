"""Shared fixtures of the core's unit tests (no ROS master needed)."""

import numpy as np
import pytest

from hri_assembly_task.config import load_config
from hri_assembly_task.kinematics import KinematicsSolver


@pytest.fixture(scope="session")
def config():
    return load_config()


@pytest.fixture(scope="session")
def solver(config):
    return KinematicsSolver(config=config)


@pytest.fixture(scope="session")
def ready_pose(config):
    return np.array(config["robot"]["ready_pose"])
