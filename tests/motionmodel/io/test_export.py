"""encode_motion: every format decodes again, options are checked, oversized outputs are refused early."""

from __future__ import annotations

import io
import zipfile
from typing import Any

import numpy as np
import pytest

import motionmodel as mm
from motionmodel.errors import ExportLimitError, FBXTimeout
from motionmodel.io import export
from motionmodel.io.export import FORMATS, ExportLimits, encode_motion
from tests.motionmodel.io.synthetic_motion import synthetic_motion
from tests.system_tools import system_tool


@pytest.fixture(scope="module")
def motion() -> mm.Motion:
    return synthetic_motion(np.random.default_rng(7), n_frames=30)


def test_bvh_is_format_bvh_and_reads_back(motion: mm.Motion) -> None:
    assert encode_motion(motion, "bvh") == mm.format_bvh(motion).encode()
    again = mm.read_bvh(encode_motion(motion, "bvh", rotation_order="xyz", fps=60.0))
    assert again.fps == pytest.approx(60.0) and again.n_frames == 59
    assert again.skeleton.channels[1] == ("Xrotation", "Yrotation", "Zrotation")


def test_a_list_of_motions_is_a_scene_of_characters(motion: mm.Motion) -> None:
    other = synthetic_motion(np.random.default_rng(8), n_frames=30, start_x=2.0)
    with zipfile.ZipFile(io.BytesIO(encode_motion([motion, other], "zip", fps=15.0))) as archive:
        assert archive.namelist() == ["character_1.bvh", "character_2.bvh"]
        assert mm.read_bvh(archive.read("character_2.bvh")).fps == pytest.approx(15.0)
    scene = mm.scene_from_glb(encode_motion([motion, other], "glb"))
    assert len(scene.motions) == 2
    # BVH holds one character: a scene's first.
    assert encode_motion([motion, other], "bvh") == encode_motion(motion, "bvh")


def test_glb_png_and_gif_are_what_they_say(motion: mm.Motion) -> None:
    glb = encode_motion(motion, "glb", fps=10.0)
    assert glb[:4] == b"glTF" and mm.read_glb_motion(glb).n_frames == 10
    assert encode_motion(motion, "png", poses=3).startswith(b"\x89PNG\r\n\x1a\n")
    assert encode_motion(motion, "gif", fps=10.0, size=64)[:6] in (b"GIF89a", b"GIF87a")
    assert set(FORMATS) == {"bvh", "glb", "fbx", "zip", "png", "gif"}


def test_fbx_is_the_glb_through_blender(motion: mm.Motion) -> None:
    system_tool("blender", install="apt-get install blender python3-numpy")
    fbx = encode_motion(motion, "fbx", fps=10.0)
    assert fbx.startswith(b"Kaydara FBX Binary")
    with pytest.raises(FBXTimeout, match=r"within 0\.001 s"):
        encode_motion(motion, "fbx", timeout_s=0.001)


@pytest.mark.parametrize(
    ("fmt", "options", "field"),
    [
        ("avi", {}, "format"),
        ("fbx", {"timeout_s": 0.0}, "timeout_s"),
        ("fbx", {"rotation_order": "XYZ"}, "rotation_order"),
        ("bvh", {"size": 64}, "size"),
        ("bvh", {"fps": 0.0}, "fps"),
        ("bvh", {"fps": float("nan")}, "fps"),
        ("bvh", {"fps": 1e300}, "fps"),
        ("bvh", {"fps": "30"}, "fps"),
        ("bvh", {"rotation_order": "XXY"}, "rotation_order"),
        ("zip", {"rotation_order": 3}, "rotation_order"),
        ("png", {"poses": 0}, "poses"),
        ("png", {"poses": 2.5}, "poses"),
        ("png", {"poses": True}, "poses"),
        ("gif", {"size": 10}, "size"),
        ("gif", {"fps": 1000.0}, "fps"),
    ],
)
def test_bad_options_are_export_errors(
    motion: mm.Motion, fmt: str, options: dict[str, Any], field: str
) -> None:
    with pytest.raises(ExportLimitError) as info:
        encode_motion(motion, fmt, **options)
    assert isinstance(info.value, ValueError) and info.value.field == field
    assert info.value.expected and info.value.expected in str(info.value)


def test_none_options_mean_the_default(motion: mm.Motion) -> None:
    assert encode_motion(motion, "bvh", fps=None, rotation_order=None) == encode_motion(motion, "bvh")


def test_an_oversized_resample_is_refused_before_encoding(
    motion: mm.Motion, monkeypatch: pytest.MonkeyPatch
) -> None:
    # 42,000 frames at 30 fps with 27 channels: 1.1 M values; at 240 fps 335,993 frames, 9.1 M, past the
    # default 8 M (the issue's case: a 31 MiB clip resampled to 240 fps, 260 MB of text).
    long = synthetic_motion(np.random.default_rng(1), n_frames=42_000)

    def never(*args: object, **kwargs: object) -> bytes:
        raise AssertionError("encoded although refused")

    monkeypatch.setattr(export, "_encode_motions", never)
    with pytest.raises(ExportLimitError, match=r"240 fps would hold 9,071,811 values") as info:
        encode_motion(long, "bvh", fps=240.0)
    assert info.value.field == "fps" and "MB" in str(info.value)
    with pytest.raises(ExportLimitError, match="per character"):
        encode_motion([long, long], "zip", fps=120.0)
    with pytest.raises(ExportLimitError) as small:
        encode_motion(motion, "glb", limits=ExportLimits(max_values=100))
    assert small.value.field == "frames"


@pytest.mark.parametrize("order", [None, "XYZ"])
@pytest.mark.parametrize("fps", [None, 45.0, 7.0])
def test_the_size_estimate_is_the_written_size(
    motion: mm.Motion, order: str | None, fps: float | None
) -> None:
    text = encode_motion(motion, "bvh", rotation_order=order, fps=fps).decode()
    rows = text.split("Frame Time:")[1].splitlines()[1:]
    written = sum(len(r.split()) for r in rows)
    assert written == export._frames_at(motion, fps) * export._bvh_channels(motion, order)


def test_the_encoded_size_is_checked_too(motion: mm.Motion) -> None:
    with pytest.raises(ExportLimitError, match="bytes") as info:
        encode_motion(motion, "png", limits=ExportLimits(max_bytes=100))
    assert info.value.field == "bytes"


@pytest.mark.parametrize("change", ["fps", "root"])
def test_glb_refuses_what_float32_cannot_hold(motion: mm.Motion, change: str) -> None:
    # These made glb_bytes fail with "Out of range float values are not JSON compliant".
    bad = (
        motion.with_arrays(fps=1e-300)
        if change == "fps"
        else motion.with_arrays(root_pos=motion.root_pos * 1e300)
    )
    with pytest.raises(mm.MotionShapeError, match="float32"):
        encode_motion(bad, "glb")


def test_deep_skeletons_export_without_recursion() -> None:
    depth = 3000
    lines = ["HIERARCHY", "ROOT r", "{", "OFFSET 0 0 0", "CHANNELS 3 Xposition Yposition Zposition"]
    for i in range(depth):
        lines += [f"JOINT j{i}", "{", "OFFSET 0 0.05 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    lines += ["End Site", "{", "OFFSET 0 0.05 0", "}", *["}"] * (depth + 1)]
    lines += ["MOTION", "Frames: 1", "Frame Time: 0.03", " ".join(["0"] * (3 + 3 * depth))]
    deep = mm.read_bvh("\n".join(lines).encode())
    again = mm.read_bvh(encode_motion(deep, "bvh"))
    assert again.skeleton.n_joints == depth + 1
    np.testing.assert_array_equal(again.skeleton.parents, deep.skeleton.parents)
