"""A start-to-walk bent toward a place off to one side, so a walk to it opens with the real start.

The start model walks two steps straight on. For a place up to ``MAX_BEND_DEG`` to either side
of the heading the whole start is turned progressively (a smoothstep from nothing on its
standing first frame to the place's bearing on its last) about the vertical through its first
pelvis position, and its feet are held where the unbent start plants them (the project's
contact detector, ``footplant.pin_feet``), so the planted foot does not turn with the body.
45 degrees over the start's two steps is 22 degrees a step; the Bandai turning walks
(walk/bandai2_turns) turn 90 degrees in 3-4 steps, 22-30 a step. The walk after it then heads
for the place instead of turning toward it at walking speed.
"""

from __future__ import annotations

import math

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted

MAX_BEND_DEG = 45.0
"""The most a start is bent (22 degrees a step, as the turning walks turn)."""

BEARING_TOLERANCE_DEG = 0.5
"""A place this much beyond ``MAX_BEND_DEG`` still bends the start (a point written to the
millimetre at 45 degrees reads 45.01)."""

Point = tuple[float, float]


def _off(start: Point, heading: float, target: Point) -> float:
    bearing = math.atan2(target[0] - start[0], target[1] - start[1])
    return math.remainder(bearing - heading, 2.0 * math.pi)


def bends_toward(start: Point, heading: float, target: Point) -> bool:
    """Whether a start from ``start`` facing ``heading`` can be bent to head for ``target``."""
    return abs(math.degrees(_off(start, heading, target))) <= MAX_BEND_DEG + BEARING_TOLERANCE_DEG


def bend_angle(start: Point, heading: float, target: Point) -> float:
    """Radians (positive left) the start bends by toward ``target``: its bearing from
    ``start`` off ``heading``, held within ``MAX_BEND_DEG``."""
    off = _off(start, heading, target)
    limit = math.radians(MAX_BEND_DEG)
    return max(-limit, min(limit, off))


def bent_start(motion: Motion, model: DeformableModel, angle: float) -> Motion:
    """``motion`` (a start, world frame) turned progressively by up to ``angle`` radians about
    the vertical through its first pelvis position, its feet held where ``motion`` plants them."""
    if angle == 0.0:
        return motion
    t = np.linspace(0.0, 1.0, motion.n_frames)
    yaw = angle * t * t * (3.0 - 2.0 * t)
    pelvis, _ = ops.pelvis_transforms(motion[:1])
    turned = ops.transform_motion(motion, yaw, pelvis[0], pelvis[0])
    return pinned_where_planted(turned, motion, model, pivot_on_toe=True)
