"""Projection of clips onto a model, plausibility, and reconstruction error (cm, root-relative)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

from motionmodel.core.framerate import same_rate
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.alignment import align_poses, sample_rows
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.encoding import unit_frame
from motionmodel.model.units import MotionUnit
from motionmodel.model.warps import log_increments_from_warp, reference_times


@dataclass(frozen=True, eq=False)
class Projection:
    """A unit instance explained by the model.

    Attributes
    ----------
    alpha, beta : the parameters that best explain it (least squares in weighted columns)
    shape : array (n_ref, width), its own pose vectors on the reference axis
    warp : array (n_ref,), its own time warp
    frame_pos, frame_yaw : its unit frame in the world (x, z metres; radians)
    """

    alpha: np.ndarray
    beta: np.ndarray
    shape: np.ndarray
    warp: np.ndarray
    frame_pos: np.ndarray
    frame_yaw: float


def project(model: DeformableModel, unit: MotionUnit) -> Projection:
    """Align an instance to the model's reference and project its shape and timing."""
    if len(unit.motions) != model.n_characters:
        raise ModelError(f"the model has {model.n_characters} characters, the unit {len(unit.motions)}")
    for m, c in zip(unit.motions, model.layout.characters, strict=True):
        if not m.skeleton.same_topology(c.skeleton):
            raise ModelError(
                f"clip {m.name!r} has a different skeleton ({m.n_joints} joints) from the model's "
                f"({c.skeleton.n_joints}: {', '.join(c.skeleton.names[:4])}, ...)"
            )
        if not same_rate(m.fps, model.fps):
            raise ModelError(
                f"clip {m.name!r} runs at {m.fps:g} fps, the model at {model.fps:g}; resample it"
            )
    poses = model.layout.encode(unit.motions)
    shape, warp, _ = align_poses(model.layout, model.reference_poses, model.keyframes, poses, unit.keyframes)
    alpha = model.encode_shape(shape)
    beta = model.timing.coefficients(log_increments_from_warp(warp))
    pos, yaw = unit_frame(unit.motions[0], model.layout.characters[0].forward_axis)
    return Projection(alpha, beta, shape, warp, pos, yaw)


def plausibility(model: DeformableModel, alpha: np.ndarray, beta: np.ndarray) -> tuple[float, float]:
    """Mahalanobis distance under the prior and the chance of a prior draw lying farther out.

    Returns
    -------
    distance : ``sqrt(alpha' Sa^-1 alpha + beta' Sb^-1 beta)``
    p_value : ``P(chi2_{m+n} >= distance^2)``: near 1 for typical instances, near 0 for
        implausible ones
    """
    d = model.mahalanobis(alpha, beta)
    return d, float(stats.chi2.sf(d * d, model.n_parameters))


def _body_joints(model: DeformableModel) -> np.ndarray:
    """Joints that belong to the body: the pelvis and everything not above it."""
    layout = model.layout.characters[0]
    return np.sort(np.concatenate(([layout.skeleton.pelvis], layout.free_joints)))


def root_relative_positions(model: DeformableModel, motions: Sequence[Motion]) -> np.ndarray:
    """Body joint positions minus each character's pelvis, characters side by side, (T, K*J', 3)."""
    joints = _body_joints(model)
    out = []
    for m in motions:
        p = forward_kinematics(m)
        out.append(p[:, joints] - p[:, m.skeleton.pelvis][:, None])
    return np.concatenate(out, axis=1)


def truncated(
    model: DeformableModel, alpha: np.ndarray, beta: np.ndarray, m: int | None, n: int | None
) -> tuple[np.ndarray, np.ndarray]:
    """Parameters with only the first m geometry and n timing components kept."""
    a, b = alpha.copy(), beta.copy()
    if m is not None:
        a[m:] = 0.0
    if n is not None:
        b[n:] = 0.0
    return a, b


def reconstruction_errors(
    model: DeformableModel,
    units: Sequence[MotionUnit],
    *,
    m: int | None = None,
    n: int | None = None,
) -> dict[str, float]:
    """Mean joint position error (cm, root-relative) of units rebuilt from their projections.

    Parameters
    ----------
    m, n : keep only the first m geometry and n timing components (None: all of the model's)

    Returns
    -------
    dict with
    ``aligned_cm``: the shape on the reference axis against the instance resampled there
    (geometry only, the way functional-PCA models are usually scored);
    ``clip_cm``: the rebuilt motion played with its rebuilt warp, sampled at the instance's
    own frames (duration normalised), against the instance itself (geometry and timing)
    """
    aligned, clip = [], []
    zero = (np.zeros(2), 0.0)
    for u in units:
        proj = project(model, u)
        a, b = truncated(model, proj.alpha, proj.beta, m, n)
        rebuilt = model.shape(a)
        truth = model.layout.decode(proj.shape, *zero, model.fps)
        approx = model.layout.decode(rebuilt, *zero, model.fps)
        aligned.append(
            np.linalg.norm(
                root_relative_positions(model, truth) - root_relative_positions(model, approx), axis=-1
            ).mean()
        )
        warp = model.warp(b)
        times = np.linspace(0.0, warp[-1], u.n_frames)
        played = model.layout.decode(sample_rows(rebuilt, reference_times(warp, times)), *zero, model.fps)
        original = model.layout.decode(model.layout.encode(u.motions), *zero, model.fps)
        clip.append(
            np.linalg.norm(
                root_relative_positions(model, original) - root_relative_positions(model, played), axis=-1
            ).mean()
        )
    return {"aligned_cm": 100.0 * float(np.mean(aligned)), "clip_cm": 100.0 * float(np.mean(clip))}


def _components_for(ratio: np.ndarray, variance: float) -> int:
    cumulative = np.cumsum(ratio)
    if not len(ratio):
        return 0
    return min(int(np.searchsorted(cumulative, variance - 1e-12)) + 1, len(ratio))


def error_report(units: Sequence[MotionUnit], *, variance: float = 0.95) -> dict[str, object]:
    """Training-set and leave-one-take-out reconstruction errors, at the kept variance and with
    every component.

    The model is trained once on all units (training-set error) and once per take on the
    other takes' units (the whole pipeline: reference, alignment, PCA), its units projected
    and rebuilt. Units are grouped into takes by ``MotionUnit.source``.

    Returns
    -------
    dict: ``m`` and ``n`` (components at ``variance`` on all units), ``train`` and
    ``leave_one_take_out``, each ``{"at_m": {...}, "all": {...}}`` of ``reconstruction_errors``
    dicts (cm), and ``takes`` (the number of folds)
    """
    from motionmodel.model.training import train_units

    full = train_units(units, variance=1.0, knobs=False)
    m = _components_for(full.geometry.variance_ratio, variance)
    n = _components_for(full.timing.variance_ratio, variance)
    report: dict[str, object] = {
        "m": m,
        "n": n,
        "train": {
            "at_m": reconstruction_errors(full, units, m=m, n=n),
            "all": reconstruction_errors(full, units),
        },
    }
    takes = sorted({u.source for u in units})
    if len(takes) < 2:
        report["leave_one_take_out"] = None
        report["takes"] = len(takes)
        return report
    sums: dict[str, dict[str, float]] = {"at_m": {}, "all": {}}
    count = 0
    for take in takes:
        held = [u for u in units if u.source == take]
        rest = [u for u in units if u.source != take]
        fold = train_units(rest, variance=1.0, knobs=False)
        fm = _components_for(fold.geometry.variance_ratio, variance)
        fn = _components_for(fold.timing.variance_ratio, variance)
        for key, (mm, nn) in (("at_m", (fm, fn)), ("all", (None, None))):
            for name, value in reconstruction_errors(fold, held, m=mm, n=nn).items():
                sums[key][name] = sums[key].get(name, 0.0) + value * len(held)
        count += len(held)
    report["leave_one_take_out"] = {k: {name: v / count for name, v in d.items()} for k, d in sums.items()}
    report["takes"] = len(takes)
    return report
