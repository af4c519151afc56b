"""Video reading: counts, frame-rate override, stride, and clear errors for bad files."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionmodel.errors import MotionModelError, VideoError
from motionmodel.tracking.video import VideoReader, read_frame
from tests.motionmodel.tracking.conftest import SyntheticVideo


def test_reads_every_frame_with_its_index(walkers_video: SyntheticVideo) -> None:
    reader = VideoReader(walkers_video.path)
    indices = [i for i, _ in reader]
    assert indices == list(range(walkers_video.n_frames))
    assert reader.info.size == walkers_video.size
    assert reader.info.fps == pytest.approx(walkers_video.fps)
    assert reader.frames_decoded == walkers_video.n_frames


def test_fps_override_keeps_the_files_rate_on_record(walkers_video: SyntheticVideo) -> None:
    reader = VideoReader(walkers_video.path, fps=7.0)
    assert reader.info.fps == 7.0
    assert reader.info.fps_in_file == pytest.approx(walkers_video.fps)


def test_stride_and_range(walkers_video: SyntheticVideo) -> None:
    reader = VideoReader(walkers_video.path, stride=4, start=3, stop=20)
    assert [i for i, _ in reader] == [3, 7, 11, 15, 19]
    assert reader.n_frames_expected == 5


def test_frames_are_bgr_uint8(walkers_video: SyntheticVideo) -> None:
    frame = read_frame(walkers_video.path, 5)
    assert frame.shape == (walkers_video.size[1], walkers_video.size[0], 3)
    assert frame.dtype.name == "uint8"


def test_not_a_video(tmp_path: Path) -> None:
    bad = tmp_path / "notes.mp4"
    bad.write_text("this is not a video\n" * 100)
    with pytest.raises(VideoError, match="not a video"):
        VideoReader(bad)


def test_missing_and_empty_files(tmp_path: Path) -> None:
    with pytest.raises(VideoError, match="no such file"):
        VideoReader(tmp_path / "nope.mp4")
    empty = tmp_path / "empty.mp4"
    empty.write_bytes(b"")
    with pytest.raises(VideoError, match="empty"):
        VideoReader(empty)


def test_truncated_video_is_refused(walkers_video: SyntheticVideo, tmp_path: Path) -> None:
    data = walkers_video.path.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 3])
    with pytest.raises(VideoError):
        # Either the container cannot be opened any more, or far fewer frames decode than it states.
        list(VideoReader(cut))


def test_truncated_pets_mp4_is_refused(pets_video: Path, tmp_path: Path) -> None:
    cut = tmp_path / "cut.mp4"
    cut.write_bytes(pets_video.read_bytes()[:400_000])
    with pytest.raises(VideoError):
        list(VideoReader(cut))


def test_huge_resolution_is_refused_before_decoding(walkers_video: SyntheticVideo) -> None:
    with pytest.raises(VideoError, match="over the limit"):
        VideoReader(walkers_video.path, max_pixels=100 * 100)


def test_zero_frames(tmp_path: Path) -> None:
    import cv2

    path = tmp_path / "zero.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), 10.0, (64, 48))
    writer.release()
    with pytest.raises(VideoError):
        list(VideoReader(path))


def test_bad_options(walkers_video: SyntheticVideo) -> None:
    with pytest.raises(VideoError, match="stride"):
        VideoReader(walkers_video.path, stride=0)
    with pytest.raises(VideoError, match="fps"):
        VideoReader(walkers_video.path, fps=-1)
    with pytest.raises(VideoError, match="start"):
        VideoReader(walkers_video.path, start=10, stop=5)


def test_errors_are_value_errors_of_the_library() -> None:
    assert issubclass(VideoError, MotionModelError)
    assert issubclass(VideoError, ValueError)


def test_pets_states_ten_fps_but_decodes_all_frames(pets_video: Path) -> None:
    reader = VideoReader(pets_video, fps=7.0, start=780)
    assert reader.info.fps_in_file == pytest.approx(10.0)
    assert reader.info.n_frames_in_file == 795
    assert [i for i, _ in reader][-1] == 794
