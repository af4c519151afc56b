"""Uploaded files as the services take them (framework-free): the part, its content-type check,
and a spool to disk for the readers that take paths."""

from __future__ import annotations

import contextlib
import shutil
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from motionmodel.errors import ExportLimitError, MotionModelError, MotionParseError
from motionstore.errors import FileProblem, InvalidInput, UnsupportedMediaType


@dataclass(frozen=True)
class Upload:
    """One uploaded file, as the framework handed it over."""

    filename: str
    content_type: str | None
    file: BinaryIO


def check_content_type(upload: Upload, allowed: frozenset[str], what: str) -> None:
    media = (upload.content_type or "application/octet-stream").split(";")[0].strip().lower()
    if media not in allowed:
        raise UnsupportedMediaType(
            f"{upload.filename}: content type {media!r} is not accepted for {what}; "
            f"send one of {', '.join(sorted(allowed))}",
            file=upload.filename,
        )


@contextlib.contextmanager
def spooled_to_disk(upload: Upload, suffix: str) -> Iterator[Path]:
    """The upload's bytes in a temporary file (OpenCV reads paths, not streams); removed afterwards."""
    upload.file.seek(0)
    with tempfile.TemporaryDirectory(prefix="motionapi-") as tmp:
        path = Path(tmp) / f"upload{suffix}"
        with open(path, "wb") as out:
            shutil.copyfileobj(upload.file, out, 1 << 20)
        upload.file.seek(0)
        yield path


def bad_file(filename: str, exc: MotionModelError | ValueError, *, path: Path | None = None) -> InvalidInput:
    """A library error about one uploaded file as the domain error the API answers with (a 422
    naming ``filename``, and the line and column when the parser knows them). ``path``, the
    temporary file the library read, is replaced by ``filename`` in the message."""
    line = column = field = expected = None
    reason = str(exc)
    if isinstance(exc, MotionParseError):
        line, column, reason = exc.line, exc.column, exc.message
    if isinstance(exc, MotionParseError | ExportLimitError):
        field, expected = exc.field, exc.expected
    if path is not None:
        reason = reason.replace(str(path), filename)
    reason = reason.removeprefix(f"{filename}: ")
    return InvalidInput(
        f"{filename}: {reason}" + (f" (line {line})" if line else ""),
        [FileProblem(file=filename, line=line, column=column, reason=reason, field=field, expected=expected)],
    )
