"""A motion's mirror image played by its own skeleton (not by a reflected copy of it).

``ops.mirror`` reflects the skeleton's offsets too, so its result has a skeleton of its own and
cannot chain with the original's other motions (a model set shares one skeleton). Here the
mirrored pose is carried over onto the original skeleton: per joint, the rotation ``C_j`` that
takes the original rest directions of the joint's children (and end sites) onto the mirrored
ones, so ``G_j = G_mirrored_j C_j`` puts every joint where the mirror image has it. A Bandai
skeleton's rest frames differ per chain (the legs spread along local y, the shoulders along z),
which is why ``C_j`` is solved per joint.
"""

from __future__ import annotations

import numpy as np

from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import (
    matrices_from_quats,
    quat_conjugate,
    quat_multiply,
    quats_from_matrices,
)
from motionmodel.errors import MotionShapeError

REST_TOLERANCE = 0.05
"""The mirrored rest directions (unit vectors: End Site lengths differ between sides in some
takes) must be reachable by one rotation per joint within this (about 3 degrees)."""


def _children_offsets(skeleton, joint: int) -> np.ndarray:
    kids = [skeleton.offsets[c] for c in range(skeleton.n_joints) if skeleton.parents[c] == joint]
    kids += [np.asarray(s.offset) for s in skeleton.end_sites if s.parent == joint]
    vectors = np.array(kids, dtype=np.float64).reshape(-1, 3)
    lengths = np.linalg.norm(vectors, axis=1)
    keep = lengths > 1e-6
    return vectors[keep] / lengths[keep, None]


_HALF_TURNS = np.array(
    [np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
)


def _rest_candidates(source: np.ndarray, target: np.ndarray) -> list[np.ndarray]:
    """Rotations (3, 3) taking the ``source`` vectors onto ``target``: the identity or a half
    turn about an axis (a symmetric skeleton's rest frames differ by one of these) when they
    fit, else the least-squares one (Kabsch). With fewer than two vectors the twist about the
    bone is free, so several fit; the caller picks."""
    fits = [
        r for r in _HALF_TURNS if len(source) == 0 or np.abs(source @ r.T - target).max() < REST_TOLERANCE
    ]
    if fits:
        return fits
    u, _, vt = np.linalg.svd(source.T @ target)
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    if np.abs(source @ r.T - target).max() > REST_TOLERANCE:
        raise MotionShapeError("cannot mirror onto this skeleton: its left and right sides differ")
    return [r]


def mirrored_same_skeleton(motion: Motion) -> Motion:
    """``motion`` reflected in the world plane x = 0 (a left turn becomes a right one, heading
    h becomes -h), on ``motion``'s own skeleton: joint positions are the reflected ones with
    left and right exchanged (up to the skeleton's own asymmetry)."""
    skeleton = motion.skeleton
    mirrored = ops.mirror(motion)
    mirrored_skeleton = mirrored.skeleton
    n = skeleton.n_joints
    above_pelvis = set()
    j = int(skeleton.parents[skeleton.pelvis])
    while j >= 0:
        above_pelvis.add(j)
        j = int(skeleton.parents[j])
    _, globals_m = forward_kinematics_full(mirrored)
    c = np.tile(np.array([0.0, 0.0, 0.0, 1.0]), (n, 1))
    g = np.empty_like(globals_m)
    local = np.empty_like(motion.rotations)
    for j in range(n):  # parents come before their children
        parent = int(skeleton.parents[j])
        if j in above_pelvis:
            # Their only child is the pelvis, whose offset is where a take starts, not a bone.
            candidates = [np.eye(3)]
        else:
            candidates = _rest_candidates(
                _children_offsets(skeleton, j), _children_offsets(mirrored_skeleton, j)
            )
        # Of the rotations that fit, the one whose local rotations stay nearest the original's
        # (a mirrored pose bends its joints as much as the pose itself).
        best = -1.0
        for r in candidates:
            q = quats_from_matrices(r)
            gj = quat_multiply(globals_m[:, j], np.broadcast_to(q, globals_m[:, j].shape))
            lj = gj if parent < 0 else quat_multiply(quat_conjugate(g[:, parent]), gj)
            closeness = float(np.abs(np.sum(lj * motion.rotations[:, j], axis=1)).mean())
            if closeness > best:
                best, c[j], g[:, j], local[:, j] = closeness, q, gj, lj
    translations = {}
    for j, t in mirrored.joint_translations.items():
        parent = skeleton.parents[j]
        # mirrored: parent frame G_m[parent]; ours: G_m[parent] C[parent]
        translations[j] = t @ matrices_from_quats(c[parent]) if parent >= 0 else t
    out = motion.with_arrays(root_pos=mirrored.root_pos, rotations=local, joint_translations=translations)
    return out.with_arrays(name=f"{motion.name}_mirrored")
