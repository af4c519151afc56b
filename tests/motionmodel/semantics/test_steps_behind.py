"""Exactly N steps to a place behind: the turn toward it counts among the N (the start turns
as it steps off; without a start model the turn is on the spot)."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.errors import CommandError, ModelError
from motionmodel.semantics import parse
from motionmodel.semantics.planner import CharacterMotion, ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.steps_behind import split_steps

BEHIND = (-0.6, -2.0)


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def assert_n_steps_to(character: CharacterMotion, n: int, place: tuple[float, float]) -> None:
    """Exactly ``n`` plants, the pelvis ends within 2 cm of ``place``, standing at both ends,
    natural over the whole output and at every join, one timeline entry for it all."""
    motion = character.motion
    assert len(foot_plants(detect_contacts(motion))) == n
    (entry,) = character.timeline
    assert entry.steps == n and (entry.start_frame, entry.end_frame) == (0, motion.n_frames - 1)
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - place)) < 0.02
    pose = standing_pose(body_tracks(motion))
    assert pose[0] and pose[-1]
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)
    assert character.quality is not None and character.quality.natural, character.quality.problems


def test_the_split_uses_the_start_only_when_it_leaves_the_gait_a_step_and_refuses_too_few() -> None:
    assert split_steps(9, 4, 2, 1).started == 2
    assert split_steps(9, 4, 2, 1).counted == 3
    assert split_steps(7, 4, 2, 1).started == 0  # 7 - 4 - 2 - 1 leaves the gait none
    assert split_steps(6, 4, None, 1).counted == 2
    with pytest.raises(ModelError, match="takes 4 of the 5 steps and stopping 1: at least 6 steps"):
        split_steps(5, 4, 2, 1)


def test_a_start_that_turns_always_plays_and_refuses_fewer_steps_than_it_and_a_step_and_the_stop() -> None:
    split = split_steps(4, 0, 2, 1, start_turns=True)
    assert (split.started, split.counted) == (2, 2)
    with pytest.raises(
        ModelError, match="turning toward the place, takes 2 of the 3 steps and stopping 1: at least 4"
    ):
        split_steps(3, 0, 2, 1, start_turns=True)
    with pytest.raises(ModelError, match="needs the gait's start model"):
        split_steps(8, 0, None, 1, start_turns=True)


@pytest.mark.parametrize(
    ("n", "place"), [(4, BEHIND), (8, BEHIND), (4, (1.5, 0.0)), (4, (0.0, -1.5)), (5, (-1.5, -1.5))]
)
def test_n_steps_behind_turn_as_the_walk_starts_end_at_a_and_start_and_end_standing(
    n: int, place: tuple[float, float], everything: ModelSet
) -> None:
    (character,) = play(f"walk {n} steps to A", everything, {"A": place}).characters
    assert_n_steps_to(character, n, place)
    assert character.ends == "start"
    assert character.joins[0].before == "start to walk"


def test_too_few_steps_behind_are_refused_with_the_steps_the_turning_start_takes(
    everything: ModelSet,
) -> None:
    # Three steps step round on the standing foot and close: 2 m is beyond them.
    with pytest.raises(CommandError, match=r"3 steps reach \d\.\d\d-\d\.\d\d m toward this place") as info:
        play("walk three steps to A", everything, {"A": BEHIND})
    assert info.value.offset == 0
    with pytest.raises(CommandError, match=r"2 steps reach \d\.\d\d-\d\.\d\d m toward this place"):
        play("walk two steps to A", everything, {"A": BEHIND})


def test_without_a_start_model_the_turn_is_on_the_spot_and_its_landings_count(everything: ModelSet) -> None:
    models = ModelSet.of([m for m in everything.models.values() if m.action != "walk_start"])
    (character,) = play("walk eight steps to A", models, {"A": BEHIND}).characters
    assert_n_steps_to(character, 8, BEHIND)
    assert character.joins[0].before == "turn toward A: turning toward the place"


def test_n_steps_behind_in_chinese_give_the_identical_plan_and_motion(everything: ModelSet) -> None:
    a = play("walk four steps to A", everything, {"A": BEHIND})
    b = play("走四步到达点A", everything, {"A": BEHIND})
    assert a.plan == b.plan
    ma, mb = a.characters[0].motion, b.characters[0].motion
    assert np.array_equal(ma.root_pos, mb.root_pos) and np.array_equal(ma.rotations, mb.rotations)


def test_n_steps_behind_then_a_gesture_count_the_walks_own_steps(everything: ModelSet) -> None:
    (character,) = play(
        "walk four steps to A, then wave with the right hand", everything, {"A": BEHIND}
    ).characters
    walk, wave = character.timeline
    assert wave.label == "wave with the right hand"
    assert walk.steps == 4 and walk.start_frame == 0
    assert len(foot_plants(detect_contacts(character.motion[: walk.end_frame + 1]))) == 4
    pelvis, _ = ops.pelvis_transforms(character.motion)
    assert np.hypot(*(pelvis[walk.end_frame, [0, 2]] - BEHIND)) < 0.02
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)
