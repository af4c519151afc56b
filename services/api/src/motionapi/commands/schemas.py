"""Bodies of /v1/commands."""

from __future__ import annotations

import uuid
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from motionapi.motion_models.schemas import Degrees, Metres
from motionmodel.semantics import PLAN_SCHEMA

Point = tuple[Metres, Metres]
ScenePoint = tuple[Metres, Metres] | tuple[Metres, Metres, Metres]
"""(x, z) on the ground, or (x, y, z) for an object y metres above it (to pick up)."""
Name = Annotated[str, Field(min_length=1, max_length=100)]
MAX_SCRIPT_CHARS = 2000

# The plan's JSON schema inline (without the identifiers of a standalone document).
_PLAN_SCHEMA = {k: v for k, v in PLAN_SCHEMA.items() if not k.startswith("$")}


class CharacterCommand(BaseModel):
    """One entry of the cast: a character with its script or plan, a script for several
    characters, or a character that another entry's script names.

    - With ``name`` and a script or plan: that character, and the script is its alone (a
      clause naming another character is a 422 at the name).
    - Without ``name``: every character its script (or plan) names plays, in its order, one
      motion each, exactly as if each had its own entry here ("A walks to P; B waves",
      "A走到P；B挥手"); an unnamed script is one character, named character_N.
    - With ``name`` and neither script nor plan: a character declared for an unnamed entry's
      script to name, giving its start and heading. Once the request declares one, scripts
      may name declared characters only (another name is a 422 at its offset, listing them),
      and Chinese or multi-word names ("小明") are recognised.
    """

    name: Name | None = Field(None, description="the character's name in the output (default character_N)")
    script: str | None = Field(
        None, min_length=1, max_length=MAX_SCRIPT_CHARS, description="English or Chinese"
    )
    plan: dict[str, Any] | None = Field(
        None, description="the plan itself (what a script becomes)", json_schema_extra=_PLAN_SCHEMA
    )
    start: Point | None = Field(
        None,
        description="ground (x, z) metres where the pelvis starts (default: 1.5 m apart along +X "
        "in the order of the output; the first of a script's several characters starts here, the "
        "others 1.5 m apart along +X from it)",
    )
    heading: Degrees = Field(0.0, description="degrees the character first faces (0 faces +Z, 90 faces +X)")

    @model_validator(mode="after")
    def _one_source(self) -> CharacterCommand:
        if self.script is not None and self.plan is not None:
            raise ValueError("give script or plan, not both")
        if self.script is None and self.plan is None and self.name is None:
            raise ValueError("give script or plan, or a name to declare a character a script names")
        return self

    @property
    def declared(self) -> bool:
        """A character declared for another entry's script (nothing of its own to play)."""
        return self.script is None and self.plan is None


EXAMPLE_EN: dict[str, Any] = {
    "scene": {"A": [0.6, 1.8]},
    "characters": [{"script": "walk four steps to A"}],
    "model_set": "gaits",
}
EXAMPLE_ZH: dict[str, Any] = {
    "scene": {"A": [0.6, 1.8]},
    "characters": [{"script": "走四步到达点A"}],
    "model_set": "gaits",
}
EXAMPLE_CAST: dict[str, Any] = {
    "scene": {"P": [2.0, 4.0]},
    "characters": [
        {"script": "A walks to P; B waves with the right hand"},
        {"name": "B", "start": [-1.5, 0.0], "heading": 90.0},
        {"name": "A"},
    ],
    "model_set": "greeter",
}
EXAMPLE_CAST_ZH: dict[str, Any] = {
    "scene": {"P": [2.0, 4.0]},
    "characters": [
        {"script": "小明走到P；小红挥手"},
        {"name": "小明"},
        {"name": "小红", "start": [3.0, 0.0]},
    ],
    "model_set": "greeter",
}
EXAMPLE_TWO: dict[str, Any] = {
    "scene": {"P": [2.0, 4.0], "Q": [-1.0, 3.0]},
    "characters": [
        {"name": "anna", "script": "walk to P, then run to Q", "start": [0.0, 0.0]},
        {
            "name": "ben",
            "plan": {"characters": [{"segments": [{"action": "walk", "steps": 6}]}]},
            "start": [1.5, 0.0],
            "heading": 45.0,
        },
    ],
    "models": {"walk": "0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d", "run": "9a1b2c3d-3333-4c5d-9e6f-7a8b9c0d1e2f"},
}


class CommandRequest(BaseModel):
    """What to play: the scene's named points, the characters (see `CharacterCommand`: one
    script may play several), and the models (a set, or one model per action)."""

    scene: dict[Name, ScenePoint] = Field(
        default_factory=dict,
        max_length=100,
        description='named points, metres: on the ground [x, z], e.g. {"A": [3.0, 4.0]}, or an object '
        'above it [x, y, z] (y its height, for "pick up the object at B"), e.g. {"B": [1.0, 0.8, 2.0]}',
    )
    characters: list[CharacterCommand] = Field(min_length=1, max_length=10)
    model_set: Name | None = Field(None, description="a model set's id or name (the newest of that name)")
    models: dict[Annotated[str, Field(min_length=1, max_length=50)], uuid.UUID] | None = Field(
        None, max_length=30, description="action -> model id, instead of a set"
    )
    allow_unnatural: bool = Field(
        False, description="return the motion even when a quality report fails (by default a 422)"
    )

    model_config = ConfigDict(
        json_schema_extra={"examples": [EXAMPLE_EN, EXAMPLE_ZH, EXAMPLE_TWO, EXAMPLE_CAST, EXAMPLE_CAST_ZH]}
    )

    @model_validator(mode="after")
    def _one_model_source(self) -> CommandRequest:
        if (self.model_set is None) == (self.models is None):
            raise ValueError("give model_set or models, not both and not neither")
        return self
