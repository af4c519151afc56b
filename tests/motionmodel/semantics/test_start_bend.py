"""A walk to a place off to one side opens with the real start, bent toward the place."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.rotations import heading_angles
from motionmodel.model.generate import generate
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion
from motionmodel.semantics.start_bend import MAX_BEND_DEG, bend_angle, bends_toward, bent_start


def test_the_bend_is_the_bearing_within_its_limit() -> None:
    assert bend_angle((0.0, 0.0), 0.0, (1.0, 1.0)) == pytest.approx(math.radians(45.0))
    assert bend_angle((0.0, 0.0), 0.0, (-1.0, 1.0)) == pytest.approx(math.radians(-45.0))
    assert bend_angle((0.0, 0.0), 0.0, (3.0, 1.0)) == pytest.approx(math.radians(MAX_BEND_DEG))
    assert bends_toward((0.0, 0.0), 0.0, (2.192, 2.192)) and not bends_toward((0.0, 0.0), 0.0, (3.0, 1.0))


def test_a_bent_start_turns_its_end_and_keeps_its_planted_feet(everything: ModelSet) -> None:
    model = everything["walk_start"]
    start = generate(model, allow_unnatural=True).motions[0]
    bent = bent_start(start, model, math.radians(-40.0))
    (_, q0), (_, q1) = ops.pelvis_transforms(start[-1:]), ops.pelvis_transforms(bent[-1:])
    forward = model.layout.characters[0].forward_axis
    turned = heading_angles(q1, forward)[0] - heading_angles(q0, forward)[0]
    assert math.degrees(math.remainder(turned, 2 * math.pi)) == pytest.approx(-40.0, abs=1.0)
    contacts = detect_contacts(start)
    bent_at, start_at = forward_kinematics(bent), forward_kinematics(start)
    assert model.feet is not None
    for side in ("left", "right"):
        toe = model.feet.toes[side]
        assert toe is not None
        planted = np.flatnonzero(contacts[side].planted)
        for run in np.split(planted, np.flatnonzero(np.diff(planted) > 1) + 1):

            def drift(p: np.ndarray, run: np.ndarray = run, toe: int = toe) -> float:
                return float(np.linalg.norm(p[run, toe][:, [0, 2]] - p[run[0], toe][[0, 2]], axis=1).max())

            # The toe rolls 1-3 cm over a plant in the take; the bend adds at most 3 cm to that.
            assert drift(bent_at) < drift(start_at) + 0.03, (side, run[0])


def test_five_steps_at_45_degrees_open_with_the_start_and_end_at_a(everything: ModelSet) -> None:
    a = (2.0, 2.0)  # 2.83 m: within five steps' reach (steps_reach; 3.10 m is beyond it)
    plan = parse("walk five steps to A", actions=everything.playable, points={"A": a})
    (character,) = plan_motion(plan, everything, points={"A": a}).characters
    motion = character.motion
    assert character.joins[0].before == "start to walk"
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    assert measure(motion).step_count == 5
