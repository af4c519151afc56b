""" "Walk two steps to A" from standing to standing on real models: the start's first step and the stop."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.errors import ModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.two_steps import first_step_to, two_steps_reach
from tests.motionmodel.semantics.turning import peak_yaw_rate, yaw_deg


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


@pytest.mark.parametrize("a", [(0.0, 0.65), (0.3, 0.45), (-0.3, 0.6), (0.0, 0.5), (0.0, 0.8)])
def test_two_steps_start_and_end_standing_with_two_strikes_and_end_at_a(
    a: tuple[float, float], everything: ModelSet
) -> None:
    (character,) = play("walk two steps to A", everything, {"A": a}).characters
    motion = character.motion
    assert measure(motion).step_count == 2
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    tracks = body_tracks(motion)
    assert standing_pose(tracks)[0] and standing_pose(tracks)[-1]
    assert tracks.max_speed[-1] < 0.5
    (entry,) = character.timeline
    assert (entry.steps, entry.start_frame, entry.end_frame) == (2, 0, motion.n_frames - 1)
    assert entry.quality is not None and entry.quality.natural, entry.quality.problems
    (join,) = character.joins
    assert (join.before, join.after) == ("walk two steps to A", "stand")
    assert join.quality is not None and join.quality.natural, join.quality.problems
    # Not the report's own measure: no frame step slides a foot more than the walk takes do.
    assert measure(motion).skating_ratio <= 0.02


@pytest.mark.parametrize(
    ("english", "chinese", "a"),
    [
        ("walk two steps to A", "走两步到达点A", (0.0, 0.65)),
        ("walk one step to A", "走一步到达点A", (0.0, 0.62)),
    ],
)
def test_two_steps_in_chinese_give_the_identical_plan_and_motion(
    english: str, chinese: str, a: tuple[float, float], everything: ModelSet
) -> None:
    points = {"A": a}
    en, zh = play(english, everything, points), play(chinese, everything, points)
    assert en.plan == zh.plan
    a, b = en.characters[0].motion, zh.characters[0].motion
    assert np.array_equal(a.root_pos, b.root_pos) and np.array_equal(a.rotations, b.rotations)


def test_the_first_step_refuses_a_place_out_of_its_reach_with_the_range(everything: ModelSet) -> None:
    lo, hi = two_steps_reach(everything["walk_start"])
    assert 0.3 < lo < hi < 1.0
    with pytest.raises(ModelError, match=rf"two steps from standing end {lo:.2f} to {hi:.2f} m"):
        first_step_to(everything["walk_start"], (0.0, 0.0), (0.0, hi + 0.1))


@pytest.mark.parametrize("a", [(0.5, 0.5), (-0.5, 0.5)])
def test_two_steps_off_the_heading_turn_through_the_step_not_at_its_first_frame(
    a: tuple[float, float], everything: ModelSet, mocap_dir: Path
) -> None:
    (character,) = play("walk two steps to A", everything, {"A": a}).characters
    yaw = yaw_deg(character.motion, everything["walk"])
    assert abs(yaw[0]) < 1.0  # faces the way it stood (0 degrees), not 45 degrees off
    assert abs(yaw[-1] - np.degrees(np.arctan2(*a))) < 10.0
    # No faster than the turning walks turn (walk/bandai2_turns, 59-314 degrees/s here).
    turns = [read_bvh(p) for p in sorted((mocap_dir / "walk" / "bandai2_turns").glob("*.bvh"))]
    fastest = max(peak_yaw_rate(t, everything["walk"]) for t in turns)
    assert 0.0 < peak_yaw_rate(character.motion, everything["walk"]) <= fastest
