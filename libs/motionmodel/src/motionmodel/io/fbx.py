"""FBX export through Blender headless: our GLB in, Blender's FBX exporter out, skinned and animated.

FBX is a closed format whose only complete writer is Autodesk's SDK; Blender's exporter is the
open one studios already trust (Mixamo-style rigs, Unity and Unreal import it), so we drive it
rather than write FBX ourselves. Debian's assimp 5.2 (``assimp export x.glb x.fbx``) is far
smaller, but Blender rejects its binary FBX of our walk ("failed to read nested block
sentinel") and does not read its ASCII FBX at all. The GLB from :mod:`motionmodel.io.gltf` is imported with
Blender's glTF importer and written back as FBX 7.4 binary with every frame baked, Y up, metres.
The tool runs as a subprocess with a time limit in a temporary folder that is always removed.

Blender comes from the distribution (``apt-get install blender python3-numpy`` on Debian, whose
glTF importer needs numpy); :class:`FBXToolMissing` says so when it is not on PATH.
"""

from __future__ import annotations

import logging
import math
import shutil
import subprocess
import tempfile
from os import PathLike, fspath
from pathlib import Path
from typing import IO

import numpy as np

from motionmodel.core.framerate import nominal_fps
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import FBXExportError, FBXTimeout, FBXToolMissing, GLTFParseError
from motionmodel.io.glb_read import animation_times, read_glb
from motionmodel.io.gltf import EXTRAS_KEY, glb_bytes

log = logging.getLogger(__name__)

SCRIPT = Path(__file__).with_name("fbx_blender.py")
"""The script Blender runs (it imports ``bpy``, so only Blender's Python can load it)."""

DEFAULT_TIMEOUT_S = 300.0
"""Measured here: CMU 01_01 (31 joints, 2,752 frames) converts in 5.6 s (median of 3), a
273-frame Bandai walk in 1.6 s; a long multi-character scene takes proportionally longer."""

INSTALL_HINT = "install Blender (Debian: apt-get install blender python3-numpy) or pass blender=PATH"


def find_blender(blender: str | PathLike[str] | None = None) -> str:
    """The Blender executable: ``blender`` if given (a path or a name on PATH), else ``blender``.

    Raises
    ------
    FBXToolMissing naming what to install when it cannot be found
    """
    name = fspath(blender) if blender is not None else "blender"
    found = shutil.which(name)
    if found is None:
        raise FBXToolMissing(
            f"FBX export needs Blender, and {name!r} is not an executable on PATH: {INSTALL_HINT}"
        )
    return found


def _frames_and_rate(glb: bytes) -> tuple[int, float]:
    """Frame count and nominal rate of the GLB's first animation (our files state their rate)."""
    asset = read_glb(glb)
    if not asset.document.get("skins"):
        raise GLTFParseError("the GLB has no skin: FBX export needs a skinned character")
    if not asset.document.get("animations"):
        return 1, 30.0
    times = animation_times(asset)
    fps = asset.document["animations"][0].get("extras", {}).get(EXTRAS_KEY, {}).get("fps")
    if fps is None:
        fps = 1.0 / float(np.median(np.diff(times))) if times.size > 1 else 30.0
    if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
        raise GLTFParseError(f"animations[0].extras.{EXTRAS_KEY}.fps must be a positive number, got {fps!r}")
    rate = float(nominal_fps(float(fps)))
    return round(float(times[-1] - times[0]) * rate) + 1, rate


def fbx_from_glb(
    glb: bytes,
    *,
    blender: str | PathLike[str] | None = None,
    timeout_s: float = DEFAULT_TIMEOUT_S,
) -> bytes:
    """An FBX file of the skinned, animated characters in a GLB.

    Every skin becomes an armature with one bone per joint and its mesh skinned to it; the first
    animation is baked at every frame (frame ``k`` at ``k / fps`` s, the rate rounded to the
    file's nominal one, 30 rather than 30.00003). Axes are FBX's Y up, -Z forward; units metres.

    Parameters
    ----------
    glb : bytes of a GLB file with at least one skin (as :func:`motionmodel.io.gltf.glb_bytes` writes)
    blender : the Blender executable (default ``blender`` on PATH)
    timeout_s : seconds before the conversion is abandoned

    Returns
    -------
    bytes of a binary FBX 7.4 file

    Raises
    ------
    GLTFParseError when ``glb`` is not a GLB with a skin
    FBXToolMissing when Blender is not installed
    FBXExportError when Blender fails (`FBXTimeout` when it runs past ``timeout_s``)
    """
    n_frames, fps = _frames_and_rate(glb)
    executable = find_blender(blender)
    with tempfile.TemporaryDirectory(prefix="motionmodel-fbx-") as tmp:
        source, target = Path(tmp, "in.glb"), Path(tmp, "out.fbx")
        source.write_bytes(glb)
        command = [
            executable,
            "--background",
            "--factory-startup",
            "-noaudio",
            "--python-exit-code",
            "3",
            "--python",
            str(SCRIPT),
            "--",
            str(source),
            str(target),
            repr(fps),
            str(n_frames),
        ]
        try:
            result = subprocess.run(
                command, capture_output=True, text=True, timeout=timeout_s, check=False, cwd=tmp
            )
        except subprocess.TimeoutExpired:
            raise FBXTimeout(f"Blender did not finish the FBX export within {timeout_s:g} s") from None
        except OSError as exc:
            raise FBXToolMissing(f"cannot run Blender at {executable!r} ({exc}): {INSTALL_HINT}") from None
        if result.returncode != 0 or not target.is_file():
            output = (result.stderr.strip() or result.stdout.strip())[-2000:]
            raise FBXExportError(f"Blender's FBX export failed (exit {result.returncode}): {output}")
        summary = [ln for ln in result.stdout.splitlines() if ln.startswith("motionmodel-fbx")]
        log.info("%s", summary[-1] if summary else "FBX export done")
        return target.read_bytes()


def fbx_bytes(
    source: Motion | Scene,
    *,
    blender: str | PathLike[str] | None = None,
    timeout_s: float = DEFAULT_TIMEOUT_S,
) -> bytes:
    """An FBX file of one motion or a multi-character scene; see :func:`fbx_from_glb`."""
    return fbx_from_glb(glb_bytes(source), blender=blender, timeout_s=timeout_s)


def write_fbx(
    source: Motion | Scene,
    path_or_file: str | PathLike[str] | IO[bytes],
    *,
    blender: str | PathLike[str] | None = None,
    timeout_s: float = DEFAULT_TIMEOUT_S,
) -> None:
    """Write ``source`` as an FBX file; see :func:`fbx_from_glb`."""
    data = fbx_bytes(source, blender=blender, timeout_s=timeout_s)
    if isinstance(path_or_file, str | PathLike):
        Path(path_or_file).write_bytes(data)
    else:
        path_or_file.write(data)
