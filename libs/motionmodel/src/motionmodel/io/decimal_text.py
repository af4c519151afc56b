"""Rows of numbers as fixed-point decimal text, byte for byte what ``"%.6f"`` writes, compiled.

A BVH file is mostly its motion block: a 4-cycle synthesis is 18,000 numbers. Python's
``"%.6f" % tuple(values)`` over one template, the fastest pure-Python way, took half the time a
4-cycle BVH cost to write (5.9 of 11.8 ms); this is about 9x faster than that template, and with
the Euler conversion batched per order (bvh.py), ``format_bvh`` takes 0.24-0.34 of its earlier
time on the shared takes (``benchmarks/ab_bvh.py REV --write``).

Exactness: ``"%.6f"`` rounds the double's exact binary value half to even. Here the value is
scaled by 10**6 in floating point, whose rounding error is at most half an ulp of the product; a
product whose fraction lies within two ulps of one half could round either way, so those few
values (about one in several hundred) are formatted by Python itself and only their digits are
written by the kernel. Values too large for exact scaled integers (|x| >= 2**40 / 10**6) or not
finite fall back to Python for the whole array.
"""

from __future__ import annotations

import numpy as np
from numba import njit

DECIMALS = 6
_SCALE = 10.0**DECIMALS
_LIMIT = 2.0**40 / _SCALE  # |x| below this: the scaled value has an ulp of at most 2**-12


@njit(cache=True)
def _scaled_digits(  # pragma: no cover - compiled
    flat: np.ndarray, scale: float, scaled: np.ndarray, unsure: np.ndarray
) -> None:
    """|x| * scale rounded half to even, into ``scaled``; ``unsure`` where the product's own
    rounding could have moved it across the half (within 2**-11, which is 2 ulps of the largest
    product allowed: a few values in a thousand are handed back to Python)."""
    for i in range(flat.size):
        p = abs(flat[i]) * scale
        whole = np.floor(p)
        frac = p - whole  # exact: p and floor(p) share their exponent's leading bits
        r = np.uint64(whole)
        if frac > 0.5 or (frac == 0.5 and r & np.uint64(1)):
            r += np.uint64(1)
        scaled[i] = r
        unsure[i] = abs(frac - 0.5) <= 2.0**-11


@njit(cache=True)
def _write_rows(  # pragma: no cover - compiled
    flat: np.ndarray, scaled: np.ndarray, columns: int, decimals: int
) -> np.ndarray:
    """The text of ``flat`` as rows of ``columns`` numbers, space-separated, each row ended by \\n.
    Unsigned arithmetic throughout: signed division carries numba's floor-division fix-ups."""
    n = flat.size
    ten = np.uint64(10)
    # At most 7 integer digits below the limit, a sign, a point, the decimals and a separator.
    out = np.empty(n * (decimals + 10), dtype=np.uint8)
    digits = np.empty(32, dtype=np.uint8)
    k = 0
    for i in range(n):
        if np.signbit(flat[i]):
            out[k] = 45  # '-', also for -0.0 and for negatives that round to zero, as %f does
            k += 1
        v = scaled[i]
        m = 0  # digits, last first: the decimals, then at least one integer digit
        while True:
            digits[m] = np.uint8(48 + v % ten)
            v //= ten
            m += 1
            if m > decimals and v == 0:
                break
        for d in range(m - 1, decimals - 1, -1):
            out[k] = digits[d]
            k += 1
        out[k] = 46  # '.'
        k += 1
        for d in range(decimals - 1, -1, -1):
            out[k] = digits[d]
            k += 1
        out[k] = 10 if (i + 1) % columns == 0 else 32
        k += 1
    return out[:k]


def format_rows(values: np.ndarray) -> str:
    """``values`` (rows, columns) as text, row after row: ``"%.6f"`` of each, joined by spaces."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    if values.ndim != 2:
        raise ValueError(f"expected a 2-D array of rows, got shape {values.shape}")
    rows, columns = values.shape
    if values.size == 0:
        return "\n" * rows if columns == 0 else ""
    flat = values.ravel()
    if not np.isfinite(flat).all() or np.abs(flat).max() >= _LIMIT:
        row = " ".join(["%.6f"] * columns) + "\n"
        return (row * rows) % tuple(flat.tolist())
    scaled = np.empty(flat.size, dtype=np.uint64)
    unsure = np.empty(flat.size, dtype=np.bool_)
    _scaled_digits(flat, _SCALE, scaled, unsure)
    for i in np.flatnonzero(unsure):
        scaled[i] = int(f"{abs(float(flat[i])):.6f}".replace(".", ""))
    return _write_rows(flat, scaled, columns, DECIMALS).tobytes().decode("ascii")


def warm_up() -> None:
    """Compile (or load from the disk cache) the kernels before a first request needs them."""
    format_rows(np.array([[0.5e-6, -1.25]]))
