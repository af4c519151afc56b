"""Task contract of model-set training (see ``motionstore.base``): name, kind, params."""

from __future__ import annotations

import uuid

from pydantic import BaseModel, Field

from motionstore.base import TaskSpec, register


class ActionTraining(BaseModel):
    """The clips of one action: ids, or every motion with a label."""

    action: str = Field(min_length=1, max_length=50)
    motion_ids: list[uuid.UUID] = Field(default_factory=list)
    label: str | None = None


class TrainModelSetParams(BaseModel):
    """One model per action (in order), all at one kept variance, stored as a set called ``name``."""

    actions: list[ActionTraining] = Field(min_length=1)
    variance: float = Field(0.95, gt=0.0, le=1.0)
    name: str = ""


TRAIN_MODEL_SET = register(
    TaskSpec(name="motionmodel.model_sets.train", kind="model-sets.train", params=TrainModelSetParams)
)
