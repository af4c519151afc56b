"""Constraint-based synthesis: where a walk ends, which way it faces, how long it takes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure, skating_ratio
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.errors import ModelError, UnnaturalMotionError
from motionmodel.model import constraints
from motionmodel.model.constraints import Constraints, FootPlant, HandTarget, _Chain, solve
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.synthesis import Span, synthesize_chain


@pytest.mark.parametrize("bearing", range(0, 360, 45))
def test_a_walk_ends_within_5_cm_of_a_point_3_to_8_m_away(walk_model: DeformableModel, bearing: int) -> None:
    rng = np.random.default_rng(bearing)
    distance = 3.0 + 5.0 * rng.random()
    target = (distance * math.sin(math.radians(bearing)), distance * math.cos(math.radians(bearing)))
    result = generate(walk_model, to=target)
    motion = result.motions[0]
    end = ops.pelvis_transforms(motion)[0][-1]
    assert math.hypot(end[0] - target[0], end[2] - target[1]) < 0.05
    start = ops.pelvis_transforms(motion)[0][0]
    assert abs(start[0]) < 1e-9 and abs(start[2]) < 1e-9
    assert skating_ratio(motion) <= 0.1


@pytest.mark.parametrize("cycles", [3, 5, 8])
def test_a_given_number_of_cycles_reaches_the_point(walk_model: DeformableModel, cycles: int) -> None:
    target = (-2.0, 5.0)
    result = generate(walk_model, to=target, cycles=cycles)
    assert result.meta["pieces"] == cycles + 1  # and the settle after the last landing
    end = ops.pelvis_transforms(result.motions[0])[0][-1]
    assert math.hypot(end[0] - target[0], end[2] - target[1]) < 0.02
    assert measure(result.motions[0]).step_count == 2 * cycles


def test_end_heading_and_duration(walk_model: DeformableModel) -> None:
    result = generate(walk_model, to=(4.0, 4.0), end_heading_deg=90.0, duration=6.0)
    errors = result.meta["constraint_errors"]
    assert isinstance(errors, dict)
    assert errors["end_position_m"] < 0.05 and errors["end_heading_deg"] < 3.0
    assert result.motions[0].duration == pytest.approx(6.0, abs=1.0 / walk_model.fps)
    assert skating_ratio(result.motions[0]) <= 0.1


def test_a_foot_plant_lands_where_asked(walk_model: DeformableModel) -> None:
    spans: list[Span] = ["cycle"] * 3
    free = generate(walk_model, cycles=3)
    assert walk_model.feet is not None
    heel = walk_model.feet.legs["right"][2]
    # Ask the right foot of the second cycle to land 15 cm to the side of where it would.
    assert walk_model.split_frame is not None
    frame = round(walk_model.warp()[-1] + walk_model.warp()[walk_model.split_frame])
    natural = forward_kinematics(free.motions[0])[frame, heel]
    point = (float(natural[0]) + 0.15, float(natural[2]))
    sol = solve(walk_model, spans, Constraints(foot_plants=(FootPlant(1, "right", point),)))
    assert sol.errors["foot_plant_0_m"] < 0.02
    assert sol.meta["per_piece"] is True
    # In the synthesised motion (feet cleaned up), the heel stands there through its stance.
    out = synthesize_chain(walk_model, sol.pieces)[0]
    total = sum(walk_model.warp(p.beta)[-1] for p in sol.pieces)
    landing = (
        walk_model.warp(sol.pieces[0].beta)[-1] + walk_model.warp(sol.pieces[1].beta)[walk_model.split_frame]
    )
    at = round(landing * (out.n_frames - 1) / total)
    stance = forward_kinematics(out)[at + 1 : at + 6, heel][:, [0, 2]]
    assert np.all(np.linalg.norm(stance - np.array(point), axis=1) < 0.02)


def test_a_hand_target_at_a_keyframe(walk_model: DeformableModel) -> None:
    sk = walk_model.layout.characters[0].skeleton
    hand = sk.names[sk.index("Hand_R")]
    target = HandTarget(0, "right_foot_strike", hand, (-0.35, 1.0, 0.75))
    sol = solve(walk_model, ["cycle"], Constraints(hand_targets=(target,)))
    assert sol.errors["hand_target_0_m"] < 0.01
    # In the synthesised motion, at the keyframe's (fractional) time between output frames.
    out = synthesize_chain(walk_model, sol.pieces)[0]
    key = next(k.frame for k in walk_model.keyframes if k.label == "right_foot_strike")
    warp = walk_model.warp(sol.pieces[0].beta)
    t = warp[key] * (out.n_frames - 1) / warp[-1]
    i, frac = int(t), t - int(t)
    pos = forward_kinematics(out)[:, sk.index(hand)]
    assert np.linalg.norm((1 - frac) * pos[i] + frac * pos[i + 1] - np.array(target.point)) < 0.03


def test_bad_constraints_are_refused(walk_model: DeformableModel) -> None:
    with pytest.raises(ModelError, match="piece must be"):
        solve(walk_model, ["cycle"], Constraints(foot_plants=(FootPlant(3, "left", (0.0, 0.0)),)))
    with pytest.raises(ModelError, match="no keyframe 'wave'"):
        solve(walk_model, ["cycle"], Constraints(hand_targets=(HandTarget(0, "wave", "Hand_R", (0, 1, 0)),)))
    with pytest.raises(ModelError, match="cycles or steps"):
        generate(walk_model, cycles=2, steps=3)


def test_an_unreachable_request_is_refused_with_what_is_reachable(walk_model: DeformableModel) -> None:
    reach = r"1 cycle of this walk reaches at most 2\.\d+ m; \(0, 8\) is 8\.00 m away and needs at least \d"
    with pytest.raises(ModelError, match=reach):
        generate(walk_model, cycles=1, to=(0.0, 8.0))
    with pytest.raises(UnnaturalMotionError, match="jerkiest training take"):
        generate(walk_model, cycles=1, to=(0.0, 8.0), allow_implausible=True)
    forced = generate(walk_model, cycles=1, to=(0.0, 8.0), allow_implausible=True, allow_unnatural=True)
    distance = forced.meta["mahalanobis"]
    assert isinstance(distance, float) and distance > 8.0
    assert forced.quality is not None and not forced.quality.natural
    assert forced.quality.pelvis_accel_ratio > 2.0


@pytest.mark.parametrize("spans", [["cycle"], ["first", "cycle", "cycle", "second"], ["cycle"] * 6])
def test_the_end_pose_jacobian_equals_central_differences(
    walk_model: DeformableModel, spans: list[Span]
) -> None:
    chain = _Chain(walk_model, spans, np.array([0.3, -0.2]), 0.7)
    rng = np.random.default_rng(len(spans))
    m = walk_model.m
    alphas = rng.standard_normal((len(spans), m)) * walk_model.sigma[:m]
    turns = rng.standard_normal(len(spans)) * 0.4
    d_alpha, d_turn = chain.end_pose_jacobian(alphas, turns)

    def end(a: np.ndarray, t: np.ndarray) -> np.ndarray:
        position, heading, _ = chain.end_pose(a, t)
        return np.array([position[0], position[1], heading])

    h = 1e-6
    for k in range(len(spans)):
        for j in range(m):
            step = np.zeros_like(alphas)
            step[k, j] = h
            numeric = (end(alphas + step, turns) - end(alphas - step, turns)) / (2 * h)
            np.testing.assert_allclose(d_alpha[:, k, j], numeric, atol=1e-7)
        step_t = np.zeros_like(turns)
        step_t[k] = h
        numeric = (end(alphas, turns + step_t) - end(alphas, turns - step_t)) / (2 * h)
        np.testing.assert_allclose(d_turn[:, k], numeric, atol=1e-7)


@pytest.mark.parametrize(
    ("target", "heading"), [((0.8, 2.2), None), ((-3.0, -2.0), None), ((4.0, 4.0), 90.0)]
)
def test_the_closed_form_solve_finds_what_finite_differences_find(
    walk_model: DeformableModel,
    target: tuple[float, float],
    heading: float | None,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    c = Constraints(end_position=target, end_heading=None if heading is None else math.radians(heading))
    spans: list[Span] = ["first", "cycle", "cycle", "cycle", "second"]
    closed = solve(walk_model, spans, c)
    real_least_squares = constraints.least_squares
    monkeypatch.setattr(
        constraints, "least_squares", lambda *a, **kw: real_least_squares(*a, **{**kw, "jac": "2-point"})
    )
    numeric = solve(walk_model, spans, c)
    assert closed.errors["end_position_m"] < 0.005 and numeric.errors["end_position_m"] < 0.005
    if heading is not None:
        assert closed.errors["end_heading_deg"] < 0.5
    # The same optimum: parameters within a thousandth of their prior spread, turns of 0.01 degree.
    for a, b in zip(closed.pieces, numeric.pieces, strict=True):
        np.testing.assert_allclose(a.alpha, b.alpha, atol=1e-3 * float(walk_model.sigma.max()))
        assert abs(a.turn - b.turn) < math.radians(0.01)
    assert closed.mahalanobis == pytest.approx(numeric.mahalanobis, rel=1e-3)
