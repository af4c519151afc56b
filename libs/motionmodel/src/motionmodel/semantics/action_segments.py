"""Which model plays a segment of a non-cyclic action, and how many times and for how long.

A model set keeps gestures by ``actions.model_name`` ("wave_right", "bow"): a segment's side
picks the model, a segment without one takes the action's own model, else its right-hand
one (the takes' default hand), else the only side there is. Repetitions chain whole units
(each starts and ends standing); a duration sets how many and the tempo that fits them in.
"""

from __future__ import annotations

from collections.abc import Mapping

from motionmodel.model.actions import SIDES, model_name, split_name
from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics.plan import Segment


def action_models(models: Mapping[str, DeformableModel], action: str) -> dict[str | None, DeformableModel]:
    """The set's models of ``action``, by side (None: a model without a side)."""
    out: dict[str | None, DeformableModel] = {}
    for name, model in models.items():
        base, side = split_name(name)
        if name == action:
            out[None] = model
        elif base == action and side is not None:
            out[side] = model
    return out


def playable_actions(models: Mapping[str, DeformableModel]) -> set[str]:
    """Every action a set's models play: a sided model ("wave_right") under its action's name."""
    return {split_name(name)[0] for name in models}


def model_for(
    models: Mapping[str, DeformableModel], action: str, side: str | None
) -> tuple[DeformableModel | None, tuple[str, ...]]:
    """The model for ``action`` done with ``side`` (None when the set has none) and the sides
    the set has for it (for the error)."""
    by_side = action_models(models, action)
    sides = tuple(s for s in SIDES if s in by_side)
    if side is not None:
        return by_side.get(side), sides
    for choice in (None, "right", *sides):
        if choice in by_side:
            return by_side[choice], sides
    return None, sides


def repetitions_and_duration(
    segment: Segment, model: DeformableModel, duration_scale: float | None
) -> tuple[int, float | None]:
    """(units to chain, total seconds or None): the segment's repetitions (default 1), or for
    a duration alone the count of units whose mean length comes nearest it; a manner's
    duration scale ("slowly") multiplies the mean length of those units."""
    one = model.duration()
    duration = segment.duration
    if segment.repetitions is not None:
        count = int(segment.repetitions)
    elif duration is not None:
        count = max(1, round(duration / one))
    else:
        count = 1
    if duration is None and duration_scale is not None:
        duration = duration_scale * count * one
    return count, duration


def describe_model(name: str) -> str:
    """ "wave (right)" for "wave_right": how a refusal names a model."""
    base, side = split_name(name)
    return f"{base} ({side})" if side else base


__all__ = [
    "action_models",
    "describe_model",
    "model_for",
    "model_name",
    "playable_actions",
    "repetitions_and_duration",
]
