"""Pose features (METHOD.md section 2) and the Lee et al. 2002 frame distance."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.features import (
    PoseFeatures,
    frame_distance_matrix,
    joint_reach,
    mean_rotations,
    pose_features,
)
from motionmodel.core import ops
from motionmodel.core.rotations import quat_conjugate, quat_multiply
from motionmodel.errors import MotionShapeError
from tests.motionmodel.analysis.clips import clip

BANDAI = "walk/bandai2/dataset-2_walk_normal_001.bvh"
CMU = "walk/cmu_cgspeed/16_11.bvh"


def test_layout_and_first_frame() -> None:
    m = clip(BANDAI)
    f = pose_features(m)
    sk = m.skeleton
    assert f.joints[0] == sk.pelvis and sk.index("joint_Root") not in f.joints
    assert len(f.joints) == sk.n_joints - 1
    assert f.values.shape == (m.n_frames, 4 + 3 * len(f.joints)) == (m.n_frames, f.weights.shape[0])
    assert len(f.labels) == f.values.shape[1] and f.labels[:4] == (
        "root_height",
        "root_x",
        "root_z",
        "heading",
    )
    assert f.labels[4] == "Hips.rx"
    np.testing.assert_allclose(f.values[0, 1:4], 0.0, atol=1e-12)  # planar position and heading
    assert f.values[0, 0] == pytest.approx(ops.pelvis_transforms(m)[0][0, 1])
    # Walking forward: the forward coordinate grows, the sideways one stays small.
    assert f.values[-1, 2] > 5.0 and abs(f.values[-1, 1]) < 1.5
    assert np.all(f.weights >= 0) and np.all(f.weights[:4] > 0)


def test_features_do_not_depend_on_where_the_clip_starts_or_faces() -> None:
    """A clip walking north and the same clip walking east are the same motion."""
    m = clip(CMU)
    moved = ops.transform_motion(m, 2.1, np.zeros(3), np.array([5.0, 0.0, -3.0]))
    a = pose_features(m)
    b = pose_features(moved, reference_rotations=a.reference_rotations)
    np.testing.assert_allclose(b.values, a.values, atol=1e-9)


def test_rotations_are_taken_about_the_mean() -> None:
    f = pose_features(clip(BANDAI))
    rotations = f.values[:, 4:].reshape(f.n_frames, -1, 3)
    # About the chordal mean the exponential maps average to (nearly) zero, far from pi.
    assert np.abs(rotations.mean(axis=0)).max() < 0.05
    assert np.linalg.norm(rotations, axis=-1).max() < 2.0


def test_mean_rotations_of_a_spread_cluster() -> None:
    rng = np.random.default_rng(5)
    centre = np.array([0.2, -0.3, 0.1, 0.9]) / np.linalg.norm([0.2, -0.3, 0.1, 0.9])
    noise = np.concatenate([rng.normal(scale=0.05, size=(200, 3)), np.ones((200, 1))], axis=1)
    noise /= np.linalg.norm(noise, axis=1, keepdims=True)
    q = quat_multiply(centre, noise)
    q[::2] *= -1  # q and -q are one rotation
    mean = mean_rotations(q)
    assert abs(np.dot(mean, centre)) > 0.999


def test_joint_weights_follow_reach() -> None:
    sk = clip("walk/cmu07_iclone/007_02.bvh").skeleton
    reach = joint_reach(sk)
    assert reach[sk.index("CC_Base_L_Thigh")] > 0.7  # moves the whole leg
    assert reach[sk.index("CC_Base_L_Upperarm")] > 10 * reach[sk.index("CC_Base_L_Index3")]
    f = pose_features(clip("walk/cmu07_iclone/007_02.bvh"))
    col = f.labels.index("CC_Base_L_Thigh.rx")
    assert f.weights[col] == pytest.approx(reach[sk.index("CC_Base_L_Thigh")] ** 2)


def test_reference_rotations_must_fit_the_skeleton() -> None:
    with pytest.raises(MotionShapeError, match="reference_rotations must be"):
        pose_features(clip(BANDAI), reference_rotations=np.zeros((3, 4)))


def test_frame_distance_of_a_clip_with_itself() -> None:
    m = clip(BANDAI)
    d = frame_distance_matrix(m, m)
    assert d.shape == (m.n_frames, m.n_frames)
    np.testing.assert_allclose(np.diag(d), 0.0, atol=1e-9)
    np.testing.assert_allclose(d, d.T, atol=1e-9)
    assert np.all(d >= 0)


def test_frame_distance_equals_its_definition_pair_by_pair() -> None:
    a, b = clip(BANDAI)[:40], clip("walk/bandai2/dataset-2_walk_active_001.bvh")[:30]
    nu = 0.02
    fa = pose_features(a)
    fb = pose_features(b, reference_rotations=fa.reference_rotations)
    d = frame_distance_matrix(a, b, nu=nu)
    va, vb = fa.velocities(), fb.velocities()
    for i, j in [(0, 0), (5, 17), (39, 29), (20, 3)]:
        d_pos = np.sum(fa.weights * (fa.values[i] - fb.values[j]) ** 2)
        d_vel = np.sum(fa.weights * (va[i] - vb[j]) ** 2)
        assert d[i, j] == pytest.approx(d_pos + nu * d_vel, rel=1e-9)
    np.testing.assert_allclose(frame_distance_matrix(fa, fb, nu=nu), d)


def test_joint_terms_approximate_geodesic_angles_near_the_reference() -> None:
    """For nearby poses the exponential-map difference about the mean is the geodesic angle."""
    m = clip(BANDAI)
    f = pose_features(m)
    joints = list(f.joints[1:])
    for i, j in [(100, 101), (100, 103), (150, 152)]:
        q = quat_multiply(quat_conjugate(m.rotations[i, joints]), m.rotations[j, joints])
        geodesic = 2 * np.arccos(np.clip(np.abs(q[:, 3]), 0.0, 1.0))
        diff = (f.values[i, 7:] - f.values[j, 7:]).reshape(-1, 3)
        np.testing.assert_allclose(np.linalg.norm(diff, axis=1), geodesic, rtol=0.1, atol=2e-3)


def test_velocity_term_adds_nu_times_velocity_distance() -> None:
    m = clip(BANDAI)[:60]
    d0 = frame_distance_matrix(m, m, nu=0.0)
    d1 = frame_distance_matrix(m, m, nu=0.01)
    d2 = frame_distance_matrix(m, m, nu=0.02)
    assert np.all(d1 >= d0 - 1e-12)
    np.testing.assert_allclose(d2 - d0, 2 * (d1 - d0), atol=1e-9)


def test_different_skeletons_cannot_be_compared() -> None:
    with pytest.raises(MotionShapeError, match="different skeletons"):
        frame_distance_matrix(pose_features(clip(BANDAI)), pose_features(clip(CMU)))
    assert isinstance(pose_features(clip(CMU)), PoseFeatures)
