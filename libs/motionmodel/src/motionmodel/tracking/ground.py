"""Image to ground plane: homographies (a matrix or 4+ point pairs) and Tsai camera calibration.

Image points are pixels (x right, y down, (0, 0) the top-left corner) of the frames being tracked;
ground points are metres on the z = 0 plane. Both mappers here offer the same two methods,
``image_to_ground`` and ``ground_to_image``, so the tracker takes either.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import cv2
import numpy as np

from motionmodel.errors import HomographyError


class GroundMapper(Protocol):
    """Anything that maps image pixels to ground metres and back."""

    def image_to_ground(self, points: np.ndarray) -> np.ndarray: ...

    def ground_to_image(self, points: np.ndarray) -> np.ndarray: ...


def _as_points(points: np.ndarray, name: str) -> np.ndarray:
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise HomographyError(f"{name} must be an (N, 2) array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise HomographyError(f"{name} must be finite")
    return arr


def _apply(h: np.ndarray, points: np.ndarray) -> np.ndarray:
    hom = points @ h[:, :2].T + h[:, 2]
    w = hom[:, 2:3]
    with np.errstate(divide="ignore", invalid="ignore"):
        out = hom[:, :2] / w
    # Points on the horizon line (w = 0) have no image; NaN says so rather than a huge number.
    out[np.abs(w[:, 0]) < 1e-12] = np.nan
    return out


# Row and column swap: ETH's H.txt takes [row, col, 1], the image convention here is [x=col, y=row, 1].
_SWAP_XY = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Homography:
    """A plane-to-plane projective map from image pixels to ground metres.

    Attributes
    ----------
    matrix : array, shape (3, 3), with ``[X, Y, 1]^T ∝ matrix @ [x, y, 1]^T``, (x, y) pixels, (X, Y) metres.
    """

    matrix: np.ndarray

    def __post_init__(self) -> None:
        h = np.asarray(self.matrix, dtype=np.float64)
        if h.shape != (3, 3):
            raise HomographyError(f"a homography is a 3x3 matrix, got shape {h.shape}")
        if not np.all(np.isfinite(h)):
            raise HomographyError("the homography has non-finite entries")
        s = np.linalg.svd(h, compute_uv=False)
        if s[0] == 0 or s[-1] / s[0] < 1e-12:
            raise HomographyError(
                f"the homography is degenerate (singular values {s[0]:.3g} .. {s[-1]:.3g}): "
                "it maps the image onto a line or a point"
            )
        object.__setattr__(self, "matrix", h)

    @classmethod
    def from_points(
        cls, image_points: np.ndarray, ground_points: np.ndarray, *, ransac_threshold: float | None = None
    ) -> Homography:
        """Fit a homography to four or more image-to-ground point pairs with ``cv2.findHomography``.

        Parameters
        ----------
        image_points : array, shape (N, 2), pixels, N >= 4
        ground_points : array, shape (N, 2), metres
        ransac_threshold : if given, fit with RANSAC and this reprojection threshold (metres);
            otherwise least squares over all pairs.

        Raises
        ------
        HomographyError
            Fewer than four pairs, three of four points on a line, or no fit found.
        """
        img = _as_points(image_points, "image_points")
        gnd = _as_points(ground_points, "ground_points")
        if img.shape != gnd.shape:
            raise HomographyError(f"{img.shape[0]} image points but {gnd.shape[0]} ground points")
        if img.shape[0] < 4:
            raise HomographyError(f"a homography needs at least 4 point pairs, got {img.shape[0]}")
        for name, pts in (("image", img), ("ground", gnd)):
            if _max_triangle_span(pts) < 1e-9:
                raise HomographyError(f"the {name} points are (nearly) collinear: no plane-to-plane map fits")
        method = cv2.RANSAC if ransac_threshold is not None else 0
        h, _ = cv2.findHomography(img, gnd, method, ransac_threshold or 3.0)
        if h is None:
            raise HomographyError("cv2.findHomography found no homography for these points")
        return cls(h)

    @classmethod
    def from_rowcol_matrix(cls, matrix: np.ndarray) -> Homography:
        """From a matrix that takes ``[row, col, 1]`` (ETH ``H.txt``) rather than ``[x, y, 1]``."""
        return cls(np.asarray(matrix, dtype=np.float64) @ _SWAP_XY)

    def image_to_ground(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) pixels -> (N, 2) metres."""
        return _apply(self.matrix, _as_points(points, "points"))

    def ground_to_image(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) metres -> (N, 2) pixels."""
        return _apply(np.linalg.inv(self.matrix), _as_points(points, "points"))

    def scaled_image(self, factor: float) -> Homography:
        """The same map for frames resized by ``factor`` (pixel coordinates multiplied by it)."""
        return Homography(self.matrix @ np.diag([1.0 / factor, 1.0 / factor, 1.0]))


def _max_triangle_span(pts: np.ndarray) -> float:
    """The largest triangle area over point triples, relative to the squared extent (0 = all collinear)."""
    centred = pts - pts.mean(axis=0)
    extent = float(np.max(np.linalg.norm(centred, axis=1))) if len(pts) else 0.0
    if extent == 0:
        return 0.0
    # The smaller singular value of the centred cloud is zero exactly when all points lie on a line.
    s = np.linalg.svd(centred / extent, compute_uv=False)
    return float(s[-1] / math.sqrt(len(pts)))


def load_homography(
    path: str | Path, *, order: Literal["xy", "rowcol"] = "xy", image_scale: float = 1.0
) -> Homography:
    """Read a 3x3 image-to-ground homography from a text file (whitespace or commas).

    Parameters
    ----------
    path : text file with three rows of three numbers.
    order : ``"xy"`` if the matrix takes ``[x, y, 1]`` pixels; ``"rowcol"`` if it takes ``[row, col, 1]``
        (the ETH/BIWI ``H.txt`` files do, see the data notes).
    image_scale : how the tracked frames relate to the image the matrix was made for (0.5 = half size).
    """
    text = Path(path).read_text(encoding="utf-8", errors="replace").replace(",", " ")
    try:
        values = np.array([float(v) for v in text.split()], dtype=np.float64)
    except ValueError as exc:
        raise HomographyError(f"{path}: not a matrix of numbers ({exc})") from exc
    if values.size != 9:
        raise HomographyError(f"{path}: a homography file holds 9 numbers (3x3), got {values.size}")
    matrix = values.reshape(3, 3)
    try:
        h = Homography.from_rowcol_matrix(matrix) if order == "rowcol" else Homography(matrix)
    except HomographyError as exc:
        raise HomographyError(f"{path}: {exc}") from exc
    return h if image_scale == 1.0 else h.scaled_image(image_scale)


def homography_from_vsp(vsp_to_world: np.ndarray, frame_size: tuple[int, int] = (720, 576)) -> Homography:
    """Pixel homography for UCY videos, from the matrix on centred, y-up spline coordinates.

    The UCY ``.vsp`` points are ``x = col - w/2``, ``y = h/2 - row``; this composes that with the
    given vsp-to-world matrix so that the result takes ordinary ``[col, row, 1]`` pixels.
    """
    w, h = frame_size
    pixel_to_vsp = np.array([[1.0, 0.0, -w / 2.0], [0.0, -1.0, h / 2.0], [0.0, 0.0, 1.0]])
    return Homography(np.asarray(vsp_to_world, dtype=np.float64) @ pixel_to_vsp)


@dataclass(frozen=True)
class TsaiCamera:
    """A camera calibrated with Tsai's model (radial distortion ``kappa1``), the form PETS 2009 ships.

    World units are those of the calibration (PETS: millimetres); ``units_per_metre`` converts.
    ``image_scale`` is the size of the tracked frames relative to the calibrated ones (the PETS09
    mp4 is 0.625 of the 768x576 original), so methods take and return pixels of the tracked frames.
    """

    width: int
    height: int
    ncx: float
    nfx: float
    dx: float
    dy: float
    dpx: float
    dpy: float
    focal: float
    kappa1: float
    cx: float
    cy: float
    sx: float
    rotation: np.ndarray  # (3, 3), world -> camera
    translation: np.ndarray  # (3,), world units
    units_per_metre: float = 1000.0
    image_scale: float = 1.0

    def with_image_scale(self, image_scale: float) -> TsaiCamera:
        """The same camera for frames resized by ``image_scale``."""
        if not (math.isfinite(image_scale) and image_scale > 0):
            raise HomographyError(f"image_scale must be positive, got {image_scale}")
        fields = {k: getattr(self, k) for k in self.__dataclass_fields__}
        fields["image_scale"] = image_scale
        return TsaiCamera(**fields)

    def image_to_ground(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) pixels of the tracked frames -> (N, 2) metres on the z = 0 plane (NaN above the horizon)."""
        pts = _as_points(points, "points") / self.image_scale
        xd = self.dpx * (pts[:, 0] - self.cx) / self.sx
        yd = self.dpy * (pts[:, 1] - self.cy)
        factor = 1.0 + self.kappa1 * (xd * xd + yd * yd)
        rays = np.stack([xd * factor, yd * factor, np.full_like(xd, self.focal)], axis=1)
        r_t = self.rotation.T
        origin = -r_t @ self.translation  # camera centre in world units
        dirs = rays @ self.rotation  # = (R^T d) for each ray
        with np.errstate(divide="ignore", invalid="ignore"):
            s = -origin[2] / dirs[:, 2]
        world = origin[None, :] + s[:, None] * dirs
        world[(s <= 0) | ~np.isfinite(s)] = np.nan
        return world[:, :2] / self.units_per_metre

    def world_to_image(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) world points in metres -> (N, 2) pixels of the tracked frames."""
        pw = np.asarray(points, dtype=np.float64).reshape(-1, 3) * self.units_per_metre
        pc = pw @ self.rotation.T + self.translation
        with np.errstate(divide="ignore", invalid="ignore"):
            xu = self.focal * pc[:, 0] / pc[:, 2]
            yu = self.focal * pc[:, 1] / pc[:, 2]
        xd, yd = _undistorted_to_distorted(xu, yu, self.kappa1)
        xf = self.sx * xd / self.dpx + self.cx
        yf = yd / self.dpy + self.cy
        out = np.stack([xf, yf], axis=1) * self.image_scale
        out[pc[:, 2] <= 0] = np.nan
        return out

    def ground_to_image(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) metres on the ground -> (N, 2) pixels of the tracked frames."""
        pts = _as_points(points, "points")
        return self.world_to_image(np.concatenate([pts, np.zeros((len(pts), 1))], axis=1))

    def homography(self, *, grid: int = 5) -> Homography:
        """The homography through ``grid x grid`` image points over the frame (distortion neglected)."""
        w, h = self.width * self.image_scale, self.height * self.image_scale
        xs, ys = np.meshgrid(np.linspace(0.1 * w, 0.9 * w, grid), np.linspace(0.35 * h, 0.95 * h, grid))
        img = np.stack([xs.ravel(), ys.ravel()], axis=1)
        gnd = self.image_to_ground(img)
        ok = np.all(np.isfinite(gnd), axis=1)
        return Homography.from_points(img[ok], gnd[ok])


def _undistorted_to_distorted(xu: np.ndarray, yu: np.ndarray, kappa1: float) -> tuple[np.ndarray, np.ndarray]:
    """Invert ``Xu = Xd (1 + kappa1 r_d^2)`` for the distorted sensor point, by Newton on r_d."""
    ru = np.hypot(xu, yu)
    if kappa1 == 0:
        return xu, yu
    rd = ru.copy()
    for _ in range(20):
        f = rd + kappa1 * rd**3 - ru
        rd = rd - f / (1.0 + 3.0 * kappa1 * rd**2)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(ru > 0, rd / ru, 1.0)
    return xu * ratio, yu * ratio


def _rotation_from_tsai(rx: float, ry: float, rz: float) -> np.ndarray:
    """Tsai's world-to-camera rotation from its three angles (radians), as in Willson's reference code."""
    sa, ca = math.sin(rx), math.cos(rx)
    sb, cb = math.sin(ry), math.cos(ry)
    sg, cg = math.sin(rz), math.cos(rz)
    return np.array(
        [
            [cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb],
            [cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa],
            [-sb, cb * sa, ca * cb],
        ]
    )


def read_tsai_calibration(
    path: str | Path, *, image_scale: float = 1.0, units_per_metre: float = 1000.0
) -> TsaiCamera:
    """Read a Tsai calibration XML (``<Camera><Geometry/><Intrinsic/><Extrinsic/></Camera>``, PETS 2009).

    Parameters
    ----------
    path : the XML file, e.g. PETS09 ``View_001.xml``.
    image_scale : size of the tracked frames relative to the calibrated ``Geometry`` size
        (0.625 for the 480x360 PETS09-S2L1 mp4 against the 768x576 original).
    units_per_metre : world units per metre (PETS: millimetres, 1000).
    """
    source = str(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise HomographyError(f"{source}: not XML ({exc})") from exc
    parts = {}
    for tag in ("Geometry", "Intrinsic", "Extrinsic"):
        node = root.find(tag)
        if node is None:
            raise HomographyError(f"{source}: no <{tag}> element in the calibration")
        parts[tag] = node.attrib

    def num(tag: str, key: str) -> float:
        value = parts[tag].get(key)
        if value is None:
            raise HomographyError(f"{source}: <{tag}> has no attribute {key!r}")
        try:
            out = float(value)
        except ValueError:
            raise HomographyError(f"{source}: <{tag} {key}={value!r}> is not a number") from None
        if not math.isfinite(out):
            raise HomographyError(f"{source}: <{tag} {key}> is not finite")
        return out

    cam = TsaiCamera(
        width=int(num("Geometry", "width")),
        height=int(num("Geometry", "height")),
        ncx=num("Geometry", "ncx"),
        nfx=num("Geometry", "nfx"),
        dx=num("Geometry", "dx"),
        dy=num("Geometry", "dy"),
        dpx=num("Geometry", "dpx"),
        dpy=num("Geometry", "dpy"),
        focal=num("Intrinsic", "focal"),
        kappa1=num("Intrinsic", "kappa1"),
        cx=num("Intrinsic", "cx"),
        cy=num("Intrinsic", "cy"),
        sx=num("Intrinsic", "sx"),
        rotation=_rotation_from_tsai(num("Extrinsic", "rx"), num("Extrinsic", "ry"), num("Extrinsic", "rz")),
        translation=np.array([num("Extrinsic", "tx"), num("Extrinsic", "ty"), num("Extrinsic", "tz")]),
        units_per_metre=units_per_metre,
    )
    if cam.focal <= 0 or cam.dpx <= 0 or cam.dpy <= 0 or cam.sx <= 0:
        raise HomographyError(f"{source}: focal, dpx, dpy and sx must be positive")
    return cam.with_image_scale(image_scale) if image_scale != 1.0 else cam


def load_ground_mapper(
    path: str | Path, *, image_scale: float = 1.0, order: Literal["xy", "rowcol"] = "xy"
) -> Homography | TsaiCamera:
    """A homography text file or a Tsai calibration XML, chosen by the file's suffix."""
    if Path(path).suffix.lower() == ".xml":
        return read_tsai_calibration(path, image_scale=image_scale)
    return load_homography(path, order=order, image_scale=image_scale)
