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
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from motionmodel.analysis.contacts import (
    SIDES,
    ContactThresholds,
    detect_contacts,
    lower_envelope,
    point_floors,
    point_speeds,
)
from motionmodel.core.kinematics import chain_transforms
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import matrices_from_quats, quat_multiply
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import ModelError
from motionmodel.model.small_arrays import clamp, cross, dot, norm

if TYPE_CHECKING:
    from motionmodel.model.deformable import DeformableModel

_EPS = 1e-9
CLEARANCE = 0.045
"""Height (m) above the floor below which a heel or toe near its stance counts as down: just
under the 5 cm of the skating measure, so a foot that low is either held or lifted clear."""
STANCE_WINDOW = 0.15
"""Seconds by which a synthesised foot may touch down before or lift off after its plan."""
ENTRY_SPEED = 0.5
"""m/s: a foot is held from the first low frame it moves slower than this (the contact
detector's entry speed)."""
SMOOTHING = 0.05
"""Seconds: the standard deviation of the Gaussian the corrections are smoothed with."""
RELEASE_SPEED = 1.2
"""m/s: a held point moving faster than this is lifting off, not sliding (the contact
detector's stay speed, so whatever the skating measure counts as down is still held). Holding
a toe through push-off grew corrections to 30 cm in one frame step of a prior sample, and the
knee snapped back at release (216 m/s2)."""


def _bend_knee(
    thigh: np.ndarray,
    shin: np.ndarray,
    lengths: tuple[np.ndarray, np.ndarray],
    reach: np.ndarray,
    hip_x: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The knee rotation that brings the ankle to distance ``reach`` from the hip.

    Parameters
    ----------
    thigh, shin : arrays (F, 3), metres, knee to hip and knee to ankle
    lengths : arrays (F,), metres, their lengths
    reach : array (F,), metres, the wanted hip-ankle distance (within the leg's range)
    hip_x : array (F, 3), the hip's x axis, the bend axis of a leg that is already straight

    Returns
    -------
    r1 : array (F, 4), the world rotation about the knee, a unit quaternion
    shin : array (F, 3), metres, knee to ankle after it
    """
    lab, lbc = lengths
    knee_now = np.arccos(clamp(dot(thigh, shin) / np.maximum(lab * lbc, _EPS), -1.0, 1.0))
    cos_knee = (lab * lab + lbc * lbc - reach * reach) / np.maximum(2.0 * lab * lbc, _EPS)
    turn = np.arccos(clamp(cos_knee, -1.0, 1.0)) - knee_now
    axis = cross(thigh, shin)
    size = norm(axis)
    straight = size < 1e-8
    if np.any(straight):
        axis[straight], size[straight] = hip_x[straight], 1.0
    n = axis / np.maximum(size, _EPS)[:, None]
    r1 = np.concatenate((n * np.sin(0.5 * turn)[:, None], np.cos(0.5 * turn)[:, None]), axis=1)
    # Rodrigues' formula (the axis is normal to the shin except for a straight leg).
    cos_t, sin_t = np.cos(turn)[:, None], np.sin(turn)[:, None]
    along = n * (dot(n, shin)[:, None] * (1.0 - cos_t))
    return r1, shin * cos_t + cross(n, shin) * sin_t + along


def _swing(u: np.ndarray, v: np.ndarray, v_length: np.ndarray) -> np.ndarray:
    """The shortest rotations (F, 4) taking directions ``u`` (F, 3) to ``v`` (F, 3) of length
    ``v_length`` (F,): the half-way quaternion (u x v, |u||v| + u.v), normalised."""
    q = np.concatenate((cross(u, v), (norm(u) * v_length + dot(u, v))[:, None]), axis=1)
    return q / np.maximum(norm(q), _EPS)[:, None]


def _solve_legs(
    local: np.ndarray, joints: np.ndarray, frames_of_parents: np.ndarray, targets: np.ndarray
) -> np.ndarray:
    """New local rotations of (hip, knee, ankle) rows that put each ankle on its target.

    Parameters
    ----------
    local : array, shape (F, 3, 4), the rows' current local rotations of hip, knee and ankle
    joints : array, shape (F, 3, 3), metres, world positions of hip, knee and ankle
    frames_of_parents : array, shape (F, 3, 3, 3), world rotation matrices of the hip's
        parent, the hip and the knee
    targets : array, shape (F, 3), metres, world ankle targets

    Returns
    -------
    array, shape (F, 3, 4): the knee bends by ``r1`` (law of cosines), then the whole leg
    swings by ``r2`` about the hip; the ankle gets the inverse so the foot keeps its world
    orientation. A world rotation ``r`` applied below a joint of world frame ``G`` is the
    local rotation ``G^-1 r G``, whose vector part is ``G^T`` times r's, so no world
    quaternions are needed.
    """
    a, b = joints[:, 0], joints[:, 1]
    thigh, shin, to_target = a - b, joints[:, 2] - b, targets - a
    lab, lbc, dist = norm(thigh), norm(shin), np.maximum(norm(to_target), _EPS)
    # Keep the leg a hair short of straight so the knee direction stays defined.
    reach = clamp(dist, np.abs(lab - lbc) + 1e-4, (lab + lbc) * 0.9999)
    r1, shin_new = _bend_knee(thigh, shin, (lab, lbc), reach, frames_of_parents[:, 1, :, 0])
    r2 = _swing(shin_new - thigh, to_target, dist)
    # World corrections below the hip's parent (r2), the hip (r1) and the knee (r2 r1, undone).
    world = np.stack((r2, r1, quat_multiply(r2, r1)), axis=1)
    delta = np.empty_like(world)
    delta[..., :3] = np.einsum("fkji,fkj->fki", frames_of_parents, world[..., :3])
    delta[..., 3] = world[..., 3]
    delta[:, 2, :3] *= -1.0
    return quat_multiply(delta, local)


def _check_chains(skeleton: Skeleton, rows: np.ndarray) -> None:
    parents = skeleton.parents
    hip, knee, ankle = rows[:, 0], rows[:, 1], rows[:, 2]
    bad = (parents[ankle] != knee) | (parents[knee] != hip) | (parents[hip] < 0)
    if np.any(bad):
        names = [skeleton.names[j] for j in rows[bad][0]]
        raise ModelError(f"joints {names} are not a hip-knee-ankle chain below a parent")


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
    _check_chains(sk, rows)
    rot = motion.rotations.copy()
    if len(frames) == 0:
        return rot
    with_parent = np.concatenate((sk.parents[rows[:, :1]], rows[:, :2]), axis=1)
    at = frames[:, None]
    rot[at, rows] = _solve_legs(
        rot[at, rows], positions[at, rows], matrices_from_quats(orientations[at, with_parent]), targets
    )
    return rot


def _run_starts(mask: np.ndarray) -> np.ndarray:
    """Per frame of ``mask`` (T, S), the first frame of the run of True it is in (else 0)."""
    starts = mask.copy()
    starts[1:] &= ~mask[:-1]
    return np.maximum.accumulate(np.where(starts, np.arange(len(mask))[:, None], 0), axis=0)


def _corrections(
    heels: np.ndarray, toes: np.ndarray, planted: np.ndarray, toe_down: np.ndarray
) -> np.ndarray:
    """Horizontal ankle offsets (T, S, 3) that hold each plant's contact point still, all S
    feet at once.

    ``heels`` and ``toes`` are (T, S, 3), metres, their positions per frame; ``planted`` and
    ``toe_down`` are (T, S) bool. Within a plant the offset is minus the contact point's
    accumulated ground-plane motion since the plant began; over the following swing it fades
    linearly to zero by the next plant; before the first plant it is zero.
    """
    n = len(heels)
    corr = np.zeros((n, *planted.shape[1:], 3))
    if n < 2:
        return corr
    use_toe = (toe_down[1:] & toe_down[:-1])[..., None]
    steps = np.where(use_toe, toes[1:], heels[1:]) - np.where(use_toe, toes[:-1], heels[:-1])
    steps[..., 1] = 0.0
    # travelled[t]: the point's ground-plane motion over frames 0..t.
    travelled = corr.copy()
    np.cumsum(steps, axis=0, out=travelled[1:])
    feet = np.arange(planted.shape[1])
    begun = travelled[_run_starts(planted), feet]
    corr = np.where(planted[..., None], begun - travelled, 0.0)
    idx = np.arange(n)[:, None]
    last = np.maximum.accumulate(np.where(planted, idx, -1), axis=0)
    upcoming = np.minimum.accumulate(np.where(planted, idx, n)[::-1], axis=0)[::-1]
    swing = ~planted & (last >= 0)
    # Over a swing from frame b (the plant ended at b - 1) to the next plant at s (or the end),
    # frame t keeps 1 - (t - b + 1) / (s - b + 1) of the plant's last offset.
    ramp = 1.0 - (idx - last) / np.maximum(upcoming - last, 1)
    held = corr[np.maximum(last, 0), feet]
    return np.where(swing[..., None], held * ramp[..., None], corr)


def _smoothed(corr: np.ndarray, sigma_frames: float) -> np.ndarray:
    """The corrections (T, S, 3) low-passed along time (Gaussian, ``sigma_frames``).

    A hold begins and ends with a jump in the correction's velocity (the point's slide is
    cancelled from one frame to the next); the leg plays it as a jerk of the knee and toe
    (measured: all-joint acceleration p99 of the mean walk 22.6 m/s2 before the clean-up, 30.4
    after, real takes 26.4). Smoothed, the foot keeps a few millimetres of its slide for a
    frame or two at each end of a plant, far under the skating measure's 2.5 cm per step.
    """
    if sigma_frames <= 0 or len(corr) < 3:
        return corr
    from scipy.ndimage import gaussian_filter1d

    return gaussian_filter1d(corr, sigma_frames, axis=0, mode="nearest")


def _dilate(mask: np.ndarray, k: int) -> np.ndarray:
    """``mask`` (T, ...) widened by ``k`` frames each way along the first axis: a frame is set
    when the window around it holds a set frame (counted with one cumulative sum)."""
    n = len(mask)
    counts = np.zeros((n + 1, *mask.shape[1:]), dtype=np.int64)
    np.cumsum(mask, axis=0, out=counts[1:])
    idx = np.arange(n)
    return counts[np.minimum(idx + k + 1, n)] > counts[np.maximum(idx - k, 0)]


@dataclass(frozen=True, eq=False)
class LegRig:
    """What the clean-up needs of a skeleton, worked out once per model rather than per call.

    Attributes
    ----------
    skeleton : the skeleton the rig was built for
    joints : array (C,), int, the joints from the root down to each toe (the heel when a foot
        has no toe), parents before children: the only joints the clean-up needs positions of
    parent_slots : array (C,), int, each chain joint's parent's slot in ``joints`` (-1 for the
        root, slot 0; the joints ordered by depth, so every parent comes first)
    offsets : array (C, 3), metres, the chain joints' skeleton offsets
    legs : array (2, 3), int, (hip, knee, ankle) joints of the left and right legs
    leg_slots : array (2, 4), int, slots of (hip's parent, hip, knee, ankle) per leg
    points : array (P,), int, slots of the heels (left, right), then of the toes that exist
    toe_columns : array (2,), int, per side the toe's column in ``points`` (the heel's when
        the foot has no toe)
    has_toe : array (2,), bool, per side
    """

    skeleton: Skeleton
    joints: np.ndarray
    parent_slots: np.ndarray
    offsets: np.ndarray
    legs: np.ndarray
    leg_slots: np.ndarray
    points: np.ndarray
    toe_columns: np.ndarray
    has_toe: np.ndarray

    @classmethod
    def build(
        cls, skeleton: Skeleton, legs: Mapping[str, tuple[int, int, int]], toes: Mapping[str, int | None]
    ) -> LegRig:
        """The rig of ``legs`` (per side, hip, knee, ankle) and ``toes`` (per side, joint or None)."""
        missing = [side for side in SIDES if side not in legs]
        if missing:
            raise ModelError(f"the foot clean-up needs both legs; no {', '.join(missing)} leg given")
        chains = np.array([legs[side] for side in SIDES], dtype=np.int64)
        _check_chains(skeleton, chains)
        tips = [toes.get(side) for side in SIDES]
        needed: set[int] = set()
        for j in [*chains[:, 2], *(t for t in tips if t is not None)]:
            while j >= 0 and int(j) not in needed:
                needed.add(int(j))
                j = skeleton.parents[j]
        depth = skeleton.depths()
        joints = np.array(sorted(needed, key=lambda j: (depth[j], j)), dtype=np.int64)
        slot = {int(j): k for k, j in enumerate(joints)}
        parent_slots = np.array([slot.get(int(skeleton.parents[j]), -1) for j in joints], dtype=np.int64)
        leg_slots = np.array(
            [[slot[int(skeleton.parents[h])], slot[int(h)], slot[int(k)], slot[int(a)]] for h, k, a in chains]
        )
        toe_slots = [slot[t] for t in tips if t is not None]
        columns = iter(range(2, 2 + len(toe_slots)))
        return cls(
            skeleton=skeleton,
            joints=joints,
            parent_slots=parent_slots,
            offsets=skeleton.offsets[joints],
            legs=chains,
            leg_slots=leg_slots,
            points=np.array([*leg_slots[:, 3], *toe_slots], dtype=np.int64),
            toe_columns=np.array([side if t is None else next(columns) for side, t in enumerate(tips)]),
            has_toe=np.array([t is not None for t in tips]),
        )

    def forward_kinematics(self, motion: Motion) -> tuple[np.ndarray, np.ndarray]:
        """World positions (T, C, 3), metres, and rotation matrices (T, C, 3, 3) of the chain joints.

        The chain is a hierarchy of its own (root first, parents before children), walked by
        the compiled FK; the leg solve wants matrices, converted once at the end.
        """
        moving = {0: motion.root_pos}
        for k, j in enumerate(self.joints[1:], start=1):
            moved = motion.joint_translations.get(int(j))
            if moved is not None:
                moving[k] = moved
        positions, world = chain_transforms(
            self.parent_slots, self.offsets, moving, motion.rotations[:, self.joints]
        )
        return positions, matrices_from_quats(world)


def foot_heights(
    rig: LegRig, positions: np.ndarray, fps: float, thresholds: ContactThresholds | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Heights above the floor and speeds of the rig's heel and toe points, as
    ``analysis.contacts.foot_points`` measures them (the skating measure's view), in a few
    calls on all points at once.

    Parameters
    ----------
    positions : array, shape (T, C, 3), metres, the rig's chain positions
    fps : frames per second

    Returns
    -------
    heights : array, shape (T, P), metres above each point's planted height
    speeds : array, shape (T, P), m/s
    """
    th = ContactThresholds() if thresholds is None else thresholds
    points = positions[:, rig.points]
    speeds = point_speeds(points, fps)
    # As foot_points does: each kind's floor pools both feet (heels are columns 0 and 1,
    # toes the rest), then each point gets its own offset above it; both kinds in one call.
    y = points[..., 1]
    lowest = np.minimum.reduceat(y, [0, 2] if y.shape[1] > 2 else [0], axis=1)
    envelope = lower_envelope(lowest, fps)[:, np.minimum(np.arange(y.shape[1]) // 2, lowest.shape[1] - 1)]
    return y - point_floors(points, envelope, speeds, th), speeds


def _held(low: np.ndarray, slow: np.ndarray) -> np.ndarray:
    """Within each run of ``low`` (T, S) along time, True from its first ``slow`` frame on."""
    idx = np.arange(len(low))[:, None]
    starts = low.copy()
    starts[1:] &= ~low[:-1]
    last_start = np.maximum.accumulate(np.where(starts, idx, -1), axis=0)
    last_slow = np.maximum.accumulate(np.where(low & slow, idx, -1), axis=0)
    return low & (last_slow >= last_start)


def pin_feet(
    motion: Motion,
    legs: Mapping[str, tuple[int, int, int]],
    toes: Mapping[str, int | None],
    stance: Mapping[str, np.ndarray] | np.ndarray,
    *,
    window: float = STANCE_WINDOW,
    clearance: float = CLEARANCE,
    rig: LegRig | None = None,
    pivot_on_toe: bool = False,
) -> Motion:
    """The motion with each planted foot held still on the ground plane.

    A foot counts as planted where its heel or toe is within ``clearance`` of the floor (as
    ``analysis.contacts.foot_points`` measures it) during its planned stance,
    widened by ``window`` seconds each way: a synthesised foot may touch down a little before
    or after the unit's reference did. The heel (ankle) is held while it is down, then the toe.

    Parameters
    ----------
    legs : per side ("left" and "right"), the (hip, knee, ankle) joints
    toes : per side, the toe joint or None
    stance : per side, array (T,) bool, the unit's planned stance of that foot; or one
        array (T, 2), the left and right columns
    rig : ``LegRig.build(motion.skeleton, legs, toes)``, built here when not given (pass it
        when pinning many motions of one skeleton)
    pivot_on_toe : hold the toe whenever it is down, the heel only before it comes down: for
        a motion turned about the vertical while a foot is planted. The foot keeps its turned
        world orientation, so a held heel swings the toe round it (a start bent 45 degrees
        slid its standing toe 5.3 cm); a held toe lets the heel swing, a pivot on the ball of
        the foot as the real turning walks do

    Returns
    -------
    Motion, the same skeleton and frames, leg rotations changed
    """
    if rig is None or rig.skeleton is not motion.skeleton:
        rig = LegRig.build(motion.skeleton, legs, toes)
    positions, frames_of = rig.forward_kinematics(motion)
    heights, speeds = foot_heights(rig, positions, motion.fps)
    # Columns (T, 2): left, right. A side without a toe reads its heel column as its toe,
    # never low (masked by has_toe).
    toe_cols, has_toe = rig.toe_columns, rig.has_toe
    heel_h, heel_v = heights[:, :2], speeds[:, :2]
    toe_h, toe_v = heights[:, toe_cols], speeds[:, toe_cols]
    heel_low = heel_h < clearance
    toe_low = (toe_h < clearance) & has_toe
    planned = (
        stance if isinstance(stance, np.ndarray) else np.stack([np.asarray(stance[s]) for s in SIDES], axis=1)
    ).astype(bool, copy=False)
    low = _dilate(planned, max(1, round(window * motion.fps))) & (heel_low | toe_low)
    speed = np.minimum(np.where(heel_low, heel_v, np.inf), np.where(toe_low, toe_v, np.inf))
    # Hold the foot from when it has come (nearly) to rest, not from the first low frame:
    # a foot still sweeping forward would be frozen short of where it lands.
    down = _held(low & (speed < RELEASE_SPEED), speed < ENTRY_SPEED)
    # Hold whichever point is down and moving least: the heel from heel strike, the toe
    # once the heel starts to peel off (while it may still be under the clearance).
    on_toe = down & toe_low & (pivot_on_toe | ~heel_low | (toe_v < heel_v))
    corr = _corrections(positions[:, rig.points[:2]], positions[:, rig.points[toe_cols]], down, on_toe)
    corr = _smoothed(corr, SMOOTHING * motion.fps)
    moved = dot(corr, corr) > 1e-12
    if not np.any(moved):
        return motion
    # Both legs in one solve, a row per frame and leg: they share no joint. Rows that need
    # no correction are solved too (fewer gathers) and then left as they were.
    n, slots = motion.n_frames, rig.leg_slots
    local = motion.rotations[:, rig.legs]
    solved = _solve_legs(
        local.reshape(-1, 3, 4),
        positions[:, slots[:, 1:]].reshape(-1, 3, 3),
        frames_of[:, slots[:, :3]].reshape(-1, 3, 3, 3),
        (positions[:, slots[:, 3]] + corr).reshape(-1, 3),
    )
    rotations = motion.rotations.copy()
    rotations[:, rig.legs] = np.where(moved[..., None, None], solved.reshape(n, 2, 3, 4), local)
    return motion.with_arrays(rotations=rotations)


def pinned_where_planted(
    moved: Motion, planted_in: Motion, model: DeformableModel, *, pivot_on_toe: bool = False
) -> Motion:
    """``moved`` with each foot held still where ``planted_in`` (the same frames before they were
    moved: turned, bent, blended) has it planted by the project's contact detector; ``moved``
    itself for a model that knows no feet. ``pivot_on_toe``: as ``pin_feet``'s, for a body
    turned over its planted feet."""
    if model.feet is None or model.leg_rigs is None:
        return moved
    contacts = detect_contacts(planted_in)
    stance = np.stack([contacts["left"].planted, contacts["right"].planted], axis=1)
    return pin_feet(
        moved, model.feet.legs, model.feet.toes, stance, rig=model.leg_rigs[0], pivot_on_toe=pivot_on_toe
    )
