"""Bodies of /v1/commands."""

from __future__ import annotations

import uuid
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from motionapi.motion_models.schemas import Degrees, Metres
from motionmodel.semantics import PLAN_SCHEMA

Point = tuple[Metres, Metres]
Name = Annotated[str, Field(min_length=1, max_length=100)]
MAX_SCRIPT_CHARS = 2000

# The plan's JSON schema inline (without the identifiers of a standalone document).
_PLAN_SCHEMA = {k: v for k, v in PLAN_SCHEMA.items() if not k.startswith("$")}


class CharacterCommand(BaseModel):
    """One character: a script or a plan (one character's), where it starts and what it faces."""

    name: Name | None = Field(None, description="the character's name in the output (default character_N)")
    script: str | None = Field(
        None, min_length=1, max_length=MAX_SCRIPT_CHARS, description="English or Chinese"
    )
    plan: dict[str, Any] | None = Field(
        None, description="the plan itself (what a script becomes)", json_schema_extra=_PLAN_SCHEMA
    )
    start: Point | None = Field(
        None, description="ground (x, z) metres where the pelvis starts (default: 1.5 m apart along +X)"
    )
    heading: Degrees = Field(0.0, description="degrees the character first faces (0 faces +Z, 90 faces +X)")

    @model_validator(mode="after")
    def _one_source(self) -> CharacterCommand:
        if (self.script is None) == (self.plan is None):
            raise ValueError("give script or plan, not both and not neither")
        return self


EXAMPLE_EN: dict[str, Any] = {
    "scene": {"A": [0.8, 2.2]},
    "characters": [{"script": "walk four steps to A"}],
    "model_set": "gaits",
}
EXAMPLE_ZH: dict[str, Any] = {
    "scene": {"A": [0.8, 2.2]},
    "characters": [{"script": "走四步到达点A"}],
    "model_set": "gaits",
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
    """What to play: the scene's named points, the characters, and the models (a set, or one
    model per action)."""

    scene: dict[Name, Point] = Field(
        default_factory=dict, max_length=100, description='named ground points, e.g. {"A": [3.0, 4.0]}'
    )
    characters: list[CharacterCommand] = Field(min_length=1, max_length=10)
    model_set: Name | None = Field(None, description="a model set's id or name (the newest of that name)")
    models: dict[Annotated[str, Field(min_length=1, max_length=50)], uuid.UUID] | None = Field(
        None, max_length=30, description="action -> model id, instead of a set"
    )
    allow_unnatural: bool = Field(
        False, description="return the motion even when a quality report fails (by default a 422)"
    )

    model_config = ConfigDict(json_schema_extra={"examples": [EXAMPLE_EN, EXAMPLE_ZH, EXAMPLE_TWO]})

    @model_validator(mode="after")
    def _one_model_source(self) -> CommandRequest:
        if (self.model_set is None) == (self.models is None):
            raise ValueError("give model_set or models, not both and not neither")
        return self
