"""Turning on the spot by any angle: turn units (``model.turn_units``) with their yaw scaled.

The set's ``turn_left`` / ``turn_right`` model plays one standing pivot (57 degrees in the
Bandai guide take). A turn of ``angle`` plays ``k`` of them, each with the pelvis yaw's change
from its first frame scaled by ``s = angle / (k * unit angle)``: the fewest units that keep
``s`` within ``MAX_YAW_SCALE`` (180 degrees: 3 pivots of 60). A unit turned further lasts
longer by ``sqrt(s)`` (its time-scale direction), so it turns no more than ``sqrt(s)`` times
faster than its take. The whole body turns about the vertical through the pelvis's first
position; the feet are then held where the unscaled unit has them planted (the project's
contact detector, ``footplant.pin_feet``), so the stepping foot lands rotated with the body
and the planted one does not slide.

The pelvis drifts as the take's does (27 cm toward where the guide points; "turn around" ends
0.46 m from where it began). Keeping a third of it was tried: the pivots then slide their feet
at the joins (8.3% of frame steps against the takes' 5.8%) and the bow -> turn join jerks 2.2x.
Also tried (session 6, not kept): (a) the whole body moved back by the net drift as fast as the
take makes it, feet pinned: "turn around" ends 0.0 cm from its start, but the stepping foot
still lands 24-28 cm ahead (the pelvis 14 cm behind the feet's midpoint) and the next pivot's
join slides the feet on 8.3% of frame steps ("turn left", 2 pivots); (b) as (a), with the
stepping foot put by leg IK where the standing stance turned with the body has it: the foot
then moves 14 cm in the take's 6-frame swing, under the contact detector's 1.2 m/s release, so
it reads as a planted foot sliding (a pivot of "turn around" 5.9% against 5.8%) and no step.
The guide take's pivot is a fast shuffle forward (the toe rises 2 cm); a pivot in place needs a
take of one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.quality import QualityReport, quality_report
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles, quat_conjugate, quat_multiply, quat_rotate
from motionmodel.errors import ModelError, UnnaturalMotionError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.model.generate import generate
from motionmodel.semantics.action_segments import model_for

MAX_YAW_SCALE = 1.3
"""A unit's pelvis yaw is scaled by at most this (more pivots beyond): 1.3 x 57 = 74 degrees."""
NO_TURN_DEG = 0.5
"""A turn smaller than this is no turn (the character already faces that way)."""


@dataclass(frozen=True, eq=False)
class TurnPiece:
    """One pivot of a turn: its motion (world frame), model, and quality report."""

    motion: Motion
    model: DeformableModel
    quality: QualityReport | None


def turn_models(models: Mapping[str, DeformableModel]) -> dict[str, DeformableModel]:
    """The set's turn-on-the-spot models by side ("left", "right"); empty without both."""
    out = {side: model_for(models, "turn", side)[0] for side in ("left", "right")}
    return {s: m for s, m in out.items() if m is not None} if all(out.values()) else {}


def _yaws(motion: Motion, model: DeformableModel) -> np.ndarray:
    _, quat = ops.pelvis_transforms(motion)
    return np.unwrap(heading_angles(quat, model.layout.characters[0].forward_axis))


def pivot_plan(angle: float, unit_angle: float) -> tuple[int, float]:
    """(pivots, yaw scale per pivot) for a turn of ``angle`` radians by units of ``unit_angle``."""
    k = max(1, math.ceil(abs(angle) / (MAX_YAW_SCALE * abs(unit_angle))))
    return k, abs(angle) / (k * abs(unit_angle))


def scaled_pivot(unit: Motion, model: DeformableModel, scale: float) -> Motion:
    """``unit`` with its pelvis yaw change from frame 0 times ``scale``, turned about the
    vertical through its first pelvis position, feet held where ``unit`` plants them."""
    yaw = _yaws(unit, model)
    extra = (scale - 1.0) * (yaw - yaw[0])
    pelvis, _ = ops.pelvis_transforms(unit[:1])
    turned = ops.transform_motion(unit, extra, pelvis[0], pelvis[0])
    return pinned_where_planted(ground_drift_scaled(turned, min(1.0, scale)), unit, model, pivot_on_toe=True)


def ground_drift_scaled(motion: Motion, factor: float) -> Motion:
    """The pelvis's ground-plane drift from its first frame times ``factor`` (a smaller turn
    steps less far: a 10-degree turn drifting the unit's 27 cm jerks the pelvis 1.5x its take)."""
    if factor == 1.0:
        return motion
    world, world_quat = ops.pelvis_transforms(motion)
    p = motion.skeleton.pelvis
    parent_quat = quat_multiply(world_quat, quat_conjugate(motion.rotations[:, p]))
    shift = (factor - 1.0) * (world - world[:1])
    shift[:, 1] = 0.0
    translations = dict(motion.joint_translations)
    translations[p] = motion.pelvis_local_translation() + quat_rotate(quat_conjugate(parent_quat), shift)
    return motion.with_arrays(joint_translations=translations)


def turn_on_the_spot(
    models: Mapping[str, DeformableModel],
    angle: float,
    start: tuple[float, float],
    heading: float,
    *,
    allow_unnatural: bool = False,
) -> list[TurnPiece]:
    """The pivots that turn a standing character at ``start`` (x, z) facing ``heading``
    (radians, the pelvis's) by ``angle`` radians (positive left), each placed where the one
    before ends; empty for a turn under ``NO_TURN_DEG``.

    Raises
    ------
    ModelError
        the set has no turn models; UnnaturalMotionError (a ModelError) when a pivot's
        quality report fails and ``allow_unnatural`` is not set
    """
    by_side = turn_models(models)
    if not by_side:
        raise ModelError("the model set has no turn_left and turn_right models to turn on the spot")
    if abs(math.degrees(angle)) < NO_TURN_DEG:
        return []
    model = by_side["left" if angle > 0 else "right"]
    mean = generate(model, allow_unnatural=True).motions[0]
    unit_yaw = _yaws(mean, model)
    k, scale = pivot_plan(angle, unit_yaw[-1] - unit_yaw[0])
    duration = model.duration() * math.sqrt(max(1.0, scale))
    unit = generate(model, duration=duration, allow_unnatural=True).motions[0] if scale > 1.0 else mean
    pivot = scaled_pivot(unit, model, scale)
    yaw = _yaws(pivot, model)
    pelvis, _ = ops.pelvis_transforms(pivot)
    pieces = []
    at, facing = np.array([start[0], 0.0, start[1]]), heading
    for _ in range(k):
        placed = ops.transform_motion(
            pivot, facing - yaw[0], pelvis[0], at + np.array([0.0, pelvis[0, 1], 0.0])
        )
        report = quality_report([placed], model.quality_reference) if model.quality_reference else None
        if report is not None and not report.natural and not allow_unnatural:
            raise UnnaturalMotionError(
                "the turn would not move like the takes: " + "; ".join(report.problems), report
            )
        pieces.append(TurnPiece(placed, model, report))
        end, _ = ops.pelvis_transforms(placed[placed.n_frames - 1 :])
        at = np.array([end[0, 0], 0.0, end[0, 2]])
        facing += yaw[-1] - yaw[0]
    return pieces
