"""How a character's motion begins and ends standing, when its first or last segment is a gait.

A gesture begins and ends standing by itself (its units run standing pose to standing pose).
A gait does not: its cycles are mid-stride. Before a first gait segment the set's
``{gait}_start`` model plays (standing to the first left landing: the walk takes' opening
steps), else its standing idle (``stand``) and the join's blend starts the gait; after a last
gait segment the standing idle plays and the join's blend stops it, played slower over the
last stride so the walk brakes as real stops do (``slowing_stop``; the Bandai walks and runs
here all end in mid-stride, so there are no stopping steps to learn from; the one other take
that stops, CMU 131_01, stops with a kick: ``model.stop_units``). A set with neither
model plays the gait as before, from and to mid-stride.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from motionmodel.model.actions import STAND, START_SUFFIX
from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics.plan import Segment
from motionmodel.semantics.vocabulary import default_vocabulary

STRIKE_SUFFIX = "_foot_strike"
CLOSING_STEPS = 1
"""Foot landings the closing plays: the trailing foot steps up beside the other as the gait's
last stride blends into the standing idle (feet side by side), and a contact detector counts
it; "walk four steps" walks three and closes with the fourth."""


def opening_model(
    models: Mapping[str, DeformableModel], gait: str, steps: int | None, use_start: bool = True
) -> DeformableModel | None:
    """The model that opens a first ``gait`` segment of ``steps`` steps (None: any number):
    its start (with ``use_start``) when that leaves at least one step for the gait itself,
    else the standing idle."""
    start = models.get(gait + START_SUFFIX) if use_start else None
    if start is not None and (steps is None or steps > start_strikes(start)):
        return start
    return models.get(STAND)


ENDS = ("start", "stand", "none")
"""How a character's gaits may begin and end, in the order the planner tries them: with the
start model and the standing idle, with the standing idle alone, from and to mid-stride."""


def standing_ends_apply(
    segments: Sequence[Segment], models: Mapping[str, DeformableModel], ends: str
) -> bool:
    """Whether ``ends`` ("start" or "stand") changes how these segments play with this set:
    a gait at either end and the model it needs."""
    if not segments:
        return False
    stand = models.get(STAND) is not None
    if ends == "stand":
        return stand and any(_is_gait(s, models) for s in (segments[0], segments[-1]))
    first = segments[0]
    return models.get(_gait_of(first) + START_SUFFIX) is not None and _is_gait(first, models)


def _gait_of(segment: Segment) -> str:
    """The action a segment begins with: a walk for picking up an object at a place."""
    words = default_vocabulary().actions.get(segment.action)
    return (
        "walk" if words is not None and words.takes_object and segment.target is not None else segment.action
    )


def _is_gait(segment: Segment, models: Mapping[str, DeformableModel]) -> bool:
    model = models.get(_gait_of(segment))
    return model is not None and model.split_frame is not None


def closing_model(models: Mapping[str, DeformableModel]) -> DeformableModel | None:
    """The model that closes a last gait segment: the standing idle, if the set has one."""
    return models.get(STAND)


def start_strikes(model: DeformableModel) -> int:
    """Foot landings a start model plays (they count among its segment's steps)."""
    return sum(k.label.endswith(STRIKE_SUFFIX) for k in model.keyframes[1:])


def is_start(model: DeformableModel) -> bool:
    return model.action.endswith(START_SUFFIX)
