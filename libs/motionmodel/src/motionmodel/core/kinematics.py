"""Forward kinematics: world positions and orientations of every joint, every frame.

The walk down the hierarchy is the compiled loop of core/kernels.py (each frame, each joint
after its parent); this module turns a :class:`Motion` or a skeleton with per-frame
translations into its arguments. Translations that never change (the bones) are read from
the skeleton's rest offsets, so no (T, J, 3) array of repeated offsets is ever built.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_rotate
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import MotionShapeError


def _transforms(
    parents: np.ndarray,
    rest: np.ndarray,
    moving: dict[int, np.ndarray] | np.ndarray,
    rotations: np.ndarray,
    *,
    orientations: bool,
) -> tuple[np.ndarray, np.ndarray | None]:
    """FK from ``rest`` (J, 3) translations, overridden per frame for the ``moving`` joints:
    a dict joint -> (T, 3), or the first M joints' (T, M, 3) translations at once.

    Returns positions (T, J, 3) and, with ``orientations``, world rotations (T, J, 4).
    """
    n_frames, n_joints = rotations.shape[:2]
    if isinstance(moving, np.ndarray):
        rows = np.full(n_joints, -1, dtype=np.int64)
        rows[: moving.shape[1]] = np.arange(moving.shape[1])
        translations = np.ascontiguousarray(np.moveaxis(moving, 1, 0), dtype=np.float64)
    else:
        rows = np.full(n_joints, -1, dtype=np.int64)
        rows[list(moving)] = np.arange(len(moving))
        per_frame = [np.broadcast_to(t, (n_frames, 3)) for t in moving.values()]
        translations = np.stack(per_frame) if per_frame else np.zeros((0, n_frames, 3))
    positions = np.empty((n_frames, n_joints, 3))
    world = np.empty((n_frames if orientations else 1, n_joints, 4))
    from motionmodel.core import kernels  # numba's import costs a second: only callers pay it

    kernels.forward_kinematics(
        np.asarray(parents, dtype=np.int64),
        np.ascontiguousarray(rest, dtype=np.float64),
        rows,
        translations,
        np.ascontiguousarray(rotations, dtype=np.float64),
        positions,
        world,
    )
    return positions, world if orientations else None


def chain_transforms(
    parents: np.ndarray, rest: np.ndarray, moving: dict[int, np.ndarray], rotations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, J, 3) and rotations (T, J, 4) of any small hierarchy.

    Parameters
    ----------
    parents : array (J,), int, -1 for the root, every parent before its child
    rest : array (J, 3), each joint's translation in its parent when it does not move
    moving : joint -> (T, 3) translation per frame, for the joints that move (the root)
    rotations : array (T, J, 4), local unit quaternions (x, y, z, w)

    Raises
    ------
    MotionShapeError
        when a parent comes after its child (the compiled walk would read a world rotation
        it has not computed yet)
    """
    order = np.asarray(parents, dtype=np.int64)
    if len(order) and (
        order[0] != -1 or np.any(order[1:] >= np.arange(1, len(order))) or np.any(order[1:] < 0)
    ):
        raise MotionShapeError("chain_transforms needs the root first and every parent before its child")
    pos, quats = _transforms(order, rest, moving, rotations, orientations=True)
    assert quats is not None
    return pos, quats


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
    pos, quats = _transforms(
        skeleton.parents, skeleton.offsets, local_translations, rotations, orientations=True
    )
    assert quats is not None
    return pos, quats


def _moving(motion: Motion) -> dict[int, np.ndarray]:
    """The root's and the moving joints' translations (T, 3)."""
    moving = {0: np.asarray(motion.root_pos)}
    moving.update((j, np.asarray(t)) for j, t in motion.joint_translations.items())
    return moving


def forward_kinematics_full(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Global positions (T, J, 3), metres, and orientations (T, J, 4) of every joint."""
    sk = motion.skeleton
    pos, quats = _transforms(sk.parents, sk.offsets, _moving(motion), motion.rotations, orientations=True)
    assert quats is not None
    return pos, quats


def forward_kinematics(motion: Motion) -> np.ndarray:
    """Global positions of the J joints in file order (end sites not included).

    Returns
    -------
    array, shape (T, J, 3), metres, world frame
    """
    sk = motion.skeleton
    return _transforms(sk.parents, sk.offsets, _moving(motion), motion.rotations, orientations=False)[0]


def end_site_positions(motion: Motion, positions: np.ndarray, orientations: np.ndarray) -> np.ndarray:
    """World positions of the skeleton's end sites, shape (T, E, 3), metres."""
    sites = motion.skeleton.end_sites
    if not sites:
        return np.zeros((motion.n_frames, 0, 3))
    parents = np.array([s.parent for s in sites])
    offsets = np.broadcast_to(np.stack([s.offset for s in sites]), (motion.n_frames, len(sites), 3))
    return positions[:, parents] + quat_rotate(orientations[:, parents], offsets)


def point_heights(
    parents: np.ndarray,
    site_parents: Sequence[int],
    site_offsets: np.ndarray,
    local_translations: np.ndarray,
    rotations: np.ndarray,
) -> np.ndarray:
    """World heights (y) of every joint, then every end site, for a few frames.

    What the BVH reader needs to tell where a character's feet land before it has built a
    skeleton, so it takes the hierarchy and the end sites directly.

    Parameters
    ----------
    parents : array, shape (J,), int64, -1 for the root
    site_parents, site_offsets : the end sites' joints, and their offsets (E, 3) in the
        translations' unit
    local_translations : array, shape (T, J, 3), each joint's translation in its parent
    rotations : array, shape (T, J, 4), unit quaternions (x, y, z, w), local to each parent

    Returns
    -------
    array, shape (T, J + E), in the translations' length unit: the J joints in file order,
    then the E end sites in order
    """
    # The end sites join the hierarchy as joints of their own (at rest, unrotated), so one
    # kernel call places everything: rotating the sites afterwards in numpy cost ten times
    # the FK of these few frames.
    n_frames, n_joints = rotations.shape[:2]
    n_points = n_joints + len(site_parents)
    rest = np.zeros((n_points, 3))
    rest[n_joints:] = site_offsets
    all_rotations = np.empty((n_frames, n_points, 4))
    all_rotations[:, :n_joints] = rotations
    all_rotations[:, n_joints:] = (0.0, 0.0, 0.0, 1.0)
    all_parents = np.concatenate([np.asarray(parents), np.asarray(site_parents)])
    positions, _ = _transforms(all_parents, rest, local_translations, all_rotations, orientations=False)
    return positions[..., 1]
