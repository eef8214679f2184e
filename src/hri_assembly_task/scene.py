"""What RViz shows of the cell besides the robot (thesis 5.1.1, Figure 5.2), without ROS.

Both profiles as boxes at their tracked (motion-capture) poses and at the simulator's ground
truth, each with its marker base at the negative-x end (docs/interfaces.md, profile frames), and a
text with the controller's state and alert. A body whose pose stops arriving is greyed out, then
removed, so a frozen box never passes for a tracked one. ``scripts/scene_markers`` turns the
:class:`MarkerSpec` list into visualization_msgs/MarkerArray.

Poses are ROS-style: position [m] and quaternion ``(x, y, z, w)``.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from .gui.model import ALERT_ERROR, ALERT_WARN, mode_label

TRACKED = "tracked"
GROUND_TRUTH = "ground_truth"
STATE = "state"
SOURCES = (TRACKED, GROUND_TRUTH)
BODIES = ("robot_profile", "human_profile")

#: RGBA of the profiles (RViz' dark background), of a marker base, and of a stale body.
BODY_COLOURS = {"robot_profile": (0.25, 0.5, 0.95, 1.0), "human_profile": (0.95, 0.55, 0.1, 1.0)}
BASE_COLOUR = (0.12, 0.12, 0.12, 1.0)
STALE_COLOUR = (0.55, 0.55, 0.55, 0.45)
#: Ground truth is drawn see-through so that the tracked box inside it stays visible.
GROUND_TRUTH_ALPHA = 0.35
TEXT_COLOURS = {ALERT_WARN: (1.0, 0.65, 0.1, 1.0), ALERT_ERROR: (1.0, 0.25, 0.2, 1.0)}
TEXT_COLOUR = (0.95, 0.95, 0.95, 1.0)

FRESH, STALE, GONE = "fresh", "stale", "gone"


class InvalidPose(ValueError):
    """A pose with a non-finite value or a quaternion that is not (close to) unit length."""


@dataclass(frozen=True)
class Pose:
    """A rigid transform: position [m], unit quaternion (x, y, z, w)."""

    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @classmethod
    def checked(cls, position: Sequence[float], quaternion: Sequence[float], tolerance: float = 1e-2) -> "Pose":
        """A Pose from raw numbers, the quaternion renormalised; InvalidPose for NaN / inf, or a
        quaternion whose norm is off 1 by more than ``tolerance``."""
        p = np.asarray(position, dtype=float)
        q = np.asarray(quaternion, dtype=float)
        if p.shape != (3,) or q.shape != (4,):
            raise InvalidPose(f"expected 3 + 4 numbers, got {list(p)} and {list(q)}")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
            raise InvalidPose(f"non-finite pose: position {list(p)}, quaternion {list(q)}")
        n = float(np.linalg.norm(q))
        if abs(n - 1.0) > tolerance:
            raise InvalidPose(f"quaternion {list(q)} is not unit (norm {n:.4f})")
        q = q / n
        return cls((float(p[0]), float(p[1]), float(p[2])), (float(q[0]), float(q[1]), float(q[2]), float(q[3])))

    def rotation(self) -> np.ndarray:
        """The 3x3 rotation matrix of the quaternion."""
        x, y, z, w = self.quaternion
        return np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ])

    def apply(self, point: Sequence[float]) -> np.ndarray:
        """This transform applied to a point: p + R point [m]."""
        return np.asarray(self.position) + self.rotation() @ np.asarray(point, dtype=float)

    def compose(self, other: "Pose") -> "Pose":
        """self * other: ``other`` given in this pose's frame, expressed in this pose's parent
        (T_a_c = T_a_b T_b_c). The quaternion is the Hamilton product q_self q_other."""
        x1, y1, z1, w1 = self.quaternion
        x2, y2, z2, w2 = other.quaternion
        q = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
             w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
             w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
             w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
        p = self.apply(other.position)
        return Pose.checked(p, q)


@dataclass(frozen=True)
class MarkerSpec:
    """One RViz marker: kind "cube", "text" or "delete"; pose in the scene's frame; scale [m]
    (a text's height is scale[2]); rgba 0-1."""

    ns: str
    id: int
    kind: str
    pose: Pose = Pose((0.0, 0.0, 0.0))
    scale: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rgba: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    text: str = ""


@dataclass(frozen=True)
class SceneConfig:
    """The ``scene_markers`` section of config/hri_assembly_task.yaml.

    lengths: profile length per body [m]; width: the extrusion's side [m]; marker_base: size of the
    marker base (along x, y, z of the profile) [m]; stale_after_s / remove_after_s: a body not seen
    for longer is greyed / removed [s]; status_timeout_s: the state text says "controller not
    running" after this long without a status [s]; text_position [m] and text_height [m] of the
    state text; text_width: characters per line of the alert.
    """

    lengths: Mapping[str, float]
    width: float
    marker_base: tuple[float, float, float]
    stale_after_s: float
    remove_after_s: float
    status_timeout_s: float
    text_position: tuple[float, float, float]
    text_height: float
    text_width: int

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> "SceneConfig":
        """From the ``scene_markers`` mapping; ValueError naming a missing or invalid entry."""
        try:
            cfg = cls(
                lengths={b: float(section["profiles"][b]["length"]) for b in BODIES},
                width=float(section["profile_width"]),
                marker_base=_triple(section["marker_base_size"], "marker_base_size"),
                stale_after_s=float(section["stale_after_s"]),
                remove_after_s=float(section["remove_after_s"]),
                status_timeout_s=float(section["status_timeout_s"]),
                text_position=_triple(section["text_position"], "text_position"),
                text_height=float(section["text_height"]),
                text_width=int(section["text_width"]),
            )
        except KeyError as e:
            raise ValueError(f"scene_markers: missing {e}") from None
        positive = {"profile_width": cfg.width, "stale_after_s": cfg.stale_after_s, "text_height": cfg.text_height,
                    "status_timeout_s": cfg.status_timeout_s, **{f"profiles.{b}.length": v for b, v in cfg.lengths.items()}}
        for name, v in positive.items():
            if not math.isfinite(v) or v <= 0.0:
                raise ValueError(f"scene_markers.{name}: {v!r} must be a positive number")
        if cfg.text_width < 8:
            raise ValueError(f"scene_markers.text_width: {cfg.text_width!r} must be at least 8 characters")
        if not cfg.remove_after_s > cfg.stale_after_s:
            raise ValueError("scene_markers.remove_after_s must be longer than stale_after_s")
        return cfg


@dataclass
class _Seen:
    pose: Pose
    at: float


@dataclass
class _Status:
    state: str
    step: int
    steps: int
    alert: str
    alert_level: int
    mode: str
    at: float


class SceneModel:
    """The latest poses of both profiles from each source and the controller's last status; turns
    them into markers for a given time (a monotonic clock [s])."""

    def __init__(self, config: SceneConfig) -> None:
        self.config = config
        self._seen: dict[tuple[str, str], _Seen] = {}
        self._status: _Status | None = None

    def update_body(self, source: str, body: str, pose: Pose, now: float) -> None:
        """A new pose of ``body`` ("robot_profile" / "human_profile") from ``source`` ("tracked" /
        "ground_truth"), in the scene's frame."""
        if source not in SOURCES or body not in BODIES:
            raise ValueError(f"unknown source / body {source!r} / {body!r}")
        self._seen[(source, body)] = _Seen(pose, now)

    def update_status(self, state: str, step: int, steps: int, alert: str, alert_level: int, mode: str,
                      now: float) -> None:
        """The controller's latest TaskInfo status."""
        self._status = _Status(state, int(step), int(steps), alert, int(alert_level), mode, now)

    def freshness(self, source: str, body: str, now: float) -> str | None:
        """FRESH, STALE or GONE by the time since the body's last pose; None if never seen."""
        seen = self._seen.get((source, body))
        if seen is None:
            return None
        age = now - seen.at
        if age > self.config.remove_after_s:
            return GONE
        return STALE if age > self.config.stale_after_s else FRESH

    def body_markers(self, source: str, now: float) -> list[MarkerSpec]:
        """Per body seen: the profile box (id 2i) and its marker base (id 2i + 1), i the body's index
        in BODIES; greyed when stale, deleted when gone."""
        out: list[MarkerSpec] = []
        for i, body in enumerate(BODIES):
            fresh = self.freshness(source, body, now)
            if fresh is None:
                continue
            box_id, base_id = 2 * i, 2 * i + 1
            if fresh == GONE:
                out += [MarkerSpec(source, box_id, "delete"), MarkerSpec(source, base_id, "delete")]
                continue
            pose = self._seen[(source, body)].pose
            length = self.config.lengths[body]
            colour, base_colour = BODY_COLOURS[body], BASE_COLOUR
            if fresh == STALE:
                colour = base_colour = STALE_COLOUR
            elif source == GROUND_TRUTH:
                colour = (*colour[:3], GROUND_TRUTH_ALPHA)
                base_colour = (*base_colour[:3], GROUND_TRUTH_ALPHA)
            w = self.config.width
            bx = self.config.marker_base[0]
            # The marker base sits on the profile's negative end (docs/interfaces.md, Figure 3.3).
            base_pose = Pose.checked(pose.apply((-0.5 * length + 0.5 * bx, 0.0, 0.0)), pose.quaternion)
            out.append(MarkerSpec(source, box_id, "cube", pose, (length, w, w), colour))
            out.append(MarkerSpec(source, base_id, "cube", base_pose, self.config.marker_base, base_colour))
        return out

    def state_text(self, now: float) -> str:
        """The state text: state and step, collaborative mode, the alert wrapped; or "controller
        not running"."""
        s = self._status
        if s is None or now - s.at > self.config.status_timeout_s:
            return "controller not running"
        head = s.state + (f"  (step {min(s.step, s.steps)} of {s.steps})" if s.steps > 0 and s.step > 0 else "")
        lines = [head]
        if s.mode:
            lines.append(f"mode: {mode_label(s.mode)}")
        if s.alert:
            lines += textwrap.wrap(s.alert, self.config.text_width)
        return "\n".join(lines)

    def state_marker(self, now: float) -> MarkerSpec:
        """The state text (ns "state", id 0) at text_position, coloured by the alert's level."""
        s = self._status
        running = s is not None and now - s.at <= self.config.status_timeout_s
        level = s.alert_level if running and s is not None else ALERT_ERROR
        colour = TEXT_COLOURS.get(level, TEXT_COLOUR)
        h = self.config.text_height
        return MarkerSpec(STATE, 0, "text", Pose(self.config.text_position), (h, h, h), colour, self.state_text(now))


def _triple(value: Any, name: str) -> tuple[float, float, float]:
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 3:
        raise ValueError(f"scene_markers.{name}: expected 3 numbers, got {value!r}")
    a, b, c = (float(v) for v in value)
    return a, b, c
