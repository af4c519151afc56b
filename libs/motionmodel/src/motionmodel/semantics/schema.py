"""The JSON Schema of a plan (`plan_to_dict`), for clients that send the plan instead of a script.

Hand-written so it documents the fields; the tests check that every parsed plan validates and
that what the schema rejects `plan_from_dict` rejects too. Rules across fields (which action
takes steps, a side, ...) are `check_segment`'s, not the schema's.
"""

from __future__ import annotations

from typing import Any

from motionmodel.semantics.plan import (
    MAX_COORDINATE_M,
    MAX_DURATION_S,
    MAX_REPETITIONS,
    MAX_STEPS,
    MAX_TURN_DEG,
    PLAN_VERSION,
)
from motionmodel.semantics.vocabulary import SIDES

_PLACE: dict[str, Any] = {
    "description": "a named point of the request's scene, or a world position in metres: [x, z] on the "
    "ground, or [x, y, z] for an object y above it (to pick up)",
    "oneOf": [
        {
            "type": "object",
            "properties": {"point": {"type": "string", "minLength": 1}},
            "required": ["point"],
            "additionalProperties": False,
        },
        {
            "type": "object",
            "properties": {
                "position": {
                    "type": "array",
                    "items": {"type": "number", "minimum": -MAX_COORDINATE_M, "maximum": MAX_COORDINATE_M},
                    "minItems": 2,
                    "maxItems": 3,
                }
            },
            "required": ["position"],
            "additionalProperties": False,
        },
    ],
}

_KNOB: dict[str, Any] = {
    "type": "object",
    "description": "a knob of the action's model: a scale on its mean attribute, or an absolute value",
    "properties": {
        "name": {"type": "string", "minLength": 1},
        "scale": {"type": "number", "exclusiveMinimum": 0},
        "value": {"type": "number", "exclusiveMinimum": 0},
    },
    "required": ["name"],
    "oneOf": [{"required": ["scale"]}, {"required": ["value"]}],
    "additionalProperties": False,
}

_SEGMENT: dict[str, Any] = {
    "type": "object",
    "properties": {
        "action": {"type": "string", "minLength": 1, "description": "an action of the vocabulary"},
        "steps": {"type": "integer", "minimum": 1, "maximum": MAX_STEPS, "description": "exact foot plants"},
        "target": {**_PLACE, "description": "where the pelvis ends (locomotion) or the action happens"},
        "facing": {
            "description": "toward a place, or a turn in degrees (positive: left)",
            "oneOf": [
                {
                    "type": "object",
                    "properties": {"toward": _PLACE},
                    "required": ["toward"],
                    "additionalProperties": False,
                },
                {
                    "type": "object",
                    "properties": {
                        "turn": {
                            "type": "number",
                            "minimum": -MAX_TURN_DEG,
                            "maximum": MAX_TURN_DEG,
                            "not": {"const": 0},
                        }
                    },
                    "required": ["turn"],
                    "additionalProperties": False,
                },
            ],
        },
        "knobs": {"type": "array", "items": _KNOB},
        "duration": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_DURATION_S, "description": "s"},
        "repetitions": {"type": "integer", "minimum": 1, "maximum": MAX_REPETITIONS},
        "side": {"enum": list(SIDES), "description": "which hand (or foot)"},
        "span": {
            "type": "array",
            "items": {"type": "integer", "minimum": 0},
            "minItems": 2,
            "maxItems": 2,
            "description": "character offsets [start, end) of the segment in the script",
        },
    },
    "required": ["action"],
    "additionalProperties": False,
}

PLAN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://motionmodel.invalid/schemas/plan.json",
    "title": "Command plan",
    "description": "What a command script means: one plan per character, each a sequence of segments.",
    "type": "object",
    "properties": {
        "version": {"const": PLAN_VERSION},
        "script": {"type": "string"},
        "characters": {
            "type": "array",
            "minItems": 1,
            "description": "one entry per character, in order; a script names them before their "
            "actions ('A walks to P; B waves', 'A走到P；B挥手')",
            "items": {
                "type": "object",
                "properties": {
                    "name": {
                        "type": ["string", "null"],
                        "minLength": 1,
                        "description": "the character's name; null for a script's only, unnamed "
                        "character; with several, each has its own. Where the command lists its "
                        "characters, one of those (another is refused at this path)",
                    },
                    "segments": {"type": "array", "minItems": 1, "items": _SEGMENT},
                },
                "required": ["segments"],
                "additionalProperties": False,
            },
        },
    },
    "required": ["characters"],
    "additionalProperties": False,
}
