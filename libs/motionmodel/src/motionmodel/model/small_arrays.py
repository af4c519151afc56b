"""Array helpers for the per-request path (synthesis and the foot clean-up).

A synthesised cycle is ~40 frames, so each numpy call costs its fixed overhead rather than its
arithmetic. ``np.clip``, ``np.sum``, ``np.linalg.norm`` and ``np.cross`` go through Python-level
wrappers and checks worth several microseconds each; these call the ufuncs directly.
"""

from __future__ import annotations

import numpy as np


def clamp(x: np.ndarray, lo: np.ndarray | float, hi: np.ndarray | float) -> np.ndarray:
    """``np.clip(x, lo, hi)`` (lo <= hi) as two ufunc calls."""
    return np.minimum(np.maximum(x, lo), hi)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products over the last axis: (..., 3) x (..., 3) -> (...)."""
    return np.add.reduce(a * b, axis=-1)


def norm(v: np.ndarray) -> np.ndarray:
    """Lengths over the last axis: (..., 3) -> (...)."""
    return np.sqrt(np.add.reduce(v * v, axis=-1))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products over the last axis, (..., 3) each (np.cross costs ten times more here)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out
