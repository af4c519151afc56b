"""Multipart uploads as the services take them: one conversion and one content-type check."""

from __future__ import annotations

from fastapi import Request, UploadFile

from motionapi.services.clips import Upload
from motionstore.errors import UnsupportedMediaType


def upload_of(file: UploadFile) -> Upload:
    """The service-side view of an uploaded part (streamed, not read into memory)."""
    return Upload(filename=file.filename or "upload", content_type=file.content_type, file=file.file)


def optional_upload(file: UploadFile | None) -> Upload | None:
    return None if file is None else upload_of(file)


def require_multipart(request: Request, *, what: str, example: str) -> None:
    """415 unless the body is multipart/form-data; ``example`` is the curl form to suggest."""
    if not request.headers.get("content-type", "").startswith("multipart/form-data"):
        raise UnsupportedMediaType(f"send {what} as multipart/form-data (curl -F {example})")
