"""Semantic control: the command language (English and Chinese), its typed plans, and their descriptions."""

from motionmodel.semantics.describe import describe
from motionmodel.semantics.parser import parse
from motionmodel.semantics.plan import (
    CharacterPlan,
    Facing,
    Knob,
    Plan,
    Segment,
    Target,
    plan_from_dict,
    plan_to_dict,
)
from motionmodel.semantics.schema import PLAN_SCHEMA
from motionmodel.semantics.trainable import TRAINABLE_ACTIONS, trainable_actions
from motionmodel.semantics.vocabulary import Vocabulary, default_vocabulary, load_vocabulary

__all__ = [
    "PLAN_SCHEMA",
    "TRAINABLE_ACTIONS",
    "CharacterPlan",
    "Facing",
    "Knob",
    "Plan",
    "Segment",
    "Target",
    "Vocabulary",
    "default_vocabulary",
    "describe",
    "load_vocabulary",
    "parse",
    "plan_from_dict",
    "plan_to_dict",
    "trainable_actions",
]
