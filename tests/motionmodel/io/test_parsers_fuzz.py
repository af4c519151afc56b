"""Property tests for every parser: any input parses or raises the parser's documented error.

Inputs are real files mutated with the issue's corpus (Unicode digits, long digit runs, tiny and
huge numbers, deep nesting, huge joint counts); bounded to a few seconds each. The longer,
coverage-guided run is ``make fuzz`` (benchmarks/fuzz_parsers.py).
"""

from __future__ import annotations

import io
import tempfile
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import motionmodel as mm
from motionmodel.errors import (
    ASFAMCParseError,
    BVHParseError,
    ClipLimitError,
    MotionParseError,
    TrajectoryParseError,
    VideoError,
    ZipArchiveError,
)
from motionmodel.io import trajectories
from motionmodel.io.asfamc import motion_from_asf_amc_text
from motionmodel.io.bvh_zip import read_bvh_zip
from motionmodel.io.checked import read_checked_clip
from tests.conftest import data_dir

DATA = data_dir()
CMU = DATA / "mocap/walk/cmu_cgspeed/02_01.bvh"
# Header and 30 frames of a real clip: mutations land in the parser, and each example is cheap.
_LINES = CMU.read_text().splitlines()
_TIME = next(i for i, line in enumerate(_LINES) if line.startswith("Frame Time"))
SEED = "\n".join([*_LINES[: _TIME - 1], "Frames: 30", *_LINES[_TIME : _TIME + 31]]) + "\n"

UNICODE_DIGITS = ["²", "⁶", "٣", "１", "𝟓", "৪"]
TOKENS = [
    *UNICODE_DIGITS,
    "9" * 5000,
    "1" + "0" * 400,
    "1e-10",
    "1e-300",
    "1e300",
    "1.8e197",
    "-1",
    "nan",
    "inf",
    "0x10",
    "1_0",
    "{",
    "}",
    "JOINT",
    "End",
    "Site",
    "ROOT",
    "MOTION",
    "Frames:",
    "Frame",
    "Time:",
    "CHANNELS",
    "OFFSET",
    "7",
    "\x00",
    "\ufeff",
    "",
]
SLOW = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def mutated(draw: st.DrawFn, seed: str) -> bytes:
    """``seed`` with one to four of: a word replaced by a token, a token line inserted, lines
    dropped, a line repeated (up to 1,200 times: deep nesting), a truncation."""
    lines = seed.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        kind = draw(st.integers(0, 4))
        if kind == 0 and lines and lines[i].split():
            words = lines[i].split()
            words[draw(st.integers(0, len(words) - 1))] = draw(st.sampled_from(TOKENS))
            lines[i] = " ".join(words)
        elif kind == 1:
            lines.insert(i, draw(st.sampled_from(TOKENS)))
        elif kind == 2:
            del lines[i : i + draw(st.integers(1, 5))]
        elif kind == 3 and lines:
            lines[i:i] = [lines[i]] * draw(st.sampled_from([2, 70, 1200]))
        else:
            lines = lines[:i]
    return ("\n".join(lines) + "\n").encode("utf-8", errors="surrogatepass")


def only(errors: tuple[type[Exception], ...], fn: Callable[[], object]) -> None:
    """Run ``fn``: returning or raising one of ``errors`` passes; anything else fails the test."""
    try:
        fn()
    except errors as exc:
        assert isinstance(exc, ValueError) and str(exc)


# --------------------------------------------------------------------------- BVH
@SLOW
@given(mutated(SEED))
def test_mutated_bvh_parses_or_raises_bvh_parse_error(data: bytes) -> None:
    only((BVHParseError,), lambda: mm.read_bvh(data))


@SLOW
@given(mutated(SEED))
def test_mutated_uploads_are_clips_or_documented_errors(data: bytes) -> None:
    only((MotionParseError,), lambda: read_checked_clip(data, name="upload.bvh"))


def _replace_field(text: str, field: str, value: str) -> str:
    lines = text.splitlines()
    for i, line in enumerate(lines):
        words = line.split()
        if field == "data" and i == len(lines) - 1:
            words[0] = value
        elif words and words[0] == field:
            words[1 if field != "Frame" else 2] = value
        else:
            continue
        lines[i] = " ".join(words)
        break
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("token", [*UNICODE_DIGITS, "9" * 5000, "٣٣"])
@pytest.mark.parametrize("field", ["Frames:", "CHANNELS", "OFFSET", "Frame", "data"])
def test_unicode_digits_and_digit_runs_in_every_number(field: str, token: str) -> None:
    data = _replace_field(SEED, field, token).encode()
    with pytest.raises(BVHParseError) as info:
        mm.read_bvh(data)
    assert info.value.line is not None and len(str(info.value)) < 300


def _nested(depth: int, *, inline: bool) -> bytes:
    """A chain ``depth`` joints deep below the root, each opened on its JOINT line or the next."""
    opening = [f"JOINT j{d} {{" if inline else f"JOINT j{d}\n{{" for d in range(depth)]
    body = [f"{o}\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation" for o in opening]
    text = "\n".join(
        [
            "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition",
            *body,
            "End Site\n{\nOFFSET 0 1 0\n}",
            *["}"] * (depth + 1),
            "MOTION\nFrames: 1\nFrame Time: 0.03",
            " ".join(["0"] * (3 + 3 * depth)),
        ]
    )
    return text.encode()


@pytest.mark.parametrize(
    ("field", "token"), [("Frames:", "1" * 13), ("CHANNELS", "03"), ("CHANNELS", "1" * 13)]
)
def test_counts_are_bounded_in_digits(field: str, token: str) -> None:
    with pytest.raises(BVHParseError):
        mm.read_bvh(_replace_field(SEED, field, token).encode())


@pytest.mark.parametrize("inline", [False, True])
def test_deep_nesting_parses_without_recursion(inline: bool) -> None:
    # 998 nested joints were a RecursionError in the word-by-word parser.
    assert mm.read_bvh(_nested(1500, inline=inline)).skeleton.n_joints == 1501
    with pytest.raises(ClipLimitError, match="levels deep"):
        read_checked_clip(_nested(900, inline=inline), name="deep.bvh")


def test_a_huge_joint_count_stops_at_the_limit() -> None:
    joint = "JOINT j\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}"
    text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
    text += "\n".join([joint] * 100_000) + "\n}\nMOTION\nFrames: 1\nFrame Time: 0.03\n0 0 0\n"
    with pytest.raises(BVHParseError, match="more than 10000 joints") as info:
        mm.read_bvh(text.encode())
    # The root and 9,999 joints fit; the 10,000th JOINT line (5 header lines, 8 a joint) does not.
    assert info.value.line == 5 + 8 * 9_999 + 1 and info.value.field == "JOINT"


@pytest.mark.parametrize("frame_time", ["1e-10", "1e-300", "1e300", "5e-324"])
def test_absurd_frame_times_are_refused_at_upload_and_harmless_after(frame_time: str) -> None:
    data = _replace_field(SEED, "Frame", frame_time).encode()
    with pytest.raises(MotionParseError) as info:
        read_checked_clip(data, name="t.bvh")
    assert info.value.field == "Frame Time" and info.value.line == SEED.count("\n") - 30
    if frame_time == "5e-324":  # 1 / 5e-324 is infinite: no frame rate at all
        assert type(info.value) is BVHParseError
        return
    assert type(info.value) is ClipLimitError
    motion = mm.read_bvh(data)  # the plain reader takes it; the summary still finishes
    assert mm.summarize_motion(motion).to_dict()["frames"] == 30


# --------------------------------------------------------------------------- ASF / AMC
ASF = (DATA / "mocap/walk/cmu35/35.asf").read_text()
AMC = "\n".join((DATA / "mocap/walk/cmu35/35_01.amc").read_text().splitlines()[:300]) + "\n"


def _asf_amc(asf: str, amc: str) -> object:
    return motion_from_asf_amc_text(asf, amc, asf_source="a.asf", amc_source="a.amc")


@SLOW
@given(mutated(ASF))
def test_mutated_asf_parses_or_raises_asfamc_error(data: bytes) -> None:
    only((ASFAMCParseError,), lambda: _asf_amc(data.decode(), AMC))


@SLOW
@given(mutated(AMC))
def test_mutated_amc_parses_or_raises_asfamc_error(data: bytes) -> None:
    only((ASFAMCParseError,), lambda: _asf_amc(ASF, data.decode()))


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("axis XYZ", "axis XXY"),
        ("dof rx ry rz", "dof rx rx"),
        ("name lhipjoint", "name"),
        ("order TX", "order QQ"),
    ],
)
def test_asf_mistakes_name_their_line(old: str, new: str) -> None:
    assert old in ASF
    with pytest.raises(ASFAMCParseError) as info:
        _asf_amc(ASF.replace(old, new, 1), AMC)
    assert info.value.line == ASF[: ASF.index(old)].count("\n") + 1


def test_a_cyclic_asf_hierarchy_is_an_error_not_a_loop() -> None:
    cyclic = ASF.replace(":hierarchy\n  begin\n", ":hierarchy\n  begin\n    lfemur lhipjoint\n", 1)
    assert cyclic != ASF
    with pytest.raises(ASFAMCParseError, match="twice"):
        _asf_amc(cyclic, AMC)


# --------------------------------------------------------------------------- zip
def _zip(members: list[tuple[str, bytes]]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in members:
            archive.writestr(name, data)
    return buffer.getvalue()


@SLOW
@given(
    st.lists(
        st.tuples(st.sampled_from(["a.bvh", "b/c.bvh", "d.BVH", "e.txt", "._f.bvh"]), mutated(SEED)),
        min_size=1,
        max_size=3,
        unique_by=lambda m: m[0],
    ),
    st.binary(max_size=64),
    st.integers(0, 2000),
)
def test_zips_of_mutated_clips_and_damaged_zips(
    members: list[tuple[str, bytes]], junk: bytes, cut: int
) -> None:
    data = _zip(members)
    for archive in (data, data[:cut] + junk + data[cut:], data[: len(data) - cut]):
        try:
            clips = list(read_bvh_zip(io.BytesIO(archive), name="batch.zip"))
        except ZipArchiveError:
            continue
        for clip in clips:
            assert (clip.motion is None) != (clip.error is None)
            assert clip.error is None or isinstance(clip.error, MotionParseError)


# --------------------------------------------------------------------------- trajectories and video
TRAJECTORY_SEEDS = {
    "read_eth_obsmat": DATA / "crowd/trajectories/eth/obsmat.txt",
    "read_frame_id_xy": DATA / "crowd/trajectories/sgan_format/biwi_hotel.txt",
    "read_mot": DATA / "crowd/motmetrics_fixtures/TUD-Campus/gt.txt",
    "read_ucy_vsp": DATA / "crowd/trajectories/zara01/annotation.vsp",
}


def _seed_text(path: Path, reader: str) -> str:
    text = path.read_text()
    return text if reader == "read_ucy_vsp" else "\n".join(text.splitlines()[:80]) + "\n"


@pytest.mark.parametrize("reader", sorted(TRAJECTORY_SEEDS))
def test_mutated_trajectory_files_parse_or_raise_trajectory_errors(reader: str, tmp_path: Path) -> None:
    seed = _seed_text(TRAJECTORY_SEEDS[reader], reader)
    path = tmp_path / ("t.vsp" if reader == "read_ucy_vsp" else "t.txt")

    @settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(mutated(seed))
    def check(data: bytes) -> None:
        path.write_bytes(data)
        only((TrajectoryParseError, mm.MotionShapeError), lambda: getattr(trajectories, reader)(path))

    check()


@pytest.mark.parametrize("tracks", [[{"id": 1e400, "frames": [1]}], ["x"], [{"id": 1, "frames": [2**70]}]])
def test_tracks_json_with_absurd_values_is_a_trajectory_error(tracks: list[object]) -> None:
    with pytest.raises(TrajectoryParseError, match="track 0"):
        trajectories.tracks_from_dict({"format": trajectories.TRACKS_JSON_FORMAT, "tracks": tracks})


VIDEO = sorted((DATA / "crowd").rglob("*.mp4"))[0]


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 200_000), st.binary(min_size=1, max_size=16), st.integers(1_000, 400_000))
def test_damaged_videos_probe_or_raise_video_error(at: int, junk: bytes, keep: int) -> None:
    head = VIDEO.read_bytes()[:400_000]
    data = head[:at] + junk + head[at + len(junk) : keep]
    with tempfile.NamedTemporaryFile(suffix=".mp4") as f:
        f.write(data)
        f.flush()
        from motionmodel.tracking.video import VideoReader

        def probe() -> None:
            for _ in VideoReader(f.name, stop=2, strict=False):
                pass

        only((VideoError,), probe)


def test_the_seeds_are_valid() -> None:
    # Otherwise the mutations above would only ever test error paths.
    assert mm.read_bvh(SEED.encode()).n_frames == 30
    assert _asf_amc(ASF, AMC) is not None
    for reader, path in TRAJECTORY_SEEDS.items():
        assert len(getattr(trajectories, reader)(_write(path, reader))) > 0
    assert np.isfinite(mm.read_bvh(SEED.encode()).root_pos).all()


def _write(path: Path, reader: str) -> Path:
    out = Path(tempfile.mkdtemp()) / ("t.vsp" if reader == "read_ucy_vsp" else "t.txt")
    out.write_text(_seed_text(path, reader))
    return out
