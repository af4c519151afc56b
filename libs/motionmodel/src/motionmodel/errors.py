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


class UnnaturalMotionError(ModelError):
    """A synthesis request whose output fails its quality report (``analysis.quality``); the
    report is attached. Ask with ``allow_unnatural`` to get the motion anyway."""

    def __init__(self, message: str, report: object) -> None:
        super().__init__(message)
        self.report = report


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


class FBXExportError(MotionModelError):
    """The FBX export tool (Blender) failed or ran out of time."""


class FBXToolMissing(FBXExportError):
    """The FBX export tool is not installed; the message says what to install."""


class ContactError(MotionModelError, ValueError):
    """A skeleton's feet cannot be found, or contacts cannot be computed for a motion."""


class RetargetError(MotionModelError, ValueError):
    """A motion cannot be moved onto a skeleton: joints that cannot be matched, a bad joint map
    or rig file."""
