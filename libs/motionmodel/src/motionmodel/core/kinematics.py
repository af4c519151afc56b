"""Forward kinematics, vectorised over frames and batched by hierarchy depth.

Arrays are laid out component-major inside ((4, J, T) and (3, J, T)) so that every quaternion
product works on contiguous rows; this, and one set of array operations per depth instead of
per joint, is what brings a 2752-frame, 31-joint clip to a few milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import matrices_from_quats, quat_rotate
from motionmodel.core.skeleton import Skeleton


@dataclass(frozen=True)
class _Level:
    """The joints at one hierarchy depth: indices, parents, and which of them have children."""

    joints: np.ndarray
    parents: np.ndarray
    inner: np.ndarray  # boolean over ``joints``: the joint has children (its orientation is needed)


def _depth_levels(skeleton: Skeleton) -> list[_Level]:
    parents = [int(p) for p in skeleton.parents]
    depths = [0] * len(parents)
    for j in range(1, len(parents)):
        depths[j] = depths[parents[j]] + 1
    has_children = np.zeros(len(parents), dtype=bool)
    has_children[skeleton.parents[1:]] = True
    by_depth: dict[int, list[int]] = {}
    for j in range(1, len(parents)):
        by_depth.setdefault(depths[j], []).append(j)
    levels = []
    for d in sorted(by_depth):
        joints = np.asarray(by_depth[d])
        levels.append(_Level(joints, skeleton.parents[joints], has_children[joints]))
    return levels


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products of (4, ...) component-major quaternions, built in place row by row."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    x, y, z, w = out
    np.multiply(aw, bx, out=x)
    x += ax * bw
    x += ay * bz
    x -= az * by
    np.multiply(aw, by, out=y)
    y -= ax * bz
    y += ay * bw
    y += az * bx
    np.multiply(aw, bz, out=z)
    z += ax * by
    z -= ay * bx
    z += az * bw
    np.multiply(aw, bw, out=w)
    w -= ax * bx
    w -= ay * by
    w -= az * bz
    return out


def _qrot_add(q: np.ndarray, v: np.ndarray, base: np.ndarray) -> np.ndarray:
    """``base + q v q*`` for (4, n, T) quaternions, (3, n, T or 1) vectors, (3, n, T) bases.

    v + w t + qv x t with t = 2 qv x v. ``v`` is usually a bone (3, n, 1), broadcast over
    frames, so the first cross product reads three small arrays.
    """
    qx, qy, qz, qw = q
    vx, vy, vz = v + v
    tx = qy * vz
    tx -= qz * vy
    ty = qz * vx
    ty -= qx * vz
    tz = qx * vy
    tz -= qy * vx
    out = base + v
    ox, oy, oz = out
    ox += qw * tx
    ox += qy * tz
    ox -= qz * ty
    oy += qw * ty
    oy += qz * tx
    oy -= qx * tz
    oz += qw * tz
    oz += qx * ty
    oz -= qy * tx
    return out


def _transforms_component_major(
    skeleton: Skeleton,
    translations: np.ndarray,
    moving: dict[int, np.ndarray],
    rotations: np.ndarray,
    *,
    leaf_orientations: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """FK on component-major arrays.

    Parameters
    ----------
    translations : (3, J, T) local translations, or (3, J, 1) rest offsets with the root's
        translation in ``moving[0]``; moving : joint -> (3, T) translations that override
        ``translations`` (the root, the Bandai Hips); rotations : (4, J, T) local quaternions
    leaf_orientations : compute the orientations of joints without children; positions
        never need them, so ``forward_kinematics`` skips those products

    Returns
    -------
    positions (3, J, T) and orientations (4, J, T); without ``leaf_orientations`` the leaves'
    orientations are left unset.
    """
    n_frames = rotations.shape[2]
    positions = np.empty((3, skeleton.n_joints, n_frames))
    orientations = np.empty_like(rotations)
    positions[:, 0] = moving.get(0, translations[:, 0])
    orientations[:, 0] = rotations[:, 0]
    for level in _depth_levels(skeleton):
        joints, parents = level.joints, level.parents
        parent_q = orientations[:, parents]
        v = translations[:, joints]
        if any(int(j) in moving for j in joints):
            v = np.repeat(v, n_frames, axis=2) if v.shape[2] == 1 else v
            for i, j in enumerate(joints):
                if int(j) in moving:
                    v[:, i] = moving[int(j)]
        positions[:, joints] = _qrot_add(parent_q, v, positions[:, parents])
        if leaf_orientations or level.inner.all():
            orientations[:, joints] = _qmul(parent_q, rotations[:, joints])
        elif level.inner.any():
            inner = joints[level.inner]
            orientations[:, inner] = _qmul(parent_q[:, level.inner], rotations[:, inner])
    return positions, orientations


def global_transforms(
    skeleton: Skeleton, local_translations: np.ndarray, rotations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Global joint positions and orientations.

    Parameters
    ----------
    local_translations : array, shape (T, J, 3), metres, each joint's translation in its parent
    rotations : array, shape (T, J, 4), unit quaternions (x, y, z, w), local to each parent

    Returns
    -------
    positions : array, shape (T, J, 3), metres, world frame
    orientations : array, shape (T, J, 4), world-frame unit quaternions
    """
    t = np.ascontiguousarray(np.transpose(local_translations, (2, 1, 0)))
    pos, quats = _transforms_component_major(skeleton, t, {}, _component_major(rotations))
    return np.ascontiguousarray(pos.transpose(2, 1, 0)), np.ascontiguousarray(quats.transpose(2, 1, 0))


def _component_major(rotations: np.ndarray) -> np.ndarray:
    """(T, J, 4) quaternions as a contiguous (4, J, T) array."""
    return np.ascontiguousarray(np.transpose(rotations, (2, 1, 0)))


def _motion_arrays(motion: Motion) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """The rest offsets (3, J, 1), and the root's and moving joints' translations -> (3, T).

    Bones stay (3, J, 1) and broadcast over frames: no (3, J, T) array of repeated offsets.
    """
    moving = {j: np.asarray(v).T for j, v in motion.joint_translations.items()}
    moving[0] = np.asarray(motion.root_pos).T
    return np.asarray(motion.skeleton.offsets).T[:, :, None], moving


def forward_kinematics_full(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global positions (T, J, 3), metres, and orientations (T, J, 4) of every joint."""
    offsets, moving = _motion_arrays(motion)
    pos, quats = _transforms_component_major(
        motion.skeleton, offsets, moving, _component_major(motion.rotations)
    )
    return np.ascontiguousarray(pos.transpose(2, 1, 0)), np.ascontiguousarray(quats.transpose(2, 1, 0))


def forward_kinematics(motion: Motion) -> np.ndarray:
    """Global positions of the J joints in file order (end sites not included).

    Returns
    -------
    array, shape (T, J, 3), metres, world frame
    """
    offsets, moving = _motion_arrays(motion)
    pos, _ = _transforms_component_major(
        motion.skeleton, offsets, moving, _component_major(motion.rotations), leaf_orientations=False
    )
    return np.ascontiguousarray(pos.transpose(2, 1, 0))


def end_site_positions(motion: Motion, positions: np.ndarray, orientations: np.ndarray) -> np.ndarray:
    """World positions of the skeleton's end sites, shape (T, E, 3), metres."""
    sites = motion.skeleton.end_sites
    if not sites:
        return np.zeros((motion.n_frames, 0, 3))
    parents = np.array([s.parent for s in sites])
    offsets = np.broadcast_to(np.stack([s.offset for s in sites]), (motion.n_frames, len(sites), 3))
    return positions[:, parents] + quat_rotate(orientations[:, parents], offsets)


def joint_and_end_site_positions(
    skeleton: Skeleton, local_translations: np.ndarray, rotations: np.ndarray
) -> np.ndarray:
    """World positions of every joint, then every end site, for a few frames.

    Composes 3x3 matrices, one ``matmul`` per hierarchy depth: for a handful of frames the
    cost of FK is the number of numpy calls, not arithmetic, and this makes three calls a
    depth where the quaternion path makes forty. (For whole clips the quaternion path is
    faster; both are tested against an independent matrix chain.)

    Parameters
    ----------
    local_translations : array, shape (T, J, 3), each joint's translation in its parent
    rotations : array, shape (T, J, 4), unit quaternions (x, y, z, w), local to each parent

    Returns
    -------
    array, shape (T, J + E, 3), in the translations' length unit: the J joints in file order,
    then the E end sites in ``skeleton.end_sites`` order
    """
    local = matrices_from_quats(rotations)
    world = np.empty_like(local)
    pos = np.empty((local.shape[0], skeleton.n_joints + len(skeleton.end_sites), 3))
    world[:, 0] = local[:, 0]
    pos[:, 0] = local_translations[:, 0]
    for level in _depth_levels(skeleton):
        joints, parents = level.joints, level.parents
        parent_world = world[:, parents]
        world[:, joints] = parent_world @ local[:, joints]
        pos[:, joints] = pos[:, parents] + (parent_world @ local_translations[:, joints, :, None])[..., 0]
    if skeleton.end_sites:
        parents = np.array([s.parent for s in skeleton.end_sites])
        offsets = np.stack([s.offset for s in skeleton.end_sites])
        pos[:, skeleton.n_joints :] = pos[:, parents] + (world[:, parents] @ offsets[:, :, None])[..., 0]
    return pos
