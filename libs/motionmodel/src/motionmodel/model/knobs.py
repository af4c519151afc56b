"""Named knobs: measured attributes of the training units mapped onto (alpha, beta).

Every training unit is measured (speed, stride, cadence, duration, arm swing, turn, root-height
range). A request fixes some attributes; the parameters come from a ridge regression of the
training parameters onto the requested attributes (so the unrequested ones take their mean
given the requested ones: for an attribute unrelated to the request, its training mean), then
the attributes the model computes exactly from (alpha, beta) (duration, cadence, stride, speed)
are brought onto their targets by a few Gauss-Newton steps of least prior norm, and a turn is
met exactly by bending the path. Each knob reports its R^2 (how much of the attribute the
parameters explain, leave-one-out) and its training range.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.units import MotionUnit

KNOB_UNITS = {
    "speed": "m/s",
    "stride": "m",
    "cadence": "steps/min",
    "duration": "s",
    "arm_swing": "deg",
    "turn": "deg",
    "root_height_range": "m",
}
EXACT = ("duration", "cadence", "stride", "speed")
"""Knobs computed from (alpha, beta) exactly and met by Gauss-Newton refinement."""
RANGE_MARGIN = 0.25
"""How far beyond the training range (as a share of it) a request may reach."""
MAX_TURN_DEG = 90.0
"""Largest turn per cycle a request may ask for (met by bending the path)."""
RIDGE = 1e-2


@dataclass(frozen=True, eq=False)
class KnobSet:
    """The knobs of one model.

    Attributes
    ----------
    names : knob names, in column order
    values : array (N, A), the attributes of the N training units
    params : array (N, m + n), their (alpha, beta)
    r2 : array (A,), leave-one-out R^2 of each attribute predicted linearly from (alpha, beta)
    """

    names: tuple[str, ...]
    values: np.ndarray
    params: np.ndarray
    r2: np.ndarray

    def index(self, name: str) -> int:
        if name not in self.names:
            raise ModelError(f"unknown knob {name!r}; this model has {', '.join(self.names)}")
        return self.names.index(name)

    def training_range(self, name: str) -> tuple[float, float]:
        col = self.values[:, self.index(name)]
        return float(np.nanmin(col)), float(np.nanmax(col))

    def allowed_range(self, name: str) -> tuple[float, float]:
        if name == "turn":
            return -MAX_TURN_DEG, MAX_TURN_DEG
        lo, hi = self.training_range(name)
        span = max(hi - lo, 1e-6 * max(abs(lo), abs(hi), 1.0))
        # Every attribute but the turn is a magnitude: never allow a negative one.
        return max(lo - RANGE_MARGIN * span, 0.0), hi + RANGE_MARGIN * span

    def describe(self) -> list[dict[str, Any]]:
        """Per knob: name, unit, R^2, training range, allowed range, mean (JSON-able)."""
        out = []
        for k, name in enumerate(self.names):
            lo, hi = self.training_range(name)
            alo, ahi = self.allowed_range(name)
            out.append(
                {
                    "name": name,
                    "unit": KNOB_UNITS.get(name, ""),
                    "r2": round(float(self.r2[k]), 4),
                    "training_range": [lo, hi],
                    "allowed_range": [alo, ahi],
                    "mean": float(np.nanmean(self.values[:, k])),
                }
            )
        return out


def unit_attributes(unit: MotionUnit) -> dict[str, float]:
    """The knob attributes of one unit instance (character 1), as ``measure`` reports them on
    a steady chain of this instance: stride is the ground distance the pelvis covers from the
    unit's first frame to its last (one cycle, left landing to left landing), speed that
    distance over the unit's duration, cadence two steps per cycle."""
    motion = unit.motions[0]
    ms = measure(motion)
    duration = motion.duration
    pelvis = motion.skeleton.pelvis
    pos = forward_kinematics(motion[0 : motion.n_frames : max(motion.n_frames - 1, 1)])[:, pelvis]
    stride = float(np.linalg.norm(pos[-1, [0, 2]] - pos[0, [0, 2]]))
    h = np.unwrap(ops.headings(motion))
    return {
        "speed": stride / duration if duration > 0 else math.nan,
        "stride": stride,
        "cadence": 120.0 / duration if duration > 0 else math.nan,
        "duration": duration,
        "arm_swing": ms.arm_swing_deg,
        "turn": float(np.degrees(h[-1] - h[0])),
        "root_height_range": ms.root_height_range_m,
    }


def _loo_r2(X: np.ndarray, y: np.ndarray, lam: float) -> float:
    """Leave-one-out R^2 of ridge regression y ~ X (closed form through the hat matrix)."""
    n = len(y)
    if n < 3 or np.nanstd(y) == 0:
        return 0.0
    Xc = np.column_stack([np.ones(n), X])
    reg = lam * np.eye(Xc.shape[1])
    reg[0, 0] = 0.0
    H = Xc @ np.linalg.solve(Xc.T @ Xc + reg, Xc.T)
    resid = (y - H @ y) / np.maximum(1.0 - np.diag(H), 1e-9)
    return float(1.0 - np.sum(resid**2) / np.sum((y - y.mean()) ** 2))


def fit_knobs(model: DeformableModel, units: Sequence[MotionUnit], params: np.ndarray) -> DeformableModel:
    """The model with its knobs: every unit measured, R^2 per knob from (alpha, beta)."""
    rows = [unit_attributes(u) for u in units]
    names = tuple(n for n in KNOB_UNITS if all(np.isfinite(r[n]) for r in rows))
    values = np.array([[r[n] for n in names] for r in rows])
    z = params / np.maximum(model.sigma, 1e-12)
    r2 = np.array([_loo_r2(z, values[:, k], RIDGE * len(units)) for k in range(len(names))])
    return dataclasses.replace(model, knobs=KnobSet(names, values, params, r2))


# -- requests ------------------------------------------------------------------------------------


def check_request(model: DeformableModel, request: Mapping[str, float]) -> dict[str, float]:
    """Validated knob targets, or ModelError naming the knobs and ranges allowed."""
    knobs = model.knobs
    if knobs is None:
        raise ModelError("this model was trained without knobs")
    out = {}
    for name, value in request.items():
        knobs.index(name)
        v = float(value)
        lo, hi = knobs.allowed_range(name)
        if not (math.isfinite(v) and lo <= v <= hi):
            tlo, thi = knobs.training_range(name)
            raise ModelError(
                f"knob {name}={value} is outside what this model can do: allowed {lo:.3g} to {hi:.3g} "
                f"{KNOB_UNITS.get(name, '')} (training range {tlo:.3g} to {thi:.3g})"
            )
        out[name] = v
    return out


def regressed_parameters(model: DeformableModel, targets: Mapping[str, float]) -> np.ndarray:
    """(alpha, beta) from a ridge regression of the training parameters on the requested
    attributes (standardised), evaluated at the targets. No targets: the mean (zeros)."""
    knobs = model.knobs
    names = [n for n in targets if n != "turn"]
    if knobs is None or not names:
        return np.zeros(model.n_parameters)
    cols = [knobs.index(n) for n in names]
    A = knobs.values[:, cols]
    mu, sd = A.mean(axis=0), np.maximum(A.std(axis=0), 1e-12)
    As = (A - mu) / sd
    P = knobs.params
    coef = np.linalg.solve(As.T @ As + RIDGE * len(A) * np.eye(len(cols)), As.T @ (P - P.mean(axis=0)))
    t = (np.array([targets[n] for n in names]) - mu) / sd
    return P.mean(axis=0) + t @ coef


def _exact_values(
    model: DeformableModel, p: np.ndarray, names: Sequence[str]
) -> tuple[np.ndarray, np.ndarray]:
    """Exact attribute values at p and their Jacobian (rows d value / d p)."""

    alpha, beta = model.split(p)
    z = model.log_increments(beta)
    steps = np.exp(z)
    frames = float(steps.sum())
    dur = frames / model.fps
    d_dur = np.concatenate([np.zeros(model.m), (steps @ model.timing.components.T) / model.fps])
    # Pelvis ground displacement over the unit: linear in alpha.
    w = model.layout.width
    cw = model.column_weights
    comp = model.geometry.components / cw
    mean = model.geometry.mean / cw
    last = (model.n_ref - 1) * w
    dx = mean[last] - mean[0] + alpha @ (comp[:, last] - comp[:, 0])
    dz = mean[last + 1] - mean[1] + alpha @ (comp[:, last + 1] - comp[:, 1])
    dist = max(float(np.hypot(dx, dz)), 1e-9)
    d_dist = np.concatenate(
        [
            ((comp[:, last] - comp[:, 0]) * dx + (comp[:, last + 1] - comp[:, 1]) * dz) / dist,
            np.zeros(model.n),
        ]
    )
    values, rows = [], []
    for name in names:
        if name == "duration":
            values.append(dur)
            rows.append(d_dur)
        elif name == "cadence":
            values.append(120.0 / dur)
            rows.append(-120.0 / dur**2 * d_dur)
        elif name == "stride":
            values.append(dist)
            rows.append(d_dist)
        elif name == "speed":
            # Distance over duration, as ``measure`` reports it over whole cycles.
            values.append(dist / dur)
            rows.append(d_dist / dur - dist / dur**2 * d_dur)
    return np.array(values), np.array(rows)


def exact_attributes(model: DeformableModel, p: np.ndarray, names: Sequence[str]) -> np.ndarray:
    """The attributes ``names`` (among duration, cadence, stride, speed) of one cycle played
    with [alpha, beta] ``p``, computed from the parameters (no synthesis)."""
    return _exact_values(model, p, names)[0]


def parameters_for(
    model: DeformableModel, request: Mapping[str, float], *, iterations: int = 8
) -> tuple[np.ndarray, float]:
    """(alpha, beta) concatenated and the extra turn (radians) that realise a knob request.

    Raises
    ------
    ModelError
        unknown knob, or a value outside the allowed range
    """
    targets = check_request(model, request)
    p = regressed_parameters(model, targets)
    exact = [n for n in EXACT if n in targets]
    if exact:
        goal = np.array([targets[n] for n in exact])
        p = _meet_smooth(model, p, exact, goal, iterations)
    turn = 0.0
    if "turn" in targets:
        alpha, _ = model.split(p)
        natural = float(np.degrees(_heading_change(model, alpha)))
        turn = math.radians(targets["turn"] - natural)
    return p, turn


def _meet_smooth(
    model: DeformableModel, start: np.ndarray, names: Sequence[str], goal: np.ndarray, iterations: int
) -> np.ndarray:
    """Gauss-Newton steps of least prior norm from ``start`` onto the smooth attributes."""
    var = model.sigma**2
    p = start
    for _ in range(iterations):
        f, J = _exact_values(model, p, names)
        err = goal - f
        if np.all(np.abs(err) <= 1e-4 * np.abs(goal)):
            break
        JS = J * var
        p = p + JS.T @ np.linalg.solve(J @ JS.T + 1e-12 * np.eye(len(names)), err)
    return p


def _heading_change(model: DeformableModel, alpha: np.ndarray) -> float:
    poses = model.shape(alpha)
    return float(poses[-1, 3] - poses[0, 3])
