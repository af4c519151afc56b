"""Checking an uploaded zip before it is queued: safe member names, counts and sizes."""

from __future__ import annotations

import zipfile
from pathlib import PurePosixPath
from typing import BinaryIO

from motionstore.errors import FileProblem, InvalidInput, LimitExceeded

CLIP_SUFFIXES = (".bvh",)


def unsafe_reason(name: str) -> str | None:
    """Why a member name could escape an extraction folder, or None if it is safe."""
    normalized = name.replace("\\", "/")
    if normalized.startswith("/") or (len(normalized) > 1 and normalized[1] == ":"):
        return "absolute path in archive"
    if ".." in PurePosixPath(normalized).parts:
        return "path escapes the archive ('..')"
    return None


def clip_members(archive: zipfile.ZipFile) -> list[zipfile.ZipInfo]:
    """The archive's clip files in name order (folders, macOS metadata and non-BVH files skipped)."""
    return sorted(
        (
            info
            for info in archive.infolist()
            if not info.is_dir()
            and info.filename.lower().endswith(CLIP_SUFFIXES)
            and "__MACOSX" not in PurePosixPath(info.filename).parts
            and not PurePosixPath(info.filename).name.startswith("._")
        ),
        key=lambda info: info.filename,
    )


def check_archive(filename: str, file: BinaryIO, *, max_files: int, max_uncompressed_bytes: int) -> list[str]:
    """Validate a zip of clips; return the clip member names. Raises InvalidInput / LimitExceeded."""
    try:
        archive = zipfile.ZipFile(file)
    except (zipfile.BadZipFile, OSError) as exc:
        raise InvalidInput(
            f"{filename}: not a zip archive ({exc})", [FileProblem(file=filename, reason="not a zip archive")]
        ) from None
    with archive:
        infos = archive.infolist()
        problems = [
            FileProblem(file=info.filename, reason=reason)
            for info in infos
            if (reason := unsafe_reason(info.filename)) is not None
        ]
        if problems:
            raise InvalidInput(f"{filename}: unsafe member paths; nothing was imported", problems)
        if len(infos) > max_files:
            raise LimitExceeded(f"{filename}: {len(infos)} entries, more than the limit of {max_files}")
        total = sum(info.file_size for info in infos)
        if total > max_uncompressed_bytes:
            raise LimitExceeded(
                f"{filename}: expands to {total} bytes, more than the limit of {max_uncompressed_bytes}"
            )
        clips = [info.filename for info in clip_members(archive)]
    if not clips:
        raise InvalidInput(
            f"{filename}: no .bvh files in the archive", [FileProblem(file=filename, reason="no .bvh files")]
        )
    file.seek(0)
    return clips
