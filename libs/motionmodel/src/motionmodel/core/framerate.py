"""The nominal frame rate behind a file's rounded frame time (30, not 30.000030000029998)."""

from __future__ import annotations

import math
from fractions import Fraction

from motionmodel.errors import MotionShapeError

MAX_DENOMINATOR = 10
"""Tenths at most (12.5, 7.5, 29.9): with larger ones some odd fraction explains any rate."""

NTSC = 1001
"""The video rates 24000/1001, 30000/1001, 60000/1001: multiples of 1000/1001."""

FRAME_TIME_RESOLUTION_S = 5e-7
"""Half a unit of the sixth decimal: BVH files write the frame time as ``0.033333``."""


def nominal_fps(fps: float, *, rel_tol: float = 1e-6) -> Fraction:
    """The rate with the smallest denominator that explains ``fps``.

    A rate ``p/q`` (``q <= 10``, or ``q = 1001`` with ``p`` a multiple of 1000) explains ``fps``
    when it is within ``rel_tol`` of it, or when its frame time is within half a unit of the
    sixth decimal of ``1 / fps``, the precision files write: ``Frame Time: 0.033333`` reads as
    30.00003 fps, 1.0000001e-6 away from 30, which a relative tolerance of 1e-6 alone would
    miss. Small denominators first; when none explains ``fps`` it comes back exactly.

    Parameters
    ----------
    fps : frames per second, finite and positive
    rel_tol : relative tolerance on the rate itself

    Returns
    -------
    Fraction, frames per second

    Raises
    ------
    MotionShapeError (a ValueError) when ``fps`` is not a finite positive number
    """
    if not (math.isfinite(fps) and fps > 0):
        raise MotionShapeError(f"a frame rate must be a finite positive number, got {fps!r}")
    frame_time = 1.0 / fps
    candidates = [Fraction(round(fps * q), q) for q in range(1, MAX_DENOMINATOR + 1)]
    candidates.append(Fraction(round(fps * NTSC / 1000) * 1000, NTSC))
    for rate in candidates:
        if rate > 0 and (
            abs(float(rate) - fps) <= rel_tol * fps
            or abs(1 / float(rate) - frame_time) <= FRAME_TIME_RESOLUTION_S
        ):
            return rate
    return Fraction(fps)


def same_rate(a: float, b: float) -> bool:
    """Whether two frame rates are one: the same nominal rate (a take written with
    ``Frame Time: 0.0333333`` and one resampled to exactly 30 fps chain), or within 1e-9."""
    return abs(a - b) <= 1e-9 * max(a, b) or nominal_fps(a) == nominal_fps(b)


def format_fps(fps: float) -> str:
    """``fps`` as people write it: ``30``, ``29.97``, ``23.976``, ``12.5``."""
    rate = nominal_fps(fps)
    if rate.denominator == 1:
        return str(rate.numerator)
    return f"{float(rate):.6g}"
