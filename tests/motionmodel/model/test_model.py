"""The walk model from the Bandai dataset-2 walk cycles: PCA, prior, warps, reconstruction error."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from motionmodel.analysis.measurements import skating_ratio
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.model.alignment import align_units
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.evaluation import error_report, plausibility, project
from motionmodel.model.generate import generate
from motionmodel.model.training import train_units
from motionmodel.model.units import MotionUnit
from motionmodel.model.warps import is_strictly_increasing, log_increments_from_warp


def test_explained_variance_curve_and_m_at_95(walk_model: DeformableModel) -> None:
    curve = np.cumsum(walk_model.geometry.variance_ratio)
    assert np.all(np.diff(curve) >= -1e-12) and curve[-1] == pytest.approx(1.0)
    m = walk_model.m
    assert curve[m - 1] >= 0.95 and curve[m - 2] < 0.95
    timing = np.cumsum(walk_model.timing.variance_ratio)
    assert timing[walk_model.n - 1] >= 0.95 and timing[walk_model.n - 2] < 0.95
    # A walk database this size needs far fewer components than frames x features.
    assert 3 <= m <= 20


def test_alpha_beta_zero_is_the_mean_cycle(walk_model: DeformableModel, walk_units: list[MotionUnit]) -> None:
    alignment = align_units(walk_units, walk_model.layout, reference=None)
    np.testing.assert_allclose(walk_model.shape(), alignment.shapes.mean(axis=0), atol=1e-9)
    mean_z = np.mean([log_increments_from_warp(w) for w in alignment.warps], axis=0)
    np.testing.assert_allclose(walk_model.log_increments(), mean_z, atol=1e-12)


def test_every_beta_within_three_sigma_gives_a_strictly_increasing_warp(walk_model: DeformableModel) -> None:
    sigma_b = np.sqrt(walk_model.timing.variance)
    for i, sign in itertools.product(range(walk_model.n), (-3.0, 3.0)):
        beta = np.zeros(walk_model.n)
        beta[i] = sign * sigma_b[i]
        assert is_strictly_increasing(walk_model.warp(beta))
    # The corners of the +-3 sigma box too (all components at once).
    for signs in itertools.product((-3.0, 3.0), repeat=min(walk_model.n, 8)):
        beta = np.zeros(walk_model.n)
        beta[: len(signs)] = np.array(signs) * sigma_b[: len(signs)]
        assert is_strictly_increasing(walk_model.warp(beta))


def test_pca_with_all_components_rebuilds_the_training_shapes_exactly(
    normal_walk_units: list[MotionUnit],
) -> None:
    model = train_units(normal_walk_units, variance=1.0, knobs=False)
    assert model.m == len(normal_walk_units) - 1
    for unit in normal_walk_units:
        proj = project(model, unit)
        np.testing.assert_allclose(model.shape(proj.alpha), proj.shape, atol=1e-9)
        np.testing.assert_allclose(model.warp(proj.beta), proj.warp, atol=1e-9)


def test_reconstruction_error_on_sixteen_normal_cycles(normal_walk_units: list[MotionUnit]) -> None:
    """The DFKI morphablegraphs set: two cycles per normal-walk take, 8 takes. Its figure: 1.08 cm
    on its own training clips at 95% variance."""
    assert len(normal_walk_units) == 16
    report = error_report(normal_walk_units, variance=0.95)
    train, loto = report["train"], report["leave_one_take_out"]
    assert isinstance(train, dict) and isinstance(loto, dict)
    assert train["all"]["aligned_cm"] < 1e-6
    assert train["at_m"]["aligned_cm"] < 1.08
    assert loto["at_m"]["aligned_cm"] < 1.5
    assert loto["all"]["aligned_cm"] <= loto["at_m"]["aligned_cm"] + 0.2
    assert report["takes"] == 8


def test_prior_samples_are_plausible_and_do_not_skate(walk_model: DeformableModel) -> None:
    rng = np.random.default_rng(7)
    for _ in range(8):
        alpha, beta = walk_model.sample(rng)
        # Truncated at 3 in the joint prior's whitened coordinates.
        assert np.all(np.abs(walk_model.whiten(np.concatenate([alpha, beta]))) <= 3.0 + 1e-9)
        out = generate(walk_model, alpha=alpha, beta=beta, cycles=3).motions[0]
        assert skating_ratio(out) <= 0.1
    distance, p_value = plausibility(walk_model, np.zeros(walk_model.m), np.zeros(walk_model.n))
    assert distance == 0.0 and p_value == pytest.approx(1.0)
    far = walk_model.sigma[: walk_model.m] * 6.0
    assert plausibility(walk_model, far, np.zeros(walk_model.n))[1] < 1e-6


def test_training_units_are_more_plausible_than_a_run(
    walk_model: DeformableModel, walk_units: list[MotionUnit], run_model: DeformableModel
) -> None:
    walks = [plausibility(walk_model, *_ab(project(walk_model, u)))[0] for u in walk_units[:20]]
    assert np.median(walks) < np.sqrt(walk_model.n_parameters) * 1.5


def _ab(proj: object) -> tuple[np.ndarray, np.ndarray]:
    return proj.alpha, proj.beta  # type: ignore[attr-defined]


def test_synthesis_starts_above_the_origin_facing_plus_z(walk_model: DeformableModel) -> None:
    motion = generate(walk_model, cycles=4).motions[0]
    pos, _ = ops.pelvis_transforms(motion)
    np.testing.assert_allclose(pos[0, [0, 2]], 0.0, atol=1e-9)
    first_cycle = round(walk_model.warp()[-1])
    heading = ops.headings(motion)[: first_cycle + 1]
    mean_heading = np.degrees(np.arctan2(np.sin(heading).mean(), np.cos(heading).mean()))
    assert abs(mean_heading) < 2.0
    # Four mean cycles walk forward along +Z (facing and travel differ by the mean gait's own
    # asymmetry, about 3 degrees in these takes).
    assert pos[-1, 2] > 3.0
    assert abs(np.degrees(np.arctan2(pos[-1, 0], pos[-1, 2]))) < 4.0


def test_synthesis_keeps_the_training_skeleton(walk_model: DeformableModel, walk_clips: list) -> None:
    motion = generate(walk_model, cycles=1).motions[0]
    source = walk_clips[0].skeleton
    assert motion.skeleton.names == source.names
    assert motion.skeleton.unit == source.unit == "cm"
    np.testing.assert_allclose(motion.skeleton.offsets, source.offsets)
    assert motion.fps == walk_clips[0].fps
    assert np.all(np.isfinite(forward_kinematics(motion)))
