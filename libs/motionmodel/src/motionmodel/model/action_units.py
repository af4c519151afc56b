"""Non-cyclic action units: a take cut from its standing pose before the action to the one after.

A gesture take of the Bandai set rarely stands still at its ends (the arm is already rising
on frame 0, 0.3-1.5 m/s), but the pelvis is still and the body is in the standing pose there
(feet planted under it, trunk upright, hands down: ``semantic_keyframes.standing_pose``). A
unit opens at the stillest frame of the standing pose before the action's first semantic
keyframe and closes at the stillest one after its last, so every unit starts and ends standing
and chains with any other at those frames. Its keyframes are the opening, the semantic
keyframes of the action's side (hand highest, bow deepest, the strikes) and the closing, so
DTW aligns takes on them.

Standing idle units are the takes' standing-still spans themselves (``standing_spans``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.analysis.keyframes import Keyframe
from motionmodel.analysis.semantic_keyframes import (
    DETECTORS,
    BodyTracks,
    SemanticKeyframe,
    body_tracks,
    semantic_keyframes,
    standing_pose,
    standing_spans,
)
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.repeated_units import first_repetition, repetitions
from motionmodel.model.units import MotionUnit

UNIT_START = "stand_before"
UNIT_END = "stand_after"
MAIN_LABELS = ("hand_highest", "bow_deepest", "punch_strike", "kick_strike", "grasp")
"""The semantic keyframes a unit is aligned on. A raise aligns on where the hand goes up and
comes down (``hand_up``, ``hand_down``: its episode's ends), not on its highest frame, which
falls anywhere in a wave's plateau (frame 9 of one take, 200 of another); wave strokes are not
used either: takes differ in their count. A unit holds one grasp: a take that repeats its
pick-up without standing between gives one spliced unit (``repeated_units``)."""
STAND_MIN_SECONDS = 1.0
"""The shortest standing-still span that becomes an idle unit."""


def _stillest(tracks: BodyTracks, frames: np.ndarray) -> int | None:
    """The frame among ``frames`` where the fastest joint is slowest, None for no frames."""
    if len(frames) == 0:
        return None
    return int(frames[np.argmin(tracks.max_speed[frames])])


def _main_keyframes(events: Sequence[SemanticKeyframe], side: str | None) -> list[Keyframe]:
    """The side's aligning keyframes: every strike of that side, else the longest raise of
    that side (a "both" raise counts for either hand when the side has none) as its up and
    down frames, else the deepest point of the bow; empty when the take has none of them."""
    main = [e for e in events if e.label in MAIN_LABELS]
    grasps = [e for e in main if e.label == "grasp" and (side is None or e.side in (side, "both"))]
    if grasps:
        return [Keyframe(e.frame, e.label) for e in grasps]
    strikes = [e for e in main if e.label.endswith("_strike") and (side is None or e.side == side)]
    if strikes:
        return [Keyframe(e.frame, e.label) for e in strikes]
    raises = [e for e in main if e.label == "hand_highest"]
    for wanted in (side, "both") if side is not None else (None,):
        chosen = [e for e in raises if wanted is None or e.side == wanted]
        if chosen:
            e = max(chosen, key=lambda e: e.end - e.start)
            return [Keyframe(e.start, "hand_up"), Keyframe(max(e.start + 1, e.end - 1), "hand_down")]
    return [Keyframe(e.frame, e.label) for e in main if e.label == "bow_deepest"][:1]


def action_unit(motion: Motion, action: str, *, side: str | None = None, standing: bool = True) -> MotionUnit:
    """The take's action as one unit, standing pose to standing pose.

    Parameters
    ----------
    motion : one take of ``action`` (a Bandai-like skeleton with hands, head and feet)
    action : the vocabulary's action ("wave", "bow", "punch", ...)
    side : the hand (or foot) whose keyframes align the unit; None for any
    standing : the unit must open and close in the standing pose; without, a take that never
        takes it (a punch or kick held in a guard, hands up) opens and closes at its stillest
        frame in the second before its first and after its last keyframe

    Raises
    ------
    ModelError
        when the take has no frames between its opening and closing, or (``standing``) it
        does not stand before or after the action
    """
    tracks = body_tracks(motion)
    events = semantic_keyframes(motion, action, tracks=tracks)
    main = _main_keyframes(events, side)
    if not main and action in DETECTORS:
        raise ModelError(
            f"take {motion.name!r} shows no {side + ' ' if side else ''}{action} "
            f"(its detectors: {', '.join(DETECTORS[action])}); is it a take of this action and side?"
        )
    n = motion.n_frames
    first = min((e.frame for e in main), default=n // 2)
    last = max((e.frame for e in main), default=n // 2)
    idx = np.arange(n)
    pose = standing_pose(tracks) if standing else np.abs(idx - np.clip(idx, first, last)) <= motion.fps
    start = _stillest(tracks, idx[pose & (idx < first)])
    end = _stillest(tracks, idx[pose & (idx > last)])
    if start is None or end is None:
        where = "before" if start is None else "after"
        raise ModelError(f"take {motion.name!r} does not stand {where} its {action}")
    if end - start < 3:
        raise ModelError(f"take {motion.name!r}: no action between frames {start} and {end}")
    if len(main) > 1 and all(k.label == "grasp" for k in main):
        spliced, grasp = first_repetition(motion, tracks, [k.frame for k in main], start, end)
        one = (Keyframe(0, UNIT_START), Keyframe(grasp, "grasp"), Keyframe(spliced.n_frames - 1, UNIT_END))
        return MotionUnit((spliced,), one, action, motion.name, start)
    inner = [Keyframe(k.frame - start, k.label) for k in main if start < k.frame < end]
    keys = (Keyframe(0, UNIT_START), *inner, Keyframe(end - start, UNIT_END))
    return MotionUnit((motion[start : end + 1],), keys, action, motion.name, start)


def action_units(clips: Sequence[Motion], action: str, *, side: str | None = None) -> list[MotionUnit]:
    """One unit per take (``action_unit``); takes that do not show the action on ``side``, do
    not stand before and after it, or whose keyframe labels differ from the commonest sequence
    are left out (DTW aligns one sequence). When no take stands at both ends (the punches and
    the kick), the units open and close at their stillest frames instead (``standing=False``).
    ModelError when no take is left."""
    units: list[MotionUnit] = []
    for standing in (True, False):  # takes that stand at both ends; else the stillest frames
        for m in clips:
            try:
                units.append(action_unit(m, action, side=side, standing=standing))
            except ModelError:
                continue
        if units:
            break
    if not units:
        shown = f"{side} {action}" if side else action
        raise ModelError(f"none of the {len(clips)} takes given shows a {shown} between two standing poses")
    counts: dict[tuple[str, ...], int] = {}
    for u in units:
        counts[u.labels] = counts.get(u.labels, 0) + 1
    commonest = max(counts, key=lambda k: counts[k])
    return [u for u in units if u.labels == commonest]


def standing_units(clips: Sequence[Motion], *, min_seconds: float = STAND_MIN_SECONDS) -> list[MotionUnit]:
    """Every standing-still span of at least ``min_seconds`` in the takes, as idle units
    (keyframes: the span's first and last frame)."""
    out = []
    for m in clips:
        for a, b in standing_spans(body_tracks(m)):
            if (b - a) / m.fps >= min_seconds:
                keys = (Keyframe(0, UNIT_START), Keyframe(b - 1 - a, UNIT_END))
                out.append(MotionUnit((m[a:b],), keys, "stand", m.name, a))
    return out


def reference_takes(clips: Sequence[Motion], action: str, *, side: str | None = None) -> list[Motion]:
    """The takes an action's output is judged against: each take, or for a take that repeats
    its action without standing between (``repeated_units``) each of its repetitions."""
    out: list[Motion] = []
    for m in clips:
        tracks = body_tracks(m)
        main = _main_keyframes(semantic_keyframes(m, action, tracks=tracks), side)
        if len(main) < 2 or not all(k.label == "grasp" for k in main):
            out.append(m)
            continue
        pose, idx = standing_pose(tracks), np.arange(m.n_frames)
        start = _stillest(tracks, idx[pose & (idx < main[0].frame)])
        end = _stillest(tracks, idx[pose & (idx > main[-1].frame)])
        if start is None or end is None:
            out.append(m)
            continue
        out.extend(repetitions(m, tracks, [k.frame for k in main], start, end))
    return out
