"""Picking up the object at B on real data: the iClone pick-up retargeted onto the Bandai
skeleton, its grasp keyframe, its model, and "pick up the object at B" in English and Chinese
with the hand on B at the grasp, standing at both ends, natural at every join."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import skating_ratio
from motionmodel.analysis.semantic_keyframes import body_tracks, grasps, standing_pose
from motionmodel.cli import main
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.mirror_same_skeleton import mirrored_same_skeleton
from motionmodel.core.motion import Motion
from motionmodel.core.ops import resample
from motionmodel.errors import CommandError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import save_model
from motionmodel.retarget import correspond, retarget
from motionmodel.retarget.check import effector_errors
from motionmodel.retarget.twists import twists_like
from motionmodel.semantics import parse, pickup
from motionmodel.semantics.pickup import grasp_of
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion

PICKUP = "misc/pickup/002_06_iclone.bvh"
WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
REACH_M = 0.05  # the bound on the hand's distance from B at the grasp


@pytest.fixture(scope="module")
def bandai_walk(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / WALK)


@pytest.fixture(scope="module")
def iclone_pickup(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / PICKUP)


@pytest.fixture(scope="module")
def pickup_take(iclone_pickup: Motion, bandai_walk: Motion) -> Motion:
    """The take on the Bandai skeleton at the Bandai rate, twisted as the Bandai takes are."""
    moved = resample(retarget(iclone_pickup, bandai_walk.skeleton), bandai_walk.fps)
    return twists_like(moved, bandai_walk).with_arrays(name="002_06_bandai")


@pytest.fixture(scope="module")
def pickup_models(pickup_take: Motion) -> dict[str, DeformableModel]:
    left = mirrored_same_skeleton(pickup_take)
    return {
        "right": train_action([pickup_take], "pickup"),
        "left": train_action([left.with_arrays(name="002_06_bandai_mirrored")], "pickup_left"),
    }


@pytest.fixture(scope="module")
def models(
    walk_model: DeformableModel,
    action_models: dict[str, DeformableModel],
    pickup_models: dict[str, DeformableModel],
) -> ModelSet:
    return ModelSet.of(
        [walk_model, action_models["stand"], action_models["walk_start"], *pickup_models.values()]
    )


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def hand_at_grasp(motion: Motion, side: str, start: int) -> tuple[int, np.ndarray]:
    """The grasp keyframe (hand lowest) of ``side`` after frame ``start``, and the hand there."""
    found = [g for g in grasps(body_tracks(motion[start:])) if g.side in (side, "both")]
    assert len(found) == 1, found
    frame = start + found[0].frame
    hand = motion.skeleton.index("Hand_R" if side == "right" else "Hand_L")
    return frame, forward_kinematics(motion[frame : frame + 1])[0, hand]


# -- the take on the Bandai skeleton ------------------------------------------------------------


def test_the_retargeted_take_keeps_its_effectors_and_feet_and_the_twists_move_no_joint(
    iclone_pickup: Motion, bandai_walk: Motion
) -> None:
    moved = retarget(iclone_pickup, bandai_walk.skeleton)
    match = correspond(iclone_pickup.skeleton, bandai_walk.skeleton)
    errors = effector_errors(iclone_pickup, moved, match)
    leg = 0.80  # Bandai's leg, metres (retarget/check.py)
    for name in ("left_hand", "right_hand", "head"):
        assert errors[name].max() < 0.02 * leg, name
    assert skating_ratio(moved) <= skating_ratio(iclone_pickup)
    twisted = twists_like(moved, bandai_walk)
    np.testing.assert_allclose(forward_kinematics(twisted), forward_kinematics(moved), atol=1e-9)
    # ... and the standing pose's spine and arms now turn as the Bandai walk's do.
    for name in ("Spine", "Shoulder_R", "UpperArm_R"):
        j = bandai_walk.skeleton.index(name)
        before = abs(float(np.dot(moved.rotations[0, j], bandai_walk.rotations[0, j])))
        after = abs(float(np.dot(twisted.rotations[0, j], bandai_walk.rotations[0, j])))
        assert after > before and after > np.cos(np.radians(45.0) / 2), name


def test_the_take_scoops_six_times_with_the_right_hand(pickup_take: Motion) -> None:
    found = grasps(body_tracks(pickup_take))
    # By hand: the pelvis lowest at 60 fps frames ~72, 240, 396, 564, 732, 888 (test_keyframes).
    by_hand = np.array([72, 240, 396, 564, 732, 888]) / 2
    assert [g.side for g in found] == ["right"] * 6
    assert np.abs(np.array([g.frame for g in found]) - by_hand).max() <= 0.25 * pickup_take.fps
    assert all(g.value < 0.3 for g in found)  # the wrist within 30 cm of the ground


def test_a_bandai_gesture_shows_no_grasp(mocap_dir: Path) -> None:
    for path in (
        "misc/bow/dataset-1_bow_normal_001.bvh",
        "misc/wave/dataset-2_wave-right-hand_normal_001.bvh",
    ):
        assert grasps(body_tracks(read_bvh(mocap_dir / path))) == []


# -- the model -----------------------------------------------------------------------------------


def test_pickup_trains_one_unit_standing_to_standing_with_the_grasp(
    pickup_models: dict[str, DeformableModel],
) -> None:
    model = pickup_models["right"]
    assert model.action == "pick_up"
    assert model.info["few_takes"] and model.info["units"] == 1
    assert [k.label for k in model.keyframes] == ["stand_before", "grasp", "stand_after"]
    played = generate(model)
    assert played.quality is not None and played.quality.natural, played.quality
    motion = played.motions[0]
    pose = standing_pose(body_tracks(motion))
    assert pose[0] and pose[-1]
    assert len([g for g in grasps(body_tracks(motion)) if g.side == "right"]) == 1
    assert skating_ratio(motion) == 0.0
    assert pickup_models["left"].action == "pick_up_left"


# -- the planner ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("where", "place"),
    [
        ("ahead", (0.0, 3.0)),
        ("to the right side", (-3.0, 0.5)),
        ("to the left side", (3.0, 0.5)),
        ("behind", (-2.0, -4.0)),
    ],
)
def test_the_hand_reaches_b_at_the_grasp_and_the_character_stands_at_both_ends(
    models: ModelSet, where: str, place: tuple[float, float]
) -> None:
    (character,) = play("pick up the object at B", models, {"B": place}).characters
    motion = character.motion
    assert [e.action for e in character.timeline] == ["walk", "pick_up"], where
    pickup = character.timeline[-1]
    _, hand = hand_at_grasp(motion, "right", pickup.start_frame)
    height = grasp_of(models["pick_up"]).reach[1]  # a ground point: the take's grasp height
    assert 0.15 < height < 0.3
    target = np.array([place[0], height, place[1]])
    assert np.linalg.norm(hand - target) < REACH_M, (where, hand)
    pose = standing_pose(body_tracks(motion))
    assert pose[0] and pose[-1], where
    assert character.joins and all(j.quality is not None and j.quality.natural for j in character.joins)
    for entry in character.timeline:
        assert entry.quality is not None and entry.quality.natural, (where, entry.label)
        assert entry.quality.skating <= entry.quality.skating_limit
    assert skating_ratio(motion[pickup.start_frame :]) == 0.0


def test_the_reach_blends_in_and_out_without_a_pop(
    models: ModelSet, pickup_take: Motion, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: dict[str, object] = {}
    solve = pickup.reach_object

    def spy(motion: Motion, grasp: pickup.Grasp, frame: int, lo: int, hi: int, target: np.ndarray) -> Motion:
        out = solve(motion, grasp, frame, lo, hi, target)
        seen.update(
            before=motion, after=out, window=pickup.reach_weights(motion.n_frames, frame, motion.fps, lo, hi)
        )
        return out

    monkeypatch.setattr(pickup, "reach_object", spy)
    play("pick up the object at B", models, {"B": (-3.0, 0.5)})
    before, after, window = seen["before"], seen["after"], seen["window"]
    assert isinstance(before, Motion) and isinstance(after, Motion) and isinstance(window, np.ndarray)
    hand = before.skeleton.index("Hand_R")

    def hand_accel(m: Motion) -> np.ndarray:
        p = forward_kinematics(m)[:, hand]
        return np.linalg.norm(np.diff(p, 2, axis=0), axis=-1) * m.fps**2

    inside = np.nonzero(window[1:-1] > 0.0)[0]
    # The reach moved the hand (the walk's stance leaves it a few cm off B) ...
    assert np.abs(forward_kinematics(after) - forward_kinematics(before)).max() > 0.01
    # ... adding under 1 m/s2 to it (a quintic over 0.8 s), its peak within the take's.
    added = hand_accel(after)[inside] - hand_accel(before)[inside]
    assert added.max() < 1.0
    assert hand_accel(after)[inside].max() <= hand_accel(pickup_take).max()


def test_english_and_chinese_give_the_same_plan_and_motion(models: ModelSet) -> None:
    points = {"A": (0.0, 3.0), "B": (2.0, 5.0)}
    plans = [
        parse(s, actions=models.playable, points=points)
        for s in ("pick up the object at B", "pick up the box at B", "在B点捡起物体", "捡起B处的箱子")
    ]
    assert all(p == plans[0] for p in plans)
    chain = [
        parse(s, actions=models.playable, points=points)
        for s in ("walk to A, then pick up the object at B", "走到A点，然后在B点捡起物体")
    ]
    assert chain[0] == chain[1]
    a, b = (plan_motion(p, models, points=points).characters[0].motion for p in chain)
    np.testing.assert_array_equal(a.rotations, b.rotations)


def test_walk_to_a_then_pick_up_at_b_and_with_the_left_hand(models: ModelSet) -> None:
    points = {"A": (0.0, 3.0), "B": (2.0, 5.0)}
    (character,) = play("walk to A, then pick up the object at B", models, points).characters
    assert character.timeline[0].label == "walk to A"
    _, hand = hand_at_grasp(character.motion, "right", character.timeline[-1].start_frame)
    assert np.linalg.norm(hand[[0, 2]] - np.array(points["B"])) < REACH_M
    assert all(j.quality is not None and j.quality.natural for j in character.joins)
    (left,) = play("pick up the box at B with the left hand", models, points).characters
    _, hand = hand_at_grasp(left.motion, "left", left.timeline[-1].start_frame)
    assert np.linalg.norm(hand[[0, 2]] - np.array(points["B"])) < REACH_M


def test_a_set_without_a_pick_up_or_a_walk_refuses_at_the_words(
    models: ModelSet, walk_model: DeformableModel, pickup_models: dict[str, DeformableModel]
) -> None:
    points = {"B": (2.0, 5.0)}
    with pytest.raises(CommandError) as info:
        parse("pick up the object at B", actions=ModelSet.of([walk_model]).playable, points=points)
    assert info.value.offset == 0
    alone = ModelSet.of([pickup_models["right"]])
    with pytest.raises(CommandError, match="has no walk"):
        play("pick up the object at B", alone, points)


def test_the_cli_walks_to_a_and_picks_up_at_b(
    tmp_path: Path,
    models: ModelSet,
    capsys: pytest.CaptureFixture[str],
) -> None:
    files = []
    for name, model in models.models.items():
        files.append(str(tmp_path / f"{name}.npz"))
        save_model(model, files[-1])
    out = tmp_path / "pickup.bvh"
    script = "walk to A, then pick up the object at B"
    code = main(["do", *files, script, "--point", "A=0,3", "--point", "B=2,5", "-o", str(out)])
    assert code == 0
    printed = capsys.readouterr().out
    assert "pick up the object at B" in printed
    motion = read_bvh(out)
    _, hand = hand_at_grasp(motion, "right", 0)
    assert np.linalg.norm(hand[[0, 2]] - np.array([2.0, 5.0])) < REACH_M


def test_the_cli_retargets_the_take_at_the_rigs_rate_and_twists_and_it_trains(
    tmp_path: Path, mocap_dir: Path, pickup_take: Motion
) -> None:
    out = tmp_path / "pickup_bandai.bvh"
    walk = str(mocap_dir / WALK)
    code = main(["retarget", str(mocap_dir / PICKUP), str(out), "--rig", walk, "--twists-like", walk])
    assert code == 0
    written = read_bvh(out)
    assert written.fps == pytest.approx(pickup_take.fps) and written.n_frames == pickup_take.n_frames
    np.testing.assert_allclose(forward_kinematics(written), forward_kinematics(pickup_take), atol=1e-3)
    model_path = tmp_path / "pick_up.npz"
    assert main(["train", "--action", "pickup", str(out), "-o", str(model_path)]) == 0


# -- an object at a height (x, y, z) ------------------------------------------------------------


def test_an_object_at_a_height_is_reached_there_and_a_ground_point_still_plays(models: ModelSet) -> None:
    grasp = grasp_of(models["pick_up"])
    for where, height in (((1.0, 2.0), 0.0), ((1.0, 0.3, 2.0), 0.3)):
        (character,) = play("pick up the object at B", models, {"B": where}).characters  # type: ignore[dict-item]
        begin = character.timeline[-1].start_frame
        hand = character.motion.skeleton.index("Hand_R")
        path = forward_kinematics(character.motion[begin:])[:, hand]
        target = pickup.object_point(grasp, (1.0, 2.0), height)
        assert np.linalg.norm(path - target, axis=1).min() < REACH_M, where
        assert target[1] == pytest.approx(float(grasp.reach[1]) + height)
        for j in character.joins:
            assert j.quality is not None and j.quality.natural, (where, j.before, j.after, j.quality.problems)


def test_an_object_out_of_reach_above_the_crouch_is_refused_with_the_heights_reached(
    models: ModelSet,
) -> None:
    with pytest.raises(
        CommandError, match=r"1\.00 m above the ground: .* reaches objects 0\.00-0\.\d\d m"
    ) as info:
        play("pick up the object at B", models, {"B": (1.0, 1.0, 2.0)})  # type: ignore[dict-item]
    assert info.value.offset == 0
    with pytest.raises(CommandError, match=r"three \(x, y, z\) for an object"):
        play("pick up the object at B", models, {"B": (1.0, 1.0, 2.0, 3.0)})  # type: ignore[dict-item]


def test_the_cli_reads_a_point_with_a_height() -> None:
    from motionmodel.commands.do import _named_point

    assert _named_point("B=1,0.3,2") == ("B", (1.0, 0.3, 2.0))
    assert _named_point("A=3,4") == ("A", (3.0, 4.0))


def test_a_plan_carries_an_object_height_as_x_y_z_and_a_walk_to_a_height_is_refused(models: ModelSet) -> None:
    from motionmodel.semantics import Plan

    plan = {"characters": [{"segments": [{"action": "pick_up", "target": {"position": [1.0, 0.3, 2.0]}}]}]}
    read = Plan.from_dict(plan, actions=models.playable)
    (segment,) = read.characters[0].segments
    assert segment.target is not None and (segment.target.position, segment.target.height) == (
        (1.0, 2.0),
        0.3,
    )
    assert Plan.from_dict(read.to_dict(), actions=models.playable) == read
    inline = plan_motion(read, models).characters[0].motion
    named = play("pick up the object at B", models, {"B": (1.0, 0.3, 2.0)}).characters[0].motion  # type: ignore[dict-item]
    np.testing.assert_allclose(forward_kinematics(inline), forward_kinematics(named), atol=1e-9)
    walk = {"characters": [{"segments": [{"action": "walk", "target": {"position": [1.0, 0.3, 2.0]}}]}]}
    with pytest.raises(CommandError, match=r"a height \[x, y, z\] is an object's"):
        Plan.from_dict(walk, actions=models.playable)
