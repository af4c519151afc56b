"""Foot-plant clean-up after synthesis: planted feet pinned on the ground plane by two-bone leg IK.

Blending, path bending and PCA truncation all let a planted foot slide a little. Per foot, the
planted point (the toe joint once the toe is down, else the heel/ankle) is held still on the
ground plane by moving the ankle target against the point's horizontal motion; during the swing
the accumulated correction fades back to zero, so every plant starts uncorrected. Hip and knee
rotations are solved analytically (law of cosines, then one swing of the whole leg); the foot
keeps its world orientation.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionmodel.analysis.contacts import FootJoints, contact_intervals, foot_points
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_conjugate, quat_multiply, quat_normalize, quat_rotate
from motionmodel.errors import ModelError

_EPS = 1e-9
CLEARANCE = 0.045
"""Height (m) above the floor below which a heel or toe near its stance counts as down: just
under the 5 cm of the skating measure, so a foot that low is either held or lifted clear."""
STANCE_WINDOW = 0.15
ENTRY_SPEED = 0.5
"""m/s: a foot is held from the first low frame it moves slower than this (the contact
detector's entry speed)."""
"""Seconds by which a synthesised foot may touch down before or lift off after its plan."""


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis (numpy's np.cross costs ten times more on small arrays)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    n = axis / np.maximum(np.linalg.norm(axis, axis=-1, keepdims=True), _EPS)
    half = 0.5 * angle[..., None]
    return np.concatenate((n * np.sin(half), np.cos(half)), axis=-1)


def _arc(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Shortest rotation taking directions u to v (..., 3), as unit quaternions."""
    u = u / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), _EPS)
    v = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), _EPS)
    q = np.concatenate((_cross(u, v), 1.0 + np.sum(u * v, axis=-1, keepdims=True)), axis=-1)
    return quat_normalize(q)


def _angle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    nu = np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1)
    return np.arccos(np.clip(np.sum(u * v, axis=-1) / np.maximum(nu, _EPS), -1.0, 1.0))


def two_bone_ik(
    motion: Motion,
    chains: np.ndarray,
    targets: np.ndarray,
    frames: np.ndarray,
    positions: np.ndarray,
    orientations: np.ndarray,
) -> np.ndarray:
    """Local rotations (T, J, 4) with chain ends moved to ``targets``, many chains at once.

    Parameters
    ----------
    chains : array, shape (F, 3) or (3,), int: per row the (hip, knee, ankle) joints, each the
        parent of the next (one chain for every row when given once)
    targets : array, shape (F, 3), metres, world ankle positions
    frames : array, shape (F,), int, the frame of each row (a frame may appear once per chain)
    positions, orientations : the motion's forward kinematics, (T, J, 3) and (T, J, 4)
    """
    sk = motion.skeleton
    rows = np.broadcast_to(np.asarray(chains, dtype=np.int64), (len(frames), 3))
    hip, knee, ankle = rows[:, 0], rows[:, 1], rows[:, 2]
    if np.any(sk.parents[ankle] != knee) or np.any(sk.parents[knee] != hip) or np.any(sk.parents[hip] < 0):
        bad = rows[(sk.parents[ankle] != knee) | (sk.parents[knee] != hip) | (sk.parents[hip] < 0)][0]
        raise ModelError(f"joints {[sk.names[j] for j in bad]} are not a hip-knee-ankle chain below a parent")
    rot = motion.rotations.copy()
    if len(frames) == 0:
        return rot
    a, b, c = positions[frames, hip], positions[frames, knee], positions[frames, ankle]
    ga, gb, gc = orientations[frames, hip], orientations[frames, knee], orientations[frames, ankle]
    gp = orientations[frames, sk.parents[hip]]
    lab = np.linalg.norm(b - a, axis=-1)
    lbc = np.linalg.norm(c - b, axis=-1)
    # Keep the leg a hair short of straight so the knee direction stays defined.
    reach = np.clip(np.linalg.norm(targets - a, axis=-1), np.abs(lab - lbc) + 1e-4, (lab + lbc) * 0.9999)
    knee_now = _angle(a - b, c - b)
    cos_knee = (lab**2 + lbc**2 - reach**2) / np.maximum(2.0 * lab * lbc, _EPS)
    knee_new = np.arccos(np.clip(cos_knee, -1.0, 1.0))
    bend_axis = _cross(a - b, c - b)
    # A straight leg has no bend plane: bend it forward about the hip's own x axis.
    straight = np.linalg.norm(bend_axis, axis=-1) < 1e-8
    if np.any(straight):
        bend_axis[straight] = quat_rotate(ga[straight], np.array([1.0, 0.0, 0.0]))
    r1 = _axis_angle(bend_axis, knee_new - knee_now)
    c_bent = b + quat_rotate(r1, c - b)
    r2 = _arc(c_bent - a, targets - a)
    ga_new = quat_multiply(r2, ga)
    gb_new = quat_multiply(r2, quat_multiply(r1, gb))
    rot[frames, hip] = quat_multiply(quat_conjugate(gp), ga_new)
    rot[frames, knee] = quat_multiply(quat_conjugate(ga_new), gb_new)
    rot[frames, ankle] = quat_multiply(quat_conjugate(gb_new), gc)
    return rot


def _corrections(points: np.ndarray, planted: np.ndarray, toe_down: np.ndarray) -> np.ndarray:
    """Horizontal ankle offsets (T, 3) that hold each plant's contact point still.

    ``points`` is (T, 2, 3): heel and toe positions per frame. Within a plant the offset is
    minus the contact point's accumulated ground-plane motion; over the following swing it
    fades linearly to zero.
    """
    n = len(points)
    corr = np.zeros((n, 3))
    if n < 2:
        return corr
    use_toe = toe_down[1:] & toe_down[:-1]
    point = np.where(use_toe[:, None], points[1:, 1], points[1:, 0])
    prev = np.where(use_toe[:, None], points[:-1, 1], points[:-1, 0])
    steps = point - prev
    steps[:, 1] = 0.0
    for a, b in contact_intervals(planted):
        if b - a > 1:
            corr[a + 1 : b] = -np.cumsum(steps[a : b - 1], axis=0)
        swing_end = b
        while swing_end < n and not planted[swing_end]:
            swing_end += 1
        if b < n and swing_end > b:
            ramp = 1.0 - np.arange(1, swing_end - b + 1) / (swing_end - b + 1)
            corr[b:swing_end] = corr[b - 1] * ramp[:, None]
    return corr


def _dilate(mask: np.ndarray, k: int) -> np.ndarray:
    out = mask.copy()
    for shift in range(1, k + 1):
        out[shift:] |= mask[:-shift]
        out[:-shift] |= mask[shift:]
    return out


def pin_feet(
    motion: Motion,
    legs: Mapping[str, tuple[int, int, int]],
    toes: Mapping[str, int | None],
    stance: Mapping[str, np.ndarray],
    *,
    window: float = STANCE_WINDOW,
    clearance: float = CLEARANCE,
) -> Motion:
    """The motion with each planted foot held still on the ground plane.

    A foot counts as planted where its heel or toe is within ``clearance`` of the floor (as
    ``analysis.contacts.foot_points`` measures it) during its planned stance,
    widened by ``window`` seconds each way: a synthesised foot may touch down a little before
    or after the unit's reference did. The heel (ankle) is held while it is down, then the toe.

    Parameters
    ----------
    legs : per side, the (hip, knee, ankle) joints
    toes : per side, the toe joint or None
    stance : per side, array (T,) bool, the unit's planned stance of that foot

    Returns
    -------
    Motion, the same skeleton and frames, leg rotations changed
    """
    positions, orientations = forward_kinematics_full(motion)
    k = max(1, round(window * motion.fps))
    feet = {side: FootJoints(heel=chain[2], toe=toes.get(side)) for side, chain in legs.items()}
    # Heights above the floor exactly as the contact and skating measures see them.
    points = foot_points(motion, feet, positions)
    jobs: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for side, chain in legs.items():
        ankle = chain[2]
        toe = toes.get(side)
        heel_low = points[side, "heel"].height < clearance
        toe_low = points[side, "toe"].height < clearance if toe is not None else np.zeros_like(heel_low)
        near = _dilate(np.asarray(stance[side], dtype=bool), k)
        low = near & (heel_low | toe_low)
        speed = np.where(heel_low, points[side, "heel"].speed, np.inf)
        if toe is not None:
            speed = np.minimum(speed, np.where(toe_low, points[side, "toe"].speed, np.inf))
        # Hold the foot from when it has come (nearly) to rest, not from the first low frame:
        # a foot still sweeping forward would be frozen short of where it lands.
        down = np.zeros_like(low)
        for a, b in contact_intervals(low):
            slow = np.flatnonzero(speed[a:b] < ENTRY_SPEED)
            if len(slow):
                down[a + slow[0] : b] = True
        pts = np.stack([positions[:, ankle], positions[:, toe if toe is not None else ankle]], axis=1)
        # Hold whichever point is down and moving least: the heel from heel strike, the toe
        # once the heel starts to peel off (while it may still be under the clearance).
        on_toe = (
            toe_low & (~heel_low | (points[side, "toe"].speed < points[side, "heel"].speed))
            if toe is not None
            else toe_low
        )
        corr = _corrections(pts, down, down & on_toe)
        frames = np.flatnonzero(np.linalg.norm(corr, axis=-1) > 1e-6)
        jobs.append(
            (np.broadcast_to(chain, (len(frames), 3)), positions[frames, ankle] + corr[frames], frames)
        )
    if not any(len(f) for _, _, f in jobs):
        return motion
    # Both legs in one solve: they share no joint, so their rows are independent.
    chains = np.concatenate([j[0] for j in jobs])
    targets = np.concatenate([j[1] for j in jobs])
    frames = np.concatenate([j[2] for j in jobs])
    rotations = two_bone_ik(motion, chains, targets, frames, positions, orientations)
    return motion.with_arrays(rotations=rotations)
