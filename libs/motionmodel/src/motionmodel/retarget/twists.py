"""Re-splitting a retargeted motion's rotations the way the target's own takes split them.

`retarget` matches where every bone points, but a bone's turn about its own axis (its twist)
is free: it moves no joint. The iClone pick-up on Bandai comes out with its spine, shoulders
and upper arms twisted 86-169 degrees from how the Bandai takes hold the same standing pose,
the children turned back to match. Both read the same positions, but a blend of local
rotations between the two (the planner's joins) swings the arm through 280 m/s2. Here each
joint with one child is turned about that child's bone, once for the whole motion, by the twist
that brings its first frame nearest the reference's; the child takes the inverse, so every
joint stays where it was.
"""

from __future__ import annotations

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import make_continuous, quat_conjugate, quat_multiply, quat_normalize


def _twist(q: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The twist part (4,) of rotation ``q`` about the unit ``axis`` (swing-twist split)."""
    t = np.array([*(axis * float(axis @ q[:3])), q[3]])
    n = float(np.linalg.norm(t))
    return t / n if n > 1e-9 else np.array([0.0, 0.0, 0.0, 1.0])


def twists_like(motion: Motion, reference: Motion, frame: int = 0) -> Motion:
    """``motion`` with each single-child joint's twist about its child's bone set so that its
    local rotation at ``frame`` is nearest ``reference``'s at its first frame (same skeleton
    topology); forward kinematics is unchanged.

    Returns
    -------
    Motion, the same skeleton, frames and positions; rotations re-split
    """
    sk = motion.skeleton
    children: dict[int, list[int]] = {}
    for j, p in enumerate(sk.parents):
        if p >= 0:
            children.setdefault(int(p), []).append(j)
    rotations = motion.rotations.copy()
    for j in np.argsort(sk.depths(), kind="stable"):
        kids = children.get(int(j), [])
        bone = sk.offsets[kids[0]] if len(kids) == 1 else None
        if bone is None or float(np.linalg.norm(bone)) < 1e-6 or int(j) == sk.pelvis:
            continue
        axis = bone / np.linalg.norm(bone)
        turn = _twist(quat_multiply(quat_conjugate(rotations[frame, j]), reference.rotations[0, j]), axis)
        rotations[:, j] = quat_normalize(quat_multiply(rotations[:, j], turn))
        rotations[:, kids[0]] = quat_normalize(quat_multiply(quat_conjugate(turn), rotations[:, kids[0]]))
    return motion.with_arrays(rotations=make_continuous(rotations, axis=0))
