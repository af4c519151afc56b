"""``motionmodel preview`` on real walks: files written, a walking figure upright in them."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from motionmodel.cli import main
from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.render.animation import render_frames
from motionmodel.render.figures import PALETTE
from motionmodel.render.preview import render_key_poses
from tests.motionmodel.render.test_preview import coloured, figure_pixels

WALK = "walk/bandai1/dataset-1_walk_normal_001.bvh"


def test_preview_command_writes_png_and_gif(mocap_dir: Path, tmp_path: Path) -> None:
    assert main(["preview", str(mocap_dir / WALK), "-o", str(tmp_path / "w.png")]) == 0
    image = cv2.imread(str(tmp_path / "w.png"))
    assert image is not None and image.shape[1] == 8 * 150
    assert main(["preview", str(mocap_dir / WALK), "-o", str(tmp_path / "w.gif"), "--fps", "10"]) == 0
    ok, anim = cv2.imreadanimation(str(tmp_path / "w.gif"))
    assert ok and len(anim.frames) == 65  # 195 frames at 30 fps, every third


def test_preview_command_shows_several_inputs_as_one_scene(mocap_dir: Path, tmp_path: Path) -> None:
    clips = [str(mocap_dir / f"walk/cmu_cgspeed/{n}.bvh") for n in ("02_01", "16_11")]
    assert main(["preview", *clips, "-o", str(tmp_path / "two.png")]) == 0
    image = cv2.imread(str(tmp_path / "two.png"))
    assert image is not None
    assert coloured(image, PALETTE[0], tol=10).sum() > 100 and coloured(image, PALETTE[1], tol=10).sum() > 100


def test_preview_command_refuses_an_unknown_output(mocap_dir: Path, tmp_path: Path) -> None:
    assert main(["preview", str(mocap_dir / WALK), "-o", str(tmp_path / "w.jpg")]) == 2
    assert not (tmp_path / "w.jpg").exists()


@pytest.fixture(scope="module")
def walk(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / WALK)


def test_walk_key_poses_are_upright(walk: Motion) -> None:
    strip = render_key_poses(walk, n_poses=8, panel_width=150, panel_height=260)
    for k in range(8):
        panel = strip[18:, k * 150 : (k + 1) * 150]
        mask = figure_pixels(panel)
        rows = np.flatnonzero(mask.any(axis=1))
        assert rows.max() - rows.min() > 0.6 * panel.shape[0]  # a standing person fills the panel
        # Spine and head (the unshaded centre line) above the shaded limbs' average: head up.
        spine = coloured(panel, PALETTE[0], tol=10)
        assert np.nonzero(spine)[0].mean() < np.nonzero(mask & ~spine)[0].mean()
        assert rows.max() > 0.85 * panel.shape[0]  # feet on the floor near the bottom


def test_walk_animation_moves_its_legs(walk: Motion) -> None:
    frames, _ = render_frames(walk, fps=10, size=160)
    side = np.stack([figure_pixels(f[24:, :160]) for f in frames])
    # The camera follows the walker, so only the limbs move: consecutive frames must differ, and
    # the lowest quarter (the legs) must swing through many different columns.
    assert np.mean(np.any(side[1:] != side[:-1], axis=(1, 2))) > 0.9
    legs = side[:, -40:]
    assert np.ptp([np.flatnonzero(leg.any(axis=0)).mean() for leg in legs if leg.any()]) > 5
