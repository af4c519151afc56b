"""Contacts and summaries of clips with absurd frame rates finish, in bounded memory."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.contacts import lower_envelope, point_speeds
from motionmodel.analysis.summary import summarize_motion
from tests.motionmodel.io.synthetic_motion import synthetic_motion


@pytest.mark.parametrize("fps", [1e10, 1e300, 1e-300])
def test_summaries_of_absurd_frame_rates_finish(fps: float) -> None:
    # A 1e-10 s frame time once asked the floor filter for a 1e10-frame window (MemoryError).
    motion = synthetic_motion(np.random.default_rng(3), n_frames=50).with_arrays(fps=fps)
    summary = summarize_motion(motion).to_dict()
    assert summary["frames"] == 50


def test_a_window_past_the_clip_equals_the_clamped_one() -> None:
    heights = np.random.default_rng(0).normal(size=40)
    # 1e12 frames wide, and 81 (2T + 1) wide: both span the clip from every frame.
    wide = lower_envelope(heights, fps=1e12, window=1.0)
    assert np.array_equal(wide, lower_envelope(heights, fps=81.0, window=1.0))
    assert np.ptp(wide) == 0.0  # the opening of a clip-wide window is flat
    points = np.cumsum(np.ones((40, 2, 3)), axis=0)
    np.testing.assert_allclose(point_speeds(points, 1e300), point_speeds(points, 30.0 * 40) * 1e300 / 1200.0)
