"""Image-to-ground mapping: homographies (matrices, point pairs, ETH/UCY files) and PETS Tsai calibration."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.errors import HomographyError
from motionmodel.io.trajectories import read_eth_obsmat, read_mot, read_ucy_vsp
from motionmodel.tracking.boxes import feet_points
from motionmodel.tracking.ground import (
    Homography,
    homography_from_vsp,
    load_homography,
    read_tsai_calibration,
)


def test_from_four_points_is_exact_and_inverts() -> None:
    img = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 50.0], [0.0, 50.0]])
    gnd = np.array([[0.0, 10.0], [4.0, 10.0], [3.0, 2.0], [1.0, 2.0]])
    h = Homography.from_points(img, gnd)
    np.testing.assert_allclose(h.image_to_ground(img), gnd, atol=1e-9)
    np.testing.assert_allclose(h.ground_to_image(gnd), img, atol=1e-7)
    mid = h.image_to_ground(np.array([[50.0, 25.0]]))
    assert np.all(np.isfinite(mid))


def test_degenerate_inputs_raise() -> None:
    with pytest.raises(HomographyError, match="at least 4"):
        Homography.from_points(np.zeros((3, 2)), np.zeros((3, 2)))
    line = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    with pytest.raises(HomographyError, match="collinear"):
        Homography.from_points(line, np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    with pytest.raises(HomographyError, match="degenerate"):
        Homography(np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]))
    with pytest.raises(HomographyError, match="3x3"):
        Homography(np.eye(2))
    with pytest.raises(HomographyError, match="non-finite"):
        Homography(np.array([[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]]))


def test_homography_files(tmp_path: Path) -> None:
    bad = tmp_path / "H.txt"
    bad.write_text("1 0 0\n0 1 0\n")
    with pytest.raises(HomographyError, match="9 numbers"):
        load_homography(bad)
    bad.write_text("1 0 0\n0 x 0\n0 0 1\n")
    with pytest.raises(HomographyError, match="not a matrix"):
        load_homography(bad)
    bad.write_text("0 0 0\n0 0 0\n0 0 0\n")
    with pytest.raises(HomographyError, match="degenerate"):
        load_homography(bad)


def _on_free_ground(h: Homography, world: np.ndarray, obstacle_map: np.ndarray) -> float:
    """Fraction of world points that land inside the image on a pixel the obstacle map marks walkable."""
    px = np.round(h.ground_to_image(world)).astype(int)
    rows, cols = obstacle_map.shape
    inside = (px[:, 0] >= 0) & (px[:, 0] < cols) & (px[:, 1] >= 0) & (px[:, 1] < rows)
    free = np.zeros(len(px), dtype=bool)
    free[inside] = obstacle_map[px[inside, 1], px[inside, 0]] < 128
    return float(free.mean())


@pytest.mark.parametrize("scene", ["eth", "hotel"])
def test_eth_homography_maps_annotations_onto_walkable_ground(crowd_dir: Path, scene: str) -> None:
    """The (row, col) quirk: read with order="rowcol", the annotated people stand on free ground."""
    import cv2

    base = crowd_dir / "trajectories" / scene
    h = load_homography(base / "H.txt", order="rowcol")
    obstacles = cv2.imread(str(base / "map.png"), cv2.IMREAD_GRAYSCALE)
    assert obstacles is not None
    world = np.concatenate([t.ground for t in read_eth_obsmat(base / "obsmat.txt") if t.ground is not None])
    right = _on_free_ground(h, world, obstacles)
    wrong = _on_free_ground(load_homography(base / "H.txt", order="xy"), world, obstacles)
    assert right > 0.99
    assert right > wrong
    np.testing.assert_allclose(h.image_to_ground(h.ground_to_image(world)), world, atol=1e-6)


def test_ucy_pixel_homography_matches_the_spline_world_coordinates(crowd_dir: Path) -> None:
    traj = crowd_dir / "trajectories"
    vsp_h = np.loadtxt(traj / "H_ucy_vsp_to_world.txt")
    tracks = read_ucy_vsp(traj / "zara01" / "annotation.vsp", vsp_to_world=vsp_h)
    h = homography_from_vsp(vsp_h)
    t = tracks[0]
    assert t.image is not None and t.ground is not None
    np.testing.assert_allclose(h.image_to_ground(t.image), t.ground, atol=1e-9)


def test_pets_tsai_calibration_reproduces_the_ground_truth_world_points(crowd_dir: Path) -> None:
    """S3MF1's GT gives world mm for some boxes: our back-projection of their feet hits them to the mm."""
    base = crowd_dir / "video" / "PETS09-S3MF1"
    cam = read_tsai_calibration(base / "View_001.xml")
    gt = read_mot(base / "gt" / "gt.txt")
    sel = gt.ids == 1
    feet = feet_points(gt.boxes[sel])
    world_mm = cam.image_to_ground(feet) * 1000.0
    # Frame 1's feet give frame 1's world point exactly.
    np.testing.assert_allclose(world_mm[0], gt.extra[sel][0, :2], atol=2.0)
    # Projecting back gives the pixels again.
    np.testing.assert_allclose(cam.ground_to_image(world_mm / 1000.0), feet, atol=1e-6)


def test_pets_calibration_at_the_mp4_scale(crowd_dir: Path) -> None:
    xml = crowd_dir / "video" / "PETS09-S2L1" / "annotations" / "View_001.xml"
    full = read_tsai_calibration(xml)
    small = read_tsai_calibration(xml, image_scale=0.625)
    px = np.array([[400.0, 400.0], [200.0, 300.0]])
    np.testing.assert_allclose(small.image_to_ground(px * 0.625), full.image_to_ground(px), atol=1e-9)
    # A 1.75 m person stands upright (head above the feet) and about 100 px tall near the bottom.
    head = small.world_to_image(np.array([[*small.image_to_ground(np.array([[240.0, 300.0]]))[0], 1.75]]))
    assert 40 < 300.0 - head[0, 1] < 120
    # The calibration's homography agrees with the full model to centimetres over the ground.
    h = small.homography()
    pts = np.array([[100.0, 200.0], [240.0, 250.0], [400.0, 330.0]])
    np.testing.assert_allclose(h.image_to_ground(pts), small.image_to_ground(pts), atol=0.15)


def test_tsai_file_errors(tmp_path: Path) -> None:
    bad = tmp_path / "cam.xml"
    bad.write_text("<Camera><Geometry width='768'/></Camera>")
    with pytest.raises(HomographyError, match="Intrinsic"):
        read_tsai_calibration(bad)
    bad.write_text("not xml <")
    with pytest.raises(HomographyError, match="not XML"):
        read_tsai_calibration(bad)
