"""Plans with gestures on real models: sides, repetitions, durations, chains and their joins."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.analysis.semantic_keyframes import body_tracks, bows, hand_raises, standing_pose
from motionmodel.cli import main
from motionmodel.core import ops
from motionmodel.errors import CommandError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.storage import save_model
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion

CHAIN_EN = "walk to A, then wave with the right hand, then run to B, then bow"
CHAIN_ZH = "走到A点，然后用右手挥手，然后跑到B点，然后鞠躬"
POINTS = {"A": (0.0, 3.0), "B": (4.0, 9.0)}


def play(
    script: str, models: ModelSet, points: dict[str, tuple[float, float]] | None = None
) -> PlannedMotion:
    points = points or {}
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def test_the_side_picks_the_model_and_a_wave_without_one_is_right_handed(everything: ModelSet) -> None:
    for script, raised in (
        ("wave with the right hand", "right"),
        ("wave with the left hand", "left"),
        ("wave with both hands", "both"),
        ("wave", "right"),
    ):
        (character,) = play(script, everything).characters
        assert character.quality is not None and character.quality.natural, character.quality.problems
        sides = {k.side for k in hand_raises(body_tracks(character.motion))}
        assert raised in sides, (script, sides)
        if raised != "both":
            assert ({"left", "right"} - {raised}).isdisjoint(sides), (script, sides)


def test_bow_twice_bows_twice_and_stands_between_and_at_both_ends(everything: ModelSet) -> None:
    (once,) = play("bow", everything).characters
    (twice,) = play("bow twice", everything).characters
    assert len(bows(body_tracks(once.motion))) == 1
    assert len(bows(body_tracks(twice.motion))) == 2
    # Two units share their joining frame; the chain rounds to whole frames once.
    assert abs(twice.motion.n_frames - (2 * once.motion.n_frames - 1)) <= 1
    pose = standing_pose(body_tracks(twice.motion))
    assert pose[0] and pose[-1] and pose[once.motion.n_frames - 1]
    assert twice.quality is not None and twice.quality.natural


def test_a_duration_chains_and_time_scales_units_and_an_unreachable_one_says_how_long_one_lasts(
    everything: ModelSet,
) -> None:
    (character,) = play("bow for 8 seconds", everything).characters
    assert abs(character.motion.duration - 8.0) < 0.05
    assert character.quality is not None and character.quality.natural
    # One bow lasts 3.7 s from standing to standing here: 1 s is not a bow.
    with pytest.raises(CommandError, match=r"one bow lasts \d\.\d s here") as info:
        play("bow for 1 second", everything)
    assert info.value.offset == 0


def test_the_chained_script_plays_every_segment_in_order_ends_at_b_and_is_natural_at_every_join(
    everything: ModelSet,
) -> None:
    result = play(CHAIN_EN, everything, POINTS)
    (character,) = result.characters
    timeline = character.timeline
    assert [(e.label, e.action) for e in timeline] == [
        ("walk to A", "walk"),
        ("wave with the right hand", "wave"),
        ("run to B", "run"),
        ("bow", "bow"),
    ]
    assert timeline[0].start_frame == 0 and timeline[-1].end_frame == character.motion.n_frames - 1
    for before, after in itertools.pairwise(timeline):
        assert after.start_frame == before.end_frame
        assert after.end_frame > after.start_frame
    pos, _ = ops.pelvis_transforms(character.motion)
    run_end = timeline[2].end_frame
    assert np.hypot(*(pos[run_end, [0, 2]] - POINTS["B"])) < 0.02
    # The bow is done where the run ended: the pelvis stays within a step of B.
    assert np.hypot(*(pos[-1, [0, 2]] - POINTS["B"])) < 0.3
    assert all(e.quality is not None and e.quality.natural for e in timeline)
    # It starts to walk from standing; the walk stops (its closing step onto the idle) before
    # the wave, and the run walks its last two steps and stops before the bow.
    assert [(j.before, j.after) for j in character.joins] == [
        ("start to walk", "walk to A"),
        ("walk to A", "stand"),
        ("stand", "wave with the right hand"),
        ("wave with the right hand", "run to B"),
        ("run to B", "run to B: walking the last steps"),
        ("run to B: walking the last steps", "stand"),
        ("stand", "bow"),
    ]
    assert {e.start_frame for e in timeline[1:]} <= {j.frame for j in character.joins}
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)
    pose = standing_pose(body_tracks(character.motion))
    assert pose[0] and pose[-1]


def test_the_chinese_chain_gives_the_identical_motion(everything: ModelSet) -> None:
    en, zh = play(CHAIN_EN, everything, POINTS), play(CHAIN_ZH, everything, POINTS)
    assert en.plan == zh.plan
    a, b = en.characters[0].motion, zh.characters[0].motion
    assert np.array_equal(a.root_pos, b.root_pos) and np.array_equal(a.rotations, b.rotations)


def test_a_gesture_needs_its_model_and_happens_where_the_character_stands(everything: ModelSet) -> None:
    script = "walk to A, then wave at B"
    with pytest.raises(CommandError, match="walk there first") as info:
        play(script, everything, POINTS)
    assert info.value.offset == script.index("wave")
    gaits_and_bow = ModelSet({k: everything[k] for k in ("walk", "run", "bow")})
    with pytest.raises(CommandError, match="no 'wave' model"):
        play("wave", gaits_and_bow)
    right_only = ModelSet({k: everything[k] for k in ("walk", "wave_right")})
    with pytest.raises(CommandError, match="no 'wave' with the left hand; it has sides \\('right',\\)"):
        play("wave with the left hand", right_only)


def test_turning_after_a_gesture_needs_turn_models(everything: ModelSet) -> None:
    script = "bow, then turn left"
    no_turns = ModelSet({k: v for k, v in everything.models.items() if not k.startswith("turn_")})
    with pytest.raises(CommandError, match="turning on the spot needs turn_left and turn_right") as info:
        play(script, no_turns)
    assert info.value.offset == script.index("turn")
    # A turn that comes first still sets the start heading.
    (character,) = play("face B, then bow", no_turns, POINTS).characters
    assert character.quality is not None and character.quality.natural


@pytest.mark.parametrize(
    ("script", "point", "steps", "opening"),
    [
        ("walk three steps to A", (0.0, 1.0), 3, "stand"),
        ("walk four steps to A", (1.0, 1.0), 4, "stand"),
        ("walk six steps to A", (0.0, 3.6), 6, "start to walk"),
        ("walk to A", (2.0, 4.0), None, "start to walk"),
        ("run to A", (4.0, 9.0), None, "stand"),
    ],
)
def test_a_gait_begins_and_ends_standing_with_its_steps_and_end_point_kept(
    script: str, point: tuple[float, float], steps: int | None, opening: str, everything: ModelSet
) -> None:
    (character,) = play(script, everything, {"A": point}).characters
    motion = character.motion
    tracks = body_tracks(motion)
    assert standing_pose(tracks)[0] and standing_pose(tracks)[-1]
    assert tracks.max_speed[-1] < 0.5
    # The closing's step (the trailing foot brought beside the other) is one of the N.
    assert measure(motion).step_count == character.timeline[0].steps
    if steps is not None:
        assert character.timeline[0].steps == steps
    pos, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pos[-1, [0, 2]] - point)) < 0.02
    assert character.joins[0].before == opening and character.joins[-1].after == "stand"
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)


def test_two_steps_beyond_the_starts_reach_are_refused_not_played_mid_stride(everything: ModelSet) -> None:
    # Two steps to 1.2 m: from and to mid-stride they got there, but never standing (steps_reach).
    with pytest.raises(CommandError, match=r"2 steps reach 0\.\d\d-0\.\d\d m .*this place is 1\.20 m away"):
        play("walk two steps to A", everything, {"A": (0.0, 1.2)})


def test_the_cli_acts_out_the_chain_from_model_files_and_reports_every_join(
    everything: ModelSet, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = []
    for name in ("walk", "run", "wave_right", "bow", "stand", "walk_start"):
        files.append(str(tmp_path / f"{name}.npz"))
        save_model(everything[name], files[-1])
    out = tmp_path / "chain.bvh"
    args = ["do", *files, CHAIN_ZH, "--point", "A=0,3", "--point", "B=4,9", "-o", str(out)]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed.count("join at frame") == 7
    assert "wave with the right hand -> run to B" in printed
    # A walk, a wave, a run and a bow have no one speed to judge the whole by: no verdict on it.
    assert "the whole motion: not judged as one" in printed and "NOT natural" not in printed
    assert read_bvh(out).n_frames == play(CHAIN_EN, everything, POINTS).characters[0].motion.n_frames
