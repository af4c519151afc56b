"""Forward kinematics, vectorised over frames and batched by hierarchy depth.

Arrays are laid out component-major inside ((4, J, T) and (3, J, T)) so that every quaternion
product works on contiguous rows; this, and one set of array operations per depth instead of
per joint, is what brings a 2752-frame, 31-joint clip to a few milliseconds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_rotate
from motionmodel.core.skeleton import Skeleton


@dataclass(frozen=True)
class _Level:
    """The joints at one hierarchy depth, those with children first, and where their parents
    sit among the previous level's carried joints.

    Only the joints with children (the first ``n_inner``) carry their orientations and
    positions to the next depth; putting them first makes that a slice, not a copy.
    """

    joints: np.ndarray
    parents: np.ndarray
    parent_slot: np.ndarray
    n_inner: int


def _depth_levels(skeleton: Skeleton) -> tuple[_Level, ...]:
    return _levels_of(skeleton.parents.tobytes())


def _read_only(values: list[int]) -> np.ndarray:
    array = np.asarray(values)
    array.setflags(write=False)  # shared through the cache
    return array


@lru_cache(maxsize=64)
def _levels_of(parents_bytes: bytes) -> tuple[_Level, ...]:
    """The depth plan of one topology, keyed by the parents' bytes: a service reads and
    animates the same few skeletons over and over, and building the plan is Python work per
    joint (0.2 ms for the 100 joints of an iClone character, as much as the FK it serves)."""
    parents = np.frombuffer(parents_bytes, dtype=np.int64).tolist()
    n = len(parents)
    depth = [0] * n
    has_children = [False] * n
    for j in range(1, n):
        depth[j] = depth[parents[j]] + 1
        has_children[parents[j]] = True
    by_depth: list[list[int]] = [[] for _ in range(max(depth, default=0) + 1)]
    for j in range(n):
        by_depth[depth[j]].append(j)
    levels = []
    carried = [0]
    for current in by_depth[1:]:
        inner = [j for j in current if has_children[j]]
        ordered = inner + [j for j in current if not has_children[j]]
        slot = {j: i for i, j in enumerate(carried)}
        levels.append(
            _Level(
                _read_only(ordered),
                _read_only([parents[j] for j in ordered]),
                _read_only([slot[parents[j]] for j in ordered]),
                len(inner),
            )
        )
        carried = inner
    return tuple(levels)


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
    # Blocks of frames, so that a depth's temporaries stay in cache between its forty
    # operations: CMU 01_01 (2752 frames) in blocks of 688 takes 7.3 ms instead of 11.5
    # (minima on a loaded machine; medians 8.4 against 16).
    blocks = -(-n_frames * n_joints // _BLOCK_JOINT_FRAMES)  # even blocks, none left tiny
    rows = max(1, -(-n_frames // max(blocks, 1)))
    for start in range(0, n_frames, rows):
        block = slice(start, start + rows)
        _transforms_block(
            skeleton,
            translations if translations.shape[0] == 1 else translations[block],
            {j: t[block] for j, t in moving.items()},
            rotations[block],
            positions[block],
            None if world is None else world[block],
        )
    return positions, world


# Joint-frames per FK block: about 20,000 keep a depth's component-major temporaries (a few
# hundred kB) in a core's L2 cache.
_BLOCK_JOINT_FRAMES = 21_000


def _transforms_block(
    skeleton: Skeleton,
    translations: np.ndarray,
    moving: dict[int, np.ndarray],
    rotations: np.ndarray,
    positions: np.ndarray,
    world: np.ndarray | None,
) -> None:
    """``_transforms`` on one block of frames, written into ``positions`` and ``world``."""
    n_frames = rotations.shape[0]
    root_t = moving[0] if 0 in moving else np.broadcast_to(translations[:, 0], (n_frames, 3))
    # Positions gather component-major, one contiguous row per joint and axis, and are
    # transposed into the (T, J, 3) output once per block rather than once per depth.
    gathered = np.empty((3, positions.shape[1], n_frames))
    gathered[:, 0] = root_t.T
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
        gathered[:, joints] = pos
        inner = slice(0, level.n_inner)
        keep = slice(None) if world is not None else inner
        local_q = np.ascontiguousarray(np.take(rotations, joints[keep], axis=1).transpose(2, 1, 0))
        quats = _qmul(parent_q[:, keep], local_q)
        if world is not None:
            world[:, joints] = quats.transpose(2, 1, 0)
            quats = quats[:, inner]
        carried_p, carried_q = pos[:, inner], quats
    positions[...] = gathered.transpose(2, 1, 0)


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


@dataclass(frozen=True)
class _BreadthFirst:
    """A topology in breadth-first order: each depth is one contiguous run of joints.

    ``order[i]`` is the file index of breadth-first joint i and ``rank`` its inverse;
    ``levels`` holds, per depth below the root, the run ``start:stop`` and its parents'
    breadth-first indices.
    """

    order: np.ndarray
    rank: np.ndarray
    levels: tuple[tuple[int, int, np.ndarray], ...]


@lru_cache(maxsize=64)
def _breadth_first(parents_bytes: bytes) -> _BreadthFirst:
    parents = np.frombuffer(parents_bytes, dtype=np.int64).tolist()
    depth = [0] * len(parents)
    for j in range(1, len(parents)):
        depth[j] = depth[parents[j]] + 1
    order = sorted(range(len(parents)), key=lambda j: (depth[j], j))
    rank = [0] * len(parents)
    for i, j in enumerate(order):
        rank[j] = i
    levels = []
    start = 1
    while start < len(order):
        stop = start
        while stop < len(order) and depth[order[stop]] == depth[order[start]]:
            stop += 1
        levels.append((start, stop, _read_only([rank[parents[j]] for j in order[start:stop]])))
        start = stop
    return _BreadthFirst(_read_only(order), _read_only(rank), tuple(levels))


def _quadratic_to_homogeneous() -> np.ndarray:
    """The (16, 16) map from a unit quaternion's products q_i q_j (row-major 4x4) to its 4x4
    homogeneous rotation matrix (translation zero, [3, 3] = |q|^2 = 1).

    Every entry of the rotation matrix is a quadratic form in (x, y, z, w) when written
    without the "1 -" of the usual formula (1 = x^2 + y^2 + z^2 + w^2), so the whole matrix
    is one outer product and one matmul: two numpy calls instead of thirty.
    """
    x, y, z, w = range(4)
    terms: dict[tuple[int, int], list[tuple[float, int, int]]] = {
        (0, 0): [(1, w, w), (1, x, x), (-1, y, y), (-1, z, z)],
        (0, 1): [(2, x, y), (-2, z, w)],
        (0, 2): [(2, x, z), (2, y, w)],
        (1, 0): [(2, x, y), (2, z, w)],
        (1, 1): [(1, w, w), (-1, x, x), (1, y, y), (-1, z, z)],
        (1, 2): [(2, y, z), (-2, x, w)],
        (2, 0): [(2, x, z), (-2, y, w)],
        (2, 1): [(2, y, z), (2, x, w)],
        (2, 2): [(1, w, w), (-1, x, x), (-1, y, y), (1, z, z)],
        (3, 3): [(1, x, x), (1, y, y), (1, z, z), (1, w, w)],
    }
    matrix = np.zeros((16, 16))
    for (row, col), products in terms.items():
        for weight, i, j in products:
            matrix[4 * i + j, 4 * row + col] += weight
    matrix.setflags(write=False)
    return matrix


_QUADRATIC_TO_HOMOGENEOUS = _quadratic_to_homogeneous()


def point_heights(
    parents: np.ndarray,
    site_parents: Sequence[int],
    site_offsets: np.ndarray,
    local_translations: np.ndarray,
    rotations: np.ndarray,
) -> np.ndarray:
    """World heights (y) of every joint, then every end site, for a few frames.

    What the BVH reader needs to tell where a character's feet land before it has built a
    skeleton (so it takes the parents and end sites directly). Only the second row of each
    joint's homogeneous world matrix is carried down the hierarchy: a row times the child's
    local 4x4 matrix is the child's row (its last entry the height), so a depth costs one
    gather and one ``matmul``, written in place into the depth's contiguous breadth-first
    run. For a handful of frames FK costs the number of numpy calls, not arithmetic; this
    makes two a depth where the quaternion path makes forty. (Tested against it.)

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
    plan = _breadth_first(np.asarray(parents, dtype=np.int64).tobytes())
    n_frames, n_joints = rotations.shape[:2]
    q = rotations[:, plan.order]
    local = (q[..., :, None] * q[..., None, :]).reshape(n_frames, n_joints, 16) @ _QUADRATIC_TO_HOMOGENEOUS
    local = local.reshape(n_frames, n_joints, 4, 4)
    local[..., :3, 3] = local_translations[:, plan.order]
    rows = np.empty((n_frames, n_joints, 4))
    rows[:, 0] = local[:, 0, 1]
    for start, stop, parent_rank in plan.levels:
        np.matmul(rows[:, parent_rank, None, :], local[:, start:stop], out=rows[:, start:stop, None, :])
    heights = np.empty((n_frames, n_joints + len(site_parents)))
    heights[:, :n_joints] = rows[:, plan.rank, 3]
    if len(site_parents):
        site_rows = rows[:, plan.rank[site_parents]]
        heights[:, n_joints:] = site_rows[..., 3] + np.einsum("tnk,nk->tn", site_rows[..., :3], site_offsets)
    return heights
