"""Where the package's files are, and its configuration (config/hri_assembly_task.yaml).

Every gain, limit, margin and rate lives in that YAML file, each with its source; the core reads
it here without ROS, the ROS nodes get the same values from the parameter server.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml


def package_root() -> Path:
    """The package's directory (the one holding package.xml) [path].

    The source tree when run from it or from a catkin devel space; otherwise the package's share
    directory found through rospkg (an installed package).
    """
    here = Path(__file__).resolve().parents[2]
    if (here / "package.xml").is_file():
        return here
    env = os.environ.get("HRI_ASSEMBLY_TASK_ROOT")
    if env and (Path(env) / "package.xml").is_file():
        return Path(env)
    import rospkg  # only for an installed package: the core has no ROS dependency otherwise

    return Path(rospkg.RosPack().get_path("hri_assembly_task"))


def package_path(*parts: str) -> Path:
    """A path inside the package, e.g. ``package_path("robots", "panda_robotiq.urdf")``."""
    return package_root().joinpath(*parts)


DEFAULT_URDF = "robots/panda_robotiq.urdf"
DEFAULT_CONFIG = "config/hri_assembly_task.yaml"


def load_yaml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Load a YAML mapping; a path that is not absolute is taken inside the package."""
    p = Path(path)
    if not p.is_absolute() and not p.exists():
        p = package_path(str(path))
    with open(p, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict):
        raise ValueError(f"{p}: expected a YAML mapping at the top level")
    return data


def load_config(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """The package configuration, config/hri_assembly_task.yaml unless ``path`` is given."""
    return load_yaml(path if path is not None else DEFAULT_CONFIG)


def _vec7(cfg: Mapping[str, Any], key: str) -> np.ndarray:
    value = np.asarray(cfg[key], dtype=float)
    if value.size == 1:
        value = np.full(7, float(value))
    if value.shape != (7,) or not np.all(np.isfinite(value)):
        raise ValueError(f"robot.limits.{key}: expected 7 finite numbers, got {cfg[key]!r}")
    return value


@dataclass(frozen=True)
class JointLimits:
    """The Panda's joint-space limits, thesis Table 4.1 (the same as libfranka's).

    Attributes are arrays of 7: q_min, q_max [rad]; dq_max [rad/s]; ddq_max [rad/s^2];
    dddq_max [rad/s^3]; tau_max [Nm]; dtau_max, the torque-rate limit [Nm/s].
    """

    q_min: np.ndarray
    q_max: np.ndarray
    dq_max: np.ndarray
    ddq_max: np.ndarray
    dddq_max: np.ndarray
    tau_max: np.ndarray
    dtau_max: np.ndarray

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None = None) -> "JointLimits":
        """From the ``robot.limits`` section of the configuration (the default file if None)."""
        cfg = load_config() if cfg is None else cfg
        lim = cfg["robot"]["limits"]
        values = {k: _vec7(lim, k) for k in ("q_min", "q_max", "dq_max", "ddq_max", "dddq_max", "tau_max", "dtau_max")}
        if np.any(values["q_min"] >= values["q_max"]):
            raise ValueError("robot.limits: q_min must be below q_max for every joint")
        return cls(**values)
