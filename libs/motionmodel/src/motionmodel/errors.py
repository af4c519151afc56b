"""The library's exceptions: one base, and ValueError where the cause is bad input."""

from __future__ import annotations


class MotionModelError(Exception):
    """Base of every error raised by motionmodel."""


class MotionShapeError(MotionModelError, ValueError):
    """An array does not have the shape (or dtype, or finiteness) a function needs."""


class MotionParseError(MotionModelError, ValueError):
    """A motion file could not be read. Carries the file, line and column when known."""

    def __init__(
        self,
        message: str,
        *,
        line: int | None = None,
        column: int | None = None,
        source: str | None = None,
    ) -> None:
        self.message = message
        self.line = line
        self.column = column
        self.source = source
        where = []
        if source:
            where.append(str(source))
        if line is not None:
            where.append(f"line {line}")
        if column is not None:
            where.append(f"column {column}")
        super().__init__(f"{', '.join(where)}: {message}" if where else message)


class BVHParseError(MotionParseError):
    """A BVH file is malformed."""


class ASFAMCParseError(MotionParseError):
    """An ASF skeleton or AMC motion file is malformed."""


class ModelError(MotionModelError, ValueError):
    """A model cannot be trained, loaded or used with the given input."""


class GLTFParseError(MotionParseError):
    """A glTF/GLB file is malformed or uses a feature the reader does not support."""
