"""Uploaded bytes -> a validated, summarised clip, using motionmodel; errors name file and line."""

from __future__ import annotations

import tempfile
from pathlib import Path, PurePosixPath
from typing import Any

import motionmodel
from motionapi.uploads import Upload, bad_file
from motionmodel.errors import MotionModelError, MotionParseError
from motionstore.errors import FileProblem, InvalidInput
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


def stem(filename: str) -> str:
    return PurePosixPath(filename.replace("\\", "/")).stem or "motion"


def parse_bvh(filename: str, data: bytes, *, name: str | None = None) -> ParsedClip:
    """Validate a BVH file's bytes; :class:`InvalidInput` naming the file and line if it is bad."""
    if not data.strip():
        raise InvalidInput(
            f"{filename}: the file is empty", [FileProblem(file=filename, reason="empty file")]
        )
    try:
        motion = motionmodel.read_bvh(data, name=name or stem(filename))
        if motion.n_frames == 0:
            raise MotionParseError("the MOTION section has no frames", source=filename)
        summary = summarize(motion)
    except MotionModelError as exc:
        raise bad_file(filename, exc) from None
    return ParsedClip.of(motion, bvh=data, source_format="bvh", summary=summary)


def parse_asf_amc(asf: Upload, amc: Upload, *, name: str | None = None) -> ParsedClip:
    """Validate an ASF skeleton with its AMC motion; the stored form is the BVH motionmodel writes."""
    with tempfile.TemporaryDirectory(prefix="motionmodel-upload-") as tmp:
        paths = {}
        for upload, suffix in ((asf, ".asf"), (amc, ".amc")):
            data = upload.file.read()
            if not data.strip():
                raise InvalidInput(
                    f"{upload.filename}: the file is empty",
                    [FileProblem(file=upload.filename, reason="empty file")],
                )
            paths[suffix] = Path(tmp) / f"upload{suffix}"
            paths[suffix].write_bytes(data)
        try:
            motion = motionmodel.read_asf_amc(paths[".asf"], paths[".amc"], name=name or stem(amc.filename))
            summary = summarize(motion)
            bvh = motionmodel.format_bvh(motion).encode()
        except MotionModelError as exc:
            source = getattr(exc, "source", None) or ""
            filename = asf.filename if str(source).endswith(".asf") else amc.filename
            raise bad_file(filename, exc) from None
    return ParsedClip.of(motion, bvh=bvh, source_format="asf+amc", summary=summary)
