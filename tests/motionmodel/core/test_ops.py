"""Motion operations: resample, slice, concatenate, mirror, headings, root path."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts, find_feet
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_conjugate, quat_multiply, quat_rotate, quats_about_y
from motionmodel.core.skeleton import skeleton_from_parents
from motionmodel.errors import MotionShapeError
from tests.motionmodel.analysis.clips import FAMILY_CLIPS, clip, synthetic_rig

BANDAI_WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
CMU_WALK = "walk/cmu_cgspeed/16_11.bvh"


def assert_same_rotations(a: np.ndarray, b: np.ndarray, atol: float = 1e-12) -> None:
    np.testing.assert_allclose(np.abs(np.sum(a * b, axis=-1)), 1.0, atol=atol)


# -- resample ---------------------------------------------------------------------------------


def test_resample_up_and_back_down_is_lossless() -> None:
    m = synthetic_rig(np.random.default_rng(0), 45)
    up = ops.resample(m, 60.0)
    assert up.n_frames == 2 * m.n_frames - 1 and up.fps == 60.0
    back = ops.resample(up, 30.0)
    assert back.n_frames == m.n_frames
    np.testing.assert_allclose(back.root_pos, m.root_pos, atol=1e-12)
    assert_same_rotations(back.rotations, m.rotations)
    np.testing.assert_allclose(forward_kinematics(back), forward_kinematics(m), atol=1e-12)


def test_resample_down_takes_every_nth_frame_of_a_real_clip() -> None:
    m = clip(CMU_WALK)
    down = ops.resample(m, m.fps / 4)
    assert down.n_frames == (m.n_frames - 1) // 4 + 1
    np.testing.assert_allclose(down.root_pos, m.root_pos[::4], atol=1e-9)
    assert_same_rotations(down.rotations, m.rotations[::4], atol=1e-9)


def test_resample_slerps_rotations_and_lerps_translations() -> None:
    m = synthetic_rig(np.random.default_rng(1), 3)
    # One joint turning 0 -> 90 degrees about Y between frames 0 and 1.
    rot = m.rotations.copy()
    rot[:, 1] = quats_about_y(np.radians([0.0, 90.0, 90.0]))
    m = m.with_arrays(rotations=rot)
    up = ops.resample(m, 4 * m.fps)
    angle = 2 * np.degrees(np.arctan2(up.rotations[:4, 1, 1], up.rotations[:4, 1, 3]))
    np.testing.assert_allclose(angle, [0.0, 22.5, 45.0, 67.5], atol=1e-9)
    np.testing.assert_allclose(up.root_pos[2], 0.5 * (m.root_pos[0] + m.root_pos[1]), atol=1e-12)


def test_resample_keeps_moving_joint_translations() -> None:
    m = clip(BANDAI_WALK)
    up = ops.resample(m, 2 * m.fps)
    pelvis = m.skeleton.pelvis
    assert set(up.joint_translations) == set(m.joint_translations)
    np.testing.assert_allclose(up.joint_translations[pelvis][::2], m.joint_translations[pelvis], atol=1e-9)
    np.testing.assert_allclose(ops.planar_root_path(up)[::2], ops.planar_root_path(m), atol=1e-9)


@pytest.mark.parametrize("fps", [0.0, -30.0, float("nan"), float("inf")])
def test_resample_rejects_bad_rates(fps: float) -> None:
    with pytest.raises(MotionShapeError, match="fps"):
        ops.resample(synthetic_rig(np.random.default_rng(2), 5), fps)


def test_sampled_at_whole_frames_is_those_frames_and_halfway_is_between() -> None:
    m = clip(BANDAI_WALK)
    frames = np.array([0.0, 3.0, 3.0, 7.0])
    warped = ops.sampled_at(m, frames)
    assert warped.n_frames == 4 and warped.fps == m.fps
    np.testing.assert_array_equal(warped.rotations, m.rotations[[0, 3, 3, 7]])
    half = ops.sampled_at(m, np.array([2.5]))
    np.testing.assert_allclose(half.root_pos[0], 0.5 * (m.root_pos[2] + m.root_pos[3]), atol=1e-12)


@pytest.mark.parametrize("frames", [[-1.0], [float("nan")], [1e9]])
def test_sampled_at_rejects_frames_outside_the_motion(frames: list[float]) -> None:
    with pytest.raises(MotionShapeError, match="frame"):
        ops.sampled_at(clip(BANDAI_WALK), np.array(frames))


# -- slice ------------------------------------------------------------------------------------------


def test_slice_frames() -> None:
    m = synthetic_rig(np.random.default_rng(3), 20)
    s = ops.slice_frames(m, 5, 12)
    assert s.n_frames == 7
    np.testing.assert_array_equal(s.rotations, m.rotations[5:12])
    assert ops.slice_frames(m, -4).n_frames == 4
    with pytest.raises(MotionShapeError, match="empty"):
        ops.slice_frames(m, 12, 5)


# -- concatenate ------------------------------------------------------------------------------------


@pytest.mark.parametrize("relative", [BANDAI_WALK, CMU_WALK])
@pytest.mark.parametrize("blend", [0, 1, 8])
def test_concatenate_of_a_split_clip_gives_the_clip_back(blend: int, relative: str) -> None:
    """Two overlapping pieces of one clip already stand where and face how the other ends, so
    the alignment is the identity and the blend mixes identical frames."""
    m = clip(relative)
    k = 120
    first = m[: k + max(blend, 1)]
    joined = ops.concatenate(first, m[k:], blend_frames=blend)
    if blend == 0:  # frame k appears twice
        expected = np.concatenate([m.root_pos[: k + 1], m.root_pos[k:]])
        assert joined.n_frames == m.n_frames + 1
    else:
        expected = m.root_pos
        assert joined.n_frames == m.n_frames
    np.testing.assert_allclose(joined.root_pos, expected, atol=1e-9)
    np.testing.assert_allclose(forward_kinematics(joined)[-1], forward_kinematics(m)[-1], atol=1e-9)


def test_concatenate_aligns_position_and_heading_and_stays_continuous() -> None:
    a = clip(BANDAI_WALK)[:150]
    b = clip("walk/bandai2/dataset-2_walk-turn-left_normal_001.bvh")
    n = 6
    joined = ops.concatenate(a, b, blend_frames=n)
    assert joined.n_frames == a.n_frames + b.n_frames - n

    # b moved rigidly: its pose after the overlap is b's, turned and shifted.
    path = ops.planar_root_path(joined)
    axis = ops.pelvis_forward_axis(b)
    heading = np.unwrap(ops.headings(joined, forward_axis=axis))
    heading_b = np.unwrap(ops.headings(b, forward_axis=axis))
    tail = slice(a.n_frames, None)
    turn = heading[tail] - heading_b[n:]
    np.testing.assert_allclose(turn, turn[0], atol=1e-9)
    # b starts (frame T_a - n of the result, before the blend weights it in) on a's spot.
    aligned = ops.align_to(b, a, a.n_frames - n)
    np.testing.assert_allclose(ops.planar_root_path(aligned)[0], ops.planar_root_path(a)[-n], atol=1e-9)
    axis_a = ops.pelvis_forward_axis(a)
    np.testing.assert_allclose(
        ops.headings(aligned, forward_axis=axis_a)[0], ops.headings(a, forward_axis=axis_a)[-n], atol=1e-9
    )
    # No jump at the seam: no step longer than the longest step inside either source.
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    limit = max(np.linalg.norm(np.diff(ops.planar_root_path(x), axis=0), axis=1).max() for x in (a, b))
    assert steps.max() <= 1.05 * limit


def test_concatenate_rejects_mismatched_motions() -> None:
    a = clip(BANDAI_WALK)
    with pytest.raises(MotionShapeError, match="different skeletons"):
        ops.concatenate(a, clip(CMU_WALK))
    with pytest.raises(MotionShapeError, match="fps"):
        ops.concatenate(a, ops.resample(a, 60.0))
    with pytest.raises(MotionShapeError, match="blend_frames"):
        ops.concatenate(a[:5], a[:10], blend_frames=6)


# -- mirror -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("relative", "pairs", "midline"),
    [
        (
            FAMILY_CLIPS["bandai"][0],
            [("UpperLeg_L", "UpperLeg_R"), ("Hand_L", "Hand_R")],
            ["Hips", "joint_Root"],
        ),
        (
            CMU_WALK,
            [("LeftUpLeg", "RightUpLeg"), ("LHipJoint", "RHipJoint"), ("LThumb", "RThumb")],
            ["Spine"],
        ),
        (FAMILY_CLIPS["iclone_boneroot"][0], [("CC_Base_L_Thigh", "CC_Base_R_Thigh")], ["RL_BoneRoot"]),
        (FAMILY_CLIPS["cmu_asf_amc"][0], [("lfemur", "rfemur"), ("lhipjoint", "rhipjoint")], ["lowerback"]),
        (FAMILY_CLIPS["mixamo"][0], [("mixamorig:LeftFoot", "mixamorig:RightFoot")], ["mixamorig:Hips"]),
    ],
)
def test_mirror_partners_by_name(relative: str, pairs: list[tuple[str, str]], midline: list[str]) -> None:
    sk = clip(relative).skeleton
    partners = ops.mirror_partners(sk)
    for left, right in pairs:
        assert sk.names[partners[sk.index(left)]] == right
        assert ops.joint_side(sk, sk.index(left)) == "left"
        assert ops.joint_side(sk, sk.index(right)) == "right"
    for name in midline:
        assert partners[sk.index(name)] == sk.index(name)
        assert ops.joint_side(sk, sk.index(name)) is None
    # Every family here is symmetric: each sided joint has its partner.
    sided = [j for j in range(sk.n_joints) if ops.joint_side(sk, j) is not None]
    assert all(partners[j] != j for j in sided)


@pytest.mark.parametrize("relative", [BANDAI_WALK, CMU_WALK, FAMILY_CLIPS["iclone"][0]])
def test_mirror_twice_is_identity_and_reflects_forward_kinematics(relative: str) -> None:
    m = clip(relative)
    mm = ops.mirror(m)
    back = ops.mirror(mm)
    np.testing.assert_array_equal(back.root_pos, m.root_pos)
    np.testing.assert_array_equal(back.rotations, m.rotations)
    np.testing.assert_array_equal(back.skeleton.offsets, m.skeleton.offsets)
    partners = ops.mirror_partners(m.skeleton)
    expected = forward_kinematics(m)[:, partners] * np.array([-1.0, 1.0, 1.0])
    np.testing.assert_allclose(forward_kinematics(mm), expected, atol=1e-9)
    np.testing.assert_allclose(ops.headings(mm), -ops.headings(m), atol=1e-9)


def test_mirror_refuses_chains_that_do_not_mirror() -> None:
    names = ["Hips", "LeftUpLeg", "RightUpLeg", "LeftFoot", "RightFoot"]
    sk = skeleton_from_parents(names, [-1, 0, 0, 1, 1], np.ones((5, 3)))  # RightFoot hangs off the left leg
    m = Motion(sk, 30.0, np.zeros((2, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (2, 5, 1)))
    with pytest.raises(MotionShapeError, match="do not form mirrored chains"):
        ops.mirror(m)


def test_mirror_swaps_left_and_right_contacts() -> None:
    m = clip(BANDAI_WALK)
    c, cm = detect_contacts(m), detect_contacts(ops.mirror(m))
    for side, other in (("left", "right"), ("right", "left")):
        np.testing.assert_array_equal(cm[side].heel, c[other].heel)
        np.testing.assert_array_equal(cm[side].toe, c[other].toe)
    assert not np.array_equal(c["left"].planted, c["right"].planted)


# -- heading and root path ----------------------------------------------------------------------------


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_hip_joints_are_the_thighs_on_every_family(family: str) -> None:
    """The hip line the heading is measured from joins the thighs (the feet's grandparents)."""
    m = clip(FAMILY_CLIPS[family][0])
    feet = find_feet(m.skeleton)
    thighs = tuple(int(m.skeleton.parents[m.skeleton.parents[feet[s].heel]]) for s in ("left", "right"))
    assert ops.hip_joints(m.skeleton, forward_kinematics(m)) == thighs


def test_headings_follow_the_root_yaw_whatever_the_rig_faces() -> None:
    m = synthetic_rig(np.random.default_rng(4), 50)
    yaw = np.linspace(-3.0, 3.0, m.n_frames)
    rot = m.rotations.copy()
    rot[:, 0] = quats_about_y(yaw)
    upright = m.with_arrays(rotations=rot)
    # Hip sway and leg rotations make the hip line wobble a little about the pelvis's yaw.
    np.testing.assert_allclose(ops.headings(upright), yaw, atol=0.05)

    # The same poses on a rig built facing +X at rest (offsets turned by R, every local
    # rotation conjugated by R, the root's turned back): headings must not change.
    n, j = m.n_frames, m.n_joints
    r = np.broadcast_to(quats_about_y(np.array(np.pi / 2)), (n, j, 4))
    turned_rot = quat_multiply(quat_multiply(r, rot), quat_conjugate(r))
    turned_rot[:, 0] = quat_multiply(rot[:, 0], quat_conjugate(r[:, 0]))
    sk = m.skeleton
    turned_sk = sk.with_changes(offsets=quat_rotate(r[0], sk.offsets))
    turned = upright.with_arrays(skeleton=turned_sk, rotations=turned_rot)
    np.testing.assert_allclose(forward_kinematics(turned), forward_kinematics(upright), atol=1e-9)
    np.testing.assert_allclose(ops.headings(turned), ops.headings(upright), atol=1e-9)


WALKING_FAMILIES = sorted(set(FAMILY_CLIPS) - {"perception_neuron", "mocapbank", "mixamo", "asf_names_bvh"})


@pytest.mark.parametrize("family", WALKING_FAMILIES)
def test_headings_point_where_real_walkers_go(family: str) -> None:
    """On every skeleton family that walks in its clip, the measured facing agrees with the
    direction of travel. (The squat, the one-legged stand and the 18_01 handshake hardly
    travel; the Mixamo clip turns on the spot, see the next test.)"""
    m = clip(FAMILY_CLIPS[family][0])
    path = ops.planar_root_path(m)
    step = max(1, round(m.fps / 2))
    travel = path[step:] - path[:-step]
    moving = np.linalg.norm(travel, axis=1) > 0.25 * step / m.fps  # faster than 0.25 m/s
    if moving.sum() < 10:
        pytest.skip(f"{family}: the clip hardly travels")
    direction = np.arctan2(travel[moving, 0], travel[moving, 1])
    facing = ops.headings(m)[:-step][moving]
    error = np.degrees(np.angle(np.exp(1j * (direction - facing))))
    assert np.median(np.abs(error)) < 25.0


def test_mixamo_walker_faces_its_way_then_turns_around() -> None:
    m = clip(FAMILY_CLIPS["mixamo"][0])
    path, heading = ops.planar_root_path(m), np.degrees(np.unwrap(ops.headings(m)))
    assert path[12, 1] - path[0, 1] > 0.3  # walks along +Z ...
    assert abs(heading[:12]).max() < 20.0  # ... facing +Z
    assert abs(abs(heading[-1] - heading[0]) - 180.0) < 20.0  # and ends turned around
    assert path[-1, 1] < path[30, 1] - 0.5  # walking back


def test_turn_clips_turn_the_right_way() -> None:
    left = np.unwrap(ops.headings(clip("walk/bandai2/dataset-2_walk-turn-left_normal_001.bvh")))
    right = np.unwrap(ops.headings(clip("walk/bandai2/dataset-2_walk-turn-right_normal_001.bvh")))
    assert np.degrees(left[-1] - left[0]) > 60.0
    assert np.degrees(right[-1] - right[0]) < -60.0


def test_planar_root_path_is_the_pelvis_ground_track() -> None:
    m = clip(BANDAI_WALK)
    path = ops.planar_root_path(m)
    assert path.shape == (m.n_frames, 2)
    np.testing.assert_allclose(path, forward_kinematics(m)[:, m.skeleton.pelvis][:, [0, 2]], atol=1e-12)
    # Bandai's file root stays at the origin; the path is the Hips', which travels metres.
    assert np.linalg.norm(path[-1] - path[0]) > 5.0


def test_scene_held_puts_motions_of_different_lengths_on_one_axis_holding_the_last_pose() -> None:
    from motionmodel.core.motion import Scene

    walk = clip(BANDAI_WALK)
    short, long = walk[0:40], walk[10:100]
    scene = Scene.held([short, long], ["a", "b"])
    assert scene.n_frames == 90 and scene.names == ["a", "b"]
    held = scene.motions[0]
    np.testing.assert_array_equal(held.root_pos[:40], short.root_pos)
    np.testing.assert_array_equal(held.rotations[40:], np.repeat(short.rotations[-1:], 50, axis=0))
    assert scene.motions[1] is long
