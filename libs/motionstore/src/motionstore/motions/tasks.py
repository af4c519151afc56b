"""Task contract of batch import (see ``motionstore.base``): name, kind, params."""

from __future__ import annotations

from pydantic import BaseModel, Field

from motionstore.base import TaskSpec, register


class ImportMotionsParams(BaseModel):
    """Params of a batch import: the zip's blob and the labels to give every imported clip."""

    archive_blob_key: str
    archive_name: str = Field(description="the uploaded file name, for error messages")
    members: list[str] = Field(description="the clip files to import, checked safe by the API, in order")
    labels: list[str] = Field(default_factory=list)


IMPORT_MOTIONS = register(
    TaskSpec(name="motionmodel.motions.import_batch", kind="motions.import", params=ImportMotionsParams)
)
