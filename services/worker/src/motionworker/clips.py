"""A zip member -> a checked, summarised clip for the store (motionmodel.io.checked), or the
member's problem (line, field, what was expected)."""

from __future__ import annotations

from typing import IO

from motionmodel.analysis.summary import summarize_motion
from motionmodel.errors import MotionModelError, MotionParseError
from motionmodel.io.checked import ClipLimits, read_checked_clip
from motionstore.errors import FileProblem
from motionstore.motions.ingest import ParsedClip


def parse_clip(
    member: str, source: bytes | IO[bytes], *, name: str, limits: ClipLimits | None = None
) -> ParsedClip | FileProblem:
    """The clip, or a :class:`FileProblem` naming ``member`` (and the line and field when known)."""
    try:
        data = source if isinstance(source, bytes) else source.read((limits or ClipLimits()).max_bytes + 1)
        motion = read_checked_clip(data, name=member, motion_name=name, limits=limits)
        summary = dict(summarize_motion(motion).to_dict())
    except MotionParseError as exc:
        return FileProblem(
            file=member,
            line=exc.line,
            column=exc.column,
            reason=exc.message,
            field=exc.field,
            expected=exc.expected,
        )
    except (MotionModelError, ValueError) as exc:
        return FileProblem(file=member, reason=str(exc))
    return ParsedClip.of(motion, bvh=data, source_format="bvh", summary=summary)
