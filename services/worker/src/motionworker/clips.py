"""BVH bytes -> a validated, summarised clip for the store, or the file's problem (line, reason)."""

from __future__ import annotations

import motionmodel
from motionmodel.analysis.summary import summarize_motion
from motionmodel.errors import MotionModelError, MotionParseError
from motionstore.errors import FileProblem
from motionstore.motions.ingest import ParsedClip


def parse_clip(member: str, data: bytes, *, name: str) -> ParsedClip | FileProblem:
    """The clip, or a :class:`FileProblem` naming ``member`` and the line when parsing fails."""
    if not data.strip():
        return FileProblem(file=member, reason="empty file")
    try:
        motion = motionmodel.read_bvh(data, name=name)
        if motion.n_frames == 0:
            return FileProblem(file=member, reason="the MOTION section has no frames")
        summary = dict(summarize_motion(motion).to_dict())
    except MotionParseError as exc:
        return FileProblem(file=member, line=exc.line, column=exc.column, reason=exc.message)
    except MotionModelError as exc:
        return FileProblem(file=member, reason=str(exc))
    return ParsedClip.of(motion, bvh=data, source_format="bvh", summary=summary)
