""" "Wave for N seconds" on the real wave models: raise, stroke cycles, lowering, to the frame."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.semantic_keyframes import (
    body_tracks,
    hand_raises,
    semantic_keyframes,
    standing_pose,
)
from motionmodel.errors import CommandError
from motionmodel.model.generate import generate
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.wave_cycles import stroke_frames


def play(
    script: str, models: ModelSet, points: dict[str, tuple[float, float]] | None = None
) -> PlannedMotion:
    points = points or {}
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


@pytest.mark.parametrize(
    ("script", "seconds", "side"),
    [
        ("wave for 3 seconds", 3.0, "right"),
        ("wave for 2.5 seconds", 2.5, "right"),
        ("wave with the left hand for 4 seconds", 4.0, "left"),
        ("wave with both hands for 5 seconds", 5.0, "both"),
        ("wave for 8 seconds", 8.0, "right"),
        ("wave for 20 seconds", 20.0, "right"),
    ],
)
def test_a_wave_lasts_its_duration_to_a_frame_with_more_strokes_the_longer_it_is(
    script: str, seconds: float, side: str, everything: ModelSet
) -> None:
    (character,) = play(script, everything).characters
    motion = character.motion
    assert abs(motion.duration - seconds) <= 1.0 / motion.fps
    tracks = body_tracks(motion)
    pose = standing_pose(tracks)
    assert pose[0] and pose[-1]
    assert side in {r.side for r in hand_raises(tracks)}
    # As many strokes per second as the model's own wave has (0.73 s apart one-handed, 0.5 both).
    model = everything[f"wave_{side}"]
    own = generate(model).motions[0]
    expected = len(stroke_frames(own, "wave")) * seconds / own.duration
    assert abs(len(stroke_frames(motion, "wave")) - expected) <= 2.5
    assert character.quality is not None and character.quality.natural, character.quality.problems
    (entry,) = character.timeline
    assert (entry.start_frame, entry.end_frame) == (0, motion.n_frames - 1)


def test_a_wave_too_short_is_refused_with_the_range(everything: ModelSet) -> None:
    with pytest.raises(CommandError, match=r"a wave_right here lasts 2\.\d to \d+\.\d s") as info:
        play("wave for 2 seconds", everything)
    assert info.value.offset == 0


def test_the_chinese_wave_for_three_seconds_is_the_identical_motion(everything: ModelSet) -> None:
    en, zh = play("wave for 3 seconds", everything), play("挥手3秒", everything)
    assert en.plan == zh.plan
    a, b = en.characters[0].motion, zh.characters[0].motion
    assert np.array_equal(a.root_pos, b.root_pos) and np.array_equal(a.rotations, b.rotations)


def test_bow_twice_and_a_wave_then_a_bow_stand_at_every_join(everything: ModelSet) -> None:
    (character,) = play("wave for 8 seconds, then bow twice", everything).characters
    assert [e.action for e in character.timeline] == ["wave", "bow"]
    assert all(e.quality is not None and e.quality.natural for e in character.timeline)
    events = semantic_keyframes(character.motion, "bow")
    assert sum(e.label == "bow_deepest" for e in events) == 2
    pose = standing_pose(body_tracks(character.motion))
    assert pose[0] and pose[-1] and pose[character.timeline[1].start_frame]
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)


def test_a_wave_for_a_duration_after_a_walk_is_judged_apart_from_its_join(everything: ModelSet) -> None:
    (character,) = play("walk to A, then wave for 3 seconds", everything, {"A": (0.0, 3.0)}).characters
    wave = character.timeline[1]
    assert (
        wave.action == "wave" and abs((wave.end_frame - wave.start_frame) / character.motion.fps - 3.0) < 0.05
    )
    assert wave.quality is not None and wave.quality.natural, wave.quality.problems
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)
