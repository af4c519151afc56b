"""Read and write motion files by their suffix."""

from __future__ import annotations

import os
from pathlib import Path

from motionmodel.core.motion import Motion
from motionmodel.errors import MotionParseError

READ_SUFFIXES = (".bvh", ".amc", ".glb")
WRITE_SUFFIXES = (".bvh", ".glb")


def read_motion(path: str | os.PathLike[str], *, asf: str | os.PathLike[str] | None = None) -> Motion:
    """Read a BVH file, or an AMC file with its ASF skeleton.

    For ``.amc`` the skeleton comes from ``asf``, or else from the single ``.asf`` file in the
    same folder.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".bvh":
        from motionmodel.io.bvh import read_bvh

        return read_bvh(p)
    if suffix == ".amc":
        from motionmodel.io.asfamc import read_asf_amc

        if asf is None:
            candidates = sorted(p.parent.glob("*.asf"))
            if len(candidates) != 1:
                raise MotionParseError(
                    f"{p}: an AMC file needs its ASF skeleton; found {len(candidates)} .asf files beside it, "
                    "pass one explicitly",
                    source=str(p),
                )
            asf = candidates[0]
        return read_asf_amc(asf, p)
    if suffix == ".glb":
        from motionmodel.io.glb_read import read_glb_motion

        return read_glb_motion(p)
    raise MotionParseError(
        f"{p}: unsupported motion file type {suffix or '(none)'}; expected one of {', '.join(READ_SUFFIXES)}",
        source=str(p),
    )


def write_motion(
    motion: Motion,
    path: str | os.PathLike[str],
    *,
    rotation_order: str | None = None,
    fps: float | None = None,
) -> None:
    """Write ``motion`` in the format its suffix names."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix == ".bvh":
        from motionmodel.io.bvh import write_bvh

        write_bvh(motion, p, rotation_order=rotation_order, fps=fps)
        return
    if suffix == ".glb":
        from motionmodel.core.ops import resample
        from motionmodel.io.gltf import write_glb

        # glTF keeps each joint's rotation as a quaternion: rotation_order has nothing to change.
        write_glb(motion if fps is None else resample(motion, fps), p)
        return
    raise MotionParseError(
        f"{p}: cannot write {suffix or '(no suffix)'} files; expected one of {', '.join(WRITE_SUFFIXES)}",
        source=str(p),
    )
