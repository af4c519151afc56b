"""One call from a request to motion: knobs, raw parameters or a prior sample, a number of
cycles or steps, and optional constraints (where to end, facing where, in how long)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from motionmodel.analysis.quality import QualityReport, quality_report
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError, UnnaturalMotionError
from motionmodel.model.constraints import Constraints, Solution, solve, suggested_cycles
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.feasibility import check_reach, check_solution
from motionmodel.model.knobs import parameters_for
from motionmodel.model.sampling import draw
from motionmodel.model.synthesis import Piece, Span, cycle_share, settle_after, synthesize_chain

MAX_PIECES = 200
IMPLAUSIBLE_P = 1e-6
"""A constrained solution whose parameters a prior draw exceeds with less than this chance is
refused: the constraints ask for a motion the training data does not support."""


def plausibility_limit(model: DeformableModel) -> float:
    """The largest Mahalanobis distance ``generate`` accepts for a constrained solution."""
    from scipy import stats

    return float(np.sqrt(stats.chi2.isf(IMPLAUSIBLE_P, model.n_parameters)))


@dataclass(frozen=True, eq=False)
class Generated:
    """A synthesised result: the K characters' motions and how they were made."""

    motions: list[Motion]
    pieces: list[Piece]
    solution: Solution | None = None
    meta: dict[str, object] = field(default_factory=dict)
    quality: QualityReport | None = None


def step_spans(steps: int, *, lead: str = "right") -> list[Span]:
    """Pieces for ``steps`` steps, the ``lead`` foot swinging first.

    A cycle opens with the left foot landing, so its first half is the right foot's step and
    its second half the left's; whole cycles replace first+second pairs.
    """
    if steps < 1:
        raise ModelError(f"steps must be at least 1, got {steps}")
    if lead not in ("left", "right"):
        raise ModelError(f"lead must be 'left' or 'right', got {lead!r}")
    halves: list[Span] = []
    half: Span = "first" if lead == "right" else "second"
    for _ in range(steps):
        halves.append(half)
        half = "second" if half == "first" else "first"
    spans: list[Span] = []
    i = 0
    while i < len(halves):
        if halves[i] == "first" and i + 1 < len(halves):
            spans.append("cycle")
            i += 2
        else:
            spans.append(halves[i])
            i += 1
    return spans


def base_parameters(
    model: DeformableModel,
    *,
    knobs: Mapping[str, float] | None = None,
    alpha: Sequence[float] | np.ndarray | None = None,
    beta: Sequence[float] | np.ndarray | None = None,
    rng: np.random.Generator | None = None,
) -> tuple[np.ndarray, float]:
    """[alpha, beta] and the extra turn per piece: knobs first, then explicit alpha / beta
    entries (a shorter list sets the leading components), else a prior draw when ``rng`` is
    given, else the mean."""
    p, turn = (np.zeros(model.n_parameters), 0.0)
    if knobs:
        p, turn = parameters_for(model, knobs)
    elif rng is not None and alpha is None and beta is None:
        a, b = draw(model, rng)
        p = np.concatenate([a, b])
    for values, offset, size, name in ((alpha, 0, model.m, "alpha"), (beta, model.m, model.n, "beta")):
        if values is None:
            continue
        v = np.asarray(values, dtype=np.float64).ravel()
        if len(v) > size:
            raise ModelError(f"{name} has {len(v)} entries; this model has {size} {name} components")
        p[offset : offset + len(v)] = v
    model.check_alpha_beta(p[: model.m], p[model.m :])
    return p, turn


def generate(
    model: DeformableModel,
    *,
    knobs: Mapping[str, float] | None = None,
    alpha: Sequence[float] | np.ndarray | None = None,
    beta: Sequence[float] | np.ndarray | None = None,
    rng: np.random.Generator | None = None,
    cycles: int | None = None,
    steps: int | None = None,
    lead: str = "right",
    to: tuple[float, float] | None = None,
    end_heading_deg: float | None = None,
    duration: float | None = None,
    start: tuple[float, float] = (0.0, 0.0),
    start_heading_deg: float = 0.0,
    constraints: Constraints | None = None,
    clean_feet: bool = True,
    allow_implausible: bool = False,
    allow_unnatural: bool = False,
    settle: bool = True,
) -> Generated:
    """Synthesise a chain from a model.

    Parameters
    ----------
    knobs : named attributes, e.g. {"speed": 1.2, "stride": 1.3}
    alpha, beta : raw parameters (override the knobs' values component by component)
    rng : draw the parameters from the prior (when neither knobs nor alpha/beta are given)
    cycles, steps : how much to play (one of them; default one cycle, or enough cycles of the
        mean stride to reach ``to``)
    lead : with ``steps``, the foot that swings first
    to : (x, z) metres, world ground point where the root ends
    end_heading_deg : walking direction at the end (0 faces +Z, 90 faces +X)
    duration : total seconds
    start, start_heading_deg : where the root starts and which way the first cycle heads
    constraints : further constraints (foot plants, hand targets); merged with the above
    allow_implausible : keep a constrained solution even when it lies beyond
        ``plausibility_limit`` or leaves the takes' gait range (``feasibility``); by default
        that is a ModelError saying what is reachable
    allow_unnatural : return the motion even when its quality report (``analysis.quality``)
        fails; by default that is an ``UnnaturalMotionError`` carrying the report
    settle : end with the stance after the last landing (``synthesis.settle_range``), so the
        last step is seen planted

    Returns
    -------
    Generated
    """
    if cycles is not None and steps is not None:
        raise ModelError("give cycles or steps, not both")
    heading = math.radians(start_heading_deg)
    unit = "steps" if steps is not None else "cycles"
    if steps is not None:
        spans = step_spans(int(steps), lead=lead)
    else:
        if cycles is None:
            cycles = suggested_cycles(model, to, start=start, heading=heading) if to is not None else 1
        if cycles < 1:
            raise ModelError(f"cycles must be at least 1, got {cycles}")
        spans = ["cycle"] * int(cycles)
    if len(spans) > MAX_PIECES:
        raise ModelError(f"at most {MAX_PIECES} pieces per request, got {len(spans)}")
    if settle and model.split_frame is not None:
        spans.append(settle_after(spans[-1]))
    p, turn = base_parameters(model, knobs=knobs, alpha=alpha, beta=beta, rng=rng)
    c = constraints or Constraints()
    c = Constraints(
        end_position=tuple(to) if to is not None else c.end_position,  # type: ignore[arg-type]
        end_heading=math.radians(end_heading_deg) if end_heading_deg is not None else c.end_heading,
        duration=duration if duration is not None else c.duration,
        foot_plants=c.foot_plants,
        hand_targets=c.hand_targets,
    )
    if c.end_position is not None and not allow_implausible:
        check_reach(model, spans, start, c.end_position, unit=unit)
    solution = None
    limit: float | None = None  # the plausibility limit, for a constrained solve only
    if c.is_empty():
        a, b = model.split(p)
        # A knob's turn is per cycle; the settle turns no more (its join eases the turning out).
        pieces = [Piece(a, b, s, turn * cycle_share(model, s)) for s in spans]
    else:
        solution = solve(model, spans, c, start=start, heading=heading, prior_center=p)
        limit = plausibility_limit(model)
        if not allow_implausible:
            check_solution(model, solution.pieces)
        if solution.mahalanobis > limit and not allow_implausible:
            hint = ""
            if c.end_position is not None:
                n = suggested_cycles(model, c.end_position, start=start, heading=heading)
                hint = f"; about {n} cycles of this {model.action} reach {tuple(c.end_position)}"
            raise ModelError(
                f"these constraints need an implausible {model.action}: Mahalanobis distance "
                f"{solution.mahalanobis:.1f} from the mean, allowed up to {limit:.1f} with "
                f"{len(spans)} pieces{hint}"
            )
        pieces = solution.pieces
    motions = synthesize_chain(model, pieces, start=start, heading=heading, clean_feet=clean_feet)
    meta: dict[str, object] = {"pieces": len(pieces), "spans": list(spans), "frames": motions[0].n_frames}
    if solution is not None:
        meta["constraint_errors"] = solution.errors
        meta["mahalanobis"] = solution.mahalanobis
    else:
        meta["mahalanobis"] = model.mahalanobis(*model.split(p))
    report = None
    reference = model.quality_reference
    if reference is not None:
        report = quality_report(
            motions,
            reference,
            mahalanobis=float(meta["mahalanobis"]),  # type: ignore[arg-type]
            # Only a solve is held to the limit: raw parameters and draws are the client's.
            mahalanobis_limit=limit,
            constraint_errors=solution.errors if solution is not None else None,
        )
        meta["quality"] = report.to_dict()
        if not report.natural and not allow_unnatural:
            raise UnnaturalMotionError(
                "the result would not move like the takes this model learned from: "
                + "; ".join(report.problems)
                + " (ask with allow_unnatural to get it anyway)",
                report,
            )
    return Generated(motions, pieces, solution, meta, report)
