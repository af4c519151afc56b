"""Joining an action from another skeleton onto a motion: retarget, match the rate, blend."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionmodel.core.framerate import same_rate
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.ops import concatenate, resample
from motionmodel.errors import RetargetError
from motionmodel.retarget.api import retarget
from motionmodel.retarget.cleanup import HOLD_SPEED, keep_planted
from motionmodel.retarget.joint_map import correspond

BLEND_SECONDS = 0.5
"""Default cross-fade at the join, seconds. The pick-up starts with its right hand at the
chest: blended over 0.25 s from a walk's swinging arm it moved 21 cm a frame, faster than
any hand in either clip; over 0.5 s no joint does."""

RELEASE_SECONDS = 1.0
"""Seconds over which the feet held through the blend glide to where the action puts them:
a stride's offset (35 cm) at about 1 cm a frame at 30 fps, under the 2.5 cm of a skating
step."""


def chain_after(
    before: Motion,
    action: Motion,
    *,
    joint_map: Mapping[str, str] | None = None,
    blend_seconds: float = BLEND_SECONDS,
    release_seconds: float = RELEASE_SECONDS,
) -> Motion:
    """``before`` followed by ``action`` performed on ``before``'s skeleton.

    The action is retargeted (`retarget`), resampled to ``before``'s frame rate, placed where
    and facing how ``before`` ends and cross-faded over ``blend_seconds``
    (`core.ops.concatenate`); then the feet planted in the result are held still through the
    blend and let go over ``release_seconds`` (`cleanup.keep_planted`); ``before`` stays as it
    was up to the blend.

    Returns
    -------
    Motion on ``before``'s skeleton and fps, ``T_before + T_action' - N`` frames (N blended)
    """
    if not (blend_seconds >= 0.0 and release_seconds >= 0.0):
        raise RetargetError(
            f"blend_seconds and release_seconds must be >= 0, got {blend_seconds} and {release_seconds}"
        )
    moved = retarget(action, before.skeleton, joint_map=joint_map)
    if not same_rate(moved.fps, before.fps):
        moved = resample(moved, before.fps)
    blend = min(round(blend_seconds * before.fps), before.n_frames, moved.n_frames)
    joined = concatenate(before, moved.with_arrays(fps=before.fps), blend_frames=blend)
    # A cross-fade from mid-stride into a stance drags the planted foot across to where the
    # action's is. Through the blend, hold every foot the contact detector sees down, however
    # fast the fade moves it (up to the detector's stay speed); then let go over
    # ``release_seconds``, the hold's offset fading out, so the action's own stance comes
    # back (held for good, the walk's stride stayed as a wide stance through the pick-up).
    # After that only still feet are held, as `retarget` does, which ends the fade.
    start = before.n_frames - blend
    release = max(1, round(release_seconds * before.fps))
    allowed = np.zeros(joined.n_frames, dtype=bool)
    allowed[start : start + blend] = True
    allowed[start + blend + release :] = True
    hold_speed = np.full(joined.n_frames, HOLD_SPEED)
    hold_speed[start : start + blend] = np.inf
    match = correspond(joined.skeleton, joined.skeleton)
    return keep_planted(
        joined, joined, match, forward_kinematics(joined), hold_speed=hold_speed, allowed=allowed
    )
