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
    """The joints at one hierarchy depth, and where their parents sit in the level above.

    ``parent_slot`` indexes the parent among the previous level's inner joints (those with
    children): only their orientations and positions are carried from one level to the next.
    """

    joints: np.ndarray
    parents: np.ndarray
    parent_slot: np.ndarray
    inner: np.ndarray  # boolean over ``joints``: the joint has children


def _depth_levels(skeleton: Skeleton) -> list[_Level]:
    parents = [int(p) for p in skeleton.parents]
    has_children = [False] * len(parents)
    for p in parents[1:]:
        has_children[p] = True
    levels = []
    current = [0]
    while current:
        inner = [j for j in current if has_children[j]]
        slot = {j: i for i, j in enumerate(inner)}
        current = [j for j in range(1, len(parents)) if parents[j] in slot]
        if current:
            levels.append(
                _Level(
                    np.asarray(current),
                    skeleton.parents[current],
                    np.asarray([slot[parents[j]] for j in current]),
                    np.asarray([has_children[j] for j in current]),
                )
            )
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


def _transforms(
    skeleton: Skeleton,
    translations: np.ndarray,
    moving: dict[int, np.ndarray],
    rotations: np.ndarray,
    *,
    orientations: bool,
) -> tuple[np.ndarray, np.ndarray | None]:
    """FK, one batch of numpy operations per hierarchy depth.

    Parameters
    ----------
    translations : (T, J, 3) local translations, or (1, J, 3) rest offsets; moving : joint ->
        (T, 3) translations that override them (the root, the Bandai Hips); rotations :
        (T, J, 4) local quaternions
    orientations : also return every joint's world orientation (positions never need the
        leaves' ones, so ``forward_kinematics`` skips those products)

    Returns
    -------
    positions (T, J, 3) and orientations (T, J, 4) or None

    Notes
    -----
    Each depth works component-major ((3, n, T), (4, n, T): contiguous rows for every
    product) on small arrays gathered from the inputs, and only the joints with children
    are carried to the next depth. No whole-clip intermediate is allocated: fresh
    multi-megabyte arrays page-fault on every call (820 faults a CMU 01_01 call before, 380
    now, the output's own).
    """
    n_frames, n_joints = rotations.shape[0], skeleton.n_joints
    positions = np.empty((n_frames, n_joints, 3))
    world = np.empty((n_frames, n_joints, 4)) if orientations else None
    root_t = moving[0] if 0 in moving else np.broadcast_to(translations[:, 0], (n_frames, 3))
    positions[:, 0] = root_t
    carried_p = np.ascontiguousarray(root_t.T[:, None, :])  # (3, 1, T)
    carried_q = np.ascontiguousarray(rotations[:, :1].transpose(2, 1, 0))  # (4, 1, T)
    if world is not None:
        world[:, 0] = rotations[:, 0]
    for level in _depth_levels(skeleton):
        joints = level.joints
        parent_q = np.take(carried_q, level.parent_slot, axis=1)
        v = np.ascontiguousarray(np.take(translations, joints, axis=1).transpose(2, 1, 0))
        if any(int(j) in moving for j in joints):
            v = np.repeat(v, n_frames, axis=2) if v.shape[2] == 1 else v.copy()
            for i, j in enumerate(joints):
                if int(j) in moving:
                    v[:, i] = moving[int(j)].T
        pos = _qrot_add(parent_q, v, np.take(carried_p, level.parent_slot, axis=1))
        positions[:, joints] = pos.transpose(2, 1, 0)
        keep = slice(None) if world is not None else level.inner
        local_q = np.ascontiguousarray(np.take(rotations, joints[keep], axis=1).transpose(2, 1, 0))
        quats = _qmul(parent_q[:, keep], local_q)
        if world is not None:
            world[:, joints] = quats.transpose(2, 1, 0)
            quats = quats[:, level.inner]
        carried_p, carried_q = pos[:, level.inner], quats
    return positions, world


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
    pos, quats = _transforms(skeleton, local_translations, {}, rotations, orientations=True)
    assert quats is not None
    return pos, quats


def _motion_arrays(motion: Motion) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    """The rest offsets (1, J, 3), and the root's and moving joints' translations (T, 3).

    Bones stay (1, J, 3) and broadcast over frames: no (T, J, 3) array of repeated offsets.
    """
    moving = {j: np.asarray(v) for j, v in motion.joint_translations.items()}
    moving[0] = np.asarray(motion.root_pos)
    return np.asarray(motion.skeleton.offsets)[None], moving


def forward_kinematics_full(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global positions (T, J, 3), metres, and orientations (T, J, 4) of every joint."""
    offsets, moving = _motion_arrays(motion)
    pos, quats = _transforms(motion.skeleton, offsets, moving, motion.rotations, orientations=True)
    assert quats is not None
    return pos, quats


def forward_kinematics(motion: Motion) -> np.ndarray:
    """Global positions of the J joints in file order (end sites not included).

    Returns
    -------
    array, shape (T, J, 3), metres, world frame
    """
    offsets, moving = _motion_arrays(motion)
    return _transforms(motion.skeleton, offsets, moving, motion.rotations, orientations=False)[0]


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
