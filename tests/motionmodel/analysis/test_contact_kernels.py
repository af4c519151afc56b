"""The quality report's compiled path (analysis/contact_kernels.py) against the numpy code it replaced."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis import contact_kernels
from motionmodel.analysis.contacts import (
    SIDES,
    ContactThresholds,
    FootJoints,
    contacts_from_points,
    find_feet,
    foot_points,
)
from motionmodel.analysis.measurements import cycle_speed
from motionmodel.analysis.quality import (
    QualityReference,
    TakeFigures,
    _feet_figures,
    _feet_figures_numpy,
    acceleration_p99,
    compiled_feet,
    percentile_99,
    quality_report,
)
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.errors import MotionModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.synthesis import Piece, synthesize_chain
from motionmodel.model.training import collect_units, train_units
from tests.conftest import data_dir

CLIPS = sorted(str(p.relative_to(data_dir() / "mocap")) for p in (data_dir() / "mocap").rglob("*.bvh"))


def _numpy_acceleration_p99(motion: Motion, pos: np.ndarray) -> tuple[float, float]:
    """What ``quality.acceleration_p99`` computed before it was compiled."""
    d = pos[2:] - 2.0 * pos[1:-1] + pos[:-2]
    acc = np.sqrt(np.einsum("tjk,tjk->tj", d, d)) * motion.fps**2
    return percentile_99(acc[:, motion.skeleton.pelvis]), percentile_99(acc)


def assert_same_as_numpy(motion: Motion, feet: dict[str, FootJoints] | None = None) -> None:
    pos = forward_kinematics(motion)
    feet = find_feet(motion.skeleton) if feet is None else feet
    fast = compiled_feet(motion, feet, pos)
    assert fast is not None
    th = ContactThresholds()
    points = foot_points(motion, feet, pos, th)
    contacts = contacts_from_points(points, motion.n_frames, motion.fps, th)
    for k, kind in enumerate(("heel", "toe")):
        for s, side in enumerate(SIDES):
            np.testing.assert_array_equal(
                fast.masks[k, s], getattr(contacts[side], kind), err_msg=f"{side} {kind}"
            )
            p = points.get((side, kind))
            assert (p is None) == (fast.joints[k, s] < 0)
            if p is not None:
                np.testing.assert_array_equal(fast.heights[k, s], p.height, err_msg=f"{side} {kind} height")
                np.testing.assert_array_equal(fast.speeds[k, s], p.speed, err_msg=f"{side} {kind} speed")
    old = _feet_figures_numpy(motion, feet, pos)
    assert fast.figures.skating == pytest.approx(old.skating, abs=1e-12)
    assert fast.figures.drift == pytest.approx(old.drift, abs=1e-12)
    # Sums in another order: numpy's reductions pick their SIMD kernels by CPU (bit-identical on
    # the machines this passed on before, an ulp apart on an AVX-512 one), the compiled loop adds
    # in frame order.
    assert fast.figures.speed == pytest.approx(old.speed, rel=1e-12)
    assert fast.figures.cycle_speeds == pytest.approx(old.cycle_speeds, rel=1e-12)
    if motion.n_frames >= 3:
        assert acceleration_p99(motion, pos) == pytest.approx(_numpy_acceleration_p99(motion, pos), rel=1e-12)


def test_every_shared_clip_is_read() -> None:
    # 217 when this was written; the parametrised test below must not pass by finding none.
    assert len(CLIPS) >= 200


@pytest.mark.parametrize("name", CLIPS)
def test_real_clips_match_numpy(mocap_dir: Path, name: str) -> None:
    assert_same_as_numpy(read_bvh(mocap_dir / name))


def test_a_foot_without_a_toe_beside_one_with(mocap_dir: Path) -> None:
    """The toe floor pooled over one point only (and the heels over two)."""
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")
    feet = find_feet(motion.skeleton)
    assert_same_as_numpy(motion, {"left": FootJoints(feet["left"].heel), "right": feet["right"]})


def test_short_and_still_motions(mocap_dir: Path) -> None:
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")
    for n in (1, 2, 3, 4, 20):
        assert_same_as_numpy(motion[:n])


def test_non_finite_positions_take_the_numpy_path(mocap_dir: Path) -> None:
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")
    pos = forward_kinematics(motion)
    pos[40, find_feet(motion.skeleton)["left"].heel, 1] = np.nan
    assert compiled_feet(motion, find_feet(motion.skeleton), pos) is None
    got, want = _feet_figures(motion, pos), _feet_figures_numpy(motion, find_feet(motion.skeleton), pos)
    for a, b in zip((got.speed, got.skating, got.drift), (want.speed, want.skating, want.drift), strict=True):
        assert a == b or (math.isnan(a) and math.isnan(b))
    np.testing.assert_array_equal(acceleration_p99(motion, pos), _numpy_acceleration_p99(motion, pos))


@pytest.mark.parametrize("n", [*range(300), 1000, 4321])
def test_pairwise_sum_is_numpys(n: int) -> None:
    values = np.random.default_rng(n).normal(size=n) * 10.0 ** np.random.default_rng(n + 1).integers(
        -3, 4, size=n
    )
    assert contact_kernels.pairwise_sum(values, n) == np.sum(values)


def _lexsort_matched(reference: QualityReference, speed: float) -> tuple[float, float]:
    """What ``QualityReference.matched_accel`` computed before it was compiled."""
    lo = np.array([t.speed_range[0] for t in reference.takes])
    hi = np.array([t.speed_range[1] for t in reference.takes])
    mean = np.array([t.speed_mps for t in reference.takes])
    gap = np.maximum(lo - speed, 0.0) + np.maximum(speed - hi, 0.0)
    k = min(len(mean), max(3, math.ceil(0.25 * len(mean))))
    near = np.lexsort((np.abs(mean - speed), gap))[:k]
    return (
        float(max(reference.takes[i].pelvis_accel_p99 for i in near)),
        float(max(reference.takes[i].joint_accel_p99 for i in near)),
    )


def test_matched_takes_are_lexsorts() -> None:
    rng = np.random.default_rng(7)
    for n in (1, 3, 5, 12, 40):
        lo = rng.uniform(0.3, 1.5, size=n)
        # Ties in the ranges and the means, which the order must break as lexsort does.
        lo[: n // 2] = lo[0]
        takes = tuple(
            TakeFigures(
                f"t{i}", float(lo[i] + 0.1), (float(lo[i]), float(lo[i] + 0.2)), *rng.uniform(3, 30, 2), 0.0
            )
            for i in range(n)
        )
        reference = QualityReference(takes)
        for speed in (*rng.uniform(0.0, 2.0, 25), float(lo[0]), float(lo[0] + 0.1), math.nan):
            assert reference.matched_accel(speed) == _lexsort_matched(reference, speed)


@pytest.fixture(scope="module")
def small_walk_model(mocap_dir: Path) -> DeformableModel:
    """A walk model from six Bandai normal walks (the model tests train on all of them)."""
    clips = [read_bvh(f) for f in sorted((mocap_dir / "walk" / "bandai2").glob("*_walk_normal_*.bvh"))[:6]]
    return train_units(collect_units(clips, "walk"), action="walk", takes=clips)


def test_synthesised_outputs_match_numpy(small_walk_model: DeformableModel) -> None:
    model = small_walk_model
    rng = np.random.default_rng(3)
    draws = [model.split(np.zeros(model.n_parameters))] + [model.sample(rng) for _ in range(5)]
    reference = model.quality_reference
    assert reference is not None
    compared = 0
    for alpha, beta in draws:
        for cycles in (1, 2, 4):
            for motion in synthesize_chain(model, [Piece(alpha, beta)] * cycles):
                assert_same_as_numpy(motion)
                compared += 1
            report = quality_report(synthesize_chain(model, [Piece(alpha, beta)] * cycles), reference)
            assert math.isfinite(report.speed_mps) and report.speed_mps > 0.3
    assert compared >= 18


def test_landing_free_motion_speed_is_the_smoothed_path(mocap_dir: Path) -> None:
    """No foot lands twice in half a second: the speed is `cycle_speed`'s smoothed-path fallback."""
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")
    short = motion[:15]
    pos = forward_kinematics(short)
    fast = compiled_feet(short, find_feet(short.skeleton), pos)
    assert fast is not None and fast.figures.cycle_speeds == ()
    assert fast.figures.speed == cycle_speed(pos[:, short.skeleton.pelvis], short.fps, [])


@pytest.mark.parametrize("fps", [0.5, 7.0, 240.0, 1e4])
def test_any_frame_rate_matches_numpy(mocap_dir: Path, fps: float) -> None:
    """Windows of one frame, and windows wider than the clip (clamped for the kernel)."""
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")[:200]
    assert_same_as_numpy(motion.with_arrays(fps=fps))


def test_an_absurd_frame_rate_is_measured(mocap_dir: Path) -> None:
    """1e300 fps: every window clamped to the clip, so the kernel's int64s do not overflow."""
    motion = read_bvh(mocap_dir / "walk" / "bandai2" / "dataset-2_walk_normal_001.bvh")[:200].with_arrays(
        fps=1e300
    )
    pos = forward_kinematics(motion)
    fast = compiled_feet(motion, find_feet(motion.skeleton), pos)
    assert fast is not None
    # At that rate every point moves at astronomic speed: never in contact, nothing skates.
    assert not fast.masks.any() and fast.figures.skating == 0.0 and fast.figures.drift == 0.0


def test_a_reference_without_takes_is_refused() -> None:
    with pytest.raises(MotionModelError, match="no takes"):
        QualityReference(()).matched_accel(1.0)


@pytest.mark.parametrize("n", [1, 2, 3, 10, 101, 5000])
def test_selection_gives_numpys_order_statistics(n: int) -> None:
    rng = np.random.default_rng(n)
    for values in (rng.normal(size=n), np.zeros(n), rng.integers(0, 3, size=n).astype(float)):
        for k in {0, n // 10, n // 2, n - 1}:
            scratch = values.copy()
            assert contact_kernels._select(scratch, n, k) == np.sort(values)[k]
        if n >= 2:
            assert contact_kernels._p99(values.copy()) == percentile_99(values)
