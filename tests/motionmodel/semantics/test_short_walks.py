""" "Walk one step to A" on real models: the start's first step, come to rest in a split stance."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.errors import ModelError
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.short_walks import ONE_STEP_SETTLE_SECONDS, eased_out, held
from motionmodel.semantics.two_steps import first_step, first_step_to


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


@pytest.mark.parametrize("a", [(0.0, 0.62), (0.44, 0.44), (-0.2, 0.55)])
def test_one_step_lands_one_foot_ends_at_a_and_stands_still(
    a: tuple[float, float], everything: ModelSet
) -> None:
    (character,) = play("walk one step to A", everything, {"A": a}).characters
    motion = character.motion
    assert measure(motion).step_count == 1
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    ground = np.linalg.norm(np.diff(pelvis[:, [0, 2]], axis=0), axis=1) * motion.fps
    # Still at both ends, and never faster than a walk's start (its first step: 1.3 m/s).
    assert ground[:3].max() < 0.2 and ground[-round(0.3 * motion.fps) :].max() < 0.05
    assert ground.max() < 1.0
    (entry,) = character.timeline
    assert (entry.steps, entry.start_frame, entry.end_frame) == (1, 0, motion.n_frames - 1)
    assert entry.quality is not None and entry.quality.natural, entry.quality.problems
    assert measure(motion).skating_ratio <= 0.02


def test_one_step_ends_in_a_split_stance(everything: ModelSet) -> None:
    (character,) = play("walk one step to A", everything, {"A": (0.0, 0.62)}).characters
    motion = character.motion
    toes = [motion.skeleton.names.index(n) for n in ("Toes_L", "Toes_R")]
    end = forward_kinematics(motion[motion.n_frames - 1 :])[0, toes]
    # The right foot a step ahead of the left (a close would bring them side by side).
    assert end[1, 2] - end[0, 2] > 0.4


def test_one_step_refuses_a_place_out_of_its_reach_with_the_range(everything: ModelSet) -> None:
    with pytest.raises(ModelError, match=r"one step from standing end 0\.\d\d to 0\.\d\d m"):
        first_step_to(
            everything["walk_start"], (0.0, 0.0), (0.0, 0.9), settle=ONE_STEP_SETTLE_SECONDS, what="one step"
        )


def test_easing_out_keeps_the_poses_and_comes_to_rest_in_the_last(everything: ModelSet) -> None:
    step = first_step(everything["walk_start"])
    eased = eased_out(step, 0.35)
    span = round(0.35 * step.fps)
    head = step.n_frames - span
    assert eased.n_frames == step.n_frames + span
    assert np.array_equal(eased.rotations[:head], step.rotations[:head])
    assert np.allclose(eased.rotations[-1], step.rotations[-1]) and np.allclose(
        eased.root_pos[-1], step.root_pos[-1]
    )
    pelvis, _ = ops.pelvis_transforms(eased)
    speed = np.linalg.norm(np.diff(pelvis[:, [0, 2]], axis=0), axis=1) * eased.fps
    source, _ = ops.pelvis_transforms(step)
    before = np.linalg.norm(source[-1, [0, 2]] - source[-2, [0, 2]]) * step.fps
    assert speed[-1] < 0.1 * before  # the source still moves at its last frame; the eased one does not
    assert held(eased, 0.5).n_frames == round(0.5 * eased.fps)


def test_each_character_says_how_its_walk_begins_and_ends(everything: ModelSet) -> None:
    (one,) = play("walk one step to A", everything, {"A": (0.0, 0.62)}).characters
    assert one.ends == "start" and one.to_dict()["ends"] == "start"
    # A set that can neither start nor stop plays from and to mid-stride, and says so.
    gaits_only = ModelSet({k: v for k, v in everything.models.items() if k not in ("walk_start", "stand")})
    (three,) = play("walk three steps to A", gaits_only, {"A": (0.0, 1.86)}).characters
    assert three.ends == "none"
