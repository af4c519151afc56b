"""Naturalness of a synthesised motion, measured against the takes its model learned from.

Three things give away motion no person made, and each is measured the way an animator would
see it, on the output's own joint positions (forward kinematics, finite differences at the
output's frame rate):

- jerks: the 99th percentile of the pelvis's acceleration and of all joints' accelerations,
  as ratios to what the training takes show. The takes themselves differ widely (on the Bandai
  walks the pelvis p99 runs from 4.1 m/s2 for the elderly style to 14.7 for the active one, a
  factor of 1.8 above the median; all joints 18 to 51) and grow with speed, so the ratio that
  decides is taken against the jerkiest of the takes nearest the output in ground speed (a
  quarter of them, at least 3): an output is unnatural when it is jerkier than every take of
  its speed by more than 20%. The ratio to the median of all takes is reported beside it.
  (Tried and dropped: the median of the speed-matched takes, which calls the training units of
  the active style unnatural when played back, up to 1.7x; the takes of the units nearest the
  output's parameters, which is undefined for the mean of a two-cluster run model, whose
  nearest units are the slow elderly runs.);
- sliding feet: the skating ratio (``measurements.skating_ratio``: a heel or toe in contact
  sliding more than 2.5 cm per 1/30 s) against the takes' own maximum, and the largest drift of
  a planted point over one contact (the foot-plant residual);
- implausible parameters and unmet constraints, from the synthesis itself (Mahalanobis distance
  under the prior, residuals of the constraint solve).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from motionmodel.analysis.contacts import (
    SIDES,
    ContactThresholds,
    FootJoints,
    contacts_from_points,
    find_feet,
    foot_points,
)
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.measurements import (
    SKATE_FPS,
    SKATE_HEIGHT,
    SKATE_STEP,
    cycle_speed,
    skating_from_points,
)
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import ContactError, MotionModelError

ACCELERATION_RATIO_LIMIT = 1.2
"""A natural output's acceleration p99 is at most this multiple of the speed-matched takes'."""
NEAREST_TAKES = 0.25
"""Share of the training takes (at least 3) nearest in speed that an output is compared with."""
POSITION_TOLERANCE_M = 0.02
"""A constrained end point (or foot plant, hand target) met within this is met."""
HEADING_TOLERANCE_DEG = 2.0
DURATION_TOLERANCE_S = 0.05


def percentile_99(values: np.ndarray) -> float:
    """``np.percentile(values, 99)`` (linear interpolation) by one partial sort: the report runs
    on every synthesis, and numpy's general quantile costs several times more here."""
    v = np.ravel(values)
    pos = 0.99 * (len(v) - 1)
    k = int(pos)
    if k + 1 >= len(v):
        return float(np.max(v))
    part = np.partition(v, (k, k + 1))
    return float(part[k] + (pos - k) * (part[k + 1] - part[k]))


def acceleration_p99(motion: Motion, positions: np.ndarray | None = None) -> tuple[float, float]:
    """(pelvis, all joints) 99th percentile of the acceleration's magnitude, m/s2.

    Second differences of the joint positions at the motion's frame rate; NaN for fewer than
    three frames.
    """
    from motionmodel.analysis import contact_kernels  # numba's import costs a second

    pos = forward_kinematics(motion) if positions is None else positions
    if len(pos) < 3:
        return math.nan, math.nan
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    pelvis, joints, finite = contact_kernels.acceleration_p99(pos, motion.skeleton.pelvis, motion.fps**2)
    if finite:
        return float(pelvis), float(joints)
    d = pos[2:] - 2.0 * pos[1:-1] + pos[:-2]
    acc = np.sqrt(np.einsum("tjk,tjk->tj", d, d)) * motion.fps**2
    return percentile_99(acc[:, motion.skeleton.pelvis]), percentile_99(acc)


@functools.lru_cache(maxsize=64)
def _feet_of(skeleton: Skeleton) -> dict[str, FootJoints] | None:
    """The skeleton's feet (``find_feet``, a name search worth caching), None without any."""
    try:
        return find_feet(skeleton)
    except ContactError:
        return None


def _largest_drift(position: np.ndarray, mask: np.ndarray) -> float:
    """Largest ground distance (m) of a point from where each of its contacts began."""
    if not mask.any():
        return 0.0
    idx = np.arange(len(mask))
    starts = mask.copy()
    starts[1:] &= ~mask[:-1]
    begun = np.maximum.accumulate(np.where(starts, idx, 0))
    d = position[:, [0, 2]] - position[begun][:, [0, 2]]
    return float(np.sqrt(np.max(np.einsum("tk,tk->t", d, d)[mask])))


@dataclass(frozen=True)
class _Feet:
    speed: float
    skating: float
    drift: float
    cycle_speeds: tuple[float, ...] = ()


def _feet_figures(motion: Motion, positions: np.ndarray) -> _Feet:
    """Speed (distance over time across cycles), skating ratio and the largest ground drift in
    metres of a heel or toe over one of its contacts; no feet: the path's speed, no sliding.

    Compiled (`compiled_feet`); the numpy path (`_feet_figures_numpy`, the same figures) where a
    position is not finite."""
    feet = _feet_of(motion.skeleton)
    if feet is None:
        return _Feet(cycle_speed(positions[:, motion.skeleton.pelvis], motion.fps, []), 0.0, 0.0)
    fast = compiled_feet(motion, feet, positions)
    return _feet_figures_numpy(motion, feet, positions) if fast is None else fast.figures


_THRESHOLDS = ContactThresholds()
_THRESHOLD_ROW = np.array(
    [
        _THRESHOLDS.height_on,
        _THRESHOLDS.height_off,
        _THRESHOLDS.speed_on,
        _THRESHOLDS.speed_off,
        _THRESHOLDS.max_offset,
    ]
)
_SKATE = np.array([SKATE_HEIGHT, SKATE_STEP])


@dataclass(frozen=True, eq=False)
class CompiledFeet:
    """What `compiled_feet` computes: the report's figures, and for checking them against
    ``contacts.foot_points`` / ``contacts_from_points``, per [kind (heel, toe), side (left,
    right), frame] the contact ``masks`` (bool), ``heights`` (m) and ``speeds`` (m/s), the
    latter two undefined where ``joints`` (2, 2) is -1."""

    figures: _Feet
    joints: np.ndarray
    masks: np.ndarray
    heights: np.ndarray
    speeds: np.ndarray


@functools.lru_cache(maxsize=64)
def _joint_table(feet: tuple[FootJoints, ...]) -> np.ndarray:
    table = np.array(
        [[-1 if getattr(f, kind) is None else getattr(f, kind) for f in feet] for kind in ("heel", "toe")]
    )
    return table.astype(np.int64)


def compiled_feet(
    motion: Motion, feet: Mapping[str, FootJoints], positions: np.ndarray
) -> CompiledFeet | None:
    """`_feet_figures_numpy` with default thresholds as one compiled pass
    (analysis/contact_kernels.py), with its contacts; None where a foot or pelvis position is
    not finite."""
    from motionmodel.analysis import contact_kernels  # numba's import costs a second

    th, fps = _THRESHOLDS, motion.fps
    pos = np.ascontiguousarray(positions, dtype=np.float64)
    n = len(pos)
    joints = _joint_table(tuple(feet[side] for side in SIDES))
    heights, speeds = np.empty((2, 2, n)), np.empty((2, 2, n))
    masks = np.empty((2, 2, n), dtype=bool)
    cycles, figures = np.empty(n), np.empty(3)
    written = contact_kernels.foot_figures(
        pos,
        joints,
        motion.skeleton.pelvis,
        float(fps),
        # Every window clamped where a wider one changes nothing, so an absurd frame rate
        # (1e300 fps) fits the kernel's int64 arithmetic.
        max(1, min(round(fps / 30.0), n)),
        max(1, min(round(fps), 2 * n + 1)) | 1,
        max(1, min(round(fps), n)),
        max(1, min(round(th.min_duration * fps), n + 1)),
        max(1, min(round(th.min_gap * fps), n + 1)),
        _THRESHOLD_ROW,
        _SKATE,
        fps / SKATE_FPS,
        heights,
        speeds,
        masks,
        cycles,
        figures,
    )
    if written < 0:
        return None
    feet_figures = _Feet(
        float(figures[contact_kernels.SPEED]),
        float(figures[contact_kernels.SKATING]),
        float(figures[contact_kernels.DRIFT]),
        tuple(float(c) for c in cycles[:written]),
    )
    return CompiledFeet(feet_figures, joints, masks, heights, speeds)


def _feet_figures_numpy(motion: Motion, feet: Mapping[str, FootJoints], positions: np.ndarray) -> _Feet:
    """`_feet_figures` by ``contacts.foot_points``, ``contacts_from_points`` and
    ``measurements.skating_from_points``."""
    path = positions[:, motion.skeleton.pelvis]
    thresholds = ContactThresholds()
    points = foot_points(motion, feet, positions, thresholds)
    contacts = contacts_from_points(points, motion.n_frames, motion.fps, thresholds)
    drift = 0.0
    for side in SIDES:
        for kind in ("heel", "toe"):
            p = points.get((side, kind))
            if p is not None:
                drift = max(drift, _largest_drift(p.position, getattr(contacts[side], kind)))
    landings = foot_plants(contacts)
    return _Feet(
        cycle_speed(path, motion.fps, landings),
        skating_from_points(points, contacts, motion.fps),
        drift,
        _cycle_speeds(path, motion.fps, landings),
    )


def output_speed(motion: Motion) -> float:
    """The ground speed (m/s) at which `quality_report` matches ``motion`` with the takes."""
    return _feet_figures(motion, forward_kinematics(motion)).speed


def _cycle_speeds(path: np.ndarray, fps: float, landings: list[tuple[int, str]]) -> tuple[float, ...]:
    """Ground speed of every whole cycle (one foot's landing to its next), m/s."""
    out: list[float] = []
    for side in SIDES:
        frames = [f for f, s in landings if s == side]
        for a, b in itertools.pairwise(frames):
            out.append(float(np.linalg.norm(path[b, [0, 2]] - path[a, [0, 2]])) * fps / (b - a))
    return tuple(out)


@dataclass(frozen=True)
class TakeFigures:
    """What the quality report compares with, for one training take: its speed (distance over
    time) and the range of its cycles' speeds (a take that starts and stops walks some cycles
    slower than its average), acceleration p99 of the pelvis and of all joints, skating."""

    source: str
    speed_mps: float
    speed_range: tuple[float, float]
    pelvis_accel_p99: float
    joint_accel_p99: float
    skating: float


def take_figures(source: str, motions: Sequence[Motion]) -> TakeFigures:
    """The figures of one take from its pieces (e.g. the unit instances cut from it): speed as
    distance over time, accelerations pooled over the pieces, skating over all their frame
    steps."""
    pelvis, joints, speeds, weights, skating, steps = [], [], [], [], [], []
    cycles: list[float] = []
    for m in motions:
        pos = forward_kinematics(m)
        if len(pos) >= 3:
            acc = np.linalg.norm(pos[2:] - 2.0 * pos[1:-1] + pos[:-2], axis=-1) * m.fps**2
            pelvis.append(acc[:, m.skeleton.pelvis])
            joints.append(acc.ravel())
        feet = _feet_figures(m, pos)
        speeds.append(feet.speed)
        cycles += feet.cycle_speeds or [feet.speed]
        weights.append(m.duration)
        skating.append(feet.skating)
        steps.append(max(m.n_frames - 1, 0))
    if not pelvis:
        raise MotionModelError(f"take {source!r} has no piece of three frames or more to measure")
    return TakeFigures(
        source=source,
        speed_mps=float(np.average(speeds, weights=np.maximum(weights, 1e-9))),
        speed_range=(float(min(cycles)), float(max(cycles))),
        pelvis_accel_p99=percentile_99(np.concatenate(pelvis)),
        joint_accel_p99=percentile_99(np.concatenate(joints)),
        skating=float(np.average(skating, weights=np.maximum(steps, 1))),
    )


@dataclass(frozen=True)
class QualityReference:
    """The training takes' figures, kept with a model (JSON-able through ``to_dict``)."""

    takes: tuple[TakeFigures, ...]

    @classmethod
    def from_takes(cls, takes: Mapping[str, Sequence[Motion]]) -> QualityReference:
        """From the pieces of each take, keyed by the take's name."""
        if not takes:
            raise MotionModelError("a quality reference needs at least one take")
        return cls(tuple(take_figures(name, motions) for name, motions in takes.items()))

    def to_dict(self) -> dict[str, Any]:
        return {"takes": [asdict(t) for t in self.takes]}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> QualityReference:
        return cls(tuple(TakeFigures(**{**t, "speed_range": tuple(t["speed_range"])}) for t in data["takes"]))

    @functools.cached_property
    def median_accel(self) -> tuple[float, float]:
        """(pelvis, joints) median over the takes of their acceleration p99."""
        return (
            float(np.median([t.pelvis_accel_p99 for t in self.takes])),
            float(np.median([t.joint_accel_p99 for t in self.takes])),
        )

    def matched_accel(self, speed: float) -> tuple[float, float]:
        """(pelvis, joints) largest acceleration p99 among the takes nearest ``speed`` (m/s):
        those whose cycles' speeds reach it first, then by the distance of their range."""
        from motionmodel.analysis import contact_kernels  # numba's import costs a second

        if not self.takes:
            raise MotionModelError("a quality reference with no takes matches no speed")
        lo, hi, mean, pelvis, joints = self._columns
        k = min(len(mean), max(3, math.ceil(NEAREST_TAKES * len(mean))))
        if math.isfinite(speed) and self._finite:
            worst_pelvis, worst_joints = contact_kernels.nearest_takes(lo, hi, mean, pelvis, joints, speed, k)
            return float(worst_pelvis), float(worst_joints)
        # NaN sorts last in np.lexsort, which the compiled comparisons do not reproduce.
        gap = np.maximum(lo - speed, 0.0) + np.maximum(speed - hi, 0.0)
        near = np.lexsort((np.abs(mean - speed), gap))[:k]
        return float(max(pelvis[i] for i in near)), float(max(joints[i] for i in near))

    @functools.cached_property
    def _finite(self) -> bool:
        return bool(np.isfinite(self._columns).all())

    @functools.cached_property
    def _columns(self) -> np.ndarray:
        """(5, takes): lowest and highest cycle speed, speed, pelvis and joint acceleration p99."""
        rows = [
            (t.speed_range[0], t.speed_range[1], t.speed_mps, t.pelvis_accel_p99, t.joint_accel_p99)
            for t in self.takes
        ]
        return np.ascontiguousarray(np.array(rows, dtype=np.float64).T)

    @functools.cached_property
    def skating_limit(self) -> float:
        """The largest skating ratio among the takes."""
        return float(max(t.skating for t in self.takes))


@dataclass(frozen=True)
class QualityReport:
    """How natural an output is (see the module docstring). ``natural`` is the verdict;
    ``problems`` says what failed, in words a client can act on."""

    natural: bool
    problems: list[str]
    speed_mps: float
    pelvis_accel_p99: float
    joint_accel_p99: float
    pelvis_accel_ratio: float
    joint_accel_ratio: float
    pelvis_accel_ratio_to_median: float
    joint_accel_ratio_to_median: float
    skating: float
    skating_limit: float
    foot_plant_residual_m: float
    mahalanobis: float | None = None
    mahalanobis_limit: float | None = None
    constraint_errors: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {k: (round(v, 4) if isinstance(v, float) else v) for k, v in asdict(self).items()}


def _constraint_problems(errors: Mapping[str, float]) -> list[str]:
    out = []
    for name, value in errors.items():
        if name.endswith("_m") and value > POSITION_TOLERANCE_M:
            out.append(f"{name[:-2]} missed by {value:.3f} m (tolerance {POSITION_TOLERANCE_M} m)")
        elif name.endswith("_deg") and value > HEADING_TOLERANCE_DEG:
            out.append(f"{name[:-4]} missed by {value:.1f} degrees (tolerance {HEADING_TOLERANCE_DEG})")
        elif name.endswith("_s") and value > DURATION_TOLERANCE_S:
            out.append(f"{name[:-2]} missed by {value:.3f} s (tolerance {DURATION_TOLERANCE_S} s)")
    return out


def quality_report(
    motions: Sequence[Motion],
    reference: QualityReference,
    *,
    mahalanobis: float | None = None,
    mahalanobis_limit: float | None = None,
    constraint_errors: Mapping[str, float] | None = None,
) -> QualityReport:
    """The quality report of a synthesised output (K characters: the worst character counts).

    Parameters
    ----------
    motions : the output's characters
    reference : the model's training takes
    mahalanobis, mahalanobis_limit : the parameters' distance under the prior and the largest
        the model accepts
    constraint_errors : residuals of a constraint solve (names ending ``_m``, ``_deg``, ``_s``)
    """
    if not motions:
        raise MotionModelError("a quality report needs at least one motion")
    rows = []
    for m in motions:
        pos = forward_kinematics(m)
        pelvis, joints = acceleration_p99(m, pos)
        feet = _feet_figures(m, pos)
        ref_p, ref_j = reference.matched_accel(feet.speed)
        rows.append((feet.speed, pelvis, joints, pelvis / ref_p, joints / ref_j, feet.skating, feet.drift))
    speed, pelvis, joints, ratio_p, ratio_j, skating, drift = max(rows, key=lambda r: max(r[3], r[4]))
    med_p, med_j = reference.median_accel
    skating = max(r[5] for r in rows)
    drift = max(r[6] for r in rows)
    problems = []
    if not ratio_p <= ACCELERATION_RATIO_LIMIT:
        problems.append(
            f"pelvis acceleration p99 {pelvis:.1f} m/s2 is {ratio_p:.2f}x that of the jerkiest training take "
            f"nearest its speed, {speed:.2f} m/s (allowed {ACCELERATION_RATIO_LIMIT}x)"
        )
    if not ratio_j <= ACCELERATION_RATIO_LIMIT:
        problems.append(
            f"joint acceleration p99 {joints:.1f} m/s2 is {ratio_j:.2f}x that of the jerkiest training take "
            f"nearest its speed, {speed:.2f} m/s (allowed {ACCELERATION_RATIO_LIMIT}x)"
        )
    # A ratio finer than one frame step cannot be met or missed by a short output (two steps
    # are 40 frame steps, one sliding step 2.5%): it may always slide for one step.
    steps = min(m.n_frames for m in motions) - 1
    limit = max(reference.skating_limit, 1.0 / max(steps, 1))
    if skating > limit + 1e-12:
        problems.append(
            f"feet slide on {skating:.1%} of frame steps; the training takes at most "
            f"{reference.skating_limit:.1%}"
        )
    if mahalanobis is not None and mahalanobis_limit is not None and mahalanobis > mahalanobis_limit:
        problems.append(
            f"parameters {mahalanobis:.1f} from the mean under the prior (allowed {mahalanobis_limit:.1f})"
        )
    errors = dict(constraint_errors or {})
    problems += _constraint_problems(errors)
    return QualityReport(
        natural=not problems,
        problems=problems,
        speed_mps=speed,
        pelvis_accel_p99=pelvis,
        joint_accel_p99=joints,
        pelvis_accel_ratio=ratio_p,
        joint_accel_ratio=ratio_j,
        pelvis_accel_ratio_to_median=pelvis / med_p,
        joint_accel_ratio_to_median=joints / med_j,
        skating=skating,
        skating_limit=limit,
        foot_plant_residual_m=drift,
        mahalanobis=mahalanobis,
        mahalanobis_limit=mahalanobis_limit,
        constraint_errors=errors,
    )
