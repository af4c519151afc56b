"""Exactly N steps to a place behind: the turn on the spot toward it counts among the N."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.errors import CommandError, ModelError
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.steps_behind import split_steps

BEHIND = (-0.6, -2.0)


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def test_the_split_uses_the_start_only_when_it_leaves_the_gait_a_step_and_refuses_too_few() -> None:
    assert split_steps(9, 4, 2, 1).started == 2
    assert split_steps(9, 4, 2, 1).counted == 3
    assert split_steps(7, 4, 2, 1).started == 0  # 7 - 4 - 2 - 1 leaves the gait none
    assert split_steps(6, 4, None, 1).counted == 2
    with pytest.raises(ModelError, match="takes 4 of the 5 steps and stopping 1: at least 6 steps"):
        split_steps(5, 4, 2, 1)


@pytest.mark.parametrize("n", [8, 10])
def test_n_steps_behind_turn_within_the_n_end_at_a_and_start_and_end_standing(
    n: int, everything: ModelSet
) -> None:
    (character,) = play(f"walk {n} steps to A", everything, {"A": BEHIND}).characters
    motion = character.motion
    assert len(foot_plants(detect_contacts(motion))) == n
    (entry,) = character.timeline
    assert entry.steps == n and (entry.start_frame, entry.end_frame) == (0, motion.n_frames - 1)
    assert character.joins[0].before == "turn toward A: turning toward the place"
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - BEHIND)) < 0.02
    pose = standing_pose(body_tracks(motion))
    assert pose[0] and pose[-1]
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)
    assert character.quality is not None and character.quality.natural, character.quality.problems


def test_too_few_steps_behind_are_refused_with_the_steps_the_turn_takes(everything: ModelSet) -> None:
    refusal = r"turning toward the place on the spot takes \d of the 4 steps"
    with pytest.raises(CommandError, match=refusal) as info:
        play("walk four steps to A", everything, {"A": BEHIND})
    assert info.value.offset == 0 and "at least" in info.value.message


def test_n_steps_behind_in_chinese_give_the_identical_plan_and_motion(everything: ModelSet) -> None:
    a = play("walk eight steps to A", everything, {"A": BEHIND})
    b = play("走八步到达点A", everything, {"A": BEHIND})
    assert a.plan == b.plan
    ma, mb = a.characters[0].motion, b.characters[0].motion
    assert np.array_equal(ma.root_pos, mb.root_pos) and np.array_equal(ma.rotations, mb.rotations)
