"""Synthetic videos with known boxes, and paths to the real crowd clips."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pytest


@dataclass
class SyntheticVideo:
    path: Path
    n_frames: int
    fps: float
    size: tuple[int, int]
    boxes: dict[int, np.ndarray]  # person id -> (n_frames, 4) true boxes (left, top, width, height)


def write_video(path: Path, frames: list[np.ndarray], fps: float) -> None:
    h, w = frames[0].shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), fps, (w, h))
    assert writer.isOpened(), "OpenCV cannot write MJPG here"
    for f in frames:
        writer.write(f)
    writer.release()


def make_walkers_video(
    path: Path,
    *,
    n_frames: int = 60,
    fps: float = 10.0,
    size: tuple[int, int] = (320, 240),
    walkers: list[tuple[tuple[float, float], tuple[float, float], tuple[int, int, int]]] | None = None,
    box_size: tuple[int, int] = (16, 44),
) -> SyntheticVideo:
    """A static textured background with solid rectangles ("people") moving at constant velocity.

    Each walker is ((x0, y0) top-left at frame 0, (vx, vy) px/frame, BGR colour).
    """
    rng = np.random.default_rng(7)
    w, h = size
    background = cv2.GaussianBlur(rng.integers(60, 120, (h, w, 3), dtype=np.uint8), (5, 5), 0)
    walkers = walkers or [
        ((20.0, 100.0), (3.0, 0.5), (30, 30, 200)),
        ((280.0, 60.0), (-2.5, 1.0), (200, 60, 30)),
    ]
    bw, bh = box_size
    boxes = {i + 1: np.zeros((n_frames, 4)) for i in range(len(walkers))}
    frames = []
    for t in range(n_frames):
        frame = background.copy()
        for i, ((x0, y0), (vx, vy), colour) in enumerate(walkers):
            x, y = x0 + vx * t, y0 + vy * t
            boxes[i + 1][t] = [round(x), round(y), bw, bh]
            cv2.rectangle(frame, (round(x), round(y)), (round(x) + bw - 1, round(y) + bh - 1), colour, -1)
        frames.append(frame)
    write_video(path, frames, fps)
    return SyntheticVideo(path, n_frames, fps, size, boxes)


@pytest.fixture
def walkers_video(tmp_path: Path) -> SyntheticVideo:
    return make_walkers_video(tmp_path / "walkers.avi")


@pytest.fixture(scope="session")
def pets_dir(crowd_dir: Path) -> Path:
    return crowd_dir / "video" / "PETS09-S2L1"


@pytest.fixture(scope="session")
def pets_video(pets_dir: Path) -> Path:
    return pets_dir / "PETS09-S2L1_480x360.mp4"
