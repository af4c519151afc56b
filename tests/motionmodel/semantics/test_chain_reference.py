"""What a chain of gestures (and a join between two) is judged against: each action's own takes."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionmodel.analysis.quality import QualityReference
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics import parse
from motionmodel.semantics.chain_reference import GroupedReference, chain_reference
from motionmodel.semantics.planner import ModelSet, plan_motion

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
