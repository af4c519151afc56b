"""Stick figures: bone segments of a skeleton, orthographic views and drawing them with OpenCV."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from motionmodel.core.kinematics import end_site_positions, forward_kinematics_full
from motionmodel.core.motion import Motion, Scene
from motionmodel.io.bone_mesh import body_joints

# BGR colours, one per character (cycling); the figure's left side is drawn lighter. Every
# colour here is in the fixed 3-3-2 palette of OpenCV's fast GIF encoder (blue in steps of 85,
# green and red in steps of 36), so GIF previews keep them exactly, without dithering.
PALETTE = (
    (0, 72, 216),
    (170, 108, 36),
    (85, 144, 36),
    (0, 180, 216),
    (170, 36, 144),
    (170, 144, 0),
    (85, 36, 180),
    (85, 108, 108),
)
BACKGROUND = (255, 252, 252)
GRID = (255, 216, 216)
GROUND = (170, 144, 144)
TEXT = (85, 72, 72)
GROUND_MARGIN = 0.08  # share of a side or front view's height left under the floor

_ASF_BONES = {"hipjoint", "femur", "tibia", "foot", "toes", "clavicle", "humerus", "radius", "wrist", "hand"}
_ASF_BONES |= {"fingers", "thumb"}


def body_side(name: str) -> int:
    """+1 for a joint on the figure's left (by its name), -1 right, 0 centre or unknown."""
    tokens = [
        t.lower()
        for part in re.split(r"[_\W]+", name)
        for t in re.findall(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+", part)
    ]
    if "left" in tokens or "l" in tokens:
        return 1
    if "right" in tokens or "r" in tokens:
        return -1
    low = name.lower()
    if low[:1] in ("l", "r") and low[1:] in _ASF_BONES:  # CMU ASF names: lfemur, rtibia, ...
        return 1 if low[0] == "l" else -1
    return 0


@dataclass(frozen=True)
class Figure:
    """World points of one character over time and the bones joining them.

    Attributes
    ----------
    points : array, shape (T, P, 3), metres: the J joints, then the end sites
    segments : array, shape (S, 2), int, point index pairs (parent, child) of drawn bones
    sides : array, shape (S,), int, +1 left, -1 right, 0 centre
    root : array, shape (T, 3), metres, the moving root (pelvis) position
    """

    points: np.ndarray
    segments: np.ndarray
    sides: np.ndarray
    root: np.ndarray


def figure_of(motion: Motion) -> Figure:
    """The stick figure of ``motion``: body joints and end sites by forward kinematics."""
    sk = motion.skeleton
    positions, orientations = forward_kinematics_full(motion)
    sites = end_site_positions(motion, positions, orientations)
    body = body_joints(sk)
    site_idx = [e for e, s in enumerate(sk.end_sites) if s.parent in set(body.tolist())]
    points = np.concatenate([positions[:, body], sites[:, site_idx]], axis=1)
    index = {int(j): k for k, j in enumerate(body)}
    pairs = [(index[int(sk.parents[j])], index[int(j)]) for j in body if j != sk.pelvis]
    sides = [body_side(sk.names[j]) for j in body if j != sk.pelvis]
    for k, e in enumerate(site_idx):  # an end site's bone lies on its parent's side
        parent = sk.end_sites[e].parent
        pairs.append((index[parent], len(body) + k))
        sides.append(body_side(sk.names[parent]))
    segments = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    return Figure(points, segments, np.asarray(sides, dtype=np.int64), positions[:, sk.pelvis])


def figures_of(source: Motion | Scene) -> tuple[list[Figure], list[str], float]:
    """Figures, names and fps of a motion (one figure) or a scene (one per character)."""
    if isinstance(source, Motion):
        return [figure_of(source)], [source.name], source.fps
    return [figure_of(m) for m in source.motions], list(source.names), source.fps


@dataclass(frozen=True)
class View:
    """An orthographic view: image right is world ``right``, image up is world ``up``."""

    name: str
    right: tuple[float, float, float]
    up: tuple[float, float, float]

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (..., 3) to view coordinates (..., 2), metres, v pointing up."""
        return np.stack([points @ np.asarray(self.right), points @ np.asarray(self.up)], axis=-1)


# Characters face +Z, +Y is up (right-handed): seen from the front (+Z) the world +X is on the
# image's right; seen from the character's right side (-X) +Z is on the right, so a walk along
# +Z goes left to right; seen from above, +X right and +Z down.
FRONT = View("front", (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
SIDE = View("side", (0.0, 0.0, 1.0), (0.0, 1.0, 0.0))
TOP = View("top", (1.0, 0.0, 0.0), (0.0, 0.0, -1.0))


@dataclass(frozen=True)
class Camera:
    """Maps view coordinates (metres) to pixels of a ``width`` x ``height`` panel."""

    centre: tuple[float, float]
    pixels_per_metre: float
    width: int
    height: int

    @classmethod
    def fit(cls, lo: np.ndarray, hi: np.ndarray, width: int, height: int, margin: float = 0.08) -> Camera:
        """The camera showing the view-space box [lo, hi] whole, same scale on both axes."""
        span = np.maximum(np.asarray(hi, float) - np.asarray(lo, float), 1e-3)
        scale = min(width * (1 - 2 * margin) / span[0], height * (1 - 2 * margin) / span[1])
        centre = 0.5 * (np.asarray(lo, float) + np.asarray(hi, float))
        return cls((float(centre[0]), float(centre[1])), float(scale), width, height)

    def pixels(self, uv: np.ndarray) -> np.ndarray:
        """View coordinates (..., 2) to pixel coordinates (..., 2), float, y pointing down."""
        x = (uv[..., 0] - self.centre[0]) * self.pixels_per_metre + self.width / 2
        y = self.height / 2 - (uv[..., 1] - self.centre[1]) * self.pixels_per_metre
        return np.stack([x, y], axis=-1)

    def metres(self, px: np.ndarray) -> np.ndarray:
        """Pixel coordinates back to view coordinates."""
        u = (px[..., 0] - self.width / 2) / self.pixels_per_metre + self.centre[0]
        v = (self.height / 2 - px[..., 1]) / self.pixels_per_metre + self.centre[1]
        return np.stack([u, v], axis=-1)


def blank(width: int, height: int) -> np.ndarray:
    """A white BGR canvas."""
    return _blank(width, height).copy()


@lru_cache(maxsize=8)
def _blank(width: int, height: int) -> np.ndarray:
    # Filling from a tuple costs ~25x a copy: an animation asks for hundreds of canvases.
    image = np.empty((height, width, 3), dtype=np.uint8)
    image[:] = BACKGROUND
    image.setflags(write=False)
    return image


def draw_grid(image: np.ndarray, camera: Camera, step: float = 0.5) -> None:
    """Light grid lines every ``step`` metres in view space."""
    h, w = image.shape[:2]
    lo = camera.metres(np.array([0.0, float(h)]))
    hi = camera.metres(np.array([float(w), 0.0]))
    for u in np.arange(np.floor(lo[0] / step) * step, hi[0] + step, step):
        x = round(camera.pixels(np.array([u, 0.0]))[0])
        cv2.line(image, (x, 0), (x, h - 1), GRID, 1)
    for v in np.arange(np.floor(lo[1] / step) * step, hi[1] + step, step):
        y = round(camera.pixels(np.array([0.0, v]))[1])
        cv2.line(image, (0, y), (w - 1, y), GRID, 1)


def draw_ground(image: np.ndarray, camera: Camera, height: float = 0.0) -> None:
    """The floor line (world y = ``height``) in a front or side view."""
    y = round(camera.pixels(np.array([0.0, height]))[1])
    cv2.line(image, (0, y), (image.shape[1] - 1, y), GROUND, 2)


def shade(colour: tuple[int, int, int], side: int) -> tuple[int, int, int]:
    """The character's colour, lightened for the left side and darkened for the right."""
    c = np.asarray(colour, dtype=np.float64)
    c = c + (255 - c) * 0.45 if side > 0 else c * (0.7 if side < 0 else 1.0)
    return (int(c[0]), int(c[1]), int(c[2]))


def draw_figure(
    image: np.ndarray,
    figure: Figure,
    frame: int,
    view: View,
    camera: Camera,
    colour: tuple[int, int, int],
    thickness: int = 2,
) -> None:
    """Draw one frame of a stick figure: bones as lines, the head end as a dot."""
    px = camera.pixels(view.project(figure.points[frame]))
    ends = np.round(px[figure.segments] * 16).astype(np.int32)  # 4 fractional bits, sub-pixel lines
    for side in (-1, 0, 1):
        lines = list(ends[figure.sides == side])
        if lines:
            cv2.polylines(image, lines, False, shade(colour, side), thickness, cv2.LINE_AA, shift=4)
    root = np.round(camera.pixels(view.project(figure.root[frame])) * 16).astype(np.int32)
    cv2.circle(image, (int(root[0]), int(root[1])), 3 * 16, colour, -1, cv2.LINE_AA, shift=4)


def label(image: np.ndarray, text: str, origin: tuple[int, int], scale: float = 0.45) -> None:
    cv2.putText(image, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, TEXT, 1, cv2.LINE_AA)


def travel_views(figure: Figure) -> tuple[View, View]:
    """A side view (travel left to right) and a front view (walking at the camera) of a figure.

    The travel direction is the root's horizontal displacement over the clip; a clip that stays
    in place (under 0.3 m) is shown from the canonical sides, facing +Z. The front camera looks
    back along the travel direction, so its image right is ``-travel x up``.
    """
    d = figure.root[-1] - figure.root[0]
    d[1] = 0.0
    length = float(np.linalg.norm(d))
    if length < 0.3:
        return SIDE, FRONT
    d /= length
    up = np.array([0.0, 1.0, 0.0])
    right = np.cross(-d, up)
    as_tuple = lambda v: (float(v[0]), float(v[1]), float(v[2]))  # noqa: E731
    return View("side", as_tuple(d), (0.0, 1.0, 0.0)), View("front", as_tuple(right), (0.0, 1.0, 0.0))
