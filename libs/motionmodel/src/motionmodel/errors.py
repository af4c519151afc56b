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


class FBXTimeout(FBXExportError):
    """The FBX export tool ran past its time limit (and was stopped)."""


class FBXToolMissing(FBXExportError):
    """The FBX export tool is not installed; the message says what to install."""


class ContactError(MotionModelError, ValueError):
    """A skeleton's feet cannot be found, or contacts cannot be computed for a motion."""


class RetargetError(MotionModelError, ValueError):
    """A motion cannot be moved onto a skeleton: joints that cannot be matched, a bad joint map
    or rig file."""


class CommandError(MotionModelError, ValueError):
    """A command script or plan cannot be understood or cannot be carried out.

    ``offset`` and ``end`` are character offsets into the script (``script[offset:end]`` is
    ``word``); a plan sent as JSON has ``path`` (a JSON pointer) instead. ``expected`` lists
    what would have been understood there (words, actions, point names).
    """

    def __init__(
        self,
        message: str,
        *,
        offset: int | None = None,
        end: int | None = None,
        word: str | None = None,
        expected: tuple[str, ...] = (),
        path: str | None = None,
    ) -> None:
        self.message = message
        self.offset = offset
        self.end = end
        self.word = word
        self.expected = tuple(expected)
        self.path = path
        where = []
        if offset is not None:
            where.append(f"offset {offset}" + (f" ({word!r})" if word else ""))
        if path is not None:
            where.append(path)
        text = f"{', '.join(where)}: {message}" if where else message
        if self.expected:
            shown = ", ".join(self.expected[:40]) + (", ..." if len(self.expected) > 40 else "")
            text += f"; understood: {shown}"
        super().__init__(text)

    def to_dict(self) -> dict[str, object]:
        """The error's fields as JSON-ready values (for a problem+json body)."""
        return {
            "message": self.message,
            "offset": self.offset,
            "end": self.end,
            "word": self.word,
            "path": self.path,
            "expected": list(self.expected),
        }
