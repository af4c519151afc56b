"""Measurements against SOURCES.md, against each other, and on motions built to have them."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import Measurements, arm_joints, measure, skating_ratio
from motionmodel.core import ops
from tests.motionmodel.analysis.clips import FAMILY_CLIPS, clip


def bandai_walk_speeds(mocap_dir: Path) -> dict[str, float]:
    """Median root speeds of walk/bandai1 and walk/bandai2 from SOURCES.md's per-file table."""
    text = (mocap_dir / "SOURCES.md").read_text(encoding="utf-8")
    rows = re.findall(
        r"^\| `(walk/bandai[12]/[^`]+)` \|.*median root speed ([0-9.]+) m/s", text, re.MULTILINE
    )
    return {path: float(speed) for path, speed in rows}


def test_sources_lists_every_bandai_walk(mocap_dir: Path) -> None:
    speeds = bandai_walk_speeds(mocap_dir)
    on_disk = {str(p.relative_to(mocap_dir)) for p in mocap_dir.glob("walk/bandai[12]/*.bvh")}
    assert set(speeds) == on_disk and len(speeds) == 49


def test_bandai_walk_speeds_match_sources_within_5_percent(mocap_dir: Path) -> None:
    errors = {}
    for relative, expected in bandai_walk_speeds(mocap_dir).items():
        errors[relative] = measure(clip(relative)).median_speed_mps / expected - 1.0
    worst = max(errors, key=lambda k: abs(errors[k]))
    assert abs(errors[worst]) < 0.05, f"{worst}: {errors[worst]:+.1%}"


@pytest.mark.parametrize(
    "relative",
    [
        "walk/bandai2/dataset-2_walk_normal_001.bvh",
        "walk/bandai2/dataset-2_walk_elderly_001.bvh",
        "walk/bandai1/dataset-1_walk_angry_001.bvh",
        "walk/cmu_cgspeed/16_11.bvh",
        "walk/cmu35/35_01.amc",
        "run/bandai2/dataset-2_run_normal_001.bvh",
    ],
)
def test_speed_equals_stride_times_cadence(relative: str) -> None:
    """Two feet per stride: speed = stride length x cadence / 2 / 60, from independent parts
    (pelvis path against footprints and landing times)."""
    m = measure(clip(relative))
    assert m.speed_mps == pytest.approx(m.stride_length_m * m.cadence_spm / 120.0, rel=0.15)


def test_gait_numbers_are_plausible_for_a_normal_walk() -> None:
    m = measure(clip("walk/bandai2/dataset-2_walk_normal_001.bvh"))
    assert isinstance(m, Measurements)
    assert m.frames == 273 and m.duration_s == pytest.approx(272 / m.fps)
    assert 95.0 < m.cadence_spm < 125.0  # people walk at 100-120 steps a minute
    assert 1.0 < m.stride_length_m < 1.7
    assert 0.02 < m.root_height_range_m < 0.12  # the pelvis bobs a few centimetres
    assert 20.0 < m.arm_swing_deg < 90.0
    assert abs(m.turn_angle_deg) < 20.0
    assert m.mean_speed_mps == pytest.approx(m.distance_m / m.duration_s)


def test_arm_swing_separates_styles() -> None:
    """Bandai's 'active' walks swing the arms far more than the 'elderly' ones."""
    active = measure(clip("walk/bandai2/dataset-2_walk_active_001.bvh")).arm_swing_deg
    elderly = measure(clip("walk/bandai2/dataset-2_walk_elderly_001.bvh")).arm_swing_deg
    assert active > 3 * elderly


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_arm_joints_on_every_family(family: str) -> None:
    sk = clip(FAMILY_CLIPS[family][0]).skeleton
    arms = arm_joints(sk)
    assert set(arms) == {"left", "right"}
    for shoulder, elbow in arms.values():
        assert sk.parents[elbow] == shoulder


def test_turn_angles_of_the_turning_walks() -> None:
    left = measure(clip("walk/bandai2/dataset-2_walk-turn-left_normal_001.bvh")).turn_angle_deg
    right = measure(clip("walk/bandai2/dataset-2_walk-turn-right_normal_001.bvh")).turn_angle_deg
    assert 70.0 < left < 120.0
    assert -130.0 < right < -70.0
    mirrored = measure(ops.mirror(clip("walk/bandai2/dataset-2_walk-turn-left_normal_001.bvh")))
    assert mirrored.turn_angle_deg == pytest.approx(-left, abs=1e-6)


def test_still_clips_have_no_steps_and_no_speed() -> None:
    m = measure(clip("misc/wave/dataset-2_wave-right-hand_normal_001.bvh"))
    assert m.step_count == 0
    assert m.speed_mps < 0.05
    assert math.isnan(m.stride_length_m) and math.isnan(m.cadence_spm)


def test_skating_ratio_of_real_bandai_walks_is_small(mocap_dir: Path) -> None:
    """Measured with this definition: median 0.000, mean 0.0044, max 0.025 over the 49 walks."""
    ratios = np.array([measure(clip(r)).skating_ratio for r in bandai_walk_speeds(mocap_dir)])
    assert np.median(ratios) < 0.01
    assert ratios.max() < 0.05


@pytest.mark.parametrize("fps", [30.0, 120.0])
def test_skating_ratio_catches_sliding_stance_feet(fps: float) -> None:
    """Shift the whole body forward by 3 cm per 1/30 s over the first 10/30 s, while both feet
    stand: the planted feet slide at 0.9 m/s. The same share of the clip must count as skating
    at 30 and at 120 fps (displacements are scaled to 1/30 s steps; unscaled, a 120 fps frame
    moves 0.75 cm, under the 2.5 cm threshold)."""
    m = clip("walk/bandai2/dataset-2_walk_normal_001.bvh")
    pelvis = m.skeleton.pelvis
    hips = m.joint_translations[pelvis].copy()
    hips[:, 2] += np.clip(np.arange(m.n_frames) - 2, 0, 10) * 0.03
    slid = m.with_arrays(joint_translations={pelvis: hips})
    base, slid = ops.resample(m, fps), ops.resample(slid, fps)
    added = skating_ratio(slid) - skating_ratio(base)
    sliding_share = (10 / 30.0) / m.duration
    assert 0.6 * sliding_share < added < 1.2 * sliding_share
