"""A multi-character scene as a zip archive holding one BVH file per character."""

from __future__ import annotations

import re
import zipfile
from os import PathLike
from typing import IO

from motionmodel.core.motion import Scene
from motionmodel.io.bvh import format_bvh


def bvh_file_names(names: list[str]) -> list[str]:
    """Safe, unique archive member names (``alice.bvh``, ``bob.bvh``, ``bob_2.bvh``) for characters."""
    out: list[str] = []
    for k, name in enumerate(names):
        # Keep letters, digits, dot, dash and underscore: no folders, no surprises when unzipped.
        stem = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or f"character_{k + 1}"
        candidate, n = f"{stem}.bvh", 2
        while candidate.lower() in {o.lower() for o in out}:
            candidate, n = f"{stem}_{n}.bvh", n + 1
        out.append(candidate)
    return out


def write_scene_bvh_zip(
    scene: Scene,
    path_or_file: str | PathLike[str] | IO[bytes],
    *,
    rotation_order: str | None = None,
    fps: float | None = None,
) -> list[str]:
    """Write every character of ``scene`` as its own BVH file inside one zip archive.

    Parameters
    ----------
    scene : K characters on one time axis; each file keeps the world frame, so the files
        loaded together reproduce the scene
    path_or_file : where to write the zip (a path or a binary file object)
    rotation_order, fps : as for :func:`motionmodel.io.bvh.format_bvh`, applied to every file

    Returns
    -------
    the member names, in character order
    """
    members = bvh_file_names(list(scene.names))
    with zipfile.ZipFile(path_or_file, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for motion, member in zip(scene.motions, members, strict=True):
            archive.writestr(member, format_bvh(motion, rotation_order=rotation_order, fps=fps))
    return members
