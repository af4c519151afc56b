"""A start-to-walk turning toward a place behind as it steps off: a pivot on the standing toe."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.model.generate import generate
from motionmodel.semantics.planner import ModelSet
from motionmodel.semantics.turning_start import standing_foot, start_toward, steps_walkable, turning_start


def _first_plant_toe_slide(motion: Motion, model: DeformableModel, side: str) -> float:
    """Metres the ``side`` toe moves over the ground through its first plant (the unturned
    start's), as a reader of the output would measure it."""
    assert model.feet is not None
    toe = model.feet.toes[side]
    assert toe is not None
    planted = detect_contacts(motion)[side].planted
    end = int(np.flatnonzero(~planted)[0])
    p = forward_kinematics(motion)[:end, toe][:, [0, 2]]
    return float(np.linalg.norm(p - p[0], axis=1).max())


def _swivelled_about_the_pelvis(start: Motion, model: DeformableModel, angle: float) -> Motion:
    """``start`` turned progressively about the vertical through its first pelvis position, its
    feet held where ``start`` plants them on whichever point moves least (the heel while it is
    down), so the turned foot swings its toe round the heel: a bent start's way before it held
    the toe (``start_bend``)."""
    t = np.linspace(0.0, 1.0, start.n_frames)
    pelvis, _ = ops.pelvis_transforms(start[:1])
    turned = ops.transform_motion(start, angle * t * t * (3.0 - 2.0 * t), pelvis[0], pelvis[0])
    return pinned_where_planted(turned, start, model)


@pytest.fixture(scope="module")
def start(everything: ModelSet) -> Motion:
    return generate(everything["walk_start"], allow_unnatural=True).motions[0]


def test_the_start_stands_on_its_left_foot_while_the_right_steps_off(start: Motion) -> None:
    assert standing_foot(start) == "left"


@pytest.mark.parametrize("degrees", [120.0, 180.0, -120.0, -180.0])
def test_turning_pivots_on_the_standing_toe_where_turning_about_the_pelvis_swivels_the_foot(
    degrees: float, start: Motion, everything: ModelSet
) -> None:
    model = everything["walk_start"]
    turned = turning_start(start, model, math.radians(degrees))
    forward = model.layout.characters[0].forward_axis
    (_, q0), (_, q1) = ops.pelvis_transforms(start[-1:]), ops.pelvis_transforms(turned[-1:])
    change = math.degrees(
        math.remainder(heading_angles(q1, forward)[0] - heading_angles(q0, forward)[0], 2 * math.pi)
    )
    assert abs(math.remainder(change - degrees, 360.0)) < 1.0
    pivoted = _first_plant_toe_slide(turned, model, "left")
    swivelled = _first_plant_toe_slide(
        _swivelled_about_the_pelvis(start, model, math.radians(degrees)), model, "left"
    )
    # Measured: 1-2 cm on the toe (the Bandai turning walks' toes 1.4-1.9 cm), 11-16 cm about the pelvis.
    assert pivoted < 0.03 and swivelled > 3 * pivoted


@pytest.mark.parametrize("degrees", [90.0, 135.0, 180.0, -135.0, -90.0])
def test_the_start_ends_on_the_line_to_the_place(degrees: float, start: Motion, everything: ModelSet) -> None:
    model = everything["walk_start"]
    target = (1.5 * math.sin(math.radians(degrees)), 1.5 * math.cos(math.radians(degrees)))
    turned = start_toward(start, model, 0.0, target, steps_walkable(everything["walk"], 1))
    pelvis, _ = ops.pelvis_transforms(turned)
    end = pelvis[-1, [0, 2]] - pelvis[0, [0, 2]]
    assert (
        abs(math.degrees(math.remainder(math.atan2(end[0], end[1]) - math.radians(degrees), 2 * math.pi)))
        < 1.0
    )
    # It walks on toward the place: the rest is what one step of the walk covers.
    lo, hi = steps_walkable(everything["walk"], 1)
    assert lo - 0.01 <= math.hypot(target[0] - pelvis[-1, 0], target[1] - pelvis[-1, 2]) <= hi + 0.01
