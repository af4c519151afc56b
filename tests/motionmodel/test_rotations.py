"""Closed-form rotation conversions agree with scipy's Rotation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from motionmodel.core import rotations as rot

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


@pytest.mark.parametrize("order", ORDERS)
def test_quats_from_euler_matches_scipy_intrinsic(order: str) -> None:
    angles = np.random.default_rng(1).uniform(-180, 180, (500, 3))
    ours = rot.quats_from_euler(angles, order)
    ref = Rotation.from_euler(order, angles, degrees=True).as_quat()
    sign = np.sign(np.sum(ours * ref, axis=-1))[:, None]
    np.testing.assert_allclose(ours, sign * ref, atol=1e-12)


def test_expmap_round_trip_and_matrices() -> None:
    q = Rotation.random(300, random_state=2).as_quat()
    back = rot.quats_from_expmap(rot.expmap_from_quats(q))
    np.testing.assert_allclose(np.abs(np.sum(back * q, axis=-1)), 1.0, atol=1e-12)
    np.testing.assert_allclose(rot.matrices_from_quats(q), Rotation.from_quat(q).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(rot.expmap_from_quats(q), Rotation.from_quat(q).as_rotvec(), atol=1e-10)


def test_make_continuous_removes_sign_flips_only() -> None:
    q = Rotation.random(50, random_state=3).as_quat()
    q = rot.make_continuous(q)
    flipped = q.copy()
    flipped[10:20] *= -1
    fixed = rot.make_continuous(flipped)
    np.testing.assert_allclose(fixed, q, atol=0)
    assert np.all(np.sum(fixed[1:] * fixed[:-1], axis=-1) >= 0)


@pytest.mark.parametrize("block", [1, 7, 8192])
@pytest.mark.parametrize("shape", [(400, 6, 3), (300, 3), (1, 4, 3)])
def test_block_by_block_conversion_and_continuity_equal_the_whole_array_ones(
    monkeypatch: pytest.MonkeyPatch, block: int, shape: tuple[int, ...]
) -> None:
    """Blocks (of a few rotations here, to cross many boundaries) change nothing: not the
    quaternions, and not the continuity, which carries its parity from block to block."""
    # A random walk of angles: unwrapped beyond 180 degrees, with sign flips to remove.
    angles = np.cumsum(np.random.default_rng(4).normal(0, 100, shape), axis=0)
    whole = rot.quats_from_euler(angles, "ZXY")
    continuous = rot.make_continuous(whole, axis=0)
    assert not np.array_equal(whole, continuous) or shape[0] == 1
    monkeypatch.setattr(rot, "_BLOCK_ROTATIONS", block)
    np.testing.assert_array_equal(rot.quats_from_euler(angles, "ZXY"), whole)
    np.testing.assert_array_equal(rot.quats_from_euler(angles, "ZXY", continuous=True), continuous)


def test_slerp_endpoints_and_midpoint() -> None:
    a = Rotation.from_euler("y", 0, degrees=True).as_quat()
    b = Rotation.from_euler("y", 90, degrees=True).as_quat()
    np.testing.assert_allclose(rot.quat_slerp(a, b, 0.0), a, atol=1e-12)
    np.testing.assert_allclose(rot.quat_slerp(a, b, 1.0), b, atol=1e-12)
    mid = rot.quat_slerp(a, b, 0.5)
    np.testing.assert_allclose(Rotation.from_quat(mid).as_euler("YXZ", degrees=True)[0], 45.0, atol=1e-9)


def test_heading_of_yaw_rotations() -> None:
    angles = np.linspace(-3.0, 3.0, 13)
    np.testing.assert_allclose(rot.heading_angles(rot.quats_about_y(angles)), angles, atol=1e-12)
