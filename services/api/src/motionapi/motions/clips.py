"""Uploaded clip -> a checked, summarised clip for the store (motionmodel.io.checked); errors name
the file, line, field and what was expected."""

from __future__ import annotations

from pathlib import PurePosixPath
from typing import Any

import motionmodel
from motionapi.uploads import Upload, bad_file
from motionmodel.errors import MotionModelError
from motionmodel.io.checked import ClipLimits, read_checked_clip
from motionstore.motions.ingest import ParsedClip

BVH_TYPES = frozenset(
    {
        "application/octet-stream",
        "text/plain",
        "application/x-bvh",
        "text/x-bvh",
        "model/bvh",
        "biovision/bvh",
    }
)
TEXT_TYPES = frozenset({"application/octet-stream", "text/plain"})
# Clients guess a type from the suffix, and ".asf" is registered for Microsoft's Advanced
# Systems Format video: accept that label for the skeleton part too.
ASF_TYPES = TEXT_TYPES | {"application/vnd.ms-asf"}


def summarize(motion: motionmodel.Motion) -> dict[str, Any]:
    """The fields ``motionmodel inspect`` prints (joints, frames, fps, duration_s, unit, height_m,
    steps, speed_mps, skating_ratio, keyframes)."""
    from motionmodel.analysis.summary import summarize_motion

    return dict(summarize_motion(motion).to_dict())


def parse_bvh(upload: Upload, *, name: str | None = None, limits: ClipLimits | None = None) -> ParsedClip:
    """A checked BVH upload (:func:`motionmodel.io.checked.read_checked_clip`: parsed, inside the
    sanity bounds), stored as the bytes that came; :class:`InvalidInput` naming the file, line,
    field and what was expected if it is bad."""
    upload.file.seek(0)
    try:
        data = upload.file.read()
        motion = read_checked_clip(data, name=upload.filename, motion_name=name, limits=limits)
        summary = summarize(motion)
    except MotionModelError as exc:
        raise bad_file(upload.filename, exc) from None
    return ParsedClip.of(motion, bvh=data, source_format="bvh", summary=summary)


def parse_asf_amc(
    asf: Upload, amc: Upload, *, name: str | None = None, limits: ClipLimits | None = None
) -> ParsedClip:
    """A checked ASF skeleton with its AMC motion; the stored form is the BVH motionmodel writes."""
    # read_checked_clip picks the reader by suffix: the motion part is AMC whatever it is called.
    amc_name = amc.filename if amc.filename.lower().endswith(".amc") else f"{amc.filename}.amc"
    try:
        motion = read_checked_clip(
            amc.file,
            name=amc_name,
            asf=asf.file,
            asf_name=asf.filename,
            motion_name=name or stem(amc.filename),
            limits=limits,
        )
        summary = summarize(motion)
        bvh = motionmodel.format_bvh(motion).encode()
    except MotionModelError as exc:
        source = str(getattr(exc, "source", None) or "")
        filename = asf.filename if source == asf.filename else amc.filename
        raise bad_file(filename, exc) from None
    return ParsedClip.of(motion, bvh=bvh, source_format="asf+amc", summary=summary)


def stem(filename: str) -> str:
    return PurePosixPath(filename.replace("\\", "/")).stem or "motion"
