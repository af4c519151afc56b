"""Zips of BVH files: a scene written one member per character; batches read member by member, bounded."""

from __future__ import annotations

import io
import re
import struct
import tracemalloc
import warnings
import zipfile
from pathlib import Path

import numpy as np
import pytest

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Scene
from motionmodel.errors import BVHParseError, ZipArchiveError
from motionmodel.io.bvh import read_bvh
from motionmodel.io.bvh_zip import (
    ZipLimits,
    bvh_file_names,
    clip_members,
    read_bvh_zip,
    read_member,
    write_scene_bvh_zip,
)


def test_member_names_are_safe_and_unique() -> None:
    names = bvh_file_names(["alice", "bob", "bob", "../etc/passwd", "", "Bob"])
    # Unique without regard to case (case-insensitive file systems), no folders, never empty.
    assert names == ["alice.bvh", "bob.bvh", "bob_2.bvh", "etc_passwd.bvh", "character_5.bvh", "Bob_3.bvh"]


def test_scene_zip_holds_one_bvh_per_character(mocap_dir: Path, tmp_path: Path) -> None:
    a = read_bvh(mocap_dir / "walk/bandai1/dataset-1_walk_normal_001.bvh")
    b = read_bvh(mocap_dir / "walk/bandai1/dataset-1_walk_happy_001.bvh")
    n = min(a.n_frames, b.n_frames)
    scene = Scene.of([a[:n], b[:n]], ["normal", "happy"])
    members = write_scene_bvh_zip(scene, tmp_path / "scene.zip")
    assert members == ["normal.bvh", "happy.bvh"]
    with zipfile.ZipFile(tmp_path / "scene.zip") as archive:
        assert archive.namelist() == members
        for member, original in zip(members, scene.motions, strict=True):
            back = read_bvh(archive.read(member))
            assert back.n_frames == n
            assert np.abs(forward_kinematics(back) - forward_kinematics(original)).max() < 1e-4


def test_scene_zip_to_a_file_object_in_another_rotation_order(mocap_dir: Path) -> None:
    motion = read_bvh(mocap_dir / "walk/cmu_cgspeed/02_01.bvh")[:50]
    buffer = io.BytesIO()
    write_scene_bvh_zip(Scene.of([motion], ["one"]), buffer, rotation_order="XYZ")
    with zipfile.ZipFile(io.BytesIO(buffer.getvalue())) as archive:
        text = archive.read("one.bvh").decode()
    assert "Xrotation Yrotation Zrotation" in text and "Zrotation Yrotation Xrotation" not in text
    back = read_bvh(text.encode())
    assert np.abs(forward_kinematics(back) - forward_kinematics(motion)).max() < 1e-4


# --------------------------------------------------------------------------- reading batches
def _zip(members: list[tuple[str, bytes]]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, data in members:
            archive.writestr(name, data)
    return buffer.getvalue()


@pytest.fixture(scope="module")
def clip(mocap_dir: Path) -> bytes:
    return (mocap_dir / "walk/cmu_cgspeed/02_01.bvh").read_bytes()


def test_a_mixed_batch_imports_the_good_clips_and_names_the_bad_one(clip: bytes) -> None:
    bad = re.sub(rb"Frames:\s*\d+", "Frames: ²".encode(), clip)
    data = _zip([("b_bad.bvh", bad), ("a_good.bvh", clip), ("c_good.bvh", clip), ("notes.txt", b"x")])
    out = list(read_bvh_zip(io.BytesIO(data), name="batch.zip"))
    assert [c.name for c in out] == ["a_good.bvh", "b_bad.bvh", "c_good.bvh"]
    assert out[0].motion is not None and out[0].data == clip and out[0].error is None
    assert out[2].motion is not None and out[2].motion.name == "c_good"
    error = out[1].error
    assert isinstance(error, BVHParseError) and out[1].motion is None
    assert error.source == "b_bad.bvh" and error.line == clip[: clip.index(b"Frames:")].count(b"\n") + 1


def test_a_member_over_the_limit_is_skipped_without_being_expanded() -> None:
    # The bomb, scaled: b"0\n" * 2**22 is 8 MiB that deflates to 8 kB.
    data = _zip([("bomb.bvh", b"0\n" * 2**22)])
    limits = ZipLimits(max_member_bytes=2**20)
    tracemalloc.start()
    out = list(read_bvh_zip(io.BytesIO(data), name="bomb.zip", limits=limits))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert len(out) == 1 and isinstance(out[0].error, ZipArchiveError)
    assert out[0].error.field == "bomb.bvh" and "8,388,608 bytes" in str(out[0].error)
    assert peak < 2**20  # refused from the directory: nothing decompressed


def test_a_member_that_lies_about_its_size_fails_instead_of_expanding() -> None:
    # 64 MiB of text declared as 1,000 bytes: read with a 1 MiB cap, it costs about twice the
    # cap (zipfile inflates up to the requested length per step), never the 64 MiB.
    data = bytearray(_zip([("liar.bvh", b"0\n" * 2**25)]))
    # Declare 1,000 bytes in the local header (offset 22) and the central directory (offset 24).
    for signature, offset in ((b"PK\x03\x04", 22), (b"PK\x01\x02", 24)):
        at = data.index(signature) + offset
        data[at : at + 4] = struct.pack("<I", 1000)
    tracemalloc.start()
    out = list(
        read_bvh_zip(io.BytesIO(bytes(data)), name="liar.zip", limits=ZipLimits(max_member_bytes=2**20))
    )
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert isinstance(out[0].error, ZipArchiveError) and "cannot extract" in str(out[0].error)
    assert peak < 3 * 2**20


@pytest.mark.parametrize("bad", ["../escape.bvh", "/etc/x.bvh", "C:/x.bvh", "a\x01b.bvh", "d/" + "x" * 1100])
def test_unsafe_names_refuse_the_whole_archive(clip: bytes, bad: str) -> None:
    data = _zip([("good.bvh", clip), (bad, b"x")])
    with pytest.raises(ZipArchiveError, match="nothing was read") as info:
        list(read_bvh_zip(io.BytesIO(data), name="evil.zip"))
    assert info.value.source == "evil.zip" and info.value.field == bad[:200]


def test_archive_limits_are_checked_before_reading(clip: bytes) -> None:
    data = _zip([(f"c{k}.bvh", clip) for k in range(3)])
    with pytest.raises(ZipArchiveError, match="3 entries") as entries:
        list(read_bvh_zip(io.BytesIO(data), name="z.zip", limits=ZipLimits(max_entries=2)))
    assert entries.value.field == "entries"
    with pytest.raises(ZipArchiveError, match="expand to") as total:
        list(read_bvh_zip(io.BytesIO(data), name="z.zip", limits=ZipLimits(max_total_bytes=2 * len(clip))))
    assert total.value.field == "size"
    with pytest.raises(ZipArchiveError, match="not a zip archive"):
        list(read_bvh_zip(io.BytesIO(clip), name="z.zip"))


def test_duplicate_members_are_refused(clip: bytes) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        data = _zip([("a.bvh", clip), ("a.bvh", clip)])
    with pytest.raises(ZipArchiveError, match="twice"):
        list(read_bvh_zip(io.BytesIO(data), name="z.zip"))


def test_macos_metadata_and_folders_are_not_clips(clip: bytes) -> None:
    data = _zip([("__MACOSX/._a.bvh", b"junk"), ("sub/._b.bvh", b"junk"), ("sub/a.BVH", clip)])
    archive = zipfile.ZipFile(io.BytesIO(data))
    assert [m.name for m in clip_members(archive, name="z.zip")] == ["sub/a.BVH"]
    with pytest.raises(ZipArchiveError, match="no member"):
        read_member(archive, "missing.bvh", name="z.zip", max_bytes=10)
