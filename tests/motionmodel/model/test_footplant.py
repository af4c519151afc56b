"""Two-bone leg IK, the leg-chain FK and floor measure, and foot pinning on real frames."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.contacts import contact_intervals, detect_contacts, find_feet, foot_points
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import matrices_from_quats
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import LegRig, _corrections, foot_heights, pin_feet, two_bone_ik
from motionmodel.model.synthesis import Piece, synthesize_chain


def _leg(motion: Motion, side: str) -> tuple[int, int, int]:
    ankle = find_feet(motion.skeleton)[side].heel
    knee = int(motion.skeleton.parents[ankle])
    return int(motion.skeleton.parents[knee]), knee, ankle


def test_ik_puts_both_ankles_on_their_targets_and_keeps_the_feet(walk_clips: list[Motion]) -> None:
    motion = walk_clips[22][40:80]
    pos, ori = forward_kinematics_full(motion)
    left, right = _leg(motion, "left"), _leg(motion, "right")
    frames = np.arange(0, 40, 3)
    offset = np.array([0.06, 0.03, -0.04])  # up a little: a stance leg is nearly straight
    chains = np.array([left] * len(frames) + [right] * len(frames))
    rows = np.concatenate([frames, frames])
    targets = pos[rows, chains[:, 2]] + offset
    out = motion.with_arrays(rotations=two_bone_ik(motion, chains, targets, rows, pos, ori))
    pos2, ori2 = forward_kinematics_full(out)
    np.testing.assert_allclose(pos2[rows, chains[:, 2]], targets, atol=1e-9)
    # The feet keep their world orientation (up to sign) and the bones their lengths.
    dots = np.abs(np.sum(ori2[rows, chains[:, 2]] * ori[rows, chains[:, 2]], axis=-1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-9)
    for hip, knee, ankle in (left, right):
        for a, b in ((hip, knee), (knee, ankle)):
            np.testing.assert_allclose(
                np.linalg.norm(pos2[:, a] - pos2[:, b], axis=-1),
                np.linalg.norm(pos[:, a] - pos[:, b], axis=-1),
            )
    # Frames not asked for are untouched.
    untouched = np.setdiff1d(np.arange(40), frames)
    np.testing.assert_array_equal(out.rotations[untouched], motion.rotations[untouched])


def test_an_unreachable_target_straightens_the_leg_towards_it(walk_clips: list[Motion]) -> None:
    motion = walk_clips[22][40:41]
    pos, ori = forward_kinematics_full(motion)
    hip, knee, ankle = _leg(motion, "left")
    target = pos[0, hip] + np.array([0.0, -5.0, 0.0])
    out = motion.with_arrays(
        rotations=two_bone_ik(motion, np.array([hip, knee, ankle]), target[None], np.array([0]), pos, ori)
    )
    p = forward_kinematics_full(out)[0][0]
    reach = np.linalg.norm(pos[0, knee] - pos[0, hip]) + np.linalg.norm(pos[0, ankle] - pos[0, knee])
    assert np.linalg.norm(p[ankle] - p[hip]) == pytest.approx(reach, rel=1e-3)
    direction = (p[ankle] - p[hip]) / np.linalg.norm(p[ankle] - p[hip])
    np.testing.assert_allclose(direction, [0.0, -1.0, 0.0], atol=1e-6)


def test_ik_refuses_joints_that_are_not_a_leg(walk_clips: list[Motion]) -> None:
    motion = walk_clips[0][0:2]
    pos, ori = forward_kinematics_full(motion)
    with pytest.raises(ModelError, match="not a hip-knee-ankle chain"):
        two_bone_ik(motion, np.array([2, 3, 9]), pos[[0], 9], np.array([0]), pos, ori)


def test_pinning_holds_a_sliding_planted_foot(walk_clips: list[Motion]) -> None:
    """A real stance with a slide added to the whole body: pinned, the foot stays put."""
    clip = walk_clips[22]
    motion = clip[40:75]
    legs = {side: _leg(motion, side) for side in ("left", "right")}
    toes = {side: find_feet(motion.skeleton)[side].toe for side in ("left", "right")}
    slide = np.zeros((motion.n_frames, 3))
    slide[:, 2] = np.linspace(0.0, 0.3, motion.n_frames)  # 30 cm forward drift over the clip
    moved = {j: v + slide for j, v in motion.joint_translations.items()}
    sliding = motion.with_arrays(joint_translations=moved)
    pos, _ = forward_kinematics_full(sliding)
    stance = {side: np.ones(motion.n_frames, dtype=bool) for side in legs}
    pinned = pin_feet(sliding, legs, toes, stance)
    after, _ = forward_kinematics_full(pinned)
    heel = legs["left"][2]
    # The heel's longest contact in the original clip: one footprint, the foot at rest.
    planted = detect_contacts(motion)["left"].heel
    a, b = max(contact_intervals(planted), key=lambda ab: ab[1] - ab[0])
    run = np.arange(a, b)
    assert len(run) >= 5
    # Mid-stance (the heel down and still, before it peels off about the toe).
    core = run[len(run) // 4 : len(run) // 2 + 1]
    drift_before = np.ptp(pos[core, heel, 2])
    drift_after = np.ptp(after[core, heel, 2])
    assert drift_before > 0.02 and drift_after < 0.25 * drift_before
    np.testing.assert_array_equal(pinned.joint_translations[1], sliding.joint_translations[1])
    # The pelvis and upper body are untouched: only leg joints change.
    changed = np.flatnonzero(np.any(np.abs(pinned.rotations - sliding.rotations) > 1e-12, axis=(0, 2)))
    assert set(changed) <= {j for leg in legs.values() for j in leg}


def _rig(motion: Motion) -> LegRig:
    feet = find_feet(motion.skeleton)
    legs = {side: _leg(motion, side) for side in ("left", "right")}
    return LegRig.build(motion.skeleton, legs, {side: feet[side].toe for side in legs})


def test_leg_chain_fk_matches_the_full_fk(walk_clips: list[Motion]) -> None:
    motion = walk_clips[5][100:160]
    rig = _rig(motion)
    pos, frames = rig.forward_kinematics(motion)
    full_pos, full_quats = forward_kinematics_full(motion)
    np.testing.assert_allclose(pos, full_pos[:, rig.joints], atol=1e-12)
    np.testing.assert_allclose(frames, matrices_from_quats(full_quats[:, rig.joints]), atol=1e-12)
    # Only the root, the pelvis and the two legs are computed, not the upper body.
    assert len(rig.joints) < motion.n_joints / 2


def test_foot_heights_are_the_contact_measures_own(
    walk_clips: list[Motion], walk_model: DeformableModel
) -> None:
    """The clean-up's one-pass floor measure equals analysis.contacts.foot_points, on a real
    clip and on a synthesised cycle (whose feet the skating measure later reads)."""
    rng = np.random.default_rng(3)
    synthesised = synthesize_chain(walk_model, [Piece(*walk_model.sample(rng))] * 2, clean_feet=False)[0]
    for motion in (walk_clips[9][:300], synthesised):
        rig = _rig(motion)
        heights, speeds = foot_heights(rig, rig.forward_kinematics(motion)[0], motion.fps)
        feet = find_feet(motion.skeleton)
        points = foot_points(motion, feet, forward_kinematics_full(motion)[0])
        for column, key in enumerate(
            [("left", "heel"), ("right", "heel"), ("left", "toe"), ("right", "toe")]
        ):
            np.testing.assert_allclose(heights[:, column], points[key].height, atol=1e-12)
            np.testing.assert_allclose(speeds[:, column], points[key].speed, atol=1e-12)


def test_corrections_hold_a_plant_then_fade_over_the_swing() -> None:
    n = 12
    heels = np.zeros((n, 1, 3))
    heels[:, 0, 0] = 0.01 * np.arange(n)  # the heel slides 1 cm per frame along x
    heels[:, 0, 1] = 0.3  # height plays no part
    planted = np.zeros((n, 1), dtype=bool)
    planted[2:6] = True  # a plant, a 4-frame swing, then the next plant
    planted[10:] = True
    corr = _corrections(heels, heels + 0.1, planted, np.zeros_like(planted))
    x = corr[:, 0, 0]
    np.testing.assert_allclose(x[:6], [0.0, 0.0, 0.0, -0.01, -0.02, -0.03], atol=1e-15)
    np.testing.assert_allclose(x[6:10], -0.03 * (1.0 - np.arange(1, 5) / 5.0), atol=1e-15)
    np.testing.assert_allclose(x[10:], [0.0, -0.01], atol=1e-15)
    np.testing.assert_array_equal(corr[:, 0, 1:], 0.0)


def test_stance_given_as_columns_pins_the_same(walk_clips: list[Motion]) -> None:
    motion = walk_clips[22][40:75]
    feet = find_feet(motion.skeleton)
    legs = {side: _leg(motion, side) for side in ("left", "right")}
    toes = {side: feet[side].toe for side in legs}
    contacts = detect_contacts(motion)
    stance = {side: contacts[side].planted for side in legs}
    by_side = pin_feet(motion, legs, toes, stance)
    by_column = pin_feet(motion, legs, toes, np.stack([stance["left"], stance["right"]], axis=1))
    np.testing.assert_array_equal(by_side.rotations, by_column.rotations)
