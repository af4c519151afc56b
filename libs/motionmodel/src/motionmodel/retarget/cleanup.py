"""After the pose transfer: hands and feet put where the source's are (scaled), planted feet held.

Bone directions alone leave the limbs' ends off wherever the two skeletons' upper and lower
limbs differ in proportion (CMU's forearm is 70% of its upper arm, Bandai's 92%), so each arm
and leg is solved once more with the foot clean-up's two-bone IK (``model.footplant``) for
the end the source's implies: a foot at the source's foot scaled by the legs' length ratio (in
the world, so strides and plants land where the source's did), a hand at the source's hand
relative to its shoulder scaled by the arms' ratio (the torsos differ too much for world
positions to be reachable). Then every foot the source had planted is held still by
``footplant.pin_feet`` during the source's own contacts.
"""

from __future__ import annotations

import numpy as np

from motionmodel.analysis.contacts import ContactThresholds, FootJoints, contacts_from_points, foot_points
from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_conjugate, quat_multiply
from motionmodel.core.skeleton import Skeleton
from motionmodel.model.footplant import pin_feet, two_bone_ik
from motionmodel.retarget.joint_map import SIDES, Correspondence
from motionmodel.retarget.rig import Rig
from motionmodel.retarget.transfer import Transfer, scale_points

HOLD_SPEED = 0.1
"""m/s: a source foot point in contact and slower than this is held still on the target. The
Bandai heels drift at up to 0.5 m/s while planted (rolling onto the toe); holding through
that put the target's feet 3% of a leg length off the source's, at 0.1 m/s it is 1%."""

_LIMBS = {"leg": ("thigh", "shin", "foot"), "arm": ("upper_arm", "forearm", "hand")}


def _chain(match: Correspondence, side: str, limb: str, which: int) -> tuple[int, int, int]:
    a, b, c = (match.roles[f"{side}_{part}"][which] for part in _LIMBS[limb])
    return a, b, c


def _is_chain(parents: np.ndarray, chain: tuple[int, int, int]) -> bool:
    a, b, c = chain
    return bool(parents[b] == a and parents[c] == b and parents[a] >= 0)


def limb_length(positions: np.ndarray, chain: tuple[int, int, int]) -> float:
    """Upper plus lower limb length (metres) of a chain, from one pose's positions (J, 3)."""
    a, b, c = chain
    return float(np.linalg.norm(positions[b] - positions[a]) + np.linalg.norm(positions[c] - positions[b]))


def effector_targets(
    source_positions: np.ndarray,
    target_positions: np.ndarray,
    match: Correspondence,
    scaled_feet: dict[str, np.ndarray],
    rest: tuple[np.ndarray, np.ndarray],
) -> dict[tuple[str, str], np.ndarray]:
    """Where each limb's end should be, (side, "leg"/"arm") -> (T, 3), metres, world.

    Parameters
    ----------
    source_positions, target_positions : (T, Js, 3) and (T, Jt, 3), the source's and the
        transferred target's forward kinematics
    scaled_feet : per side, the source's foot joint (T, 3) scaled onto the target's world
    rest : the source's and the target's rest positions, (Js, 3) and (Jt, 3)
    """
    out: dict[tuple[str, str], np.ndarray] = {}
    for side in SIDES:
        out[side, "leg"] = scaled_feet[side]
        s_arm, t_arm = _chain(match, side, "arm", 0), _chain(match, side, "arm", 1)
        ratio = limb_length(rest[1], t_arm) / max(limb_length(rest[0], s_arm), 1e-9)
        reach = source_positions[:, s_arm[2]] - source_positions[:, s_arm[0]]
        out[side, "arm"] = target_positions[:, t_arm[0]] + ratio * reach
    return out


def reach_effectors(moved: Transfer, match: Correspondence, source: Skeleton, rig: Rig) -> Motion:
    """The transferred motion with every arm and leg solved so its end lands on
    `effector_targets`: the feet on the source's scaled by the legs' ratio
    (`transfer.scale_points`), the hands on the source's reach from the shoulder.

    Limbs whose three joints are not parent, child and grandchild in the target are left as
    the transfer posed them.
    """
    source_positions = moved.source_positions
    scaled_feet = {
        side: scale_points(source_positions[:, match.source(f"{side}_foot")], moved.origin, moved.scale)
        for side in SIDES
    }
    rest = (source.rest_positions(), rig.rest_transforms()[0])
    motion = moved.motion
    positions, orientations = forward_kinematics_full(motion)
    motion = _bend_straight_knees(motion, match, positions, orientations)
    positions, orientations = forward_kinematics_full(motion)
    targets = effector_targets(source_positions, positions, match, scaled_feet, rest)
    parents = motion.skeleton.parents
    chains, goals = [], []
    for (side, limb), goal in targets.items():
        chain = _chain(match, side, limb, 1)
        if _is_chain(parents, chain):
            chains.append(chain)
            goals.append(goal)
    if not chains:
        return motion
    n = motion.n_frames
    rows = np.repeat(np.array(chains, dtype=np.int64), n, axis=0)
    frames = np.tile(np.arange(n), len(chains))
    rotations = two_bone_ik(motion, rows, np.concatenate(goals), frames, positions, orientations)
    return motion.with_arrays(rotations=rotations)


KNEE_HINT = 1e-3
"""Radians a dead-straight knee is bent before the leg IK (see `_bend_straight_knees`)."""


def _bend_straight_knees(
    motion: Motion, match: Correspondence, positions: np.ndarray, orientations: np.ndarray
) -> Motion:
    """``motion`` with every (nearly) straight leg bent by `KNEE_HINT` the way knees bend.

    A straight leg has no bend plane, and the leg IK (the foot clean-up's too) would bend it
    about the hip's local x axis, which points anywhere on another rig, or in whatever plane
    rounding leaves it: a Bandai frame with a dead-straight knee swung CMU's knee 2.5 cm
    sideways, and back onto Bandai 5.5 cm. Bent a milliradian forward about the body's
    left-right axis, the leg keeps its pose and the IK its plane.
    """
    rotations = None
    left = positions[:, match.target("left_thigh")] - positions[:, match.target("right_thigh")]
    left /= np.maximum(np.linalg.norm(left, axis=-1, keepdims=True), 1e-12)
    for side in SIDES:
        hip, knee, ankle = _chain(match, side, "leg", 1)
        upper, lower = positions[:, knee] - positions[:, hip], positions[:, ankle] - positions[:, knee]
        sine = np.linalg.norm(np.cross(upper, lower), axis=-1) / np.maximum(
            np.linalg.norm(upper, axis=-1) * np.linalg.norm(lower, axis=-1), 1e-12
        )
        straight = np.flatnonzero(sine < 2.0 * KNEE_HINT)
        if straight.size == 0:
            continue
        rotations = motion.rotations.copy() if rotations is None else rotations
        # A world turn r about the knee is the local turn G^-1 r G of the knee's parent frame G.
        turn = np.concatenate(
            [left[straight] * np.sin(0.5 * KNEE_HINT), np.full((len(straight), 1), np.cos(0.5 * KNEE_HINT))],
            axis=1,
        )
        parent = orientations[straight, hip]
        local = quat_multiply(quat_conjugate(parent), quat_multiply(turn, parent))
        rotations[straight, knee] = quat_multiply(local, rotations[straight, knee])
    return motion if rotations is None else motion.with_arrays(rotations=rotations)


def keep_planted(
    motion: Motion,
    source: Motion,
    match: Correspondence,
    source_positions: np.ndarray,
    *,
    hold_speed: float | np.ndarray = HOLD_SPEED,
    allowed: np.ndarray | None = None,
) -> Motion:
    """``motion`` with each foot held still while the source's was planted (``pin_feet``):
    in contact, and its point slower than ``hold_speed`` (m/s; one value, or one per frame
    (T,)), and on the frames ``allowed``
    ((T,) bool, default all). A hold ends where ``allowed`` does, and its correction fades
    out over the frames to the next hold (``footplant.pin_feet``).

    Returns the motion unchanged when a target leg is not a hip-knee-ankle chain (the leg IK
    needs one).
    """
    feet = {
        side: FootJoints(
            match.source(f"{side}_foot"), match.source(f"{side}_toe") if match.has(f"{side}_toe") else None
        )
        for side in SIDES
    }
    th = ContactThresholds()
    points = foot_points(source, feet, source_positions, th)
    contacts = contacts_from_points(points, source.n_frames, source.fps, th)
    # Held only where the source's point is down and still: the detector keeps a peeling heel
    # "in contact" up to 1.2 m/s, and holding the target's through that dragged it 10 cm behind.
    stance = np.stack(
        [
            np.logical_or.reduce(
                [
                    getattr(contacts[side], kind) & (points[side, kind].speed < hold_speed)
                    for kind in ("heel", "toe")
                    if (side, kind) in points
                ]
            )
            for side in SIDES
        ],
        axis=1,
    )
    if allowed is not None:
        stance &= np.asarray(allowed, dtype=bool)[:, None]
    legs = {side: _chain(match, side, "leg", 1) for side in SIDES}
    toes = {side: match.target(f"{side}_toe") if match.has(f"{side}_toe") else None for side in SIDES}
    if not all(_is_chain(motion.skeleton.parents, legs[side]) for side in SIDES):
        return motion
    motion = _bend_straight_knees(motion, match, *forward_kinematics_full(motion))
    # No widening of the stance: these are the source's own contacts, not a plan a synthesised
    # foot may miss by a few frames (a held foot would be dragged behind after lift-off).
    return pin_feet(motion, legs, toes, stance, window=0.0)
