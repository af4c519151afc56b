"""Pose features for statistics (METHOD.md section 2) and the Lee et al. (2002) frame distance.

Per frame, in this column order:

- root height (1), metres;
- the pelvis's ground-plane position relative to the first frame, turned into the first
  frame's heading (2: sideways x, forward z), metres;
- heading relative to the first frame, unwrapped (1), radians;
- the pelvis's orientation with its heading removed (3), and every other joint's local
  rotation (3 each), as exponential maps relative to a reference (mean) rotation, radians.

Joints on the chain above the pelvis (the Bandai ``joint_Root``) are left out: their rotation is
part of the pelvis's orientation.

Weights multiply squared differences. Rotations are weighted by the squared *reach* of the
joint, the farthest rest-pose distance from it to a point it moves (a joint, an end site), so
turning a joint by one radian costs about what moving its farthest point by ``reach`` metres
would: the shoulder counts, a fingertip barely, and the metre and radian columns become
comparable (Lee et al. 2002 set hand-picked 0/1 weights per joint; this is the same idea
without a name list per skeleton family).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.ops import pelvis_forward_axis, pelvis_transforms
from motionmodel.core.rotations import (
    expmap_from_quats,
    heading_angles,
    quat_conjugate,
    quat_multiply,
    quat_rotate,
    quats_about_y,
)
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import MotionShapeError

DEFAULT_NU = 0.01
"""Weight of velocity differences against pose differences, seconds squared. Over all frame
pairs of a Bandai and a CMU walk the median of the joint-rotation d_pos is 0.016 s^2 times the
median d_vel, so 0.01 s^2 gives the velocity term a little over half the pose term's weight."""


@dataclass(frozen=True, eq=False)
class PoseFeatures:
    """Per-frame pose features of one motion.

    Attributes
    ----------
    values : array, shape (T, D)
    weights : array, shape (D,), multiply squared differences
    reference_rotations : array, shape (J, 4): the rotations the exponential maps are taken
        relative to: per joint its mean local rotation, and in the pelvis's row the mean
        heading-free pelvis orientation (rows above the pelvis are identity and unused).
        Pass it to `pose_features` to put another motion in the same coordinates.
    joints : the joints whose rotations fill the columns from 4 on, in order (the pelvis first)
    labels : one name per column ("root_height", "root_x", "root_z", "heading", "Hips.rx", ...)
    fps : frames per second of the motion
    """

    values: np.ndarray
    weights: np.ndarray
    reference_rotations: np.ndarray
    joints: tuple[int, ...]
    labels: tuple[str, ...]
    fps: float

    @property
    def n_frames(self) -> int:
        return int(self.values.shape[0])

    def velocities(self) -> np.ndarray:
        """Time derivative of ``values`` (central differences), shape (T, D), per second."""
        if self.n_frames < 2:
            return np.zeros_like(self.values)
        return np.gradient(self.values, axis=0) * self.fps


def _above_pelvis(skeleton: Skeleton) -> set[int]:
    chain, j = set(), int(skeleton.parents[skeleton.pelvis])
    while j >= 0:
        chain.add(j)
        j = int(skeleton.parents[j])
    return chain


def feature_joints(skeleton: Skeleton) -> tuple[int, ...]:
    """The pelvis, then every joint that is neither the pelvis nor above it, in file order."""
    skip = _above_pelvis(skeleton) | {skeleton.pelvis}
    return (skeleton.pelvis, *(j for j in range(skeleton.n_joints) if j not in skip))


def joint_reach(skeleton: Skeleton) -> np.ndarray:
    """Per joint, the farthest rest-pose distance to a joint or end site below it, (J,), metres."""
    rest = skeleton.rest_positions()
    points = [(j, rest[j]) for j in range(skeleton.n_joints)]
    points += [(s.parent, rest[s.parent] + np.asarray(s.offset)) for s in skeleton.end_sites]
    reach = np.zeros(skeleton.n_joints)
    for owner, p in points:
        j = owner
        # Walk up from the point's joint: every ancestor moves the point.
        while j >= 0:
            reach[j] = max(reach[j], float(np.linalg.norm(p - rest[j])))
            j = int(skeleton.parents[j])
    return reach


def mean_rotations(quats: np.ndarray) -> np.ndarray:
    """Chordal mean of unit quaternions over axis 0: (T, ..., 4) -> (..., 4).

    Signs are first aligned with frame 0, so q and -q count as the same rotation.
    """
    sign = np.where(np.sum(quats * quats[:1], axis=-1, keepdims=True) < 0, -1.0, 1.0)
    total = np.sum(quats * sign, axis=0)
    norm = np.linalg.norm(total, axis=-1, keepdims=True)
    # An exactly cancelling sum only happens for rotations spread over the whole sphere.
    return np.where(norm > 1e-12, total / np.maximum(norm, 1e-300), quats[0])


def _relative_expmaps(quats: np.ndarray, reference: np.ndarray) -> np.ndarray:
    return expmap_from_quats(quat_multiply(quat_conjugate(reference), quats))


def pose_features(motion: Motion, *, reference_rotations: np.ndarray | None = None) -> PoseFeatures:
    """The pose features of every frame (module docstring), with their weights.

    Parameters
    ----------
    motion : the clip
    reference_rotations : array, shape (J, 4), optional: the rotations to take the exponential
        maps relative to (``PoseFeatures.reference_rotations`` of another clip, or a unit's
        mean); the clip's own mean rotations if omitted

    Returns
    -------
    PoseFeatures with values (T, 4 + 3 * len(joints)) and weights of the same width
    """
    skeleton = motion.skeleton
    pos, quat = pelvis_transforms(motion)
    heading = heading_angles(quat, pelvis_forward_axis(motion))
    unheaded = quat_multiply(quats_about_y(-heading), quat)
    rotations = motion.rotations.copy()
    rotations[:, skeleton.pelvis] = unheaded
    joints = feature_joints(skeleton)

    if reference_rotations is None:
        reference = np.tile([0.0, 0.0, 0.0, 1.0], (skeleton.n_joints, 1))
        reference[list(joints)] = mean_rotations(rotations[:, list(joints)])
    else:
        reference = np.asarray(reference_rotations, dtype=np.float64)
        if reference.shape != (skeleton.n_joints, 4):
            raise MotionShapeError(
                f"reference_rotations must be ({skeleton.n_joints}, 4) for this skeleton, "
                f"got {reference.shape}"
            )

    # Ground-plane displacement from the first frame, seen from the first frame's heading.
    offset = (pos - pos[0]) * np.array([1.0, 0.0, 1.0])
    local = quat_rotate(np.broadcast_to(quats_about_y(-heading[:1]), (len(pos), 4)), offset)
    exps = _relative_expmaps(rotations[:, list(joints)], reference[list(joints)])
    values = np.concatenate(
        [
            pos[:, 1:2],
            local[:, [0, 2]],
            (np.unwrap(heading) - heading[0])[:, None],
            exps.reshape(len(pos), -1),
        ],
        axis=1,
    )

    reach = joint_reach(skeleton)
    body = reach[skeleton.pelvis]
    weights = np.concatenate([[1.0, 1.0, 1.0, body**2], np.repeat(reach[list(joints)] ** 2, 3)])
    rotation_labels = (f"{skeleton.names[j]}.{axis}" for j in joints for axis in ("rx", "ry", "rz"))
    labels = ("root_height", "root_x", "root_z", "heading", *rotation_labels)
    return PoseFeatures(values, weights, reference, joints, labels, float(motion.fps))


def _squared_distances(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pairwise squared Euclidean distances of the rows of a (N, D) and b (M, D)."""
    d = np.sum(a * a, axis=1)[:, None] + np.sum(b * b, axis=1)[None, :] - 2.0 * (a @ b.T)
    return np.maximum(d, 0.0)


def frame_distance_matrix(
    a: Motion | PoseFeatures, b: Motion | PoseFeatures, *, nu: float = DEFAULT_NU
) -> np.ndarray:
    """Lee et al. (2002) distance between every frame of ``a`` and every frame of ``b``.

    ``D(i, j) = d_pos(i, j) + nu * d_vel(i, j)``: ``d_pos`` is the weighted squared difference
    of the pose features (root terms plus every joint's rotation, whose exponential maps about
    a shared reference make the difference the geodesic angle at the reference and close to it
    nearby), ``d_vel`` the same for their time derivatives (per second).

    Parameters
    ----------
    a, b : motions (same skeleton), or their `pose_features`; given motions, ``b`` is put in
        ``a``'s reference rotations
    nu : seconds squared, weight of the velocity term

    Returns
    -------
    array, shape (T_a, T_b), >= 0; the diagonal of a motion against itself is 0
    """
    fa = a if isinstance(a, PoseFeatures) else pose_features(a)
    fb = b if isinstance(b, PoseFeatures) else pose_features(b, reference_rotations=fa.reference_rotations)
    if fa.values.shape[1] != fb.values.shape[1]:
        raise MotionShapeError(
            f"cannot compare poses with {fa.values.shape[1]} and {fb.values.shape[1]} features: "
            "different skeletons"
        )
    w = np.sqrt(fa.weights)
    d = _squared_distances(fa.values * w, fb.values * w)
    if nu:
        d += nu * _squared_distances(fa.velocities() * w, fb.velocities() * w)
    return d
