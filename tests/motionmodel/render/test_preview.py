"""Previews: stick-figure geometry, views, and the PNG / GIF / MP4 files they make."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionShapeError
from motionmodel.render.animation import preview_gif_bytes, render_frames, write_preview_animation
from motionmodel.render.figures import (
    BACKGROUND,
    GRID,
    GROUND,
    PALETTE,
    SIDE,
    TEXT,
    Camera,
    body_side,
    figure_of,
    travel_views,
)
from motionmodel.render.preview import key_frames, preview_png_bytes, render_key_poses, write_preview_png
from tests.motionmodel.io.synthetic_motion import moving_pelvis_motion, synthetic_motion


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(3)


def standing_walker(n_frames: int = 30, direction: tuple[float, float] = (0.0, 1.0)) -> Motion:
    """The synthetic skeleton in its rest pose (upright), sliding 1.2 m/s along ``direction``."""
    m = synthetic_motion(np.random.default_rng(0), n_frames)
    t = np.arange(n_frames) / m.fps
    root = np.stack([1.2 * t * direction[0], np.full(n_frames, 0.9), 1.2 * t * direction[1]], axis=1)
    rotations = np.zeros_like(m.rotations)
    rotations[..., 3] = 1.0
    return m.with_arrays(root_pos=root, rotations=rotations)


def coloured(image: np.ndarray, colour: tuple[int, int, int], tol: int = 40) -> np.ndarray:
    return np.all(np.abs(image.astype(int) - colour) <= tol, axis=-1)


def figure_pixels(image: np.ndarray) -> np.ndarray:
    """Pixels of any figure colour: not background, grid, ground line or text."""
    theme = (BACKGROUND, GRID, GROUND, TEXT)
    return ~np.any([coloured(image, c, tol=12) for c in theme], axis=0)


@pytest.mark.parametrize(
    ("name", "side"),
    [
        ("LeftUpLeg", 1),
        ("RHipJoint", -1),
        ("UpperArm_L", 1),
        ("CC_Base_R_Thigh", -1),
        ("lfemur", 1),
        ("rtibia", -1),
        ("lowerback", 0),
        ("Hips", 0),
        ("LowerBack", 0),
    ],
)
def test_body_side_from_joint_names(name: str, side: int) -> None:
    assert body_side(name) == side


def test_figure_leaves_out_joints_above_the_pelvis(rng: np.random.Generator) -> None:
    motion = moving_pelvis_motion(rng)
    figure = figure_of(motion)
    n_body = motion.n_joints - 1  # all but the fixed file root
    assert figure.points.shape == (motion.n_frames, n_body + len(motion.skeleton.end_sites), 3)
    assert len(figure.segments) == n_body - 1 + len(motion.skeleton.end_sites)
    np.testing.assert_allclose(figure.root, motion.joint_translations[1])


def test_travel_views_follow_the_direction_of_walking() -> None:
    side, front = travel_views(figure_of(standing_walker(direction=(1.0, 0.0))))
    np.testing.assert_allclose(side.right, (1.0, 0.0, 0.0), atol=1e-12)
    # Walking at the camera along +X: the camera looks along -X, so -Z is on the image's right.
    np.testing.assert_allclose(front.right, (0.0, 0.0, -1.0), atol=1e-12)
    assert travel_views(figure_of(standing_walker(direction=(0.0, 0.0))))[0] is SIDE


def test_camera_pixels_and_metres_invert() -> None:
    camera = Camera.fit(np.array([-1.0, 0.0]), np.array([1.0, 2.0]), 200, 100)
    uv = np.array([[0.3, 1.7], [-1.0, 0.0]])
    np.testing.assert_allclose(camera.metres(camera.pixels(uv)), uv)
    px = camera.pixels(np.array([[0.0, 2.0], [0.0, 0.0]]))
    assert px[0, 1] < px[1, 1]  # up in the world is up in the image


def test_key_frames_cover_first_and_last() -> None:
    np.testing.assert_array_equal(key_frames(100, 5), [0, 25, 50, 74, 99])
    np.testing.assert_array_equal(key_frames(3, 8), [0, 1, 2])
    with pytest.raises(MotionShapeError):
        key_frames(0, 4)


def test_key_poses_show_an_upright_figure_in_every_panel() -> None:
    motion = standing_walker()
    strip = render_key_poses(motion, n_poses=4, panel_width=150, panel_height=260)
    assert strip.shape == (260, 600, 3)
    for k in range(4):
        mask = figure_pixels(strip[18:, k * 150 : (k + 1) * 150])
        rows = np.flatnonzero(mask.any(axis=1))
        # The figure is 1.4 m tall (feet 0.45 below the 0.9 m hips, head 0.55 above): it must be
        # drawn at least half the panel tall, feet low and head high.
        assert rows.size and rows.max() - rows.min() > 0.5 * (260 - 18)
        cols = np.flatnonzero(mask.any(axis=0))
        assert cols.max() - cols.min() < rows.max() - rows.min()  # taller than wide
        # Head up: the spine (the character's own colour) sits above the legs (shaded lighter
        # and darker for left and right).
        spine = coloured(strip[18:, k * 150 : (k + 1) * 150], PALETTE[0], tol=10)
        legs = mask & ~spine
        assert np.nonzero(spine)[0].mean() < np.nonzero(legs)[0].mean() - 20


def test_png_preview_decodes_with_title_strip_and_top_view(tmp_path: Path) -> None:
    motion = standing_walker()
    write_preview_png(motion, tmp_path / "p.png")
    image = cv2.imread(str(tmp_path / "p.png"))
    assert image is not None
    assert image.shape == (26 + 260 + 240, 8 * 150, 3)
    decoded = cv2.imdecode(np.frombuffer(preview_png_bytes(motion), np.uint8), cv2.IMREAD_COLOR)
    assert decoded is not None and np.array_equal(image, decoded)
    top = image[26 + 260 :]
    assert coloured(top, PALETTE[0], tol=10).sum() > 100  # the root path is drawn


def test_gif_frames_follow_a_single_walker() -> None:
    motion = standing_walker(n_frames=60)
    frames, rate = render_frames(motion, fps=15, size=200)
    assert rate == 15 and len(frames) == 30
    for image in (frames[0], frames[-1]):
        cols = np.flatnonzero(figure_pixels(image[30:, :200]).any(axis=0))
        assert abs(0.5 * (cols.min() + cols.max()) - 100) < 20  # centred in the side view


@pytest.mark.parametrize("follow", [True, False])
def test_gif_of_a_scene_shows_both_characters(follow: bool) -> None:
    a = standing_walker(n_frames=30)
    b = a.with_arrays(root_pos=a.root_pos + np.array([1.5, 0.0, 0.0]), name="b")
    frames, _ = render_frames(Scene.of([a, b], ["a", "b"]), fps=30, size=200, follow=follow)
    for image in (frames[0], frames[-1]):
        front = image[24:, 200:]
        assert coloured(front, PALETTE[0], tol=10).sum() > 30
        assert coloured(front, PALETTE[1], tol=10).sum() > 30


def test_gif_bytes_decode_to_the_rendered_frames(tmp_path: Path) -> None:
    motion = standing_walker(n_frames=20)
    path = tmp_path / "a.gif"
    write_preview_animation(motion, path, fps=10, size=96)
    assert path.read_bytes() == preview_gif_bytes(motion, fps=10, size=96)
    ok, anim = cv2.imreadanimation(str(path))
    assert ok and len(anim.frames) == 7  # 30 fps / step 3, frames 0, 3, ..., 18
    assert anim.frames[0].shape[:2] == (96, 192)
    assert anim.durations[0] == 100
    # The fast palette keeps our background exactly.
    assert tuple(int(c) for c in anim.frames[0][50, 5, :3]) == BACKGROUND


def test_mp4_preview_has_every_frame(tmp_path: Path) -> None:
    path = tmp_path / "a.mp4"
    write_preview_animation(standing_walker(n_frames=30), path, fps=15, size=96)
    capture = cv2.VideoCapture(str(path))
    count = 0
    while capture.read()[0]:
        count += 1
    capture.release()
    assert count == 15


def test_unknown_animation_suffix_is_refused(tmp_path: Path) -> None:
    with pytest.raises(MotionShapeError, match=r"\.gif or \.mp4"):
        write_preview_animation(standing_walker(), tmp_path / "a.avi")
