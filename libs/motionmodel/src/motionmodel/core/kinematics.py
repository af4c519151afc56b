"""Forward kinematics, vectorised over frames and batched by hierarchy depth."""

from __future__ import annotations

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_multiply, quat_rotate
from motionmodel.core.skeleton import Skeleton


def _depth_levels(skeleton: Skeleton) -> list[tuple[np.ndarray, np.ndarray]]:
    depths = skeleton.depths()
    levels = []
    for d in range(1, int(depths.max(initial=0)) + 1):
        joints = np.flatnonzero(depths == d)
        levels.append((joints, skeleton.parents[joints]))
    return levels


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
    positions = np.empty_like(local_translations)
    orientations = np.empty_like(rotations)
    positions[:, 0] = local_translations[:, 0]
    orientations[:, 0] = rotations[:, 0]
    # All joints of one depth at once: a handful of array operations instead of one per joint.
    for joints, parents in _depth_levels(skeleton):
        parent_q = orientations[:, parents]
        orientations[:, joints] = quat_multiply(parent_q, rotations[:, joints])
        positions[:, joints] = positions[:, parents] + quat_rotate(parent_q, local_translations[:, joints])
    return positions, orientations


def forward_kinematics(motion: Motion) -> np.ndarray:
    """Global positions of the J joints in file order (end sites not included).

    Returns
    -------
    array, shape (T, J, 3), metres, world frame
    """
    return global_transforms(motion.skeleton, motion.local_translations(), motion.rotations)[0]


def forward_kinematics_full(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global positions (T, J, 3) and orientations (T, J, 4) of every joint."""
    return global_transforms(motion.skeleton, motion.local_translations(), motion.rotations)


def end_site_positions(motion: Motion, positions: np.ndarray, orientations: np.ndarray) -> np.ndarray:
    """World positions of the skeleton's end sites, shape (T, E, 3), metres."""
    sites = motion.skeleton.end_sites
    if not sites:
        return np.zeros((motion.n_frames, 0, 3))
    parents = np.array([s.parent for s in sites])
    offsets = np.stack([s.offset for s in sites])
    return positions[:, parents] + quat_rotate(orientations[:, parents], np.broadcast_to(offsets, (motion.n_frames, *offsets.shape)))
