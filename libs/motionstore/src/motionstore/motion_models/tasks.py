"""Task contract of model training (see ``motionstore.base``): name, kind, params."""

from __future__ import annotations

import uuid

from pydantic import BaseModel, Field

from motionstore.base import TaskSpec, register


class TrainModelParams(BaseModel):
    """Which clips to train on (ids, or every motion with a label), the unit's action (one of
    the library's trainable names: the API checks it, and the worker again, since motionstore
    does not read motionmodel), the kept variance, and whether to compute the
    leave-one-take-out error (one retraining per take)."""

    motion_ids: list[uuid.UUID] = Field(default_factory=list)
    label: str | None = None
    action: str = Field("walk", min_length=1, max_length=50)
    variance: float = Field(0.95, gt=0.0, le=1.0)
    name: str = ""
    leave_one_take_out: bool = False


TRAIN_MODEL = register(
    TaskSpec(name="motionmodel.models.train", kind="models.train", params=TrainModelParams)
)
