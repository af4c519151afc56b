"""A viewable body for a skeleton: one flat-shaded box per bone, rigidly bound to its joint."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.core.skeleton import Skeleton

# Bones shorter than this are not drawn as boxes; a joint left without any box gets a cube.
MIN_BONE_LENGTH = 1e-3  # metres
# Box width as a share of bone length, kept between a thin finger and a thick thigh.
WIDTH_FRACTION = 0.2
MIN_WIDTH, MAX_WIDTH = 0.008, 0.05  # metres
JOINT_CUBE_SIZE = 0.02  # metres, for joints whose every bone has zero length

# The unit box along +x from x=0 to x=1, y and z in [-0.5, 0.5]: 6 faces x 4 corners, each face
# counter-clockwise seen from outside (glTF front faces), with its outward normal.
_FACES = np.array(
    [
        # (normal, four corners)
        [[1, 0, 0], [1, -1, -1], [1, 1, -1], [1, 1, 1], [1, -1, 1]],
        [[-1, 0, 0], [0, -1, -1], [0, -1, 1], [0, 1, 1], [0, 1, -1]],
        [[0, 1, 0], [0, 1, -1], [0, 1, 1], [1, 1, 1], [1, 1, -1]],
        [[0, -1, 0], [0, -1, -1], [1, -1, -1], [1, -1, 1], [0, -1, 1]],
        [[0, 0, 1], [0, -1, 1], [1, -1, 1], [1, 1, 1], [0, 1, 1]],
        [[0, 0, -1], [0, -1, -1], [0, 1, -1], [1, 1, -1], [1, -1, -1]],
    ],
    dtype=np.float64,
)
_BOX_NORMALS = np.repeat(_FACES[:, 0], 4, axis=0)  # (24, 3)
_BOX_CORNERS = _FACES[:, 1:].reshape(24, 3) * np.array([1.0, 0.5, 0.5])  # (24, 3)
_BOX_TRIANGLES = (np.arange(6)[:, None] * 4 + np.array([0, 1, 2, 0, 2, 3])).reshape(12, 3)


@dataclass(frozen=True)
class BoneMesh:
    """A triangle mesh in the skeleton's rest pose, each vertex bound to one joint.

    Attributes
    ----------
    positions : array, shape (V, 3), metres, world frame of the rest pose
    normals : array, shape (V, 3), unit vectors
    joints : array, shape (V,), int, the joint each vertex follows
    triangles : array, shape (F, 3), int, vertex indices, counter-clockwise from outside
    """

    positions: np.ndarray
    normals: np.ndarray
    joints: np.ndarray
    triangles: np.ndarray


def _perpendicular_frames(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to each unit direction (N, 3) and to each other."""
    # Any reference not parallel to the bone works; +Z keeps a vertical bone's faces square to
    # the character's front, +X takes over for bones that point along Z.
    ref = np.where(np.abs(directions[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    u = np.cross(directions, ref)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(directions, u)
    return u, v


def body_joints(skeleton: Skeleton) -> np.ndarray:
    """The joints that move with the body: the pelvis and everything below it, shape (B,).

    Joints above the pelvis (a Bandai ``joint_Root`` left at the origin) are not part of the
    figure, and the "bone" from them to the pelvis is the character's position, not a limb.
    """
    inside = np.zeros(skeleton.n_joints, dtype=bool)
    inside[skeleton.pelvis] = True
    for j in range(skeleton.pelvis + 1, skeleton.n_joints):
        inside[j] = inside[skeleton.parents[j]]
    return np.flatnonzero(inside)


def _segments(skeleton: Skeleton, rest: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every bone of the body as (owner joint, start, end): joint -> child, joint -> end site."""
    body = set(body_joints(skeleton).tolist())
    children = [j for j in range(1, skeleton.n_joints) if j in body and j != skeleton.pelvis]
    owners = [int(skeleton.parents[j]) for j in children]
    starts = [rest[p] for p in owners]
    ends = [rest[j] for j in children]
    for site in skeleton.end_sites:
        if site.parent not in body:
            continue
        owners.append(site.parent)
        starts.append(rest[site.parent])
        ends.append(rest[site.parent] + np.asarray(site.offset, dtype=np.float64))
    if not owners:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros((0, 3))
    return np.asarray(owners, dtype=np.int64), np.asarray(starts), np.asarray(ends)


def bone_mesh(skeleton: Skeleton, rest_positions: np.ndarray | None = None) -> BoneMesh:
    """A box along every bone of the body in its rest pose, and a cube on bone-less joints.

    Each box belongs to the bone's parent joint, so binding every vertex with weight 1 to that
    joint makes the box follow the bone exactly (rigid skinning).

    Parameters
    ----------
    skeleton : the joint hierarchy; end sites count as bones; joints above the pelvis (see
        :func:`body_joints`) get no geometry
    rest_positions : array, shape (J, 3), metres, the pose to build in
        (default ``skeleton.rest_positions()``)

    Returns
    -------
    BoneMesh with 24 vertices and 12 triangles per box
    """
    rest = skeleton.rest_positions() if rest_positions is None else np.asarray(rest_positions, float)
    owners, starts, ends = _segments(skeleton, rest)
    vectors = ends - starts
    lengths = np.linalg.norm(vectors, axis=1)
    keep = lengths >= MIN_BONE_LENGTH
    owners, starts, vectors, lengths = owners[keep], starts[keep], vectors[keep], lengths[keep]
    widths = np.clip(WIDTH_FRACTION * lengths, MIN_WIDTH, MAX_WIDTH)

    # A body joint whose bones all have zero length (a joint sitting on its parent) gets a small
    # cube, so every joint of the figure is visible and has geometry bound to it.
    bare = np.setdiff1d(body_joints(skeleton), owners)
    cube_len = np.full(bare.size, JOINT_CUBE_SIZE)
    owners = np.concatenate([owners, bare])
    starts = np.concatenate([starts, rest[bare] - [JOINT_CUBE_SIZE / 2, 0.0, 0.0]])
    directions = np.concatenate(
        [vectors / lengths[:, None], np.tile([[1.0, 0.0, 0.0]], (bare.size, 1))]
    ).reshape(-1, 3)
    lengths = np.concatenate([lengths, cube_len])
    widths = np.concatenate([widths, cube_len])

    u, v = _perpendicular_frames(directions)
    # Corner k of box b: start + x*length*d + y*width*u + z*width*v.
    basis = np.stack([directions * lengths[:, None], u * widths[:, None], v * widths[:, None]], axis=1)
    positions = starts[:, None, :] + np.einsum("kc,bcd->bkd", _BOX_CORNERS, basis)
    frame = np.stack([directions, u, v], axis=1)
    normals = np.einsum("kc,bcd->bkd", _BOX_NORMALS, frame)
    n_boxes = owners.size
    triangles = _BOX_TRIANGLES[None] + 24 * np.arange(n_boxes)[:, None, None]
    return BoneMesh(
        positions=positions.reshape(-1, 3),
        normals=normals.reshape(-1, 3),
        joints=np.repeat(owners, 24),
        triangles=triangles.reshape(-1, 3),
    )
