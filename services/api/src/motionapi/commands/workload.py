"""How long a command is, judged from its plans before anything is played: whether it is
answered in the request or run as a job.

The estimate is in steps, the unit synthesis cost grows with: counted steps as given; "walk to
A" as the straight distance over a short step (so it errs long); a duration at two steps a
second; anything else (a gesture, standing) as two steps' worth. Turns cost nothing: they
shape the segment beside them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from motionmodel.semantics import Plan, default_vocabulary

SHORT_STEP_M = 0.5
"""A short walking step: a target's distance over this over-counts the steps a walk takes."""
STEPS_PER_SECOND = 2.0
OTHER_SEGMENT_STEPS = 2


def estimated_steps(plan: Plan, points: Mapping[str, tuple[float, float]], start: tuple[float, float]) -> int:
    """Steps the plan's segments will take, over-estimated where they are not counted."""
    vocabulary = default_vocabulary()
    total = 0
    here = start
    for character in plan.characters:
        for segment in character.segments:
            if vocabulary.actions[segment.action].kind == "turn":
                continue
            there: tuple[float, float] | None = None
            if segment.target is not None:
                there = segment.target.position or points.get(str(segment.target.point), here)
            if segment.steps is not None:
                total += segment.steps
            elif there is not None:
                total += 1 + math.ceil(math.dist(here, there) / SHORT_STEP_M)
            elif segment.duration is not None:
                total += math.ceil(STEPS_PER_SECOND * segment.duration)
            else:
                total += OTHER_SEGMENT_STEPS * (segment.repetitions or 1)
            here = there or here
    return total
