"""Training a unit model from clips: units -> alignment -> geometry and timing PCA -> knobs."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from motionmodel.analysis.contacts import detect_contacts, find_feet
from motionmodel.analysis.keyframes import Keyframe
from motionmodel.analysis.quality import QualityReference
from motionmodel.core import ops
from motionmodel.core.framerate import same_rate
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import ContactError, ModelError
from motionmodel.model.alignment import Alignment, align_units
from motionmodel.model.deformable import DeformableModel, FootPlan, Subspace
from motionmodel.model.encoding import PoseLayout, SceneLayout
from motionmodel.model.pca import PCA
from motionmodel.model.units import (
    GAIT_ACTIONS,
    STEP_SPLIT,
    GaitSelection,
    MotionUnit,
    cut_units,
    gait_cycles,
    largest_group,
    merge_gait_groups,
)
from motionmodel.model.warps import log_increments_from_warp

logger = logging.getLogger(__name__)

MIN_UNITS = 3
"""Fewest unit instances a model is trained from: two give a single direction of variation
and no way to tell signal from noise."""

TIMING_MARGIN = 0.25
"""How far (in log slope, about 28% in rate) a warp may leave the training units' range at each
reference step: a stretch of the unit may play that much slower or faster than any take did."""

Progress = Callable[[str, float], None]


@dataclass
class StageTimer:
    """Wall-clock seconds per training stage, reported to an optional progress callback."""

    progress: Progress | None = None
    seconds: dict[str, float] = field(default_factory=dict)
    _t: float = field(default_factory=time.perf_counter)

    def done(self, stage: str, fraction: float) -> None:
        now = time.perf_counter()
        self.seconds[stage] = self.seconds.get(stage, 0.0) + now - self._t
        self._t = now
        logger.info("train: %s done (%.3f s)", stage, self.seconds[stage])
        if self.progress is not None:
            self.progress(stage, fraction)


def _characters(clip: Motion | Scene) -> tuple[Motion, ...]:
    return (clip,) if isinstance(clip, Motion) else tuple(clip.motions)


def check_clips(clips: Sequence[Motion | Scene]) -> None:
    """One skeleton, one frame rate and one character count across all clips, or ModelError."""
    if not clips:
        raise ModelError("no clips given: a model needs at least one clip")
    first = _characters(clips[0])
    for clip in clips[1:]:
        chars = _characters(clip)
        if len(chars) != len(first):
            raise ModelError(
                f"clip {chars[0].name!r} has {len(chars)} characters, {first[0].name!r} {len(first)}; "
                "a model needs the same number of characters in every clip"
            )
        for a, b in zip(first, chars, strict=True):
            if not a.skeleton.same_topology(b.skeleton):
                raise ModelError(
                    f"clips of different skeletons: {b.name!r} has {b.n_joints} joints "
                    f"({', '.join(b.skeleton.names[:4])}, ...), {a.name!r} has {a.n_joints} "
                    f"({', '.join(a.skeleton.names[:4])}, ...); train one model per skeleton"
                )
            if not same_rate(a.fps, b.fps):
                raise ModelError(
                    f"clip {b.name!r} runs at {b.fps:g} fps, {a.name!r} at {a.fps:g}; resample "
                    "the clips to one frame rate first (core.ops.resample)"
                )


def select_gait_units(clips: Sequence[Motion | Scene], action: str) -> GaitSelection:
    """Gait cycles of every clip (walk and run), all label groups merged (``merge_gait_groups``)."""
    if action not in GAIT_ACTIONS:
        raise ModelError(
            f"automatic units exist for {', '.join(GAIT_ACTIONS)}; for {action!r} cut units from "
            "labelled keyframes (model.units.cut_units) and pass them to train_units"
        )
    units: list[MotionUnit] = []
    for clip in clips:
        units += gait_cycles(_characters(clip), action=action)
    return merge_gait_groups(units)


def collect_units(clips: Sequence[Motion | Scene], action: str) -> list[MotionUnit]:
    """The cycles of ``select_gait_units``."""
    return select_gait_units(clips, action).units


def units_from_exemplars(
    clips: Sequence[Motion],
    exemplars: Sequence[tuple[Motion, Sequence[Keyframe]]],
    *,
    boundary: str,
    action: str,
    joints: Sequence[str] | None = None,
) -> list[MotionUnit]:
    """The semi-automatic path: keyframes a user labelled on a few exemplars are found on every
    other clip (``labelling.propagate_keyframes``), all are cut at ``boundary`` and the
    commonest label sequence is kept.

    Parameters
    ----------
    clips : the clips to cut (exemplars among them keep their own labels)
    exemplars : (clip, its labelled keyframes)
    boundary : the label that opens and closes a unit
    joints : joints the frame distance compares (default all)
    """
    from motionmodel.model.labelling import propagate_keyframes

    labelled = {id(m): list(keys) for m, keys in exemplars}
    units: list[MotionUnit] = []
    for clip in clips:
        keys = labelled.get(id(clip))
        if keys is None:
            keys = propagate_keyframes(exemplars, clip, joints=joints)
        units += cut_units(clip, keys, boundary=boundary, action=action)
    return largest_group(units)


STANCE_SHARE = 0.1
"""A reference frame is in a foot's planned stance when at least this share of the training
units has that foot down there (aligned by their warps)."""


def foot_plan(
    reference: MotionUnit, units: Sequence[MotionUnit] = (), warps: np.ndarray | None = None
) -> FootPlan | None:
    """Where the unit plants each foot on the reference axis, and the leg chains to pin them.

    With the training units and their warps, a foot's planned stance is wherever
    ``STANCE_SHARE`` of the units have it down: the clean-up then holds a foot that a
    synthesised instance plants longer than the reference did (a slow run lands before it
    lifts off, as a walk does). Without them, the reference's own contacts.
    """
    motion = reference.motions[0]
    sk = motion.skeleton
    try:
        feet = find_feet(sk)
    except ContactError:
        return None
    contacts = detect_contacts(motion, feet=feet)

    def planned(k: int) -> dict[str, np.ndarray]:
        own = {side: c.planted.copy() for side, c in detect_contacts(reference.motions[k], feet=feet).items()}
        if not len(units) or warps is None:
            return own
        share = {side: np.zeros(reference.n_frames) for side in own}
        for u, w in zip(units, warps, strict=True):
            at = np.clip(np.round(w).astype(np.int64), 0, u.n_frames - 1)
            for side, c in detect_contacts(u.motions[k], feet=feet).items():
                share[side] += c.planted[at]
        return {side: own[side] | (share[side] >= STANCE_SHARE * len(units)) for side in own}

    planted = planned(0)
    others = tuple(planned(k) for k in range(1, len(reference.motions)))
    legs: dict[str, tuple[int, int, int]] = {}
    for side, f in feet.items():
        knee = int(sk.parents[f.heel])
        hip = int(sk.parents[knee]) if knee >= 0 else -1
        if hip <= 0:  # the hip's parent must exist: IK composes the hip in it
            return None
        legs[side] = (hip, knee, f.heel)
    return FootPlan(
        legs=legs,
        toes={side: f.toe for side, f in feet.items()},
        planted=planted,
        others=others,
        toe_down={side: (c.toe & ~c.heel) for side, c in contacts.items()},
    )


def fit_subspaces(
    alignment: Alignment, weights: np.ndarray, variance: float, tempo_sd: float | None = None
) -> tuple[Subspace, Subspace, PCA, PCA]:
    """Geometry PCA on weighted stacked shapes, timing PCA on the warps' log increments; with
    ``tempo_sd``, the timing subspace also gets ``with_tempo``'s direction."""
    n, n_ref, _ = alignment.shapes.shape
    X = alignment.shapes.reshape(n, -1) * np.tile(weights, n_ref)
    Z = np.stack([log_increments_from_warp(w) for w in alignment.warps])
    g = PCA(variance).fit(X)
    t = PCA(variance).fit(Z)
    geometry = Subspace(g.mean_, g.components_, g.explained_variance_, g.explained_variance_ratio_)
    timing = Subspace(t.mean_, t.components_, t.explained_variance_, t.explained_variance_ratio_)
    if tempo_sd is not None:
        timing = with_tempo(timing, tempo_sd)
    return geometry, timing, g, t


def with_tempo(timing: Subspace, sd: float) -> Subspace:
    """``timing`` plus a uniform-tempo direction (every log slope raised alike: the whole unit
    played faster or slower), orthogonalised against its components, prior sd ``sd`` in log
    rate. One or two takes give no or one timing component; with this one a model of them
    still time-scales its take (``generate(duration=...)``)."""
    d = np.ones(len(timing.mean)) / np.sqrt(len(timing.mean))
    if timing.n:
        d = d - timing.components.T @ (timing.components @ d)
    norm = float(np.linalg.norm(d))
    if norm < 1e-6:  # the takes' own timing already spans a uniform change
        return timing
    d /= norm
    # In these coordinates a coefficient c shifts every log slope by c / sqrt(len): sd is per slope.
    variance = (sd * np.sqrt(len(timing.mean))) ** 2
    return Subspace(
        timing.mean,
        np.vstack([timing.components, d[None]]),
        np.append(timing.variance, variance),
        np.append(timing.variance_ratio, 0.0),
    )


def prior_covariance(params: np.ndarray) -> np.ndarray:
    """The covariance of the training units' [alpha, beta] (N, P), shrunk towards its diagonal.

    With few units the sample covariance is noisy or singular; the shrinkage weight P / N
    (Ledoit-Wolf's order of magnitude, capped at 1) keeps it positive definite and reduces to
    the PCA variances alone for tiny unit sets.
    """
    n, size = params.shape
    centred = params - params.mean(axis=0)
    sample = centred.T @ centred / max(n - 1, 1)
    shrink = min(1.0, size / max(n, 1))
    diag = np.diag(np.maximum(np.diag(sample), 1e-12))
    return (1.0 - shrink) * sample + shrink * diag


def _with_floor(covariance: np.ndarray, geometry: Subspace, timing: Subspace) -> np.ndarray:
    """``covariance`` with each diagonal entry raised to at least its component's variance:
    the units' coefficients on the tempo direction are all zero (it is not in their data), and
    its prior is the one ``with_tempo`` gave it."""
    floor = np.concatenate([geometry.variance, timing.variance])
    return covariance + np.diag(np.maximum(floor - np.diag(covariance), 0.0))


def timing_bounds(warps: np.ndarray) -> np.ndarray:
    """Per reference step, the training warps' lowest and highest log slope widened by
    ``TIMING_MARGIN``, shape (2, n_ref - 1)."""
    z = np.stack([log_increments_from_warp(w) for w in warps])
    return np.stack((z.min(axis=0) - TIMING_MARGIN, z.max(axis=0) + TIMING_MARGIN))


def quality_reference(
    units: Sequence[MotionUnit], takes: Sequence[Motion | Scene] | None = None
) -> QualityReference:
    """What synthesised motion is compared with: the figures of each training take (every
    character), from the whole takes when given, else from their units pooled by take."""
    pieces: dict[str, list[Motion]] = {}
    if takes:
        # Keyed like the units' sources (the take's first character's name), so an output can
        # be compared with the takes of the units it resembles.
        for take in takes:
            chars = _characters(take)
            pieces.setdefault(chars[0].name, list(chars))
    else:
        for u in units:
            pieces.setdefault(u.source, []).extend(u.motions)
    return QualityReference.from_takes(pieces)


def train_units(
    units: Sequence[MotionUnit],
    *,
    action: str | None = None,
    variance: float = 0.95,
    reference: int | None = None,
    knobs: bool = True,
    progress: Progress | None = None,
    takes: Sequence[Motion | Scene] | None = None,
    linear_time: bool = False,
    min_units: int = MIN_UNITS,
    tempo_sd: float | None = None,
) -> DeformableModel:
    """A model from unit instances of one label sequence (see ``units.cut_units``).

    Parameters
    ----------
    units : at least ``MIN_UNITS`` instances, one skeleton, K characters each
    action : the unit's action (default: the units')
    variance : kept-variance fraction for both PCAs
    reference : index of the reference instance, or None for the DTW medoid
    knobs : fit the named knobs (needs ``analysis.measurements``-style attributes)
    progress : called with (stage, fraction done) after each stage
    takes : the whole takes the units were cut from, for the quality reference (their figures
        as recorded, skating included, which the cycles alone under-count: run/bandai2 0.030
        against 0.014); default: the units, pooled by take
    linear_time : time-normalise the units linearly instead of aligning them by DTW (a
        baseline for benchmarks: the timing model then only learns each unit's length)
    min_units : the fewest units accepted (``MIN_UNITS``; ``model.actions`` trains an action
        of one or two takes with 1 and says so in its report)
    tempo_sd : add a uniform-tempo timing direction of this prior sd (``with_tempo``)

    Raises
    ------
    ModelError
        too few units, mixed label sequences, skeletons or frame rates
    """
    timer = StageTimer(progress)
    least = max(min_units, 1)
    if len(units) < least:
        raise ModelError(
            f"too few units to train: got {len(units)}, need at least {least} (for a walk or run, "
            "each clip gives one unit per complete left-to-left gait cycle)"
        )
    labels = {u.labels for u in units}
    groups: dict[tuple[str, ...], int] = {}
    for u in units:
        groups[u.original_labels] = groups.get(u.original_labels, 0) + 1
    if len(labels) > 1:
        raise ModelError(f"units of {len(labels)} label sequences; train one model per sequence")
    check_clips([Scene.of(u.motions) if len(u.motions) > 1 else u.motions[0] for u in units])
    k = len(units[0].motions)
    layout = SceneLayout(tuple(PoseLayout.from_motions([u.motions[c] for u in units]) for c in range(k)))
    timer.done("layout", 0.2)
    alignment = align_units(units, layout, reference=reference, linear=linear_time)
    timer.done("alignment", 0.6)
    geometry, timing, _, _ = fit_subspaces(alignment, layout.weights, variance, tempo_sd)
    timer.done("pca", 0.8)
    ref = units[alignment.reference]
    params = np.concatenate(
        [
            np.stack(
                [
                    geometry.coefficients(s.reshape(-1) * np.tile(layout.weights, ref.n_frames))
                    for s in alignment.shapes
                ]
            ),
            np.stack([timing.coefficients(log_increments_from_warp(w)) for w in alignment.warps]),
        ],
        axis=1,
    )
    split = next((kf.frame for kf in ref.keyframes if kf.label == STEP_SPLIT), None)
    model = DeformableModel(
        action=action or units[0].action,
        fps=float(units[0].motions[0].fps),
        layout=layout,
        n_ref=ref.n_frames,
        keyframes=tuple(ref.keyframes),
        split_frame=split,
        geometry=geometry,
        timing=timing,
        reference_poses=layout.encode(ref.motions),
        feet=foot_plan(ref, units, alignment.warps),
        prior_covariance=_with_floor(prior_covariance(params), geometry, timing)
        if tempo_sd
        else prior_covariance(params),
        timing_bounds=timing_bounds(alignment.warps),
        info={
            "units": len(units),
            "characters": k,
            "reference": {"source": ref.source, "start": ref.start, "frames": ref.n_frames},
            "sources": sorted({u.source for u in units}),
            "unit_sources": [u.source for u in units],
            "unit_starts": [u.start for u in units],
            "variance": variance,
            "label_sequence": list(ref.labels),
            "groups": [
                {"labels": list(k), "units": v} for k, v in sorted(groups.items(), key=lambda kv: -kv[1])
            ],
        },
    )
    if knobs:
        from motionmodel.model.knobs import fit_knobs

        model = fit_knobs(model, units, params)
        timer.done("knobs", 0.9)
    model.info["quality_reference"] = quality_reference(units, takes).to_dict()
    timer.done("quality", 0.95)
    model.info["timings_s"] = dict(timer.seconds)
    return model


def train_model(
    clips: Sequence[Motion | Scene],
    *,
    action: str = "walk",
    variance: float = 0.95,
    reference: int | None = None,
    knobs: bool = True,
    progress: Progress | None = None,
) -> DeformableModel:
    """A walk or run model from whole takes: cycles cut at left foot landings, then ``train_units``.

    Parameters
    ----------
    clips : takes of one skeleton and frame rate; a Scene is K characters on one time axis
        (cycles are cut at character 1's landings)
    action : "walk" or "run"
    variance : kept-variance fraction (default 0.95)
    """
    check_clips(clips)
    t0 = time.perf_counter()
    selection = select_gait_units(clips, action)
    units = selection.units
    cut = time.perf_counter() - t0
    model = train_units(
        units,
        action=action,
        variance=variance,
        reference=reference,
        knobs=knobs,
        progress=progress,
        takes=clips,
    )
    model.info["timings_s"] = {"units": cut, **model.info["timings_s"]}
    model.info["clips"] = [_characters(c)[0].name for c in clips]
    model.info["groups"] = selection.groups
    model.info["left_out"] = selection.left_out
    return model


def mirrored(clips: Sequence[Motion]) -> list[Motion]:
    """The clips reflected left to right (more training data: a left turn becomes a right one)."""
    return [ops.mirror(c).with_arrays(name=f"{c.name}_mirrored") for c in clips]
