"""The names an action model can be trained under: the one list the CLI, the service's schemas
and its worker check a requested action against.

``model.actions.train_action`` trains whatever name it is given (a name it does not know is
read as a gesture without semantic keyframes, cut from any take that stands), so the names a
client may ask for are decided here, from the gaits and the command vocabulary: a model set
keeps its models under these names and the planner finds them by them.
"""

from __future__ import annotations

import functools

from motionmodel.model.actions import STAND, START_SUFFIX, TURN, model_name
from motionmodel.model.units import GAIT_ACTIONS
from motionmodel.semantics.vocabulary import Vocabulary, default_vocabulary


@functools.cache
def trainable_actions(vocabulary: Vocabulary | None = None) -> tuple[str, ...]:
    """Every action name a model is trained for, in this order: each gait (cut into cycles),
    each gait's start from standing ("walk_start"), the standing idle ("stand"), turning on the
    spot ("turn_left", "turn_right"), then each
    gesture of the vocabulary bare (either hand: "wave") and with every side it takes
    ("wave_right", "wave_left", "wave_both")."""
    vocabulary = vocabulary or default_vocabulary()
    gestures = [
        model_name(name, side)
        for name, words in vocabulary.actions.items()
        if words.kind == "gesture"
        for side in (None, *words.sides)
    ]
    turns = (model_name(TURN, "left"), model_name(TURN, "right"))
    return (*GAIT_ACTIONS, *(g + START_SUFFIX for g in GAIT_ACTIONS), STAND, *turns, *gestures)


TRAINABLE_ACTIONS: tuple[str, ...] = trainable_actions()
"""`trainable_actions()` of the shipped vocabulary."""
