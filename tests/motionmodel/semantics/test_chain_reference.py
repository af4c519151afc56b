"""What a chain of gestures (and a join between two) is judged against: each action's own takes."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionmodel.analysis.quality import QualityReference, quality_report
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics import parse
from motionmodel.semantics.chain_reference import (
    GroupedReference,
    JoinReference,
    chain_reference,
    join_reference,
)
from motionmodel.semantics.planner import CharacterMotion, ModelSet, plan_motion

FEW_WAVES = "misc/wave/dataset-2_wave-right-hand_normal_00[1-3].bvh"
SCRIPT = "wave for 3 seconds, then bow"


@pytest.fixture(scope="module")
def few_waves(mocap_dir: Path) -> DeformableModel:
    return train_action([read_bvh(p) for p in sorted(mocap_dir.glob(FEW_WAVES))], "wave_right")


def test_gaits_stay_pooled_by_speed(walk_model: DeformableModel, run_model: DeformableModel) -> None:
    ref = chain_reference([walk_model, run_model])
    assert type(ref) is QualityReference
    assert walk_model.quality_reference is not None and run_model.quality_reference is not None
    assert ref is not None and len(ref.takes) == len(walk_model.quality_reference.takes) + len(
        run_model.quality_reference.takes
    )


def test_pooled_gesture_takes_compare_a_wave_with_bows_only_and_grouped_ones_with_both(
    few_waves: DeformableModel, action_models: dict[str, DeformableModel]
) -> None:
    bow = action_models["bow"]
    assert few_waves.quality_reference is not None and bow.quality_reference is not None
    pooled = QualityReference((*few_waves.quality_reference.takes, *bow.quality_reference.takes))
    grouped = chain_reference([few_waves, bow])
    assert isinstance(grouped, GroupedReference)
    # At the chain's 0.04 m/s the pooled takes nearest in speed are the bows' (they sway more).
    speed = 0.04
    assert pooled.matched_accel(speed) == bow.quality_reference.matched_accel(speed)
    wave_bar = few_waves.quality_reference.matched_accel(speed)
    assert grouped.matched_accel(speed)[1] == max(wave_bar[1], bow.quality_reference.matched_accel(speed)[1])
    assert grouped.skating_limit == pooled.skating_limit and grouped.median_accel == pooled.median_accel


def test_a_wave_for_three_seconds_then_a_bow_plays_and_every_part_is_natural(
    action_models: dict[str, DeformableModel],
) -> None:
    # Refused before the grouping: the whole output's joints read 1.75x the bows nearest its speed.
    models = ModelSet.of([action_models["wave_right"], action_models["bow"]])
    (character,) = plan_motion(parse(SCRIPT, actions=models.playable), models).characters
    assert [e.action for e in character.timeline] == ["wave", "bow"]
    for entry in character.timeline:
        assert entry.quality is not None and entry.quality.natural, (entry.label, entry.quality.problems)
    (join,) = character.joins
    assert join.quality is not None and join.quality.natural, join.quality.problems
    assert character.quality is not None and character.quality.natural


def _wave_then_bow(models: ModelSet) -> CharacterMotion:
    (character,) = plan_motion(parse(SCRIPT, actions=models.playable), models).characters
    return character


def test_with_three_wave_takes_the_join_is_held_to_the_bows_at_the_bows_speed(
    few_waves: DeformableModel, action_models: dict[str, DeformableModel]
) -> None:
    # Refused before: the join window's mean speed matched the calmest bows (bar 0.65 m/s2)
    # while the bow's own pelvis (0.91, its segment at 0.30x) came from a livelier one.
    character = _wave_then_bow(ModelSet.of([few_waves, action_models["bow"]]))
    (join,) = character.joins
    assert join.quality is not None and join.quality.natural, join.quality.problems
    bow_segment = character.timeline[1].quality
    assert bow_segment is not None and bow_segment.natural
    # Never a lower bar than the window's speed alone gives.
    frame = join.frame
    half = round(1.0 * character.motion.fps)
    window = character.motion[frame - half : frame + half + 1]
    ref = join_reference(few_waves, action_models["bow"], window, half)
    assert isinstance(ref, JoinReference)
    assert len(ref.standing_bars) == 2  # the wave's and the bow's, each at its own speed
    base = chain_reference([few_waves, action_models["bow"]])
    assert base is not None
    assert ref.matched_accel(join.quality.speed_mps) >= base.matched_accel(join.quality.speed_mps)


def test_a_jump_at_the_join_is_still_refused(
    few_waves: DeformableModel, action_models: dict[str, DeformableModel]
) -> None:
    character = _wave_then_bow(ModelSet.of([few_waves, action_models["bow"]]))
    (join,) = character.joins
    half = round(1.0 * character.motion.fps)
    window = character.motion[join.frame - half : join.frame + half + 1]
    ref = join_reference(few_waves, action_models["bow"], window, half)
    assert ref is not None and quality_report([window], ref).natural
    # The bow starting 10 cm to the side of where the wave stood: a pop a viewer sees.
    root = window.root_pos.copy()
    root[half + 1 :, 0] += 0.10
    jumped = window.with_arrays(root_pos=root)
    report = quality_report([jumped], join_reference(few_waves, action_models["bow"], jumped, half))
    assert not report.natural and "pelvis acceleration" in " ".join(report.problems)


def test_only_the_sides_done_standing_bring_their_own_bar(
    few_waves: DeformableModel, walk_model: DeformableModel, action_models: dict[str, DeformableModel]
) -> None:
    # A gait's speed is its pace: a walk side is matched at the window's speed only.
    character = _wave_then_bow(ModelSet.of([few_waves, action_models["bow"]]))
    window = character.motion[:61]
    walk_to_wave = join_reference(walk_model, few_waves, window, 30)
    walk_to_walk = join_reference(walk_model, walk_model, window, 30)
    assert isinstance(walk_to_wave, JoinReference) and len(walk_to_wave.standing_bars) == 1
    assert isinstance(walk_to_walk, JoinReference) and walk_to_walk.standing_bars == ()
