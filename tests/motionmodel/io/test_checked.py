"""read_checked_clip: every real clip passes, every absurd one is refused with file, line and field."""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pytest

import motionmodel as mm
from motionmodel.errors import ASFAMCParseError, BVHParseError, ClipLimitError, MotionParseError
from motionmodel.io.checked import ClipLimits, check_clip, read_checked_clip
from tests.conftest import data_dir

BVH_FILES = sorted((data_dir() / "mocap").rglob("*.bvh"))
SMALL = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 90 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Spine
\t{
\t\tOFFSET 0 50 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 120 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.033333
0 90 0 0 0 0 0 0 0
0 90 1 0 0 0 5 0 0
"""


def chain(depth: int, *, inline: bool = False, bone: float = 5.0) -> bytes:
    """A hierarchy ``depth`` joints deep below the root (cm), one frame."""
    out = ["HIERARCHY", "ROOT r", "{", "OFFSET 0 0 0", "CHANNELS 3 Xposition Yposition Zposition"]
    for i in range(depth):
        out += [f"JOINT j{i} {{"] if inline else [f"JOINT j{i}", "{"]
        out += [f"OFFSET 0 {bone} 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    out += ["End Site", "{", f"OFFSET 0 {bone} 0", "}", *["}"] * (depth + 1)]
    out += ["MOTION", "Frames: 1", "Frame Time: 0.03", " ".join(["0"] * (3 + 3 * depth))]
    return "\n".join(out).encode()


def wide(n_joints: int) -> bytes:
    """``n_joints`` sibling joints below the root, one frame."""
    out = ["HIERARCHY", "ROOT r", "{", "OFFSET 0 0 0", "CHANNELS 3 Xposition Yposition Zposition"]
    for i in range(n_joints):
        out += [f"JOINT j{i}", "{", "OFFSET 0 10 0", "End Site", "{", "OFFSET 0 10 0", "}", "}"]
    out += ["}", "MOTION", "Frames: 1", "Frame Time: 0.03", "0 0 0"]
    return "\n".join(out).encode()


def refused(
    data: bytes, error: type[MotionParseError] = ClipLimitError, **kwargs: object
) -> MotionParseError:
    with pytest.raises(error) as info:
        read_checked_clip(data, name="upload.bvh", **kwargs)  # type: ignore[arg-type]
    exc = info.value
    assert isinstance(exc, ValueError) and isinstance(exc, mm.MotionModelError)
    assert exc.source == "upload.bvh" and str(exc).startswith("upload.bvh")
    return exc


@pytest.mark.parametrize("path", BVH_FILES, ids=[p.name for p in BVH_FILES])
def test_every_shared_clip_passes_the_default_bounds_unchanged(path: Path) -> None:
    checked = read_checked_clip(path.read_bytes(), name=path.name)
    plain = mm.read_bvh(path)
    assert checked.name == path.stem
    np.testing.assert_array_equal(checked.rotations, plain.rotations)
    np.testing.assert_array_equal(checked.root_pos, plain.root_pos)


def test_bytes_file_objects_and_paths_read_alike(tmp_path: Path) -> None:
    path = tmp_path / "walk.bvh"
    path.write_text(SMALL)
    clips = [
        read_checked_clip(SMALL.encode(), name="walk.bvh"),
        read_checked_clip(io.BytesIO(SMALL.encode()), name="walk.bvh"),
        read_checked_clip(path, name="walk.bvh"),
        read_checked_clip(str(path), name="walk.bvh"),
    ]
    for clip in clips:
        assert clip.name == "walk" and clip.n_frames == 2
        np.testing.assert_array_equal(clip.root_pos, clips[0].root_pos)
    assert read_checked_clip(SMALL.encode(), name="x.bvh", motion_name="mine").name == "mine"


@pytest.mark.parametrize(
    ("old", "new", "field", "line"),
    [
        ("Frame Time: 0.033333", "Frame Time: 1e-10", "Frame Time", 18),
        ("Frame Time: 0.033333", "Frame Time: 1e300", "Frame Time", 18),
        ("Frames: 2", "Frames: 0", "Frames", 17),
        ("OFFSET 0 50 0", "OFFSET 0 1.8e199 0", "OFFSET", 6),
        ("OFFSET 0 120 0", "OFFSET 0 1e9 0", "OFFSET", 12),
        ("0 90 1 0 0 0 5 0 0", "0 1e30 1 0 0 0 5 0 0", "Xposition/Yposition/Zposition", 20),
    ],
)
def test_absurd_values_are_refused_with_line_and_field(old: str, new: str, field: str, line: int) -> None:
    if new.startswith("Frames: 0"):
        text = SMALL.replace(old, new).rsplit("\n", 3)[0] + "\n"
    else:
        text = SMALL.replace(old, new)
    exc = refused(text.encode())
    assert exc.field == field and exc.line == line
    assert exc.expected and exc.expected in str(exc)


def test_frame_count_times_channels_is_bounded_before_the_frames_are_read() -> None:
    # 10**9 frames claimed, none present: refused by the header, not by a missing-rows error.
    exc = refused(SMALL.replace("Frames: 2", "Frames: 1000000000").encode())
    assert exc.field == "Frames" and exc.line == 17
    exc = refused(SMALL.encode(), limits=ClipLimits(max_values=17))
    assert "18 values" in str(exc)


def test_deep_and_wide_hierarchies_are_refused_quickly() -> None:
    exc = refused(chain(200))
    assert exc.field == "JOINT" and "65 levels deep" in str(exc) and exc.line is not None
    for data in (chain(5000), chain(1200, inline=True), wide(100_000)):
        exc = refused(data, BVHParseError)
        assert exc.field == "JOINT" and "more than 1000 joints" in str(exc)
    assert read_checked_clip(chain(60), name="deep.bvh").skeleton.n_joints == 61
    assert read_checked_clip(wide(900), name="wide.bvh").skeleton.n_joints == 901


def test_the_limits_are_parameters() -> None:
    assert read_checked_clip(chain(100), name="d.bvh", limits=ClipLimits(max_depth=200)).n_frames == 1
    exc = refused(SMALL.encode(), limits=ClipLimits(min_frame_time_s=0.05, max_frame_time_s=1.0))
    assert exc.field == "Frame Time" and "0.05 to 1 s (1 to 20 fps)" in str(exc)
    exc = refused(SMALL.encode(), limits=ClipLimits(max_bone_length_m=1.0))
    assert exc.field == "OFFSET" and exc.line == 12  # the 1.2 m end site
    exc = refused(SMALL.encode(), limits=ClipLimits(min_bone_length_m=0.6))
    assert exc.line == 6  # the 50 cm spine


@pytest.mark.parametrize(
    "bad",
    [{"max_joints": 0}, {"min_frame_time_s": 0.0}, {"max_bytes": -1}, {"min_frames": 3, "max_frames": 2}],
)
def test_limits_reject_nonsense(bad: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="ClipLimits"):
        ClipLimits(**bad)  # type: ignore[arg-type]


def test_size_is_checked_before_reading(tmp_path: Path) -> None:
    limits = ClipLimits(max_bytes=100)
    path = tmp_path / "big.bvh"
    path.write_text(SMALL)
    with pytest.raises(ClipLimitError, match=r"is \d+ bytes; expected at most 100 bytes") as info:
        read_checked_clip(path, name="big.bvh", limits=limits)
    assert info.value.field == "size"

    asked: list[int] = []

    class Counting(io.BytesIO):
        def read(self, size: int | None = -1) -> bytes:
            asked.append(-1 if size is None else size)
            return super().read(size)

    stream = Counting(SMALL.encode())
    with pytest.raises(ClipLimitError):
        read_checked_clip(stream, name="big.bvh", limits=limits)
    assert asked == [101]


@pytest.mark.parametrize("data", [b"", b" \n\t\n"])
def test_an_empty_file_is_refused(data: bytes) -> None:
    exc = refused(data, MotionParseError)
    assert "empty" in str(exc) and exc.field == "file"


@pytest.mark.parametrize(
    ("old", "new", "line"),
    [
        ("Frames: 2", "Frames: ²", 17),
        ("Frames: 2", "Frames: " + "9" * 5000, 17),
        ("CHANNELS 3", "CHANNELS ³", 9),
        ("CHANNELS 3", "CHANNELS 3" + "0" * 5000, 9),
    ],
)
def test_unicode_digits_and_digit_runs_are_parse_errors(old: str, new: str, line: int) -> None:
    exc = refused(SMALL.replace(old, new).encode(), BVHParseError)
    assert exc.line == line
    assert len(str(exc)) < 200  # the 5,000 digits are not echoed back


def test_glb_and_asf_amc_by_suffix(tmp_path: Path, mocap_dir: Path) -> None:
    motion = mm.read_bvh(SMALL.encode())
    glb = read_checked_clip(mm.glb_bytes(motion), name="walk.glb")
    assert glb.name == "walk" and glb.n_frames == 2
    asf = (mocap_dir / "walk/cmu35/35.asf").read_bytes()
    amc = (mocap_dir / "walk/cmu35/35_01.amc").read_bytes()
    clip = read_checked_clip(amc, name="35_01.amc", asf=asf, asf_name="35.asf")
    plain = mm.read_asf_amc(mocap_dir / "walk/cmu35/35.asf", mocap_dir / "walk/cmu35/35_01.amc")
    np.testing.assert_array_equal(clip.rotations, plain.rotations)
    with pytest.raises(MotionParseError, match="needs its ASF skeleton"):
        read_checked_clip(amc, name="35_01.amc")
    with pytest.raises(ASFAMCParseError, match=r"31 joints .*expected at most 10") as info:
        read_checked_clip(amc, name="35_01.amc", asf=asf, asf_name="35.asf", limits=ClipLimits(max_joints=10))
    assert info.value.source == "35.asf" and info.value.field == "bonedata"
    with pytest.raises(ClipLimitError, match="fps") as limit:
        read_checked_clip(amc, name="35_01.amc", asf=asf, fps=5000.0)
    assert limit.value.field == "fps"


def test_check_clip_bounds_a_motion_from_anywhere() -> None:
    motion = mm.read_bvh(SMALL.encode())
    assert check_clip(motion) is motion
    with pytest.raises(ClipLimitError) as info:
        check_clip(motion, ClipLimits(max_joints=1), source="synth")
    assert info.value.field == "joints" and info.value.source == "synth"
    far = motion.with_arrays(root_pos=motion.root_pos + 1e6)
    with pytest.raises(ClipLimitError, match="frame 0"):
        check_clip(far)


def test_errors_name_the_upload_not_a_temporary_path() -> None:
    bad = re.sub(r"OFFSET 0 50 0", "OFFSET 0 x 0", SMALL)
    exc = refused(bad.encode(), BVHParseError)
    assert exc.line == 8 and exc.column is not None


@pytest.mark.parametrize(
    ("make", "bad"),
    [
        ("ExportLimits", {"max_values": 0}),
        ("ExportLimits", {"max_fps": float("inf")}),
        ("ZipLimits", {"max_entries": 1.5}),
        ("ZipLimits", {"max_member_bytes": True}),
    ],
)
def test_every_limits_class_rejects_nonsense(make: str, bad: dict[str, float]) -> None:
    from motionmodel.io.bvh_zip import ZipLimits
    from motionmodel.io.export import ExportLimits

    with pytest.raises(ValueError, match=f"{make}.{next(iter(bad))}"):
        {"ExportLimits": ExportLimits, "ZipLimits": ZipLimits}[make](**bad)  # type: ignore[arg-type]


def test_a_missing_path_is_a_parse_error_naming_the_upload(tmp_path: Path) -> None:
    with pytest.raises(MotionParseError, match="cannot read the file") as info:
        read_checked_clip(tmp_path / "gone.bvh", name="gone.bvh")
    assert info.value.source == "gone.bvh" and info.value.field == "file"
