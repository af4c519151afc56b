"""Task contract of a long command (see ``motionstore.base``): name, kind, params.

The API parses and checks the command before it queues the job, so the params hold each
character's plan in its JSON form (with the script and its spans, so that the worker's errors
point at the words too).
"""

from __future__ import annotations

import uuid
from typing import Any

from pydantic import BaseModel, Field

from motionstore.base import TaskSpec, register


class CharacterCommand(BaseModel):
    """One character: its name in the output, its one-character plan, where it starts (ground
    x, z metres) and the heading it first faces (degrees, 0 faces +Z)."""

    name: str
    plan: dict[str, Any]
    start: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0


class RunCommandParams(BaseModel):
    """Checked plans per character, the scene's named points and the model id per action."""

    characters: list[CharacterCommand] = Field(min_length=1)
    points: dict[str, tuple[float, float] | tuple[float, float, float]] = Field(default_factory=dict)
    models: dict[str, uuid.UUID] = Field(min_length=1)
    allow_unnatural: bool = False


RUN_COMMAND = register(
    TaskSpec(name="motionmodel.commands.run", kind="commands.run", params=RunCommandParams)
)
