"""The model's invertible per-frame pose vector for K characters (METHOD.md section 2).

Per character and frame, in this order:
``x, z`` the pelvis's ground-plane position and ``y`` its height, ``h`` its heading, then the
pelvis orientation with the heading removed and every other joint's local rotation, each as the
log map of its rotation relative to the training mean. Positions and headings are taken in the
unit's frame: character 1's pelvis position at the first frame, turned to character 1's mean
heading over the unit, so a walk north and a walk east are one motion and the others' placement
relative to character 1 is part of the pose.

Each column carries a weight chosen so that the weighted squared distance between two poses
approximates the mean squared displacement of the joints (metres squared): a rotation at joint
j moves every joint below it by its distance from j. PCA on weighted columns thus ranks
directions by how far they move the body.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import (
    expmap_from_quats,
    heading_angles,
    matrices_from_quats,
    quat_conjugate,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quats_about_y,
    quats_from_expmap,
)
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import ModelError

ROOT_COLUMNS = 4
"""x, z, y (metres) and heading (radians) lead each character's block."""

_ANCESTOR_TOLERANCE = 1e-3
"""Largest quaternion change (chordal) allowed in the joints above the pelvis across training."""


def mean_quaternion(quats: np.ndarray) -> np.ndarray:
    """Chordal mean of unit quaternions (N, 4) (signs aligned to the first), unit (4,)."""
    q = quats.reshape(-1, 4)
    aligned = np.where((q @ q[0])[:, None] < 0, -q, q)
    return quat_normalize(aligned.sum(axis=0))


def _chain_above_pelvis(skeleton: Skeleton) -> list[int]:
    chain, j = [], int(skeleton.parents[skeleton.pelvis])
    while j >= 0:
        chain.append(j)
        j = int(skeleton.parents[j])
    return chain[::-1]


def _subtree_spread(skeleton: Skeleton) -> np.ndarray:
    """Per joint, sqrt of the summed squared rest distances to every joint and end site below it."""
    rest = skeleton.rest_positions()
    points = [rest[j] for j in range(skeleton.n_joints)]
    owners = list(range(skeleton.n_joints))
    for site in skeleton.end_sites:
        points.append(rest[site.parent] + np.asarray(site.offset))
        owners.append(site.parent)
    spread = np.zeros(skeleton.n_joints)
    for p, owner in zip(points, owners, strict=True):
        j = owner
        while j >= 0:
            spread[j] += float(np.sum((p - rest[j]) ** 2))
            j = int(skeleton.parents[j])
    return np.sqrt(spread)


@dataclass(frozen=True)
class PoseLayout:
    """What one character's pose vector holds and how to turn it back into a motion.

    Attributes
    ----------
    skeleton : the training skeleton (first clip's)
    forward_axis : array (3,), the forward direction in the pelvis frame
    free_joints : array (F,), the joints whose local rotations are columns (all but the pelvis
        and the joints above it)
    pelvis_mean : array (4,), mean heading-free pelvis orientation
    joint_means : array (F, 4), mean local rotation of each free joint
    fixed_rotations : array (A, 4), the constant local rotations of the joints above the pelvis
    fixed_root_pos : array (3,), the constant file-root translation when the pelvis is not the
        file root (the Bandai ``joint_Root``)
    weights : array (7 + 3F,), per column, see the module docstring
    """

    skeleton: Skeleton
    forward_axis: np.ndarray
    free_joints: np.ndarray
    pelvis_mean: np.ndarray
    joint_means: np.ndarray
    fixed_rotations: np.ndarray
    fixed_root_pos: np.ndarray
    weights: np.ndarray

    @property
    def width(self) -> int:
        return ROOT_COLUMNS + 3 + 3 * len(self.free_joints)

    @classmethod
    def from_motions(cls, motions: Sequence[Motion]) -> PoseLayout:
        """Learn the layout (forward axis, mean rotations, weights) from clips of one skeleton."""
        if not motions:
            raise ModelError("need at least one clip to learn a pose layout")
        first = motions[0]
        skeleton = first.skeleton
        for m in motions[1:]:
            if not m.skeleton.same_topology(skeleton):
                raise ModelError(
                    f"clip {m.name!r} has a different skeleton ({m.n_joints} joints) from "
                    f"{first.name!r} ({first.n_joints}); a model needs clips of one skeleton"
                )
        chain = _chain_above_pelvis(skeleton)
        all_rot = np.concatenate([m.rotations for m in motions])
        if chain:
            fixed = np.stack([mean_quaternion(all_rot[:, j]) for j in chain])
            spread = np.abs(np.abs(np.einsum("tjk,jk->tj", all_rot[:, chain], fixed)) - 1.0).max()
            root_pos = np.concatenate([m.root_pos for m in motions])
            if spread > _ANCESTOR_TOLERANCE or np.ptp(root_pos, axis=0).max() > 1e-3:
                raise ModelError(
                    f"the joints above the pelvis ({', '.join(skeleton.names[j] for j in chain)}) move "
                    "in the training clips; a model needs them fixed and the body moved by the pelvis"
                )
            fixed_root_pos = root_pos.mean(axis=0)
        else:
            fixed, fixed_root_pos = np.zeros((0, 4)), np.zeros(3)
        # The forward axis is a body property; one clip's estimate wobbles by a few degrees with
        # its pelvis tilt, so average it over (up to 32 of) the clips.
        picks = motions[:: max(1, len(motions) // 32)]
        axes = np.stack([ops.pelvis_forward_axis(m) for m in picks])
        forward = axes.sum(axis=0) / np.linalg.norm(axes.sum(axis=0))
        free = np.array(
            [j for j in range(skeleton.n_joints) if j != skeleton.pelvis and j not in chain], dtype=np.int64
        )
        nh = np.concatenate([_heading_free(m, forward)[1] for m in motions])
        joint_means = (
            np.stack([mean_quaternion(all_rot[:, j]) for j in free]) if len(free) else np.zeros((0, 4))
        )
        spread = _subtree_spread(skeleton)
        rest = skeleton.rest_positions()
        n = skeleton.n_joints + len(skeleton.end_sites)
        horizontal = rest[:, [0, 2]] - rest[skeleton.pelvis, [0, 2]]
        w_heading = np.sqrt(np.sum(horizontal**2))
        # A leaf without an end site moves nothing; a small weight keeps its columns in the model.
        floor = 1e-2 * max(float(spread.max()), 1e-9)
        joint_w = np.maximum(spread[free], floor)
        weights = np.concatenate(
            [
                np.full(3, np.sqrt(n)),
                [w_heading],
                np.full(3, max(spread[skeleton.pelvis], floor)),
                np.repeat(joint_w, 3),
            ]
        ) / np.sqrt(n)
        return cls(
            skeleton=skeleton,
            forward_axis=forward,
            free_joints=free,
            pelvis_mean=mean_quaternion(nh),
            joint_means=joint_means,
            fixed_rotations=fixed,
            fixed_root_pos=fixed_root_pos,
            weights=weights,
        )

    # -- encode ------------------------------------------------------------------------------
    def encode(self, motion: Motion, frame_pos: np.ndarray, frame_yaw: float) -> np.ndarray:
        """One character's pose vectors, shape (T, width), in the frame (pos (2,) x/z, yaw)."""
        pos, nh, yaw = _heading_free(motion, self.forward_axis)
        out = np.empty((motion.n_frames, self.width))
        rel = pos[:, [0, 2]] - frame_pos
        c, s = np.cos(frame_yaw), np.sin(frame_yaw)
        # Undo the frame's yaw: world (x, z) = R(yaw) (x', z') with R as quats_about_y applies it.
        out[:, 0] = c * rel[:, 0] - s * rel[:, 1]
        out[:, 1] = s * rel[:, 0] + c * rel[:, 1]
        out[:, 2] = pos[:, 1]
        rel_yaw = yaw - frame_yaw
        out[:, 3] = rel_yaw - 2.0 * np.pi * np.round(rel_yaw[0] / (2.0 * np.pi))
        out[:, 4:7] = expmap_from_quats(quat_multiply(quat_conjugate(self.pelvis_mean), nh))
        rel_q = quat_multiply(quat_conjugate(self.joint_means)[None], motion.rotations[:, self.free_joints])
        out[:, 7:] = expmap_from_quats(rel_q).reshape(motion.n_frames, -1)
        return out

    # -- decode ------------------------------------------------------------------------------
    @cached_property
    def _rotation_means(self) -> np.ndarray:
        """(1 + F, 4): the pelvis mean then the free joints' means, the order of the columns."""
        return np.concatenate((self.pelvis_mean[None], self.joint_means))

    @cached_property
    def _pelvis_anchor(self) -> tuple[list[int], np.ndarray, np.ndarray, np.ndarray]:
        """The joints above the pelvis, then the pelvis's fixed parent frame in the world: its
        position (3,), metres, its inverse orientation as a matrix (3, 3), and that inverse
        times a quarter-turn quaternion about +Y in both halves, (2, 4), so that
        ``inverse * about_y(theta) = cos(theta/2) * [0] + sin(theta/2) * [1]``. All fixed, so
        worked out once rather than per decode."""
        skeleton = self.skeleton
        chain = _chain_above_pelvis(skeleton)
        anchor_pos, anchor_q = self.fixed_root_pos.copy(), np.array([0.0, 0.0, 0.0, 1.0])
        if chain:
            anchor_q = self.fixed_rotations[0].copy()
        for k, j in enumerate(chain[1:], start=1):
            anchor_pos = anchor_pos + quat_rotate(anchor_q, skeleton.offsets[j])
            anchor_q = quat_multiply(anchor_q, self.fixed_rotations[k])
        inv = quat_conjugate(anchor_q)
        turn = np.stack((inv, quat_multiply(inv, np.array([0.0, 1.0, 0.0, 0.0]))))
        return chain, anchor_pos, matrices_from_quats(inv), turn

    def decode(self, poses: np.ndarray, frame_pos: np.ndarray, frame_yaw: float, fps: float) -> Motion:
        """A motion from pose vectors (T, width) placed in the world frame (pos (2,), yaw)."""
        t = len(poses)
        c, s = np.cos(frame_yaw), np.sin(frame_yaw)
        world = np.empty((t, 3))
        world[:, 0] = c * poses[:, 0] + s * poses[:, 1] + frame_pos[0]
        world[:, 2] = -s * poses[:, 0] + c * poses[:, 1] + frame_pos[1]
        world[:, 1] = poses[:, 2]
        # The pelvis and the free joints' columns are consecutive exponential maps about their
        # means: one conversion for all of them.
        exps = quats_from_expmap(poses[:, ROOT_COLUMNS:].reshape(t, -1, 3))
        q = quat_multiply(self._rotation_means[None], exps)
        chain, anchor_pos, inv_matrix, turn = self._pelvis_anchor
        # The heading (about +Y) in the pelvis's parent frame, in closed form.
        half = 0.5 * (poses[:, 3] + frame_yaw)
        heading = np.cos(half)[:, None] * turn[0] + np.sin(half)[:, None] * turn[1]
        rotations = np.empty((t, self.skeleton.n_joints, 4))
        rotations[:, self.free_joints] = q[:, 1:]
        pelvis = self.skeleton.pelvis
        rotations[:, pelvis] = quat_multiply(heading, q[:, 0])
        if not chain:
            return Motion(self.skeleton, fps, world, rotations)
        # Express the pelvis in its fixed parent's frame.
        rotations[:, chain] = self.fixed_rotations[None]
        local = (world - anchor_pos) @ inv_matrix.T
        root = np.broadcast_to(self.fixed_root_pos, (t, 3)).copy()
        return Motion(self.skeleton, fps, root, rotations, {pelvis: local})


def _heading_free(motion: Motion, forward: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pelvis world position (T, 3), heading-free orientation (T, 4), unwrapped heading (T,)."""
    pos, quat = ops.pelvis_transforms(motion)
    yaw = np.unwrap(heading_angles(quat, forward))
    nh = quat_multiply(quats_about_y(-yaw), quat)
    return pos, nh, yaw


def unit_frame(motion: Motion, forward: np.ndarray) -> tuple[np.ndarray, float]:
    """A unit's frame: the pelvis ground position at its first frame (x, z) and its mean heading."""
    pos, quat = ops.pelvis_transforms(motion)
    yaw = heading_angles(quat, forward)
    mean_yaw = float(np.arctan2(np.sin(yaw).mean(), np.cos(yaw).mean()))
    return pos[0, [0, 2]].copy(), mean_yaw


@dataclass(frozen=True)
class SceneLayout:
    """K characters' pose vectors side by side; character 1 defines the unit frame."""

    characters: tuple[PoseLayout, ...]

    @property
    def n_characters(self) -> int:
        return len(self.characters)

    @property
    def width(self) -> int:
        return sum(c.width for c in self.characters)

    @property
    def weights(self) -> np.ndarray:
        return np.concatenate([c.weights for c in self.characters])

    @cached_property
    def offsets(self) -> np.ndarray:
        """Column where each character's block starts, shape (K + 1,); computed once, read-only."""
        out = np.concatenate(([0], np.cumsum([c.width for c in self.characters])))
        out.flags.writeable = False
        return out

    def encode(self, motions: Sequence[Motion]) -> np.ndarray:
        """Pose vectors (T, width) of one unit's K characters, in character 1's unit frame."""
        if len(motions) != self.n_characters:
            raise ModelError(f"this model has {self.n_characters} characters, got {len(motions)} motions")
        frame_pos, frame_yaw = unit_frame(motions[0], self.characters[0].forward_axis)
        return np.concatenate(
            [c.encode(m, frame_pos, frame_yaw) for c, m in zip(self.characters, motions, strict=True)], axis=1
        )

    def decode(self, poses: np.ndarray, frame_pos: np.ndarray, frame_yaw: float, fps: float) -> list[Motion]:
        o = self.offsets
        return [
            c.decode(poses[:, o[k] : o[k + 1]], frame_pos, frame_yaw, fps)
            for k, c in enumerate(self.characters)
        ]
