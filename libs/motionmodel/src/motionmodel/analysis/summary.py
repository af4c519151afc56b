"""A clip's summary: what `motionmodel inspect` prints and the API returns for an upload."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from motionmodel.analysis.contacts import detect_contacts, find_feet
from motionmodel.analysis.keyframes import Keyframe, detect_keyframes
from motionmodel.analysis.measurements import measure, planar_speeds
from motionmodel.core.kinematics import end_site_positions, forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.errors import ContactError

SUMMARY_KEYS = (
    "joints",
    "frames",
    "fps",
    "duration_s",
    "unit",
    "height_m",
    "steps",
    "speed_mps",
    "skating_ratio",
    "keyframes",
)


@dataclass(frozen=True)
class MotionSummary:
    """What a clip is: size, rate, unit, figure height, steps, speed, skating, keyframes.

    Attributes
    ----------
    joints : number of joints (end sites not counted)
    frames, fps, duration_s : size and length (seconds from the first to the last frame)
    unit : the length unit detected in (or given for) the source file, e.g. "cm"
    height_m : the figure's height: the vertical extent of its joints and end sites, 95th
        percentile over frames (so crouching frames do not lower it), metres
    steps : foot landings (`keyframes.step_count`)
    speed_mps : ground distance over time across whole cycles (`measurements.Measurements.speed_mps`)
    skating_ratio : `measurements.skating_ratio`; None when the skeleton has no feet to find
    keyframes : contact changes and jump apexes, sorted by frame (none without feet)
    """

    joints: int
    frames: int
    fps: float
    duration_s: float
    unit: str
    height_m: float
    steps: int
    speed_mps: float
    skating_ratio: float | None
    keyframes: tuple[Keyframe, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: exactly `SUMMARY_KEYS`, keyframes as a list of {"frame", "label"}."""
        return {
            "joints": self.joints,
            "frames": self.frames,
            "fps": self.fps,
            "duration_s": self.duration_s,
            "unit": self.unit,
            "height_m": self.height_m,
            "steps": self.steps,
            "speed_mps": self.speed_mps,
            "skating_ratio": self.skating_ratio,
            "keyframes": [{"frame": k.frame, "label": k.label} for k in self.keyframes],
        }


def figure_height(motion: Motion, positions: np.ndarray, orientations: np.ndarray) -> float:
    """Vertical extent of joints and end sites, 95th percentile over frames, metres."""
    points = np.concatenate([positions, end_site_positions(motion, positions, orientations)], axis=1)
    extent = points[..., 1].max(axis=1) - points[..., 1].min(axis=1)
    return float(np.percentile(extent, 95.0))


def summarize_motion(motion: Motion) -> MotionSummary:
    """The summary of one clip (one forward-kinematics pass for everything).

    A skeleton without recognisable feet (`contacts.find_feet` fails) still gets a summary:
    no steps, no keyframes, skating ratio None.
    """
    positions, orientations = forward_kinematics_full(motion)
    steps: int = 0
    skating: float | None = None
    keyframes: tuple[Keyframe, ...] = ()
    try:
        feet = find_feet(motion.skeleton)
    except ContactError:
        speeds = planar_speeds(positions[:, motion.skeleton.pelvis], motion.fps)
        speed = float(np.median(speeds)) if speeds.size else 0.0
    else:
        contacts = detect_contacts(motion, feet=feet, positions=positions)
        m = measure(motion, feet=feet, contacts=contacts, kinematics=(positions, orientations))
        steps, speed, skating = m.step_count, m.speed_mps, m.skating_ratio
        keyframes = tuple(detect_keyframes(motion, contacts))
    return MotionSummary(
        joints=motion.n_joints,
        frames=motion.n_frames,
        fps=float(motion.fps),
        duration_s=motion.duration,
        unit=motion.skeleton.unit,
        height_m=figure_height(motion, positions, orientations),
        steps=steps,
        speed_mps=speed,
        skating_ratio=skating,
        keyframes=keyframes,
    )
