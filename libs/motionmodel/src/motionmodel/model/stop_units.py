"""Stopping from a walk: a take's last stride into standing at rest, cut at a contact keyframe.

A stop unit opens at the left landing before the take's last foot strike (where a gait cycle
begins, so it would join the end of any walk cycle) and closes at the first frame after that
strike where both feet are planted and the pelvis is at rest (``REST_PELVIS_SPEED``). Its one
strike is the closing right foot's. A take that closes with its left foot gives its mirror
image (``mirror_same_skeleton``), so every unit closes with the right foot.

The upper body (spine, arms, head) settles over the unit, from its own pose at the opening
landing to the take's stillest standing pose before it first steps, by the closing strike.

A stop is a person coming to stand, not a flourish: the closing foot lifts at most
``MAX_CLOSING_LIFT_M`` and comes down within ``MAX_STANCE_M`` of the other (``stop_problem``).
None of the Bandai walks here stop (they end mid-stride), and no other walk in the shared data
does but CMU 131_01 ("start, walk, stop", Michael-Jackson-styled). Retargeted onto the Bandai
skeleton (``motionmodel retarget --twists-like``) it stops in 0.80 s, but its closing right
foot kicks 0.50 m up and lands 0.74 m to the side of the left (a pose of its style), so
``train_action("walk_stop", ...)`` refuses it with that reason; the planner has no stop model
to close a walk with and closes with the standing idle (``standing_ends``), slowed into it
(``semantics.slowing_stop``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.analysis.contacts import detect_contacts, find_feet
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.analysis.semantic_keyframes import BodyTracks, body_tracks, find_body, standing_pose
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.mirror_same_skeleton import mirrored_same_skeleton
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import quat_slerp
from motionmodel.model.action_units import UNIT_END
from motionmodel.model.units import CYCLE_START, MotionUnit, foot_events

STOP_SUFFIX = "_stop"
STILL_WITHIN_SECONDS = 1.5
"""The body must come to rest this soon after the closing strike (else the take walks on)."""
MAX_CLOSING_LIFT_M = 0.25
"""Highest the closing toe may rise above where it lands (a walking step lifts it 0.1-0.2 m)."""
MAX_STANCE_M = 0.45
"""Farthest apart (on the ground) the feet may stand once stopped (Bandai stands: 0.2-0.3 m)."""
REST_PELVIS_SPEED = 0.1
"""m/s: the pelvis at rest (131_01's stands at 0.01-0.09 once stopped)."""


def stop_unit(take: Motion, action: str) -> MotionUnit | None:
    """The take's stop, closing with the right foot, or None when it has none (it ends in
    mid-stride, its closing strike is the left foot's, or no left landing comes before it)."""
    tracks = body_tracks(take)
    events = foot_events(detect_contacts(take))
    strikes = [k for k in events if k.label.endswith("_foot_strike")]
    # At rest: both feet planted and the pelvis slower than the still speed (the arms may
    # still move: the settling below replaces them).
    pelvis_speed = np.r_[np.inf, np.linalg.norm(np.diff(tracks.pelvis, axis=0), axis=1) * take.fps]
    still = tracks.planted["left"] & tracks.planted["right"] & (pelvis_speed < REST_PELVIS_SPEED)
    # The last strike after which the body comes to rest (a take may shuffle once it stands).
    for closing in reversed(strikes):
        after = np.flatnonzero(still[closing.frame :])
        if after.size and after[0] <= STILL_WITHIN_SECONDS * take.fps:
            break
    else:
        return None
    if closing.label != "right_foot_strike":
        return None
    before = [k for k in strikes if k.frame < closing.frame]
    if not before or before[-1].label != CYCLE_START:
        return None
    start, end = before[-1].frame, closing.frame + int(after[0])
    inner = [Keyframe(k.frame - start, k.label) for k in events if start < k.frame < end]
    keys = (Keyframe(0, CYCLE_START), *inner, Keyframe(end - start, UNIT_END))
    unit = take[start : end + 1]
    rest = _opening_stand(tracks, strikes[0].frame if strikes else take.n_frames)
    if rest is not None:
        unit = _upper_body_settled(unit, take.rotations[rest], closing.frame - start)
    return MotionUnit((unit,), keys, action, take.name, start)


def _opening_stand(tracks: BodyTracks, first_strike: int) -> int | None:
    """The stillest frame of the standing pose before the take first steps, or None."""
    frames = np.flatnonzero(standing_pose(tracks)[:first_strike])
    return int(frames[np.argmin(tracks.max_speed[frames])]) if frames.size else None


def upper_body(motion: Motion) -> np.ndarray:
    """Indices of the joints from the pelvis's child toward the head and all below it."""
    skeleton = motion.skeleton
    parents = skeleton.parents
    top = find_body(skeleton).head
    while parents[top] != skeleton.pelvis:
        top = int(parents[top])
    inside = []
    for j in range(skeleton.n_joints):
        k = j
        while k >= 0 and k != top:
            k = int(parents[k])
        if k == top:
            inside.append(j)
    return np.array(inside)


def _upper_body_settled(unit: Motion, rest: np.ndarray, settled_at: int) -> Motion:
    """``unit`` with its upper body eased (smoothstep) from its own pose to ``rest``'s (J, 4)
    by frame ``settled_at``, and held there after."""
    joints = upper_body(unit)
    t = np.clip(np.arange(unit.n_frames) / max(1, settled_at), 0.0, 1.0)
    w = t * t * (3.0 - 2.0 * t)
    rotations = unit.rotations.copy()
    rotations[:, joints] = quat_slerp(
        unit.rotations[:, joints], np.broadcast_to(rest[joints], unit.rotations[:, joints].shape), w[:, None]
    )
    return unit.with_arrays(rotations=rotations)


def stop_problem(unit: MotionUnit) -> str | None:
    """Why a stop unit is no stop a person makes (``MAX_CLOSING_LIFT_M``, ``MAX_STANCE_M``), or None."""
    motion = unit.motions[0]
    feet = find_feet(motion.skeleton)
    positions = forward_kinematics(motion)
    left, right = (
        positions[:, feet[s].toe if feet[s].toe is not None else feet[s].heel] for s in ("left", "right")
    )
    lift = float(right[:, 1].max() - right[-1, 1])
    stance = float(np.linalg.norm(right[-1, [0, 2]] - left[-1, [0, 2]]))
    if lift > MAX_CLOSING_LIFT_M:
        return f"its closing foot rises {lift:.2f} m (a stop lifts it at most {MAX_CLOSING_LIFT_M:g} m)"
    if stance > MAX_STANCE_M:
        return f"it ends with the feet {stance:.2f} m apart (a stop stands at most {MAX_STANCE_M:g} m apart)"
    return None


def stop_units(clips: Sequence[Motion], gait: str) -> tuple[list[MotionUnit], list[str]]:
    """Every take's stop (or its mirror image's, for a take that closes with the left foot),
    and what is wrong with each stop refused (``stop_problem``), by take."""
    out, refused = [], []
    for clip in clips:
        unit = stop_unit(clip, gait + STOP_SUFFIX)
        if unit is None:
            unit = stop_unit(mirrored_same_skeleton(clip), gait + STOP_SUFFIX)
        problem = stop_problem(unit) if unit is not None else None
        if problem is not None:
            refused.append(f"{clip.name}: {problem}")
        elif unit is not None:
            out.append(unit)
    return out, refused
