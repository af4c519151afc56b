"""Joining an action from another skeleton onto a motion: retarget, match the rate, blend."""

from __future__ import annotations

from collections.abc import Mapping

from motionmodel.core.motion import Motion
from motionmodel.core.ops import concatenate, resample
from motionmodel.errors import RetargetError
from motionmodel.retarget.api import retarget

BLEND_SECONDS = 0.25
"""Default cross-fade at the join: long enough to hide a pose jump at 30 fps (8 frames),
short enough to keep the end of a step."""


def chain_after(
    before: Motion,
    action: Motion,
    *,
    joint_map: Mapping[str, str] | None = None,
    blend_seconds: float = BLEND_SECONDS,
) -> Motion:
    """``before`` followed by ``action`` performed on ``before``'s skeleton.

    The action is retargeted (`retarget`), resampled to ``before``'s frame rate, placed where
    and facing how ``before`` ends and cross-faded over ``blend_seconds`` (`core.ops.concatenate`).

    Returns
    -------
    Motion on ``before``'s skeleton and fps, ``T_before + T_action' - N`` frames (N blended)
    """
    if not (blend_seconds >= 0.0):
        raise RetargetError(f"blend_seconds must be >= 0, got {blend_seconds}")
    moved = retarget(action, before.skeleton, joint_map=joint_map)
    if abs(moved.fps - before.fps) > 1e-6 * before.fps:
        moved = resample(moved, before.fps)
    blend = min(round(blend_seconds * before.fps), before.n_frames, moved.n_frames)
    # The Bandai clips' 30.00003 fps: the resampled action carries that exact rate already.
    return concatenate(before, moved.with_arrays(fps=before.fps), blend_frames=blend)
