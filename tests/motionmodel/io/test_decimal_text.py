"""format_rows writes exactly what Python's "%.6f" writes, halves and signs included."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from motionmodel.io.decimal_text import format_rows


def reference(values: np.ndarray) -> str:
    row = " ".join(["%.6f"] * values.shape[1]) + "\n"
    return (row * values.shape[0]) % tuple(values.ravel().tolist())


@settings(max_examples=300, deadline=None)
@given(
    arrays(
        np.float64,
        st.tuples(st.integers(1, 6), st.integers(1, 7)),
        elements=st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
    )
)
def test_any_finite_values_are_written_as_percent_six_f(values: np.ndarray) -> None:
    assert format_rows(values) == reference(values)


def test_halves_round_to_even_on_the_exact_binary_value() -> None:
    # Decimal halves at the 7th place: their binary values lie either side of the half.
    halves = (np.arange(-20_000, 20_000) + 0.5) / 1e6
    values = np.concatenate([halves, halves + 1.0, halves * 1e3, [2.675, -2.675, 1.0000005]])
    values = values[: len(values) // 8 * 8].reshape(-1, 8)
    assert format_rows(values) == reference(values)


def test_negative_zero_and_tiny_negatives_keep_their_sign() -> None:
    values = np.array([[0.0, -0.0, -1e-12, 1e-12, -4e-7, -6e-7]])
    assert (
        format_rows(values)
        == reference(values)
        == ("0.000000 -0.000000 -0.000000 0.000000 -0.000000 -0.000001\n")
    )


@pytest.mark.parametrize("special", [np.nan, np.inf, -np.inf, 3e12])
def test_values_beyond_the_kernel_fall_back_to_python(special: float) -> None:
    values = np.array([[1.5, special], [-2.25, 0.125]])
    assert format_rows(values) == reference(values)


def test_shapes() -> None:
    assert format_rows(np.zeros((0, 4))) == ""
    assert format_rows(np.zeros((3, 0))) == "\n\n\n"
    with pytest.raises(ValueError, match="2-D"):
        format_rows(np.zeros(3))
