"""Nominal frame rates: the rate a file means behind its rounded frame time."""

from __future__ import annotations

from fractions import Fraction

import pytest

from motionmodel.core.framerate import format_fps, nominal_fps, same_rate
from motionmodel.errors import MotionShapeError


@pytest.mark.parametrize(
    ("fps", "nominal", "text"),
    [
        (1 / 0.033333, Fraction(30), "30"),  # Bandai's Frame Time: 1.0000001e-6 relative from 30
        (30.0, Fraction(30), "30"),
        (1 / 0.008333, Fraction(120), "120"),  # CMU at 120: 4e-5 relative, still the 6th decimal
        (1 / 0.041667, Fraction(24), "24"),
        (30000 / 1001, Fraction(30000, 1001), "29.97"),
        (1 / 0.033367, Fraction(30000, 1001), "29.97"),  # NTSC written to six decimals
        (1 / 0.041708, Fraction(24000, 1001), "23.976"),
        (12.5, Fraction(25, 2), "12.5"),
        (7.0, Fraction(7), "7"),
        (29.9, Fraction(299, 10), "29.9"),
    ],
)
def test_rates_files_mean(fps: float, nominal: Fraction, text: str) -> None:
    assert nominal_fps(fps) == nominal
    assert format_fps(fps) == text


def test_a_rate_no_small_fraction_explains_comes_back_as_it_is() -> None:
    assert nominal_fps(31.3456) == Fraction(31.3456)
    assert format_fps(31.3456) == "31.3456"
    # A six-decimal frame time hides 1.5e-5 relative at 30 fps: 30.0003 is 30, 30.001 is not.
    assert nominal_fps(30.0003) == 30
    assert nominal_fps(30.001) == Fraction(30.001)


@pytest.mark.parametrize("bad", [0.0, -30.0, float("nan"), float("inf")])
def test_a_rate_must_be_finite_and_positive(bad: float) -> None:
    with pytest.raises(MotionShapeError, match="finite positive"):
        nominal_fps(bad)


def test_rates_that_mean_one_nominal_rate_are_one_rate() -> None:
    assert same_rate(30.0, 1 / 0.0333333) and same_rate(1 / 0.033333, 30.0)
    assert same_rate(30000 / 1001, 1 / 0.0333667)
    assert not same_rate(30.0, 30000 / 1001) and not same_rate(30.0, 60.0)
    assert same_rate(31.4159265, 31.4159265) and not same_rate(31.4159265, 31.4159)
