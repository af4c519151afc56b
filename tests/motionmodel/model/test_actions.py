"""Action models on the real Bandai takes: units standing to standing, few-take models, gaits."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.cli import main
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.errors import ModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.action_units import action_units, standing_units
from motionmodel.model.actions import split_name, start_units, train_action
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import load_model

GESTURES = {
    "wave": "misc/wave/dataset-2_wave-*.bvh",
    "raise_hand": "misc/raise-hand/*.bvh",
    "bow": "misc/bow/*.bvh",
    "guide": "misc/guide/*.bvh",
    "respond": "misc/respond/*.bvh",
    "call": "misc/call/*.bvh",
    "bye": "misc/wave/dataset-1_bye*.bvh",
    "slash": "misc/slash/*.bvh",
    "kick": "misc/kick/*.bvh",
    "punch": "misc/punch/dataset-1_*.bvh",
}


def pelvis_speed_at_ends(motion: Motion) -> tuple[float, float]:
    """m/s over the first and the last three frame steps."""
    pos, _ = ops.pelvis_transforms(motion)
    v = np.linalg.norm(np.diff(pos[:, [0, 2]], axis=0), axis=1) * motion.fps
    return float(v[:3].mean()), float(v[-3:].mean())


def stands_at_both_ends(motion: Motion) -> bool:
    pose = standing_pose(body_tracks(motion))
    return bool(pose[0] and pose[-1])


@pytest.mark.parametrize("action", sorted(GESTURES))
def test_every_gesture_unit_starts_and_ends_standing(action: str, mocap_dir: Path) -> None:
    clips = [read_bvh(f) for f in sorted(mocap_dir.glob(GESTURES[action]))]
    units = action_units(clips, action)
    assert units
    for u in units:
        (motion,) = u.motions
        # The punches and the kick hold a guard (hands up) throughout: their units open and
        # close at their stillest frames instead, the pelvis still all the same.
        assert stands_at_both_ends(motion) == (action not in ("punch", "kick")), (u.source, u.start)
        assert max(pelvis_speed_at_ends(motion)) < 0.3, u.source
        assert u.labels[0] == "stand_before" and u.labels[-1] == "stand_after"


def test_a_wave_aligns_on_the_hand_going_up_and_down_and_a_punch_on_its_sides_strikes(
    mocap_dir: Path,
) -> None:
    waves = [read_bvh(f) for f in sorted(mocap_dir.glob("misc/wave/dataset-2_wave-right-hand_*.bvh"))]
    units = action_units(waves, "wave", side="right")
    assert len(units) == len(waves) == 10
    assert {u.labels for u in units} == {("stand_before", "hand_up", "hand_down", "stand_after")}
    punches = [read_bvh(f) for f in sorted(mocap_dir.glob("misc/punch/dataset-1_*.bvh"))]
    # Take 001 punches with the left hand, take 002 with the right (counted on plots, see
    # test_semantic_keyframes): each side's model gets its own take only.
    (left,) = action_units(punches, "punch", side="left")
    (right,) = action_units(punches, "punch", side="right")
    assert (left.source, right.source) == ("dataset-1_punch_normal_001", "dataset-1_punch_normal_002")
    assert left.labels.count("punch_strike") >= 4 and right.labels.count("punch_strike") >= 4
    with pytest.raises(ModelError, match="none of the 6 takes given shows a right wave"):
        action_units([read_bvh(f) for f in sorted(mocap_dir.glob("misc/bow/*.bvh"))], "wave", side="right")


def test_standing_and_start_units_come_from_still_frames(
    action_takes: dict[str, list[Motion]], walk_clips: list[Motion]
) -> None:
    stands = standing_units(action_takes["stand"])
    assert len(stands) >= 5
    assert all(u.n_frames >= 30 and stands_at_both_ends(u.motions[0]) for u in stands)
    # Of the 34 walks of walk/bandai2 (and of every Bandai walk and run here) only walk_normal_001
    # opens standing still; the others start mid-stride (double support has the standing pose,
    # not its stillness).
    (start,) = start_units(walk_clips, "walk")
    assert start.source == "dataset-2_walk_normal_001"
    assert start.labels[0] == "stand_before" and start.labels[-1] == "left_foot_strike"
    assert pelvis_speed_at_ends(start.motions[0])[0] < 0.1


def test_one_take_gives_a_model_that_plays_and_time_scales_it_and_says_how_few(
    action_models: dict[str, DeformableModel],
) -> None:
    respond = action_models["respond"]
    assert (respond.m, respond.n, respond.split_frame) == (0, 1, None)
    assert respond.info["few_takes"] and "only 1 unit(s) from 1 take(s)" in respond.info["note"]
    played = generate(respond)
    assert played.quality is not None and played.quality.natural
    assert played.motions[0].n_frames == respond.n_ref
    longer = generate(respond, duration=1.15 * respond.duration())
    assert abs(longer.motions[0].duration - 1.15 * respond.duration()) < 0.05
    assert longer.quality is not None and longer.quality.natural
    assert not action_models["wave_right"].info["few_takes"]
    assert action_models["wave_right"].info["units"] == 10


@pytest.mark.parametrize("name", ["wave_right", "wave_left", "wave_both", "raise_hand_right", "bow", "stand"])
def test_gesture_models_play_natural_motion_from_standing_to_standing(
    name: str, action_models: dict[str, DeformableModel]
) -> None:
    model = action_models[name]
    for count in (1, 2):
        result = generate(model, cycles=count)
        assert result.quality is not None and result.quality.natural, result.quality.problems
        (motion,) = result.motions
        assert stands_at_both_ends(motion)
        assert max(pelvis_speed_at_ends(motion)) < 0.3


def travel_angle_deg(motion: Motion, forward_axis: np.ndarray) -> float:
    """Direction of the pelvis's travel from its median heading, degrees, positive to the left."""
    pos, quat = ops.pelvis_transforms(motion)
    yaw = float(np.median(np.unwrap(heading_angles(quat, forward_axis))))
    moved = pos[-1, [0, 2]] - pos[0, [0, 2]]
    forward, left = np.array([np.sin(yaw), np.cos(yaw)]), np.array([np.cos(yaw), -np.sin(yaw)])
    return float(np.degrees(np.arctan2(moved @ left, moved @ forward)))


def test_the_gaits_of_the_vocabulary_train_as_cycles_and_move_their_way(mocap_dir: Path) -> None:
    # Measured: walk-back travels at 177-179 degrees from the pelvis's heading; walk-left and
    # walk-right at 21-30 and -13 to -25 degrees (their pelvis faces along the travel more than
    # across it). Each model travels its takes' way.
    folder = mocap_dir / "walk" / "bandai1_directions"
    for name, pattern in (
        ("walk_backward", "*walk-back_*"),
        ("sidestep_left", "*walk-left_*"),
        ("sidestep_right", "*walk-right_*"),
    ):
        takes = [read_bvh(f) for f in sorted(folder.glob(pattern))]
        model = train_action(takes, name)
        assert model.split_frame is not None and model.info["units"] >= 20
        (motion,) = generate(model, steps=4).motions
        assert measure(motion).step_count == 4
        axis = model.layout.characters[0].forward_axis
        seen = np.median([np.cos(np.radians(travel_angle_deg(t, axis))) for t in takes])
        wanted = np.degrees(np.arccos(seen))
        got = travel_angle_deg(motion, axis)
        if name == "walk_backward":
            assert abs(got) > 150.0, got
        else:
            assert np.sign(got) == (1.0 if name == "sidestep_left" else -1.0)
            assert abs(abs(got) - wanted) < 20.0, (name, got, wanted)


def test_the_cli_trains_any_action_and_refuses_one_without_takes(mocap_dir: Path, tmp_path: Path) -> None:
    out, report = tmp_path / "respond.npz", tmp_path / "respond.json"
    files = [str(f) for f in sorted(mocap_dir.glob("misc/respond/*.bvh"))]
    assert main(["train", "--action", "respond", *files, "-o", str(out), "--report", str(report)]) == 0
    assert load_model(out).action == "respond"
    data = json.loads(report.read_text())
    assert (data["units"], data["takes"], data["few_takes"]) == (1, 1, True)
    with pytest.raises(SystemExit):
        main(["train", "--action", "wave_up", *files, "-o", str(out)])
    assert split_name("raise_hand_both") == ("raise_hand", "both")
    assert split_name("walk_backward") == ("walk_backward", None)
