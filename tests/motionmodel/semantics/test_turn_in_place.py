"""Turning on the spot on real data: the guide take's pivot, mirrored and scaled to any angle."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.mirror_same_skeleton import mirrored_same_skeleton
from motionmodel.io.bvh import read_bvh
from motionmodel.model.turn_units import pelvis_headings_deg, turn_spans
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.turn_in_place import pivot_plan
from tests.motionmodel.semantics.turning import peak_yaw_rate, yaw_deg

GUIDE = "misc/guide/dataset-1_guide_active_001.bvh"


def play(
    script: str, models: ModelSet, points: dict[str, tuple[float, float]] | None = None
) -> PlannedMotion:
    points = points or {}
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def test_the_mirror_on_the_same_skeleton_is_the_mirror_image_and_undoes_itself(mocap_dir: Path) -> None:
    take = read_bvh(mocap_dir / GUIDE)
    mirrored = mirrored_same_skeleton(take)
    assert mirrored.skeleton is take.skeleton
    # ops.mirror reflects the skeleton too; the positions agree up to the skeleton's asymmetry.
    assert np.abs(forward_kinematics(mirrored) - forward_kinematics(ops.mirror(take))).max() < 0.002
    back = mirrored_same_skeleton(mirrored)
    assert np.abs(forward_kinematics(back) - forward_kinematics(take)).max() < 1e-9
    assert np.allclose(np.abs(np.sum(back.rotations * take.rotations, axis=-1)), 1.0)


def test_the_guide_take_holds_one_standing_pivot_each_way_and_its_mirror_the_other(mocap_dir: Path) -> None:
    take = read_bvh(mocap_dir / GUIDE)
    (left,) = turn_spans(take, "left")
    assert turn_spans(take, "right") == []
    yaw = pelvis_headings_deg(take)
    assert 50 < yaw[left[1]] - yaw[left[0]] < 65
    (right,) = turn_spans(mirrored_same_skeleton(take), "right")
    assert right == left


def test_pivot_plan_keeps_the_yaw_scale_within_its_limit() -> None:
    unit = math.radians(57.0)
    assert pivot_plan(math.radians(180.0), unit) == (3, pytest.approx(180.0 / 171.0))
    assert pivot_plan(math.radians(-30.0), unit)[0] == 1
    for degrees in range(1, 181):
        k, s = pivot_plan(math.radians(degrees), unit)
        assert s <= 1.3 and k * s * 57.0 == pytest.approx(degrees)


@pytest.mark.parametrize(
    ("script", "degrees"),
    [
        ("turn left", 90.0),
        ("turn right", -90.0),
        ("turn around", 180.0),
        ("turn right 135 degrees", -135.0),
        ("turn left 30 degrees", 30.0),
        ("turn right 10 degrees", -10.0),
    ],
)
def test_a_turn_on_the_spot_faces_the_new_way_standing_and_naturally(
    script: str, degrees: float, everything: ModelSet, mocap_dir: Path
) -> None:
    (character,) = play(script, everything).characters
    motion = character.motion
    model = everything["turn_left"]
    yaw = yaw_deg(motion, model)
    assert abs(yaw[-1] - yaw[0] - degrees) < 3.0
    pose = standing_pose(body_tracks(motion))
    assert pose[0] and pose[-1]
    assert body_tracks(motion).max_speed[-1] < 0.5
    assert character.quality is not None and character.quality.natural, character.quality.problems
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.frame, j.quality.problems)
    (entry,) = character.timeline
    assert (entry.action, entry.start_frame, entry.end_frame) == ("turn", 0, motion.n_frames - 1)
    # Stays on the spot: the take's pivot drifts 0.27 m; three of them about half a metre.
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - pelvis[0, [0, 2]])) < 0.6
    # It turns no faster than the take turns, times sqrt(1.3) for a pivot scaled up.
    take = read_bvh(mocap_dir / GUIDE)
    assert peak_yaw_rate(motion, model) <= math.sqrt(1.3) * peak_yaw_rate(take, model) * 1.05


def test_face_b_after_a_bow_turns_toward_b_and_every_join_is_natural(everything: ModelSet) -> None:
    points = {"B": (-2.0, 0.5)}
    (character,) = play("bow, then face B, then wave", everything, points).characters
    assert [e.label for e in character.timeline] == ["bow", "turn toward B", "wave"]
    turn = character.timeline[1]
    pelvis, _ = ops.pelvis_transforms(character.motion)
    at = pelvis[turn.end_frame, [0, 2]]
    toward = math.degrees(math.atan2(points["B"][0] - at[0], points["B"][1] - at[1]))
    yaw = yaw_deg(character.motion, everything["turn_left"])
    assert abs(math.remainder(yaw[turn.end_frame] - toward, 360.0)) < 3.0
    pose = standing_pose(body_tracks(character.motion))
    assert pose[0] and pose[-1] and pose[turn.start_frame]
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)


def test_walk_to_a_behind_turns_toward_it_as_it_starts_and_ends_at_a(everything: ModelSet) -> None:
    a = (0.0, -3.0)
    (character,) = play("walk to A", everything, {"A": a}).characters
    (entry,) = character.timeline
    assert (entry.start_frame, entry.end_frame) == (0, character.motion.n_frames - 1)
    # The start turns toward A as it steps off (``turning_start``), not a turn on the spot first.
    assert character.joins[0].before == "start to walk"
    pelvis, _ = ops.pelvis_transforms(character.motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    pose = standing_pose(body_tracks(character.motion))
    assert pose[0] and pose[-1]
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)


@pytest.mark.parametrize(("en", "zh"), [("turn left", "向左转"), ("bow, then turn left", "鞠躬，然后向左转")])
def test_english_and_chinese_turns_give_the_identical_plan_and_motion(
    en: str, zh: str, everything: ModelSet
) -> None:
    a, b = play(en, everything), play(zh, everything)
    assert a.plan == b.plan
    ma, mb = a.characters[0].motion, b.characters[0].motion
    assert np.array_equal(ma.root_pos, mb.root_pos) and np.array_equal(ma.rotations, mb.rotations)


def test_the_cli_trains_a_turn_model_from_the_guide_takes(mocap_dir: Path, tmp_path: Path) -> None:
    from motionmodel.cli import main
    from motionmodel.model.storage import load_model

    out = tmp_path / "turn_right.npz"
    files = [str(p) for p in sorted((mocap_dir / "misc" / "guide").glob("dataset-1_guide_*.bvh"))]
    assert main(["train", "--action", "turn_right", *files, "-o", str(out)]) == 0
    model = load_model(out)
    assert model.action == "turn_right" and model.info["few_takes"]
    assert model.info["takes"] == 1  # the guide take's mirror image
