"""A walk that slows down as it comes to stand: a time warp over its last stride and the closing.

A last gait segment closes standing by the join's blend into the standing idle
(``standing_ends``): the trailing foot steps up beside the other and the pelvis stops within
the blend. Played at the gait's own tempo that stop took 0.17 s (1.65 to 0.1 m/s, a
deceleration peak of 7.4 m/s2), where the real stops in the shared data take 0.36-0.90 s from
steady walking to under 0.1 m/s, at peaks of 2.6-6.6 m/s2 (CMU 18_01 / 19_01 approaching for
a handshake, 131_01's stop: ``benchmarks/real_stops.py``; the Bandai walks here all end
mid-stride, so there is no stop on this skeleton to learn one from).

So the stop is played slower, not elsewhere: from ``LEAD_SECONDS`` before the pelvis comes to
rest the playback rate eases (smoothstep) from 1 down to ``SLOWEST_RATE`` at rest, then back
to 1 over ``RECOVER_SECONDS`` of the idle. Every pose is the unwarped motion's (slerped between
its frames), so the feet land where they did: the same strikes, the same end point, no new
foot slide; ``steps_reach`` stays what it measures. Speeds scale by the rate, so the last
stride and the closing step slow into the stand the way a person brakes.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.ndimage import uniform_filter1d

from motionmodel.core import ops
from motionmodel.core.motion import Motion

LEAD_SECONDS = 0.9
"""How long before rest (source time) the slowing begins: about the last stride (a Bandai
normal walk's step is 0.5-0.6 s)."""
SLOWEST_RATE = 0.4
"""Playback rate at rest. Measured on "walk six steps to A" (0.62 m a step): 0.4 with a
0.9 s lead gives a stop of 0.5-0.6 s from 90% of the walking speed at a 2.5-3.6 m/s2 peak, in
the real stops' range; 0.3 stretched the closing step's swing to 0.75 s."""
RECOVER_SECONDS = 0.5
"""Over this much of the standing idle (source time) the rate eases back to 1."""
REST_MPS = 0.1
"""Pelvis ground speed (0.1 s average) at rest."""


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def rest_frame(motion: Motion, after: int) -> int | None:
    """The first frame from ``after`` where the pelvis ground speed (0.1 s average) is at rest."""
    pelvis = ops.pelvis_transforms(motion)[0][:, [0, 2]]
    speed = np.r_[0.0, np.linalg.norm(np.diff(pelvis, axis=0), axis=1) * motion.fps]
    smooth = uniform_filter1d(speed, max(1, round(0.1 * motion.fps)))
    still = np.flatnonzero(smooth[after:] < REST_MPS)
    return after + int(still[0]) if still.size else None


def slowed_stop(motion: Motion, join: int, earliest: int = 0) -> tuple[Motion, Callable[[int], int]]:
    """``motion`` with its stop after ``join`` (the frame the standing idle joins on) played
    slower, and the map from its frames to the output's (identity up to where the slowing
    begins, never before ``earliest``). Unchanged when the pelvis never comes to rest."""
    rest = rest_frame(motion, join)
    if rest is None:
        return motion, lambda frame: frame
    start = max(earliest, rest - round(LEAD_SECONDS * motion.fps))
    s = np.arange(motion.n_frames, dtype=np.float64)
    down = _smoothstep((s - start) / max(1, rest - start))
    up = _smoothstep((s - rest) / max(1.0, RECOVER_SECONDS * motion.fps))
    rate = 1.0 - (1.0 - SLOWEST_RATE) * down * (1.0 - up)
    # Output time of every source frame (trapezoids of 1 / rate), and the source position of
    # every whole output frame.
    out_time = np.r_[0.0, np.cumsum(0.5 * (1.0 / rate[1:] + 1.0 / rate[:-1]))]
    source = np.interp(np.arange(int(out_time[-1]) + 1, dtype=np.float64), out_time, s)
    source[-1] = s[-1]  # end on the last pose

    def to_output(frame: int) -> int:
        return round(float(out_time[min(max(frame, 0), motion.n_frames - 1)]))

    return ops.sampled_at(motion, source), to_output
