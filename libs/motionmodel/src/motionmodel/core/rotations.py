"""Rotation conversions on whole arrays of frames.

Quaternions are (x, y, z, w), scipy's order. scipy's ``Rotation`` is the reference for
correctness; the closed forms here exist because converting a whole clip through ``Rotation``
costs ten times more (see MEASURED.md), and they are tested against it.
"""

from __future__ import annotations

import math

import numpy as np

_AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}


def _axis_quats(axis: str, angles: np.ndarray) -> np.ndarray:
    half = 0.5 * angles
    q = np.zeros((*angles.shape, 4))
    q[..., _AXIS_INDEX[axis]] = np.sin(half)
    q[..., 3] = np.cos(half)
    return q


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` (apply b, then a), broadcasting over leading axes."""
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = aw * bx + ax * bw + ay * bz - az * by
    out[..., 1] = aw * by - ax * bz + ay * bw + az * bx
    out[..., 2] = aw * bz + ax * by - ay * bx + az * bw
    out[..., 3] = aw * bw - ax * bx - ay * by - az * bz
    return out


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    """Inverse of unit quaternions."""
    out = q.copy()
    out[..., :3] *= -1.0
    return out


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate vectors ``v (..., 3)`` by unit quaternions ``q (..., 4)``."""
    qv = q[..., :3]
    t = 2.0 * np.cross(qv, v)
    return v + q[..., 3:4] * t + np.cross(qv, t)


def quat_normalize(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


_EVEN_ORDERS = frozenset({"XYZ", "YZX", "ZXY"})


def quats_from_euler(
    angles: np.ndarray, order: str, *, degrees: bool = True, continuous: bool = False
) -> np.ndarray:
    """Intrinsic Euler angles to quaternions, as BVH channels compose them.

    Parameters
    ----------
    angles : array, shape (..., 3), one angle per letter of ``order``, in that order
    order : three distinct letters of XYZ, e.g. "ZXY": rotate about Z, then the new X, then
        the new Y (equal to scipy's upper-case ``from_euler(order, ...)``)
    continuous : also make the result continuous along the first axis (time), as
        ``make_continuous(q, axis=0)`` would, in the same pass

    Returns
    -------
    array, shape (..., 4), unit quaternions (x, y, z, w)

    Notes
    -----
    The closed form of q_i(a) q_j(b) q_k(c), with e = +1 for the cyclic orders and -1 for the
    others, divided through by cos(a/2) cos(b/2) cos(c/2): with t = tan(half angle) it is
    (ta + e tb tc, tb - e ta tc, tc + e ta tb, 1 - e ta tb tc) / sqrt((1+ta^2)(1+tb^2)(1+tc^2)).
    One ``tan`` per angle replaces a ``sin`` and a ``cos``: numpy vectorises float64 ``tan``
    (SIMD) but not ``sin``/``cos``, and the rest (products, the norm, signs, continuity) is
    one compiled pass (core/kernels.py) instead of twenty array operations. tan stays finite
    at a half angle of +-90 degrees (pi/2 is not exact in floating point), so there is no
    singular case. The division flips the sign wherever an odd number of the cosines is
    negative (an angle beyond +-180 degrees); those quaternions are negated back, so the
    result equals the sine/cosine product (and scipy) to rounding, sign included.
    """
    a = np.asarray(angles, dtype=np.float64)
    if a.ndim == 1:  # one rotation: the in-place steps below need arrays, not scalars
        return quats_from_euler(a[None], order, degrees=degrees)[0]
    out = np.empty((*a.shape[:-1], 4))
    if a.size == 0:
        return out
    from motionmodel.core import kernels  # numba's import costs a second: only callers pay it

    blocks_of = a.reshape(a.shape[0], -1, 3)
    into = out.reshape(a.shape[0], -1, 4)
    axes = np.array([_AXIS_INDEX[axis] for axis in order.upper()], dtype=np.int64)
    even = order.upper() in _EVEN_ORDERS
    # numpy's vectorised tan, then one compiled pass for the rest, block by block so that
    # the two temporaries stay in cache: 0.34 ms instead of 0.91 for the 20,800 rotations
    # of an iClone clip, all in numpy.
    rows = max(1, _BLOCK_ROTATIONS // blocks_of.shape[1])
    half = np.empty((min(rows, len(a)), *blocks_of.shape[1:]))
    tangents = np.empty_like(half)
    for start in range(0, len(a), rows):
        n = min(rows, len(a) - start)
        np.multiply(blocks_of[start : start + n], np.pi / 360.0 if degrees else 0.5, out=half[:n])
        np.tan(half[:n], out=tangents[:n])
        kernels.quats_from_tangents(half[:n], tangents[:n], axes, even, continuous, into, start)
    return out


# Rotations per block: ~8,000 keep the half angles and their tangents (0.4 MB) in cache.
_BLOCK_ROTATIONS = 8192


def euler_from_quats(
    quats: np.ndarray, order: str, *, degrees: bool = True, continuous: bool = False
) -> np.ndarray:
    """Quaternions (T, ..., 4) to intrinsic Euler angles (T, ..., 3) in ``order``: scipy's
    convention and ranges ([-180, 180), the third angle zero at gimbal lock), equal to
    ``Rotation.as_euler`` to 1e-9 degrees, in one compiled pass (a third of scipy's time
    with its argument checks, for a synthesised clip's 3,000 rotations).

    ``continuous``: each rotation's other solution (a + 180, 180 - b, c + 180), wrapped,
    wherever it is nearer the previous frame along the first axis: the branch a BVH writer
    wants (see ``bvh._continuous_euler``).
    """
    from motionmodel.core import kernels  # numba's import costs a second: only callers pay it

    upper = order.upper()
    if len(upper) != 3 or any(c not in "XYZ" for c in upper) or upper[0] == upper[1] or upper[1] == upper[2]:
        raise ValueError(f"order must be three of X, Y, Z without an axis twice in a row, got {order!r}")
    i, j, k = ("XYZ".index(c) for c in reversed(upper))  # intrinsic = extrinsic reversed
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = float((i - j) * (j - k) * (k - i) // 2)
    lead = quats.shape[:-1] if quats.ndim > 1 else (1,)
    flat = np.ascontiguousarray(quats, dtype=np.float64).reshape(lead[0], math.prod(lead[1:]), 4)
    out = np.empty((*flat.shape[:2], 3))
    kernels.euler_from_quats(flat, np.array([i, j, k], dtype=np.int64), symmetric, sign, continuous, out)
    e = out.reshape(*quats.shape[:-1], 3)
    return e if degrees else np.deg2rad(e)


def make_continuous(quats: np.ndarray, axis: int = 0, *, inplace: bool = False) -> np.ndarray:
    """Flip q to -q wherever its dot product with the previous frame is negative.

    ``axis`` is the time axis. Returns a new array (or ``quats`` itself when ``inplace``);
    the rotations are unchanged.
    """
    q = quats if inplace else np.array(quats, dtype=np.float64, copy=True)
    q = np.moveaxis(q, axis, 0)
    if len(q) > 1:
        negative = np.einsum("...i,...i->...", q[1:], q[:-1]) < 0
        if negative.any():
            # The parity of the flips so far decides each frame's final sign.
            odd = np.logical_xor.accumulate(negative, axis=0)
            q[1:][odd] *= -1.0
    return np.moveaxis(q, 0, axis)


def expmap_from_quats(quats: np.ndarray) -> np.ndarray:
    """Log map: unit quaternions (..., 4) to rotation vectors (..., 3), angle in [0, pi]."""
    q = np.where(quats[..., 3:4] < 0, -quats, quats)
    v = q[..., :3]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 3])
    scale = np.where(s > 1e-12, angle / np.maximum(s, 1e-300), 2.0)
    return v * scale[..., None]


def quats_from_expmap(vectors: np.ndarray) -> np.ndarray:
    """Exp map: rotation vectors (..., 3) to unit quaternions (..., 4)."""
    angle = np.linalg.norm(vectors, axis=-1)
    half = 0.5 * angle
    # sin(half)/angle -> 0.5 as angle -> 0
    k = np.where(angle > 1e-12, np.sin(half) / np.maximum(angle, 1e-300), 0.5 - angle**2 / 48.0)
    q = np.empty((*vectors.shape[:-1], 4))
    q[..., :3] = vectors * k[..., None]
    q[..., 3] = np.cos(half)
    return q


def matrices_from_quats(quats: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4) to rotation matrices (..., 3, 3)."""
    x, y, z, w = quats[..., 0], quats[..., 1], quats[..., 2], quats[..., 3]
    m = np.empty((*quats.shape[:-1], 3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - z * w)
    m[..., 0, 2] = 2 * (x * z + y * w)
    m[..., 1, 0] = 2 * (x * y + z * w)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - x * w)
    m[..., 2, 0] = 2 * (x * z - y * w)
    m[..., 2, 1] = 2 * (y * z + x * w)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def quats_from_matrices(matrices: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) to unit quaternions (..., 4)."""
    from scipy.spatial.transform import Rotation

    flat = matrices.reshape(-1, 3, 3)
    return Rotation.from_matrix(flat).as_quat().reshape(*matrices.shape[:-2], 4)


def quat_slerp(a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
    """Spherical interpolation between unit quaternions, the short way round.

    ``t`` broadcasts against the leading axes of ``a`` and ``b`` (0 gives a, 1 gives b).
    """
    t = np.asarray(t, dtype=np.float64)
    dot = np.sum(a * b, axis=-1)
    b = np.where(dot[..., None] < 0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin_theta = np.sin(theta)
    small = sin_theta < 1e-6
    safe = np.where(small, 1.0, sin_theta)
    wa = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / safe)
    wb = np.where(small, t, np.sin(t * theta) / safe)
    return quat_normalize(wa[..., None] * a + wb[..., None] * b)


def heading_angles(quats: np.ndarray, forward: np.ndarray | None = None) -> np.ndarray:
    """Yaw about +Y (radians) of the direction ``forward`` (default +Z) rotated by ``quats``.

    0 faces +Z, pi/2 faces +X.
    """
    f = np.array([0.0, 0.0, 1.0]) if forward is None else np.asarray(forward, dtype=np.float64)
    d = quat_rotate(quats, np.broadcast_to(f, (*quats.shape[:-1], 3)))
    return np.arctan2(d[..., 0], d[..., 2])


def quats_about_axis(axis: str, angles: np.ndarray, *, degrees: bool = False) -> np.ndarray:
    """Rotations about the coordinate axis ``axis`` ("X", "Y" or "Z") by ``angles``."""
    a = np.radians(angles) if degrees else np.asarray(angles, dtype=np.float64)
    return _axis_quats(axis.upper(), a)


def quats_about_y(angles: np.ndarray) -> np.ndarray:
    """Rotations about +Y by ``angles`` (radians)."""
    return _axis_quats("Y", np.asarray(angles, dtype=np.float64))
