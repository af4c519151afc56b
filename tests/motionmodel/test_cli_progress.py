"""Progress bars (only on a terminal), batch ``convert``, and ``track`` reporting through them."""

from __future__ import annotations

import io
import os
import pty
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from motionmodel.cli import main
from motionmodel.commands.progress import ProgressBar
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.io.bvh import read_bvh
from motionmodel.io.glb_read import read_glb_motion

WALKS = [f"walk/bandai2/dataset-2_walk_normal_00{k}.bvh" for k in (1, 2, 3)]


@pytest.fixture(scope="module")
def pets_video(crowd_dir: Path) -> Path:
    return crowd_dir / "video" / "PETS09-S2L1" / "PETS09-S2L1_480x360.mp4"


class Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_a_bar_on_a_pipe_or_file_writes_nothing() -> None:
    stream = io.StringIO()
    with ProgressBar("convert", total=3, stream=stream) as bar:
        for _ in range(3):
            bar.advance()
    assert stream.getvalue() == ""


def test_a_bar_on_a_terminal_redraws_one_line_and_ends_it() -> None:
    stream, clock = io.StringIO(), Clock()
    with ProgressBar("track", total=200, unit="frames", stream=stream, force=True, clock=clock) as bar:
        clock.now = 2.0
        bar(50, 200)
        clock.now = 2.05
        bar(60, 200)  # within 0.1 s of the last draw: not redrawn
        clock.now = 4.0
        bar(100, 200)
    out = stream.getvalue()
    draws = out.split("\r")[1:]
    assert draws[0].startswith("track [######------------------]  25%  50/200 frames  25.0/s  0:06 left")
    assert draws[1].startswith("track [############------------]  50%  100/200 frames  25.0/s  0:04 left")
    assert len(draws) == 3 and out.endswith("\n") and out.count("\n") == 1  # the final state, then newline


def test_a_bar_without_a_total_counts_and_shows_the_rate() -> None:
    clock = Clock()
    bar = ProgressBar("track", unit="frames", stream=io.StringIO(), force=True, clock=clock)
    clock.now = 4.0
    bar(100, 0)
    assert bar.line() == "track  100 frames  25.0/s"


def test_slow_items_show_seconds_each() -> None:
    clock = Clock()
    bar = ProgressBar("convert", total=4, unit="files", stream=io.StringIO(), force=True, clock=clock)
    clock.now = 10.0
    bar(2)
    assert bar.line() == "convert [############------------]  50%  2/4 files  5.0 s each  0:10 left"


def test_batch_convert_writes_every_file_and_goes_on_past_a_bad_one(
    mocap_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "broken.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n")
    sources = [mocap_dir / w for w in WALKS[:2]] + [bad]
    out = tmp_path / "out"
    assert main(["convert", *map(str, sources), "--out-dir", str(out), "--to", "glb"]) == 2
    captured = capsys.readouterr()
    assert "converted 2 of 3 files" in captured.out and "1 failed" in captured.out
    assert "broken.bvh" in captured.err and "\r" not in captured.err  # not a terminal: no bar
    assert sorted(p.name for p in out.iterdir()) == [
        "dataset-2_walk_normal_001.glb",
        "dataset-2_walk_normal_002.glb",
    ]
    back = read_glb_motion(out / "dataset-2_walk_normal_001.glb")
    np.testing.assert_allclose(forward_kinematics(back), forward_kinematics(read_bvh(sources[0])), atol=1e-4)


def test_batch_convert_refuses_two_inputs_with_one_output_name(
    mocap_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    twin = tmp_path / "copy" / Path(WALKS[0]).name
    twin.parent.mkdir()
    twin.write_bytes((mocap_dir / WALKS[0]).read_bytes())
    assert main(["convert", str(mocap_dir / WALKS[0]), str(twin), "--out-dir", str(tmp_path / "o")]) == 2
    assert "would both be written to" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_convert_without_out_dir_takes_exactly_in_and_out(
    mocap_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["convert", *(str(mocap_dir / w) for w in WALKS)]) == 2
    assert "--out-dir" in capsys.readouterr().err


def run_on_a_terminal(args: list[str], cwd: Path) -> tuple[int, str]:
    """Run the CLI with stderr on a pseudo-terminal; its exit code and what the terminal got."""
    primary, secondary = pty.openpty()
    env = {**os.environ, "COLUMNS": "120"}
    process = subprocess.Popen(
        [sys.executable, "-m", "motionmodel", *args],
        stderr=secondary,
        stdout=subprocess.DEVNULL,
        cwd=cwd,
        env=env,
    )
    os.close(secondary)
    chunks = []
    while True:
        try:
            chunk = os.read(primary, 4096)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(primary)
    return process.wait(timeout=300), b"".join(chunks).decode()


def test_batch_convert_on_a_terminal_draws_the_bar(mocap_dir: Path, tmp_path: Path) -> None:
    code, terminal = run_on_a_terminal(
        ["convert", *(str(mocap_dir / w) for w in WALKS), "--out-dir", str(tmp_path), "--to", "bvh"], tmp_path
    )
    assert code == 0
    assert "\rconvert [" in terminal and "3/3 files" in terminal and terminal.endswith("\n")


def test_track_on_a_terminal_draws_the_bar(pets_video: Path, tmp_path: Path) -> None:
    code, terminal = run_on_a_terminal(
        ["track", str(pets_video), "-o", str(tmp_path / "t.json"), "--detector", "bgsub", "--stop", "60"],
        tmp_path,
    )
    assert code == 0, terminal
    assert "\rtrack [" in terminal and "60/60 frames" in terminal


def test_track_piped_prints_only_its_summary(
    pets_video: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["track", str(pets_video), "-o", str(tmp_path / "t.json"), "--detector", "bgsub", "--stop", "30"]
    assert main([*args, "--fps", "7"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert "over 30 frames at 7 fps" in captured.out
