"""Forward kinematics, vectorised over frames and batched by hierarchy depth.

Arrays are laid out component-major inside ((4, J, T) and (3, J, T)) so that every quaternion
product works on contiguous rows; this, and one set of array operations per depth instead of
per joint, is what brings a 2752-frame, 31-joint clip to a few milliseconds.
"""

from __future__ import annotations

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_rotate
from motionmodel.core.skeleton import Skeleton


def _depth_levels(skeleton: Skeleton) -> list[tuple[np.ndarray, np.ndarray]]:
    depths = skeleton.depths()
    levels = []
    for d in range(1, int(depths.max(initial=0)) + 1):
        joints = np.flatnonzero(depths == d)
        levels.append((joints, skeleton.parents[joints]))
    return levels


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def _qrot(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    qx, qy, qz, qw = q
    vx, vy, vz = v
    tx = 2.0 * (qy * vz - qz * vy)
    ty = 2.0 * (qz * vx - qx * vz)
    tz = 2.0 * (qx * vy - qy * vx)
    return np.stack(
        [
            vx + qw * tx + (qy * tz - qz * ty),
            vy + qw * ty + (qz * tx - qx * tz),
            vz + qw * tz + (qx * ty - qy * tx),
        ]
    )


def _transforms_component_major(
    skeleton: Skeleton, translations: np.ndarray, rotations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """FK on (3, J, T) translations and (4, J, T) rotations; returns the same layouts."""
    positions = np.empty_like(translations)
    orientations = np.empty_like(rotations)
    positions[:, 0] = translations[:, 0]
    orientations[:, 0] = rotations[:, 0]
    for joints, parents in _depth_levels(skeleton):
        parent_q = orientations[:, parents]
        orientations[:, joints] = _qmul(parent_q, rotations[:, joints])
        positions[:, joints] = positions[:, parents] + _qrot(parent_q, translations[:, joints])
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
    pos, quats = _transforms_component_major(
        skeleton,
        np.ascontiguousarray(np.transpose(local_translations, (2, 1, 0))),
        np.ascontiguousarray(np.transpose(rotations, (2, 1, 0))),
    )
    return np.ascontiguousarray(pos.transpose(2, 1, 0)), np.ascontiguousarray(quats.transpose(2, 1, 0))


def _motion_translations(motion: Motion) -> np.ndarray:
    """The motion's local translations laid out (3, J, T)."""
    t = np.empty((3, motion.n_joints, motion.n_frames))
    t[:] = motion.skeleton.offsets.T[:, :, None]
    t[:, 0] = motion.root_pos.T
    for joint, values in motion.joint_translations.items():
        t[:, joint] = values.T
    return t


def forward_kinematics_full(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global positions (T, J, 3), metres, and orientations (T, J, 4) of every joint."""
    pos, quats = _transforms_component_major(
        motion.skeleton,
        _motion_translations(motion),
        np.ascontiguousarray(np.transpose(motion.rotations, (2, 1, 0))),
    )
    return np.ascontiguousarray(pos.transpose(2, 1, 0)), np.ascontiguousarray(quats.transpose(2, 1, 0))


def forward_kinematics(motion: Motion) -> np.ndarray:
    """Global positions of the J joints in file order (end sites not included).

    Returns
    -------
    array, shape (T, J, 3), metres, world frame
    """
    pos, _ = _transforms_component_major(
        motion.skeleton,
        _motion_translations(motion),
        np.ascontiguousarray(np.transpose(motion.rotations, (2, 1, 0))),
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
