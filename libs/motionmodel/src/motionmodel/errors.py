"""The library's exceptions: one base, and ValueError where the cause is bad input."""

from __future__ import annotations


class MotionModelError(Exception):
    """Base of every error raised by motionmodel."""


class MotionShapeError(MotionModelError, ValueError):
    """An array does not have the shape (or dtype, or finiteness) a function needs."""


class MotionParseError(MotionModelError, ValueError):
    """A motion file could not be read. Carries the file, line, column and field when known,
    and what was expected there."""

    def __init__(
        self,
        message: str,
        *,
        line: int | None = None,
        column: int | None = None,
        source: str | None = None,
        field: str | None = None,
        expected: str | None = None,
    ) -> None:
        self.message = message
        self.line = line
        self.column = column
        self.source = source
        self.field = field
        self.expected = expected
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


class ClipLimitError(MotionParseError):
    """A motion file is well formed but outside the sanity bounds it was checked against
    (frame time, joint count, depth, bone lengths, size); ``field`` names what, ``expected``
    the bound."""


class ExportLimitError(MotionModelError, ValueError):
    """An export would exceed its output bounds (values or bytes), or an option is out of
    range; ``field`` names the option or bound, ``expected`` what is allowed."""

    def __init__(self, message: str, *, field: str | None = None, expected: str | None = None) -> None:
        self.message = message
        self.field = field
        self.expected = expected
        super().__init__(message)


class ZipArchiveError(MotionParseError):
    """A zip archive cannot be read, names members unsafely, or is beyond its limits; ``source``
    is the archive, ``field`` the member when one is to blame."""


class ASFAMCParseError(MotionParseError):
    """An ASF skeleton or AMC motion file is malformed."""


class ModelError(MotionModelError, ValueError):
    """A model cannot be trained, loaded or used with the given input."""


class VideoError(MotionModelError, ValueError):
    """A video cannot be opened or decoded (not a video, truncated, no frames, too large)."""


class TrackingError(MotionModelError, ValueError):
    """Detection or tracking cannot run with the given input or options."""


class HomographyError(MotionModelError, ValueError):
    """An image-to-ground mapping is missing, malformed or degenerate."""


class TrajectoryParseError(MotionParseError):
    """A trajectory or tracks file (ETH/UCY, ``frame id x y``, MOTChallenge, tracks JSON) is malformed."""


class GLTFParseError(MotionParseError):
    """A glTF/GLB file is malformed or uses a feature the reader does not support."""


class ContactError(MotionModelError, ValueError):
    """A skeleton's feet cannot be found, or contacts cannot be computed for a motion."""
