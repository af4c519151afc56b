"""Compiled loops (numba): forward kinematics, and the Euler conversion after its tangents.

Forward kinematics is a walk down the hierarchy that numpy can only batch by depth: forty
array operations a depth, each streaming every frame through memory. Written as the loop it
is (each frame, each joint after its parent) and compiled, it keeps one frame's world
rotations in cache: 1.4 ms instead of 8-12 for CMU 01_01 (2752 frames x 31 joints) on a
loaded machine, 0.25 ms instead of 1.65 for a 100-joint iClone clip, and 11 microseconds for
the eight frames the BVH reader probes (numpy's call overhead alone was ten times that).
The Euler conversion keeps numpy's vectorised ``tan`` (a compiled loop calling libm's
scalar ``tan`` was no faster) and compiles the rest: products, norm, signs and continuity in
one pass instead of twenty array operations (0.5 ms instead of 1.0 for 20,800 rotations).

The kernels compile on first use and are cached on disk (``cache=True``: numba writes beside
this file, in the user's cache directory where that is read-only, or under
``NUMBA_CACHE_DIR`` when it is set), so a machine pays the compile, about two seconds,
once. :func:`warm_up` compiles ahead, for services that should not pay it on their first
request. Tested against an independent matrix chain and scipy
(tests/motionmodel/io/test_bvh.py, tests/motionmodel/test_rotations.py).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, fastmath={"nsz", "contract"})
def quats_from_tangents(
    half: np.ndarray,
    tangents: np.ndarray,
    axes: np.ndarray,
    even: bool,
    continuous: bool,
    out: np.ndarray,
    start: int,
) -> None:  # pragma: no cover - compiled; exercised through rotations.quats_from_euler
    """Unit quaternions from Euler half angles (A, B, 3) and their tangents, into
    ``out[start : start + A]`` (x y z w).

    The closed form of q_i(a) q_j(b) q_k(c) divided through by the half-angle cosines (see
    rotations.quats_from_euler), negated back where the cosines' product is negative, so the
    result is the sine/cosine product itself. With ``continuous``, each quaternion along the
    first axis is negated where it points away from the one before it in ``out`` (the previous
    block's last row for the first, so blocks chain).
    """
    e = 1.0 if even else -1.0
    i, j, k = axes[0], axes[1], axes[2]
    limit = 0.5 * np.pi
    for a in range(half.shape[0]):
        row = start + a
        for b in range(half.shape[1]):
            ta, tb, tc = tangents[a, b, 0], tangents[a, b, 1], tangents[a, b, 2]
            inv = 1.0 / np.sqrt((1.0 + ta * ta) * (1.0 + tb * tb) * (1.0 + tc * tc))
            ha, hb, hc = half[a, b, 0], half[a, b, 1], half[a, b, 2]
            if abs(ha) > limit or abs(hb) > limit or abs(hc) > limit:
                negative = (
                    (abs(ha) > limit and np.cos(ha) < 0.0)
                    ^ (abs(hb) > limit and np.cos(hb) < 0.0)
                    ^ (abs(hc) > limit and np.cos(hc) < 0.0)
                )
                if negative:
                    inv = -inv
            x = (ta + e * tb * tc) * inv
            y = (tb - e * ta * tc) * inv
            z = (tc + e * ta * tb) * inv
            w = (1.0 - e * ta * tb * tc) * inv
            if continuous and row > 0:
                dot = x * out[row - 1, b, i] + y * out[row - 1, b, j]
                dot += z * out[row - 1, b, k] + w * out[row - 1, b, 3]
                if dot < 0.0:
                    x, y, z, w = -x, -y, -z, -w
            out[row, b, i] = x
            out[row, b, j] = y
            out[row, b, k] = z
            out[row, b, 3] = w


@njit(cache=True)
def forward_kinematics(
    parents: np.ndarray,
    rest: np.ndarray,
    moving: np.ndarray,
    translations: np.ndarray,
    rotations: np.ndarray,
    positions: np.ndarray,
    orientations: np.ndarray,
) -> None:  # pragma: no cover - compiled; exercised through kinematics
    """World positions (T, J, 3) and, when ``orientations`` is (T, J, 4), world rotations.

    Parameters
    ----------
    parents : (J,) int64, every parent before its child, -1 for the root
    rest : (J, 3) each joint's translation in its parent when it does not move
    moving : (J,) int64, -1 for a joint at rest, else its row in ``translations``
    translations : (M, T, 3) the moving joints' translations per frame (the root's, the
        Bandai Hips')
    rotations : (T, J, 4) local unit quaternions x y z w
    orientations : (T, J, 4) to fill, or (1, J, 4) scratch when only positions are wanted
    """
    n_frames, n_joints = rotations.shape[0], rotations.shape[1]
    keep = orientations.shape[0] == n_frames
    for t in range(n_frames):
        world = orientations[t if keep else 0]
        for j in range(n_joints):
            qx, qy, qz, qw = rotations[t, j, 0], rotations[t, j, 1], rotations[t, j, 2], rotations[t, j, 3]
            m = moving[j]
            if m >= 0:
                vx, vy, vz = translations[m, t, 0], translations[m, t, 1], translations[m, t, 2]
            else:
                vx, vy, vz = rest[j, 0], rest[j, 1], rest[j, 2]
            p = parents[j]
            if p < 0:
                positions[t, j, 0] = vx
                positions[t, j, 1] = vy
                positions[t, j, 2] = vz
                world[j, 0], world[j, 1], world[j, 2], world[j, 3] = qx, qy, qz, qw
                continue
            ax, ay, az, aw = world[p, 0], world[p, 1], world[p, 2], world[p, 3]
            # v rotated by the parent: v + w t + a x t, with t = 2 a x v.
            tx = 2.0 * (ay * vz - az * vy)
            ty = 2.0 * (az * vx - ax * vz)
            tz = 2.0 * (ax * vy - ay * vx)
            positions[t, j, 0] = positions[t, p, 0] + vx + aw * tx + ay * tz - az * ty
            positions[t, j, 1] = positions[t, p, 1] + vy + aw * ty + az * tx - ax * tz
            positions[t, j, 2] = positions[t, p, 2] + vz + aw * tz + ax * ty - ay * tx
            world[j, 0] = aw * qx + ax * qw + ay * qz - az * qy
            world[j, 1] = aw * qy - ax * qz + ay * qw + az * qx
            world[j, 2] = aw * qz + ax * qy - ay * qx + az * qw
            world[j, 3] = aw * qw - ax * qx - ay * qy - az * qz


@njit(cache=True, inline="always")
def _wrapped_radians(x: float) -> float:  # pragma: no cover - compiled
    """``x`` in (-3 pi, 3 pi) to [-pi, pi], as scipy's as_euler wraps (pi stays pi)."""
    if x < -np.pi:
        return x + 2.0 * np.pi
    if x > np.pi:
        return x - 2.0 * np.pi
    return x


@njit(cache=True, inline="always")
def _wrapped_degrees(x: float) -> float:  # pragma: no cover - compiled
    """``(x + 180) % 360 - 180`` for x in [-540, 540), the same float as numpy's, without fmod."""
    y = x + 180.0
    if y < 0.0:
        y += 360.0
    elif y >= 360.0:
        y -= 360.0
    return y - 180.0


@njit(cache=True)
def euler_from_quats(
    quats: np.ndarray, axes: np.ndarray, symmetric: bool, sign: float, continuous: bool, out: np.ndarray
) -> None:  # pragma: no cover - compiled; exercised through rotations.euler_from_quats and bvh
    """Intrinsic Euler angles in degrees of quaternions (T, B, 4) into ``out`` (T, B, 3):
    scipy's ``as_euler`` (Bernardes & Viollet's direct method) written as one pass.

    ``axes`` are the elementary axes in extrinsic order (the intrinsic order reversed), the
    third replaced by the remaining one when the sequence is symmetric; ``sign`` is the
    parity of the permutation. At gimbal lock the third angle is zero, as scipy sets it.

    With ``continuous``, each (a, b, c) along the first axis is replaced by its other solution
    (a + 180, 180 - b, c + 180), wrapped, wherever that switches branch: the rule and the
    arithmetic of the array version this replaced (tests/motionmodel/test_rotations.py keeps
    it), a switch where the other solution is nearer the previous frame's first solution.
    """
    i, j, k = axes[0], axes[1], axes[2]
    eps = 1e-7
    degrees = 180.0 / np.pi
    n_frames, n_rot = quats.shape[0], quats.shape[1]
    previous = np.empty((n_rot, 3))
    flipped = np.zeros(n_rot, dtype=np.bool_)
    q = np.empty(4)
    for t in range(n_frames):
        for r in range(n_rot):
            norm = np.sqrt(
                quats[t, r, 0] * quats[t, r, 0]
                + quats[t, r, 1] * quats[t, r, 1]
                + quats[t, r, 2] * quats[t, r, 2]
                + quats[t, r, 3] * quats[t, r, 3]
            )
            for c in range(4):
                q[c] = quats[t, r, c] / norm
            if symmetric:
                a, b, c_, d = q[3], q[i], q[j], q[k] * sign
            else:
                a, b, c_, d = q[3] - q[j], q[i] + q[k] * sign, q[j] + q[3], q[k] * sign - q[i]
            half_sum = np.arctan2(b, a)
            half_diff = np.arctan2(d, c_)
            second = 2.0 * np.arctan2(np.hypot(c_, d), np.hypot(a, b))
            if abs(second) <= eps:
                first, third = 0.0, 2.0 * half_sum
            elif abs(second - np.pi) <= eps:
                first, third = 0.0, 2.0 * half_diff
            else:
                first, third = half_sum - half_diff, half_sum + half_diff
            if not symmetric:
                third *= sign
                second -= 0.5 * np.pi
            # Intrinsic: the extrinsic sequence's angles in reverse.
            e0 = _wrapped_radians(third) * degrees
            e1 = _wrapped_radians(second) * degrees
            e2 = _wrapped_radians(first) * degrees
            if continuous:
                if t > 0:
                    p0, p1, p2 = previous[r, 0], previous[r, 1], previous[r, 2]
                    alt0 = _wrapped_degrees(e0 + 180.0)
                    alt1 = _wrapped_degrees(180.0 - e1)
                    alt2 = _wrapped_degrees(e2 + 180.0)
                    stay = (
                        abs(_wrapped_degrees(e0 - p0))
                        + abs(_wrapped_degrees(e1 - p1))
                        + abs(_wrapped_degrees(e2 - p2))
                    )
                    cross = (
                        abs(_wrapped_degrees(alt0 - p0))
                        + abs(_wrapped_degrees(alt1 - p1))
                        + abs(_wrapped_degrees(alt2 - p2))
                    )
                    if cross + 1e-9 < stay:
                        flipped[r] = not flipped[r]
                previous[r, 0], previous[r, 1], previous[r, 2] = e0, e1, e2
                if flipped[r]:
                    e0, e1, e2 = alt0, alt1, alt2
            out[t, r, 0], out[t, r, 1], out[t, r, 2] = e0, e1, e2


def warm_up() -> None:
    """Compile (or load from the disk cache) the kernels for the array layouts the library
    passes, so that the first real call does not pay for it."""
    quats = np.zeros((2, 2, 4))
    half = np.zeros((2, 2, 3))
    quats_from_tangents(half, half, np.array([2, 0, 1], dtype=np.int64), True, True, quats, 0)
    parents = np.array([-1, 0], dtype=np.int64)
    moving = np.array([0, -1], dtype=np.int64)
    rest, translations, positions = np.zeros((2, 3)), np.zeros((1, 2, 3)), np.empty((2, 2, 3))
    for orientations in (np.empty((1, 2, 4)), np.empty((2, 2, 4))):
        forward_kinematics(parents, rest, moving, translations, quats, positions, orientations)
    quats[..., 3] = 1.0
    for symmetric, continuous in ((False, False), (False, True)):
        euler_from_quats(quats, np.array([0, 1, 2], dtype=np.int64), symmetric, 1.0, continuous, half)
