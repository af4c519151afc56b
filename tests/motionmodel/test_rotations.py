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


@pytest.mark.parametrize("order", ORDERS)
def test_quats_from_euler_is_the_sine_cosine_product_sign_included(order: str) -> None:
    """Beyond +-180 degrees too: the tan form negates back where the cosines' product is
    negative, so the quaternion is q_i(a) q_j(b) q_k(c) itself, not just the same rotation."""
    angles = np.random.default_rng(6).uniform(-720, 720, (2000, 3))
    angles[:4] = [[180, 0, 0], [0, -180, 90], [540, 180, -180], [90, 90, 90]]
    half = np.radians(angles) / 2
    product = np.zeros((len(angles), 4))
    product[:, 3] = 1.0
    for n, axis in enumerate(order):
        q = np.zeros((len(angles), 4))
        q[:, "XYZ".index(axis)] = np.sin(half[:, n])
        q[:, 3] = np.cos(half[:, n])
        product = rot.quat_multiply(product, q)
    np.testing.assert_allclose(rot.quats_from_euler(angles, order), product, atol=1e-12)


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
@pytest.mark.parametrize("shape", [(400, 6, 3), (300, 3), (1, 4, 3), (50, 2, 3, 3)])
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


def test_strided_and_radian_angles_convert_like_contiguous_degrees() -> None:
    """The reader passes a strided view of the MOTION values; radians take the same path."""
    values = np.random.default_rng(5).uniform(-400, 400, (30, 20))
    view = np.lib.stride_tricks.as_strided(values[:, 2:], shape=(30, 3, 3), strides=(160, 48, 8))
    expected = rot.quats_from_euler(np.ascontiguousarray(view), "YXZ")
    np.testing.assert_array_equal(rot.quats_from_euler(view, "YXZ"), expected)
    np.testing.assert_allclose(
        rot.quats_from_euler(np.radians(view), "YXZ", degrees=False), expected, atol=1e-15
    )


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


def _scipy_euler(quats: np.ndarray, order: str) -> np.ndarray:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # gimbal lock
        flat = Rotation.from_quat(quats.reshape(-1, 4)).as_euler(order, degrees=True)
    return flat.reshape(*quats.shape[:-1], 3)


@pytest.mark.parametrize("order", [*ORDERS, "ZXZ", "XYX", "YZY"])
def test_euler_from_quats_equals_scipy(order: str) -> None:
    """Random rotations, unnormalised, and the singular ones (second angle 0, +-90 or 180, a
    first angle of exactly 180), where scipy zeroes the third angle: within 1e-9 degrees."""
    rng = np.random.default_rng(4)
    quats = rng.normal(size=(300, 5, 4))
    singular = [[10, 90, 0], [20, -90, 5], [0, 0, 0], [180, 0, 0], [30, 180, 40], [-180, 45, 180]]
    quats[0, :] = Rotation.from_euler(order, singular[:5], degrees=True).as_quat()
    quats[1, :] = Rotation.from_euler(order, singular[1:], degrees=True).as_quat()
    np.testing.assert_allclose(
        rot.euler_from_quats(quats, order), _scipy_euler(quats, order), rtol=0, atol=1e-9
    )
    np.testing.assert_allclose(
        rot.euler_from_quats(quats[7, 2], order), _scipy_euler(quats[7, 2], order), atol=1e-9
    )
    assert rot.euler_from_quats(np.zeros((0, 3, 4)), order).shape == (0, 3, 3)


def _continuous_euler_arrays(quats: np.ndarray, order: str) -> np.ndarray:
    """The BVH writer's branch choice as it was written with array operations (before the
    compiled pass): the reference the kernel must agree with."""

    def wrap(angles: np.ndarray) -> np.ndarray:
        return (angles + 180.0) % 360.0 - 180.0

    e = _scipy_euler(quats, order)
    if len(e) < 2:
        return e
    alt = wrap(np.stack([e[..., 0] + 180.0, 180.0 - e[..., 1], e[..., 2] + 180.0], axis=-1))
    stay = np.abs(wrap(e[1:] - e[:-1])).sum(axis=-1)
    cross = np.abs(wrap(alt[1:] - e[:-1])).sum(axis=-1)
    switches = np.logical_xor.accumulate(cross + 1e-9 < stay, axis=0)
    branch = np.concatenate([np.zeros_like(switches[:1]), switches], axis=0)
    return np.where(branch[..., None], alt, e)


@pytest.mark.parametrize("order", ORDERS)
def test_continuous_euler_chooses_the_branches_the_array_version_chose(order: str) -> None:
    """A smooth path through gimbal lock and past +-180 (where the branch switches), and a
    random walk: the same angles, float for float."""
    rng = np.random.default_rng(5)
    t = np.linspace(0, 1, 400)[:, None]
    path = np.concatenate([200 * t - 100, 190 * t - 95, 400 * t], axis=1)
    smooth = Rotation.from_euler(order, path, degrees=True).as_quat()[:, None]
    walk = Rotation.from_rotvec(np.cumsum(rng.normal(scale=0.3, size=(400, 4, 3)), axis=0).reshape(-1, 3))
    quats = np.concatenate([smooth, walk.as_quat().reshape(400, 4, 4)], axis=1)
    ours = rot.euler_from_quats(quats, order, continuous=True)
    reference = _continuous_euler_arrays(quats, order)
    np.testing.assert_array_equal(ours, reference)
    assert not np.array_equal(ours, _scipy_euler(quats, order))  # some frames took the other branch
