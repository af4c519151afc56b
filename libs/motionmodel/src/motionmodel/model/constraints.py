"""Constraint-based synthesis: MAP parameters of a chain under the prior (Min, Chen & Chai 2009).

``argmin sum_c ||f_c(M(alpha, beta)) - c||^2 / tol_c^2 + (p - p0)' S^-1 (p - p0) + sum_k turn_k^2 /
sigma_turn^2`` by scipy's Levenberg-Marquardt. Constraints: where the root ends and which way
it faces, the total duration, where given feet land, where a hand is at a keyframe. The root
path is evaluated in closed form from the components (it is linear in alpha before the path
bend), which keeps a solve within milliseconds; joint positions for foot and hand targets come
from forward kinematics of the one frame they need.

Unknowns: by default one (alpha, beta) for the whole chain (one gait) plus a turn per piece;
with foot or hand targets, an (alpha, beta, turn) per piece.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import least_squares

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.synthesis import Piece, Span, bend_path, rotate_ground, span_range

SIGMA_TURN = math.radians(30.0)
"""Prior spread of the extra turn per piece: turning costs like a one-sigma style change."""
TURN_RADIUS = 1.0
"""Radius (m) of the turn in the initial guess for a target off to the side or behind."""


@dataclass(frozen=True)
class FootPlant:
    """The landing of ``side``'s foot that opens (left) or splits (right) piece ``piece``
    puts the foot joint at ground point ``point`` (x, z metres)."""

    piece: int
    side: str
    point: tuple[float, float]


@dataclass(frozen=True)
class HandTarget:
    """Joint ``joint`` (a hand) is at world ``point`` (x, y, z metres) at keyframe ``keyframe``
    (a label on the unit's reference axis) of piece ``piece``."""

    piece: int
    keyframe: str
    joint: str
    point: tuple[float, float, float]


@dataclass(frozen=True)
class Constraints:
    """What a synthesised chain must do. Angles in radians, positions in metres, time in s.

    ``end_heading`` is the walking direction at the end: the pelvis heading with the unit's
    typical sway at its last keyframe taken out.
    """

    end_position: tuple[float, float] | None = None
    end_heading: float | None = None
    duration: float | None = None
    foot_plants: tuple[FootPlant, ...] = ()
    hand_targets: tuple[HandTarget, ...] = ()
    position_tolerance: float = 0.005
    heading_tolerance: float = math.radians(0.5)
    duration_tolerance: float = 0.005

    def is_empty(self) -> bool:
        return (
            self.end_position is None
            and self.end_heading is None
            and self.duration is None
            and not self.foot_plants
            and not self.hand_targets
        )


@dataclass(frozen=True, eq=False)
class Solution:
    """A solved chain: its pieces, how far each constraint is from its target, and the cost."""

    pieces: list[Piece]
    errors: dict[str, float]
    mahalanobis: float
    seconds: float
    evaluations: int
    meta: dict[str, object] = field(default_factory=dict)


class _RootPath:
    """Character 1's x, z, heading on the reference axis as affine functions of alpha."""

    def __init__(self, model: DeformableModel) -> None:
        w = model.layout.width
        cols = (np.arange(model.n_ref)[:, None] * w + np.array([0, 1, 3])[None]).reshape(-1)
        cw = model.column_weights[cols]
        self.mean = (model.geometry.mean[cols] / cw).reshape(model.n_ref, 3)
        self.comp = (model.geometry.components[:, cols] / cw).reshape(model.m, model.n_ref, 3)

    def poses(self, alpha: np.ndarray) -> np.ndarray:
        return self.mean + np.tensordot(alpha, self.comp, axes=1)


def _frame_of(model: DeformableModel, label: str) -> int:
    for k in model.keyframes:
        if k.label == label:
            return k.frame
    raise ModelError(
        f"no keyframe {label!r} in this unit; it has {', '.join(k.label for k in model.keyframes)}"
    )


class _EndTerms(NamedTuple):
    """Per piece and reference step: the bend's cosine and sine (masked to the piece's span)
    and the turned steps; per piece: frame yaw, end heading, world displacement."""

    cos: np.ndarray
    sin: np.ndarray
    bx: np.ndarray
    bz: np.ndarray
    yaws: np.ndarray
    h1: np.ndarray
    wx: np.ndarray
    wz: np.ndarray


class _Chain:
    """The chain's placement per piece, mirroring ``synthesis.play``."""

    def __init__(
        self, model: DeformableModel, spans: Sequence[Span], start: np.ndarray, heading: float
    ) -> None:
        self.model = model
        self.spans = [span_range(model, s) for s in spans]
        self.root = _RootPath(model)
        self.start = start
        self.heading = heading
        ref = self.root.mean
        self._lo = np.array([lo for lo, _ in self.spans])
        self._hi = np.array([hi for _, hi in self.spans])
        t = np.arange(model.n_ref - 1)[None]
        span = np.maximum(self._hi - self._lo, 1)[:, None]
        # The bend's heading ramp at each step's midpoint, as in synthesis.bend_path.
        self._step_fraction = (t - self._lo[:, None] + 0.5) / span
        self._step_mask = ((t >= self._lo[:, None]) & (t < self._hi[:, None])).astype(np.float64)
        # The typical sway of the pelvis heading at the unit's last frame, from the mean cycle.
        self.end_sway = float(ref[-1, 2] - np.mean(ref[:, 2]))
        # For end_pose_jacobian: the components' per-step ground displacement (m, n_ref - 1, 2)
        # and their heading at each piece's first and last frame (pieces, m).
        comp = self.root.comp
        self._step_comp = np.diff(comp[:, :, :2], axis=1)
        self._heading_lo = comp[:, self._lo, 2].T
        self._heading_hi = comp[:, self._hi, 2].T

    def place(
        self, alphas: np.ndarray, turns: np.ndarray
    ) -> list[tuple[np.ndarray, np.ndarray, float, np.ndarray]]:
        """Per piece: (bent x/z/h rows, its base (2,), world yaw, world position (2,))."""
        pos, yaw, yaw_end = self.start.copy(), self.heading, self.heading
        out = []
        for k, (lo, hi) in enumerate(self.spans):
            p = self.root.poses(alphas[k])[lo : hi + 1]
            full = np.zeros((len(p), 4))
            full[:, [0, 1, 3]] = p
            bent = bend_path(full, np.array([0, 4]), float(turns[k]))[:, [0, 1, 3]]
            base = bent[0, :2].copy()
            if k > 0:
                yaw = yaw_end - bent[0, 2]
            out.append((bent, base, yaw, pos.copy()))
            ex, ez = rotate_ground(yaw, bent[-1, 0] - base[0], bent[-1, 1] - base[1])
            pos = pos + np.array([ex, ez])
            yaw_end = float(bent[-1, 2] + yaw)
        return out

    def _end_terms(self, alphas: np.ndarray, turns: np.ndarray) -> _EndTerms:
        """What ``end_pose`` and its Jacobian share, all pieces at once on the full reference
        axis (each piece's own span masked in)."""
        rows = self.root.mean[None] + np.einsum("km,mtc->ktc", alphas, self.root.comp)
        n_pieces = len(self.spans)
        steps = np.diff(rows[:, :, :2], axis=1)
        mid = turns[:, None] * self._step_fraction
        cos, sin = np.cos(mid) * self._step_mask, np.sin(mid) * self._step_mask
        bx = cos * steps[..., 0] + sin * steps[..., 1]
        bz = -sin * steps[..., 0] + cos * steps[..., 1]
        k = np.arange(n_pieces)
        h0 = rows[k, self._lo, 2]
        h1 = rows[k, self._hi, 2] + turns
        # Each piece's frame yaw continues the previous piece's end heading.
        yaws = np.empty(n_pieces)
        yaws[0] = self.heading
        if n_pieces > 1:
            yaws[1:] = self.heading + np.cumsum(h1[:-1] - h0[1:])
        disp_x, disp_z = bx.sum(axis=1), bz.sum(axis=1)
        wx, wz = rotate_ground(yaws, disp_x, disp_z)
        return _EndTerms(cos, sin, bx, bz, yaws, h1, wx, wz)

    def end_pose(self, alphas: np.ndarray, turns: np.ndarray) -> tuple[np.ndarray, float, float]:
        """The chain's end: root (x, z), root heading, and the last piece's end heading (its h
        plus its frame yaw), all pieces at once (the same sums as ``place``)."""
        t = self._end_terms(alphas, turns)
        end = self.start + np.array([t.wx.sum(), t.wz.sum()])
        return end, float(t.yaws[-1] + t.h1[-1]), float(t.yaws[-1])

    def end_pose_jacobian(self, alphas: np.ndarray, turns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Derivatives of :meth:`end_pose`'s root (x, z) and root heading by each piece's alpha
        and turn, in closed form: (3, pieces, m) and (3, pieces), rows x, z, heading.

        A piece's ground displacement is linear in its alpha before the bend turns its steps;
        the bend turns step t by ``turn * fraction_t`` (so d/dturn rotates each step by 90
        degrees, scaled by its fraction); a piece's frame yaw adds the heading changes of the
        pieces before it, so the alphas and turns of earlier pieces also turn every later
        piece's displacement. Equal to finite differences of ``end_pose`` (tested)."""
        t = self._end_terms(alphas, turns)
        n_pieces = len(self.spans)
        dx_comp, dz_comp = self._step_comp[..., 0], self._step_comp[..., 1]
        disp_x_alpha = t.cos @ dx_comp.T + t.sin @ dz_comp.T  # (pieces, m)
        disp_z_alpha = -t.sin @ dx_comp.T + t.cos @ dz_comp.T
        disp_x_turn = (self._step_fraction * t.bz).sum(axis=1)
        disp_z_turn = -(self._step_fraction * t.bx).sum(axis=1)
        cy, sy = np.cos(t.yaws), np.sin(t.yaws)
        # yaw_k = heading + sum_{p<k} h1_p - sum_{1<=p<=k} h0_p: by piece p's alpha and turn.
        before = np.tril(np.ones((n_pieces, n_pieces)), -1)
        through = np.tril(np.ones((n_pieces, n_pieces)))
        through[:, 0] = 0.0
        yaw_alpha = before[:, :, None] * self._heading_hi[None] - through[:, :, None] * self._heading_lo[None]
        # d(world displacement)/d(yaw) turns it by 90 degrees: (wz, -wx).
        d_alpha = np.empty((3, n_pieces, self.model.m))
        d_alpha[0] = cy[:, None] * disp_x_alpha + sy[:, None] * disp_z_alpha
        d_alpha[0] += np.einsum("k,kpm->pm", t.wz, yaw_alpha)
        d_alpha[1] = -sy[:, None] * disp_x_alpha + cy[:, None] * disp_z_alpha
        d_alpha[1] -= np.einsum("k,kpm->pm", t.wx, yaw_alpha)
        d_alpha[2] = yaw_alpha[-1]
        d_alpha[2, -1] += self._heading_hi[-1]
        d_turn = np.empty((3, n_pieces))
        d_turn[0] = cy * disp_x_turn + sy * disp_z_turn + t.wz @ before
        d_turn[1] = -sy * disp_x_turn + cy * disp_z_turn - t.wx @ before
        d_turn[2] = 1.0
        return d_alpha, d_turn

    def joint_world(
        self,
        placed: tuple[np.ndarray, np.ndarray, float, np.ndarray],
        alpha: np.ndarray,
        lo: int,
        frame: int,
        joint: int,
        turn: float,
    ) -> np.ndarray:
        """World position of ``joint`` at reference ``frame`` of a placed piece."""
        bent, base, yaw, pos = placed
        model = self.model
        pose = model.shape(alpha)[frame : frame + 1].copy()
        n = bent.shape[0]
        ramp = turn * (frame - lo) / max(n - 1, 1)
        pose[0, :2] = 0.0
        pose[0, 3] += ramp
        motion = model.layout.characters[0].decode(
            pose[:, : model.layout.characters[0].width], np.zeros(2), 0.0, model.fps
        )
        fk = forward_kinematics(motion)[0]
        pelvis = fk[motion.skeleton.pelvis]
        offset = fk[joint] - pelvis
        ox, oz = rotate_ground(yaw, offset[0], offset[2])
        px, pz = rotate_ground(yaw, bent[frame - lo, 0] - base[0], bent[frame - lo, 1] - base[1])
        return np.array([pos[0] + px + ox, pelvis[1] + offset[1], pos[1] + pz + oz])


def _initial_turns(
    target: np.ndarray, heading: float, start: np.ndarray, n: int, stride: float
) -> np.ndarray:
    """Turns of a turn-then-straight path to the target: an arc of TURN_RADIUS, then a line."""
    rel = target - start
    # Into the start frame (heading 0 faces +Z).
    x, z = rotate_ground(-heading, rel[0], rel[1])
    if abs(x) < 1e-9 and z >= 0:
        return np.zeros(n)
    s = 1.0 if x >= 0 else -1.0
    phis = np.linspace(0.0, 2.0 * np.pi, 721)
    px, pz = s * TURN_RADIUS * (1.0 - np.cos(phis)), TURN_RADIUS * np.sin(phis)
    hx, hz = np.sin(s * phis), np.cos(s * phis)
    dx, dz = x - px, z - pz
    cross = hx * dz - hz * dx
    ok = np.flatnonzero((np.sign(cross[:-1]) != np.sign(cross[1:])) & ((hx * dx + hz * dz)[:-1] > 0))
    phi = phis[ok[0]] if len(ok) else float(np.arctan2(x, z)) * s
    arc = TURN_RADIUS * phi
    turn_pieces = max(1, min(n, math.ceil(arc / max(stride, 1e-6))))
    turns = np.zeros(n)
    turns[:turn_pieces] = s * phi / turn_pieces
    return turns


def _stride(model: DeformableModel) -> float:
    root = _RootPath(model).mean
    return float(np.hypot(root[-1, 0] - root[0, 0], root[-1, 1] - root[0, 1]))


def suggested_cycles(
    model: DeformableModel,
    target: tuple[float, float],
    *,
    start: tuple[float, float] = (0.0, 0.0),
    heading: float = 0.0,
) -> int:
    """Cycles of the mean stride that cover a turn-then-straight path to ``target``."""
    stride = _stride(model)
    t, s0 = np.asarray(target, float), np.asarray(start, float)
    turns = _initial_turns(t, heading, s0, 1, 1e9)
    phi = abs(float(turns[0]))
    length = TURN_RADIUS * phi + max(float(np.linalg.norm(t - s0)) - TURN_RADIUS * min(phi, 1.0), 0.0)
    return max(1, round(length / max(stride, 1e-6)))


def solve(
    model: DeformableModel,
    spans: Sequence[Span],
    constraints: Constraints,
    *,
    start: tuple[float, float] = (0.0, 0.0),
    heading: float = 0.0,
    prior_center: np.ndarray | None = None,
    per_piece: bool | None = None,
    max_evaluations: int = 400,
) -> Solution:
    """MAP parameters of a chain of pieces (spans "cycle"/"first"/"second") under constraints.

    Parameters
    ----------
    start, heading : where the chain begins (x, z metres) and its first piece's mean heading
    prior_center : [alpha, beta] the prior is centred on (knob parameters), default zeros
    per_piece : one (alpha, beta) per piece instead of one for the chain; default: only with
        foot or hand targets

    Returns
    -------
    Solution, with ``errors`` in metres (positions), degrees (heading) and seconds
    """
    t0 = time.perf_counter()
    n_pieces = len(spans)
    if n_pieces == 0:
        raise ModelError("a chain needs at least one piece")
    for fp in constraints.foot_plants:
        if not 0 <= fp.piece < n_pieces or fp.side not in ("left", "right"):
            raise ModelError(
                f"foot plant {fp}: piece must be in 0..{n_pieces - 1} and side 'left' or 'right'"
            )
    for ht in constraints.hand_targets:
        if not 0 <= ht.piece < n_pieces:
            raise ModelError(f"hand target {ht}: piece must be in 0..{n_pieces - 1}")
    if per_piece is None:
        per_piece = bool(constraints.foot_plants or constraints.hand_targets)
    m, _n, P = model.m, model.n, model.n_parameters
    center = np.zeros(P) if prior_center is None else np.asarray(prior_center, dtype=np.float64)
    sigma = np.maximum(model.sigma, 1e-12)
    chain = _Chain(model, spans, np.asarray(start, float), float(heading))
    skeleton = model.layout.characters[0].skeleton
    foot_jobs = []
    for fp in constraints.foot_plants:
        if model.feet is None:
            raise ModelError("this model has no foot joints, so it cannot take foot plants")
        lo, _ = chain.spans[fp.piece]
        frame = lo if fp.side == "left" else model.split_frame
        if frame is None or frame < lo:
            raise ModelError(f"piece {fp.piece} ({spans[fp.piece]}) has no {fp.side} landing")
        foot_jobs.append((fp, frame, model.feet.legs[fp.side][2]))
    hand_jobs = []
    for ht in constraints.hand_targets:
        hand_jobs.append((ht, _frame_of(model, ht.keyframe), skeleton.index(ht.joint)))
    n_sets = n_pieces if per_piece else 1

    def unpack(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        params = x[: n_sets * P].reshape(n_sets, P)
        if not per_piece:
            params = np.repeat(params, n_pieces, axis=0)
        return params, x[n_sets * P :]

    c = constraints

    def residuals(x: np.ndarray) -> np.ndarray:
        params, turns = unpack(x)
        out = [model.whiten(x[: n_sets * P].reshape(n_sets, P) - center).ravel(), turns / SIGMA_TURN]
        if c.end_position is not None or c.end_heading is not None:
            end, end_yaw, _ = chain.end_pose(params[:, :m], turns)
            if c.end_position is not None:
                out.append((end - np.asarray(c.end_position)) / c.position_tolerance)
            if c.end_heading is not None:
                d = end_yaw - chain.end_sway - c.end_heading
                out.append(np.array([math.remainder(d, 2.0 * math.pi) / c.heading_tolerance]))
        placed = chain.place(params[:, :m], turns) if (foot_jobs or hand_jobs) else []
        if c.duration is not None:
            total = sum(
                float(np.exp(model.log_increments(params[k, m:]))[lo:hi].sum())
                for k, (lo, hi) in enumerate(chain.spans)
            )
            out.append(np.array([(total / model.fps - c.duration) / c.duration_tolerance]))
        for fp, frame, joint in foot_jobs:
            k = fp.piece
            w = chain.joint_world(placed[k], params[k, :m], chain.spans[k][0], frame, joint, float(turns[k]))
            out.append((w[[0, 2]] - np.asarray(fp.point)) / c.position_tolerance)
        for ht, frame, joint in hand_jobs:
            k = ht.piece
            w = chain.joint_world(placed[k], params[k, :m], chain.spans[k][0], frame, joint, float(turns[k]))
            out.append((w - np.asarray(ht.point)) / c.position_tolerance)
        return np.concatenate(out)

    def jacobian(x: np.ndarray) -> np.ndarray:
        """d residuals / dx in closed form, for the residuals above without foot, hand or
        duration terms (those are left to finite differences)."""
        params, turns = unpack(x)
        n_x = n_sets * P + n_pieces
        blocks = [np.zeros((n_sets * P, n_x)), np.zeros((n_pieces, n_x))]
        blocks[0][:, : n_sets * P] = np.kron(np.eye(n_sets), model.prior_whitener)
        blocks[1][:, n_sets * P :] = np.eye(n_pieces) / SIGMA_TURN
        if c.end_position is not None or c.end_heading is not None:
            d_alpha, d_turn = chain.end_pose_jacobian(params[:, :m], turns)
            if not per_piece:  # one alpha shared by every piece
                d_alpha = d_alpha.sum(axis=1, keepdims=True)
            end_rows = np.zeros((3, n_x))
            end_rows[:, : n_sets * P].reshape(3, n_sets, P)[:, :, :m] = d_alpha
            end_rows[:, n_sets * P :] = d_turn
            if c.end_position is not None:
                blocks.append(end_rows[:2] / c.position_tolerance)
            if c.end_heading is not None:
                blocks.append(end_rows[2:] / c.heading_tolerance)
        return np.concatenate(blocks)

    closed_form = not (foot_jobs or hand_jobs or c.duration is not None)
    x0 = np.concatenate([np.tile(center, n_sets), np.zeros(n_pieces)])
    if c.end_position is not None:
        x0[n_sets * P :] = _initial_turns(
            np.asarray(c.end_position, float), heading, chain.start, n_pieces, _stride(model)
        )
    scale = np.concatenate([np.tile(sigma, n_sets), np.full(n_pieces, SIGMA_TURN)])
    if c.is_empty():
        result_x, nfev = x0, 0
    else:
        res = least_squares(
            residuals,
            x0,
            jac=jacobian if closed_form else "2-point",
            method="lm",
            x_scale=scale,
            max_nfev=max_evaluations,
            xtol=1e-8,
            ftol=1e-8,
        )
        result_x, nfev = res.x, int(res.nfev)
    params, turns = unpack(result_x)
    pieces = [Piece(params[k, :m], params[k, m:], spans[k], float(turns[k])) for k in range(n_pieces)]
    errors = _errors(chain, model, params, turns, c, foot_jobs, hand_jobs)
    maha = float(np.sqrt(np.mean([model.mahalanobis(p.alpha, p.beta) ** 2 for p in pieces])))
    return Solution(pieces, errors, maha, time.perf_counter() - t0, nfev, {"per_piece": per_piece})


def _errors(
    chain: _Chain,
    model: DeformableModel,
    params: np.ndarray,
    turns: np.ndarray,
    c: Constraints,
    foot_jobs: list,
    hand_jobs: list,
) -> dict[str, float]:
    m = model.m
    placed = chain.place(params[:, :m], turns)
    end, end_yaw, _ = chain.end_pose(params[:, :m], turns)
    out: dict[str, float] = {}
    if c.end_position is not None:
        out["end_position_m"] = float(np.linalg.norm(end - np.asarray(c.end_position)))
    if c.end_heading is not None:
        d = end_yaw - chain.end_sway - c.end_heading
        out["end_heading_deg"] = abs(math.degrees(math.remainder(d, 2.0 * math.pi)))
    if c.duration is not None:
        total = sum(
            float(np.exp(model.log_increments(params[k, m:]))[lo:hi].sum())
            for k, (lo, hi) in enumerate(chain.spans)
        )
        out["duration_s"] = abs(total / model.fps - c.duration)
    for i, (fp, frame, joint) in enumerate(foot_jobs):
        k = fp.piece
        w = chain.joint_world(placed[k], params[k, :m], chain.spans[k][0], frame, joint, float(turns[k]))
        out[f"foot_plant_{i}_m"] = float(np.linalg.norm(w[[0, 2]] - np.asarray(fp.point)))
    for i, (ht, frame, joint) in enumerate(hand_jobs):
        k = ht.piece
        w = chain.joint_world(placed[k], params[k, :m], chain.spans[k][0], frame, joint, float(turns[k]))
        out[f"hand_target_{i}_m"] = float(np.linalg.norm(w - np.asarray(ht.point)))
    return out
