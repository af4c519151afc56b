""" "Walk one step" and "walk two steps" to A, standing to standing, opened by the real start.

Both play the start-to-walk model's first step (standing, the right foot lands) and no gait
cycle, heading for A with its ground drift scaled to end there (``two_steps.first_step_to``,
within ``two_steps.REACH_SCALE`` of the take's step; outside it the planner refuses with the
range). The step then comes to rest in its own poses (``eased_out``: its last stretch played
ever slower, so no blend moves a planted foot), and

- two steps close: the standing idle follows and the left foot comes up beside the right;
- one step holds its split stance, the right foot a step ahead of the left (``held``): a
  close would bring the left foot down at a new place too, a second step by any counter.
"""

from __future__ import annotations

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion

STEPS = (1, 2)
"""Step counts played from the start model's first step alone."""
HOLD_SECONDS = 1.0
"""How long one step's split stance is held."""
ONE_STEP_SETTLE_SECONDS = 0.05
"""One step is cut this soon after it lands: a held pose must keep the trailing toe near the
floor, and in the start take it rises as the weight goes onto the front foot."""
EASE_SECONDS = 0.35
"""Source seconds at a short walk's end played ever slower, down to rest (over twice that)."""


def settle_for(steps: int, default: float) -> float:
    """Seconds of stance after the landing that ``steps`` steps keep (``default`` for a close)."""
    return ONE_STEP_SETTLE_SECONDS if steps == 1 else default


def closes(steps: int) -> bool:
    """Whether ``steps`` steps end with the idle's close (one step holds its split stance)."""
    return steps != 1


def eased_out(motion: Motion, seconds: float = EASE_SECONDS) -> Motion:
    """``motion`` with its last ``seconds`` played at a rate falling linearly from 1 to 0 (over
    twice as long), so it comes to rest in its last pose. The poses are the motion's own, only
    later: a foot planted in it stays where it is."""
    span = min(motion.n_frames - 1, round(seconds * motion.fps))
    if span < 1:
        return motion
    a = motion.n_frames - 1 - span
    t = np.arange(1, 2 * span + 1, dtype=np.float64)  # output frames after frame ``a``
    tail = a + t - t * t / (4.0 * span)  # d(tail)/dt = 1 - t / (2 span): from 1 to 0
    return ops.sampled_at(motion, np.concatenate([np.arange(a + 1, dtype=np.float64), tail]))


def held(motion: Motion, seconds: float = HOLD_SECONDS) -> Motion:
    """``motion``'s last pose held still for ``seconds`` (to join on after it)."""
    n = max(3, round(seconds * motion.fps))
    return motion[motion.n_frames - 1 :].map_frames(lambda a: np.repeat(a, n, axis=0))
