"""The clip summary the CLI prints and the API returns."""

from __future__ import annotations

import json

import numpy as np
import pytest

from motionmodel.analysis.keyframes import detect_keyframes, step_count
from motionmodel.analysis.measurements import measure
from motionmodel.analysis.summary import SUMMARY_KEYS, summarize_motion
from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import skeleton_from_parents
from tests.motionmodel.analysis.clips import FAMILY_CLIPS, clip


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_summary_keys_and_agreement_with_the_parts(family: str) -> None:
    m = clip(FAMILY_CLIPS[family][0])
    s = summarize_motion(m)
    d = s.to_dict()
    assert tuple(d) == SUMMARY_KEYS
    json.dumps(d, allow_nan=False)  # plain JSON, no NaN
    assert d["joints"] == m.n_joints and d["frames"] == m.n_frames and d["fps"] == m.fps
    assert d["unit"] == m.skeleton.unit
    assert d["steps"] == step_count(m)
    assert d["speed_mps"] == pytest.approx(measure(m).speed_mps)
    assert d["keyframes"] == [{"frame": k.frame, "label": k.label} for k in detect_keyframes(m)]
    # Every figure in the shared data is a grown-up, 1.2-1.9 m from its lowest to its highest point.
    assert 1.2 < d["height_m"] < 1.9


def test_summary_of_a_skeleton_without_feet() -> None:
    sk = skeleton_from_parents(
        ["root", "body", "tail"], [-1, 0, 1], np.array([[0, 1, 0], [0, 0.5, 0], [0, 0, -1.0]])
    )
    n = 10
    root = np.stack([np.zeros(n), np.ones(n), np.linspace(0, 0.9, n)], axis=1)
    quats = np.tile([0.0, 0.0, 0.0, 1.0], (n, 3, 1))
    d = summarize_motion(Motion(sk, 30.0, root, quats)).to_dict()
    assert d["steps"] == 0 and d["keyframes"] == [] and d["skating_ratio"] is None
    assert d["speed_mps"] == pytest.approx(3.0)  # 0.1 m per 1/30 s
    assert d["height_m"] == pytest.approx(0.5)  # root at 1 m, body and tail 0.5 m above it
