""" "Walk two steps to A" from standing to standing: the start-to-walk's first step, then the stop.

A gait's cycles are mid-stride, and the start-to-walk model (the walk takes' opening, standing
to the first left landing) already plays two landings, so two steps leave no room for a gait
between a start and a stop. Here the start plays only its first step (standing, the right foot
lands) and the stance after it (``synthesis.SETTLE_SECONDS``), heading for A with its ground
drift scaled to end there; the standing idle then closes it and the left foot comes up beside
the right, the second landing. The scale is held within ``REACH_SCALE`` of the take's step (a
longer step than a person starts with, or a shuffle, is refused with the reachable range);
the feet are held where the unscaled step plants them (``footplant.pin_feet``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.errors import ModelError
from motionmodel.model.actions import STAND, START_SUFFIX
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.model.generate import generate
from motionmodel.model.synthesis import SETTLE_SECONDS
from motionmodel.model.units import foot_events
from motionmodel.semantics.turn_in_place import ground_drift_scaled

TWO_STEPS = 2
REACH_SCALE = (0.75, 1.3)
"""The first step's pelvis drift may be scaled this much (measured on walk_normal_001's start)."""


def two_step_models(models: Mapping[str, DeformableModel], gait: str) -> DeformableModel | None:
    """The start model a two-step ``gait`` from standing needs (with the standing idle), or None."""
    start = models.get(gait + START_SUFFIX)
    return start if start is not None and models.get(STAND) is not None else None


def first_step(start_model: DeformableModel, settle: float = SETTLE_SECONDS) -> Motion:
    """The start's mean from standing to ``settle`` seconds into the stance after its first
    landing (at the origin)."""
    motion = generate(start_model, allow_unnatural=True).motions[0]
    plants = foot_plants(detect_contacts(motion))
    if not plants:
        raise ModelError(f"the {start_model.action} model's start never lands a foot")
    end = min(motion.n_frames - 1, plants[0][0] + max(1, round(settle * motion.fps)))
    return motion[: end + 1]


def first_step_reach(start_model: DeformableModel, settle: float = SETTLE_SECONDS) -> tuple[float, float]:
    """(nearest, farthest) metres the pelvis can end from where it stands after the first
    step and ``settle`` seconds of its stance (``first_step_to``'s range)."""
    step = first_step(start_model, settle)
    pelvis, _ = ops.pelvis_transforms(step)
    d = float(np.hypot(*(pelvis[-1, [0, 2]] - pelvis[0, [0, 2]])))
    return REACH_SCALE[0] * d, REACH_SCALE[1] * d


def two_steps_reach(start_model: DeformableModel) -> tuple[float, float]:
    """(nearest, farthest) metres the pelvis can end from where it stands after two steps."""
    return first_step_reach(start_model)


def turn_weights(motion: Motion, end: int) -> np.ndarray:
    """Per frame of a first step, the share of its turn done: none while it still stands (up
    to the first foot's lift-off by the contact detector: a standing body that turns is not
    standing still), then a smoothstep to all of it at frame ``end``."""
    lifts = [k.frame for k in foot_events(detect_contacts(motion)) if k.label.endswith("_foot_off")]
    lift = min(lifts[0], end - 1) if lifts else 0
    u = np.clip((np.arange(motion.n_frames) - lift) / max(end - lift, 1), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def first_step_to(
    start_model: DeformableModel,
    start: tuple[float, float],
    target: tuple[float, float],
    heading: float | None = None,
    settle: float = SETTLE_SECONDS,
    what: str = "two steps",
) -> Motion:
    """The first step from standing at ``start`` (x, z), heading for ``target`` and ending its
    stance (``settle`` seconds after it lands, ``first_step``) with the pelvis there (the idle
    that follows keeps it there). ``what`` names the steps in the error.

    With ``heading`` (radians, the standing pelvis's) the step first faces that way and turns
    toward ``target`` through the step, reaching the target's heading at its landing (a
    smoothstep in time from the foot's lift-off, ``turn_weights``, the whole body turned about
    the pelvis's first position), rather than
    facing the target from its first frame (a snap of up to the planner's ``START_CONE_DEG``).

    Raises
    ------
    ModelError
        ``target`` is nearer or farther than the scaled step reaches (the message gives the range)
    """
    step = first_step(start_model, settle)
    pelvis, _ = ops.pelvis_transforms(step)
    drift = pelvis[-1, [0, 2]] - pelvis[0, [0, 2]]
    d = float(np.hypot(*drift))
    need = math.hypot(target[0] - start[0], target[1] - start[1])
    lo, hi = REACH_SCALE[0] * d, REACH_SCALE[1] * d
    if not lo <= need <= hi:
        raise ModelError(
            f"{what} from standing end {lo:.2f} to {hi:.2f} m from where they start; "
            f"{tuple(target)} is {need:.2f} m away"
        )
    scaled = ground_drift_scaled(step, need / d)
    yaw = math.atan2(target[0] - start[0], target[1] - start[1]) - math.atan2(drift[0], drift[1])
    turn: float | np.ndarray = yaw
    if heading is not None:
        _, quat = ops.pelvis_transforms(step[:1])
        first = heading - float(heading_angles(quat, start_model.layout.characters[0].forward_axis)[0])
        first = yaw + math.remainder(first - yaw, 2.0 * math.pi)
        plants = foot_plants(detect_contacts(step))
        turn = first + (yaw - first) * turn_weights(step, plants[0][0])
    placed = ops.transform_motion(scaled, turn, pelvis[0], np.array([start[0], pelvis[0, 1], start[1]]))
    return pinned_where_planted(placed, step, start_model, pivot_on_toe=True)
