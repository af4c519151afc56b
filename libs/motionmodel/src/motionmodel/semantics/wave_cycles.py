""" "Wave for 3 seconds": a wave's strokes played as a cycle between its raise and its lowering.

A wave unit runs standing to standing (``action_units``) and lasts what its takes last (the
right-hand waves 6.0-8.4 s), so a duration alone could only time-scale whole units. Here the
model's wave is cut at its strokes (``semantic_keyframes.wave_strokes``: the fingertip's
sideways extremes, one a swing cycle apart): the raise (standing to the first stroke), the
stroke cycles, and the lowering (the last stroke to standing). A wave of ``duration`` seconds
is the raise, ``k`` stroke cycles in the model's order (beyond its own, one repeated) and the
lowering, all time-scaled by one rate within ``STROKE_RATE`` (a retimed cycle after a raise at
its own rate jerked the join 1.21x the takes); joined at the strokes
by the planner (inertialised, each join with its own quality report). The frame count is
exact: the duration is met to one frame.
"""

from __future__ import annotations

import math

import numpy as np

from motionmodel.analysis.semantic_keyframes import semantic_keyframes
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate

STROKE_ACTIONS = ("wave", "bye")
STROKE_RATE = (0.9, 1.25)
"""How much shorter or longer than the model's own a wave's pieces may play (at 0.8 the
strokes of a 2 s wave jerked the pelvis 1.59x the takes at a join)."""
MAX_STROKES = 60
"""The most stroke cycles one wave plays (about 45 s of the Bandai waves' 0.77 s strokes)."""


def stroke_frames(motion: Motion, action: str) -> list[int]:
    """The frames of the wave's strokes (sorted); fewer than two: no cycle to repeat."""
    events = semantic_keyframes(motion, action)
    return sorted(e.frame for e in events if e.label == "wave_stroke")


def _retimed(motion: Motion, frames: int) -> Motion:
    """``motion`` played in exactly ``frames`` frames at its own rate (first and last kept)."""
    if frames == motion.n_frames:
        return motion
    rate = motion.fps * (frames - 1) / (motion.n_frames - 1)
    return ops.resample(motion, rate).with_arrays(fps=motion.fps)


def _cycle_order(motion: Motion, strokes: list[int], k: int) -> list[int]:
    """Which stroke cycles play, in order: the model's own while they last; beyond, the one
    whose end pose is nearest its start pose is repeated where it falls (going back from the
    last stroke to the first jerked the pelvis 1.25x the takes at the join)."""
    n = len(strokes) - 1
    if k <= n:
        return list(range(k))
    rotations = motion.rotations
    mismatch = [
        float(np.abs(np.sum(rotations[strokes[i]] * rotations[strokes[i + 1]], axis=-1)).min())
        for i in range(n)
    ]
    best = int(np.argmax(mismatch))  # the largest smallest |dot|: the nearest pose
    return list(range(best)) + [best] * (k - n + 1) + list(range(best + 1, n))


def _spans(motion: Motion, strokes: list[int], k: int) -> list[tuple[int, int]]:
    """(first, last) frames of the raise, ``k`` stroke cycles and the lowering."""
    cycles = [(strokes[i], strokes[i + 1]) for i in _cycle_order(motion, strokes, k)]
    return [(0, strokes[0]), *cycles, (strokes[-1], motion.n_frames - 1)]


def _cycle_count(motion: Motion, strokes: list[int], wanted: int) -> int | None:
    """How many stroke cycles make the whole wave ``wanted`` frame intervals long at a rate
    within ``STROKE_RATE`` (the rate nearest 1 wins), or None."""
    best, best_k = math.inf, None
    for k in range(1, MAX_STROKES + 1):
        rate = wanted / sum(b - a for a, b in _spans(motion, strokes, k))  # > 1: slower
        if STROKE_RATE[0] <= rate <= STROKE_RATE[1] and abs(math.log(rate)) < best:
            best, best_k = abs(math.log(rate)), k
        if rate < STROKE_RATE[0]:
            break
    return best_k


def wave_for(
    model: DeformableModel, duration: float, start: tuple[float, float], heading_deg: float
) -> list[Motion]:
    """The pieces of a wave lasting ``duration`` seconds at ``start`` facing ``heading_deg``:
    the raise, the stroke cycles, the lowering; each begins on the frame the previous ends.

    Raises
    ------
    ModelError
        the model's wave has fewer than two strokes, or ``duration`` is outside what its raise,
        lowering and 1..``MAX_STROKES`` stroke cycles at ``STROKE_RATE`` can last (the message
        gives the range)
    """
    action = str(model.info.get("gesture", model.action))
    mean = generate(model, start=start, start_heading_deg=heading_deg, allow_unnatural=True).motions[0]
    strokes = stroke_frames(mean, action)
    if len(strokes) < 2:
        raise ModelError(
            f"the {model.action} model's wave shows {len(strokes)} stroke(s): no cycle to repeat"
        )
    wanted = round(duration * mean.fps)  # frame intervals of the output
    k = _cycle_count(mean, strokes, wanted)
    if k is None:
        shortest = STROKE_RATE[0] * sum(b - a for a, b in _spans(mean, strokes, 1)) / mean.fps
        longest = STROKE_RATE[1] * sum(b - a for a, b in _spans(mean, strokes, MAX_STROKES)) / mean.fps
        raised, lowered = strokes[0] / mean.fps, (mean.n_frames - 1 - strokes[-1]) / mean.fps
        stroke = float(np.mean(np.diff(strokes))) / mean.fps
        raise ModelError(
            f"a {model.action} here lasts {shortest:.1f} to {longest:.1f} s (raise {raised:.1f} s, "
            f"strokes of {stroke:.2f} s, lowering {lowered:.1f} s, each played "
            f"{STROKE_RATE[0]:g}-{STROKE_RATE[1]:g}x as long); {duration:g} s is outside that"
        )
    spans = _spans(mean, strokes, k)
    natural = np.array([b - a for a, b in spans], dtype=np.float64)
    # One rate for every piece (joins keep their speed); frames shared out to add up exactly.
    edges = np.round(np.concatenate([[0.0], np.cumsum(natural)]) * wanted / natural.sum()).astype(int)
    return [_retimed(mean[a : b + 1], int(n) + 1) for (a, b), n in zip(spans, np.diff(edges), strict=True)]
