"""Bodies of /v1/model-sets."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from motionapi.motion_models.schemas import TrainableAction
from motionapi.pagination import Page
from motionstore.callbacks import MAX_URL_LENGTH
from motionstore.model_sets.tables import ModelSetRow

MODEL_SET_EXAMPLE: dict[str, Any] = {
    "id": "5d0c1f7e-2222-4b3c-8d4e-6f7a8b9c0d1e",
    "name": "gaits",
    "models": {
        "run": "9a1b2c3d-3333-4c5d-9e6f-7a8b9c0d1e2f",
        "walk": "0b7c5d4e-1111-4a2b-9c3d-5e6f7a8b9c0d",
    },
    "created_at": "2026-12-17T15:00:00Z",
}


class ActionClips(BaseModel):
    """The clips one action's model is trained on: these motions, or every motion with ``label``."""

    action: TrainableAction = Field(description="the model's action, as for POST /v1/models")
    motion_ids: list[uuid.UUID] = Field(default_factory=list, max_length=500)
    label: str | None = Field(None, min_length=1, max_length=100)

    model_config = ConfigDict(use_enum_values=True)

    @model_validator(mode="after")
    def _one_selection(self) -> ActionClips:
        if bool(self.motion_ids) == (self.label is not None):
            raise ValueError("give motion_ids or label, not both and not neither")
        return self


class ModelSetRequest(BaseModel):
    """Train one model per action in one job: ``labels`` (each both the action and the label of
    its clips) or ``actions`` (each action with its clips)."""

    name: str = Field("", max_length=255, description="how commands may name the set (newest wins)")
    labels: list[TrainableAction] = Field(
        default_factory=list, max_length=20, description="each an action's name and its clips' label"
    )
    actions: list[ActionClips] = Field(default_factory=list, max_length=20)
    variance: float = Field(0.95, gt=0.0, le=1.0, description="kept-variance fraction of every model")
    callback_url: str | None = Field(
        None,
        max_length=MAX_URL_LENGTH,
        description="public http(s) URL POSTed a signed body when the job ends",
    )

    model_config = ConfigDict(
        use_enum_values=True,
        json_schema_extra={
            "examples": [
                {"name": "gaits", "labels": ["walk", "run"]},
                {
                    "name": "gaits",
                    "actions": [{"action": "walk", "label": "walk"}, {"action": "run", "label": "dash"}],
                },
                {
                    "name": "greeter",
                    "actions": [
                        {"action": "walk", "label": "walk"},
                        {"action": "walk_start", "label": "walk"},
                        {"action": "stand", "label": "bow"},
                        {"action": "wave_right", "label": "wave"},
                        {"action": "bow", "label": "bow"},
                    ],
                },
            ]
        },
    )

    @model_validator(mode="after")
    def _one_selection(self) -> ModelSetRequest:
        if bool(self.labels) == bool(self.actions):
            raise ValueError("give labels or actions, not both and not neither")
        return self

    def per_action(self) -> list[ActionClips]:
        """The actions to train, ``labels`` spelled out."""
        return self.actions or [ActionClips(action=label, label=label) for label in self.labels]


class ModelSetOut(BaseModel):
    """A trained set: its model per action."""

    id: uuid.UUID
    name: str
    models: dict[str, uuid.UUID] = Field(description="action -> model id")
    created_at: dt.datetime

    model_config = ConfigDict(json_schema_extra={"examples": [MODEL_SET_EXAMPLE]})

    @classmethod
    def of(cls, row: ModelSetRow) -> ModelSetOut:
        return cls(id=row.id, name=row.name, models=row.model_ids, created_at=row.created_at)


class ModelSetPage(Page[ModelSetOut]):
    """One page of model sets, newest first."""
