"""A walk that slows down as it comes to stand: a time warp over its last stride and the closing.

A last gait segment closes standing by the join's blend into the standing idle
(``standing_ends``), and a gait before a gesture by the join's blend into the gesture's
standing start: the trailing foot steps up beside the other and the pelvis stops within the
blend. Played at the gait's own tempo "walk six steps to A" stopped in 0.20 s from 90% of its
walking speed to under 0.1 m/s, at a 7.4 m/s2 peak deceleration; the real stops in the shared
data (``benchmarks/real_stops.py``) take 0.36-0.90 s at peaks of 2.6-6.6 m/s2 (CMU 18_01 /
19_01 approaching for a handshake, 131_01's stop) and the Bandai kick take's approaches, which
stop into a fighting stance, 0.17-0.43 s at 6.8-7.3. The Bandai walks all end mid-stride, so
there is no walk-to-stand on this skeleton to learn one from.

So the stop is played slower, not elsewhere: from ``LEAD_SECONDS`` before the pelvis has
braked (``braked_frame``) the playback rate eases (smoothstep) from 1 down to ``SLOWEST_RATE``
there, then back to 1 over ``RECOVER_SECONDS`` of what follows. Every pose is the unwarped
motion's (slerped between its frames), so the feet land where they did: the same strikes, the
same end point, no new foot slide; ``steps_reach`` stays what it measures. Speeds scale by the
rate, so the last stride and the closing step slow into the stand the way a person brakes.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.ndimage import uniform_filter1d

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.footplant import pinned_where_planted
from motionmodel.semantics.joins import concatenated

LEAD_SECONDS = 0.9
"""How long before the pelvis has braked (source time) the slowing begins: about the last stride (a Bandai
normal walk's step is 0.5-0.6 s)."""
SLOWEST_RATE = 0.4
"""Playback rate where the pelvis has braked. Measured on "walk six steps to A" (0.62 m a step): 0.4 with a
0.9 s lead gives a stop of 0.5-0.6 s from 90% of the walking speed at a 2.5-3.6 m/s2 peak, in
the real stops' range; 0.3 stretched the closing step's swing to 0.75 s. Runs stop from
2.2-2.7 m/s: "run six steps to A" (A = (0, 5)) takes 1.1 s at a 3.1 m/s2 peak."""
RECOVER_SECONDS = 0.5
"""Over this much of the standing idle (source time) the rate eases back to 1."""
REST_MPS = 0.1
"""Pelvis ground speed (0.1 s average) at rest."""
BRAKED_SHARE = 0.25
"""The playback is slowest where the pelvis has lost this share of its speed at the join: a
walk's blend is then nearly at rest, but a run's (2.2 m/s) first dips to 0.2 m/s and rebounds
before it rests; slowest at rest instead, "run six steps to A" still braked at 10.7 m/s2,
slowest at the dip at 3.1."""


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def braked_frame(motion: Motion, after: int) -> int | None:
    """The first frame from ``after`` where the pelvis ground speed (0.1 s average) is under
    ``BRAKED_SHARE`` of its speed at ``after`` (or at rest, ``REST_MPS``), or None."""
    pelvis = ops.pelvis_transforms(motion)[0][:, [0, 2]]
    speed = np.r_[0.0, np.linalg.norm(np.diff(pelvis, axis=0), axis=1) * motion.fps]
    smooth = uniform_filter1d(speed, max(1, round(0.1 * motion.fps)))
    slow = np.flatnonzero(smooth[after:] < max(REST_MPS, BRAKED_SHARE * smooth[after]))
    return after + int(slow[0]) if slow.size else None


def slowed_stop(
    motion: Motion, join: int, feet_of: DeformableModel | None = None
) -> tuple[Motion, Callable[[int], int]]:
    """``motion`` with its stop after ``join`` (the frame the standing idle joins on) played
    slower, and the map from its frames to the output's (identity up to where the slowing
    begins). Unchanged when the pelvis never brakes (``braked_frame``).

    With ``feet_of`` (a model of the skeleton, for its legs) each foot of the slowed frames is
    held where the slowed motion has it planted: played slower, the closing foot glides its last
    centimetres onto its place under a planted foot's speed (2.1-2.5 cm, and the next join's
    re-pin followed the glide: 3.2 cm in the chained script's run -> bow, bvhio)."""
    braked = braked_frame(motion, join)
    if braked is None:
        return motion, lambda frame: frame
    start = max(0, braked - round(LEAD_SECONDS * motion.fps))
    s = np.arange(motion.n_frames, dtype=np.float64)
    down = _smoothstep((s - start) / max(1, braked - start))
    up = _smoothstep((s - braked) / max(1.0, RECOVER_SECONDS * motion.fps))
    rate = 1.0 - (1.0 - SLOWEST_RATE) * down * (1.0 - up)
    # Output time of every source frame (trapezoids of 1 / rate), and the source position of
    # every whole output frame.
    out_time = np.r_[0.0, np.cumsum(0.5 * (1.0 / rate[1:] + 1.0 / rate[:-1]))]
    source = np.interp(np.arange(int(out_time[-1]) + 1, dtype=np.float64), out_time, s)
    source[-1] = s[-1]  # end on the last pose

    def to_output(frame: int) -> int:
        return round(float(out_time[min(max(frame, 0), motion.n_frames - 1)]))

    slowed = ops.sampled_at(motion, source)
    if feet_of is not None:
        pinned = pinned_where_planted(slowed[start:], slowed[start:], feet_of, pivot_on_toe=True)
        slowed = concatenated(slowed[:start], pinned) if start > 0 else pinned
    return slowed, to_output
