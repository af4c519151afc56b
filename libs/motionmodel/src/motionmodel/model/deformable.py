"""The deformable motion model ``M(alpha, beta) = G(alpha) (x) T(beta)`` of one motion unit.

Geometry: the unit's pose vectors on the reference time axis, all frames and characters
stacked, ``S = g_0 + A alpha`` (PCA in weighted columns, see ``encoding``). Timing: the log
increments of the time warp, ``Z = t_0 + B beta``, ``W(t) = sum_{i<=t} exp(Z(i))``. The
per-component variances are the Gaussian prior on alpha and beta (METHOD.md section 5).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from motionmodel.analysis.keyframes import Keyframe
from motionmodel.errors import ModelError
from motionmodel.model.encoding import SceneLayout
from motionmodel.model.footplant import LegRig
from motionmodel.model.warps import warp_from_log_increments

if TYPE_CHECKING:
    from motionmodel.analysis.quality import QualityReference
    from motionmodel.model.knobs import KnobSet

FORMAT_VERSION = 2
"""Version 2 adds the joint prior covariance of (alpha, beta) and the timing bounds."""
READABLE_VERSIONS = (1, 2)
"""Version 1 files load with a diagonal prior and unbounded timing."""


@dataclass(frozen=True, eq=False)
class Subspace:
    """A PCA subspace as stored: ``x = mean + coefficients @ components`` (weighted units).

    Attributes
    ----------
    mean : array (D,)
    components : array (m, D), orthonormal rows
    variance : array (m,), prior variance of each coefficient
    variance_ratio : array (r,), every component's share of the total variance (the curve)
    """

    mean: np.ndarray
    components: np.ndarray
    variance: np.ndarray
    variance_ratio: np.ndarray

    @property
    def n(self) -> int:
        return int(self.components.shape[0])

    def coefficients(self, x: np.ndarray) -> np.ndarray:
        return (x - self.mean) @ self.components.T

    def point(self, coefficients: np.ndarray) -> np.ndarray:
        return self.mean + coefficients @ self.components


@dataclass(frozen=True)
class FootPlan:
    """Which foot is planted at each reference frame, for the clean-up after synthesis.

    Attributes
    ----------
    legs : per side, (hip, knee, ankle) joints
    toes : per side, toe joint or None
    planted, toe_down : per side, array (n_ref,) bool, character 1's
    others : per further character (2..K), its own planted masks per side (each character
        walks in its own gait phase)
    """

    legs: dict[str, tuple[int, int, int]]
    toes: dict[str, int | None]
    planted: dict[str, np.ndarray]
    toe_down: dict[str, np.ndarray]
    others: tuple[dict[str, np.ndarray], ...] = ()

    def stance_columns(self, character: int) -> np.ndarray:
        """array (n_ref, 2) bool: the left and right planned stance of character ``character``
        (0-based; a character without its own plan uses character 1's)."""
        if character == 0 or character > len(self.others):
            return self.planted_columns
        masks = self.others[character - 1]
        return np.stack([np.asarray(masks[side], dtype=bool) for side in ("left", "right")], axis=1)

    @cached_property
    def planted_columns(self) -> np.ndarray:
        """array (n_ref, 2) bool, read-only: ``planted`` of the left and right feet side by
        side, the layout ``footplant.pin_feet`` works in (stacked once, not per synthesis)."""
        out = np.stack([np.asarray(self.planted[side], dtype=bool) for side in ("left", "right")], axis=1)
        out.flags.writeable = False
        return out


@dataclass(frozen=True, eq=False)
class DeformableModel:
    """A trained unit model. Build with ``model.training.train_model``, save with ``model.io``.

    Attributes
    ----------
    action : the unit's action ("walk", "run", ...)
    fps : frame rate of the training clips and of every synthesised motion
    layout : the pose-vector layout (skeleton, mean rotations, column weights), K characters
    n_ref : frames on the reference time axis
    keyframes : the unit's keyframes on the reference axis, first and last included
    split_frame : the reference frame where a cycle divides into its two steps, or None
    geometry, timing : the two subspaces
    reference_poses : array (n_ref, width), the reference instance's pose vectors, which new
        clips are aligned to when projected
    feet : the foot plan, or None for a skeleton without feet
    knobs : the named knobs (``model.knobs.KnobSet``), or None
    info : JSON-able training facts (clip names, takes, counts, errors)
    prior_covariance : array (m + n, m + n), the covariance of the training units' [alpha,
        beta], or None for the diagonal of the PCA variances. Geometry and timing are
        correlated (a longer stride goes with a slower cadence: |r| up to 0.87 on the Bandai
        walks), and drawing them independently makes pairs no person makes
    timing_bounds : array (2, n_ref - 1), the lowest and highest log slope ``Z(t)`` a warp may
        have at each reference step (the training range widened by ``TIMING_MARGIN``), or None
    """

    action: str
    fps: float
    layout: SceneLayout
    n_ref: int
    keyframes: tuple[Keyframe, ...]
    split_frame: int | None
    geometry: Subspace
    timing: Subspace
    reference_poses: np.ndarray
    feet: FootPlan | None = None
    knobs: KnobSet | None = None
    info: dict[str, Any] = field(default_factory=dict)
    prior_covariance: np.ndarray | None = None
    timing_bounds: np.ndarray | None = None

    # -- sizes -------------------------------------------------------------------------------
    @property
    def m(self) -> int:
        """Number of geometry components."""
        return self.geometry.n

    @property
    def n(self) -> int:
        """Number of timing components."""
        return self.timing.n

    @property
    def n_parameters(self) -> int:
        return self.m + self.n

    @property
    def n_characters(self) -> int:
        return self.layout.n_characters

    @cached_property
    def leg_rigs(self) -> tuple[LegRig, ...] | None:
        """Per character, the foot clean-up's skeleton constants (``footplant.LegRig``), or
        None without a foot plan; built on first use and kept, so synthesis does not redo it."""
        if self.feet is None:
            return None
        return tuple(LegRig.build(c.skeleton, self.feet.legs, self.feet.toes) for c in self.layout.characters)

    @cached_property
    def quality_reference(self) -> QualityReference | None:
        """The training takes' figures the quality report compares with, or None for a model
        trained before there were any."""
        data = self.info.get("quality_reference")
        if data is None:
            return None
        from motionmodel.analysis.quality import QualityReference

        return QualityReference.from_dict(data)

    @property
    def knob_set(self) -> KnobSet:
        """The named knobs; ModelError for a model trained without them."""
        if self.knobs is None:
            raise ModelError("this model was trained without knobs (train with knobs=True)")
        return self.knobs

    @property
    def sigma(self) -> np.ndarray:
        """Prior standard deviation of every parameter, [alpha, beta], shape (m + n,)."""
        return np.sqrt(np.concatenate([self.geometry.variance, self.timing.variance]))

    @cached_property
    def column_weights(self) -> np.ndarray:
        """Weight of every entry of a stacked shape vector, shape (n_ref * width,); computed
        once (every synthesis divides by it), read-only."""
        out = np.tile(self.layout.weights, self.n_ref)
        out.flags.writeable = False
        return out

    # -- parameters --------------------------------------------------------------------------
    def split(self, params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """[alpha, beta] -> (alpha, beta), checking the length."""
        p = np.asarray(params, dtype=np.float64)
        if p.shape[-1] != self.n_parameters:
            raise ModelError(
                f"parameters must have {self.n_parameters} entries ({self.m} alpha + {self.n} beta), "
                f"got {p.shape[-1]}"
            )
        return p[..., : self.m], p[..., self.m :]

    def check_alpha_beta(
        self, alpha: np.ndarray | None, beta: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        return self._checked(alpha, "alpha"), self._checked(beta, "beta")

    def _checked(self, values: np.ndarray | None, name: str) -> np.ndarray:
        """``alpha`` or ``beta`` (zeros when None) as a float array of the model's size."""
        size, part = (self.m, "geometry") if name == "alpha" else (self.n, "timing")
        v = np.zeros(size) if values is None else np.asarray(values, dtype=np.float64)
        if v.shape != (size,):
            raise ModelError(
                f"{name} must have {size} entries (this model's {part} components), got {v.shape}"
            )
        if not np.isfinite(v).all():
            raise ModelError("alpha and beta must be finite")
        return v

    # -- G(alpha) and T(beta) ----------------------------------------------------------------
    def shape(self, alpha: np.ndarray | None = None) -> np.ndarray:
        """Pose vectors on the reference axis, shape (n_ref, width), unweighted units."""
        flat = self.geometry.point(self._checked(alpha, "alpha")) / self.column_weights
        return flat.reshape(self.n_ref, self.layout.width)

    def log_increments(self, beta: np.ndarray | None = None) -> np.ndarray:
        """``Z = t_0 + B beta`` within ``timing_bounds``, shape (n_ref - 1,).

        The bounds keep a far-out beta from compressing a stretch of the reference into a
        frame or two (a jump) or stalling it; inside the training range they change nothing.
        """
        z = self.timing.point(self._checked(beta, "beta"))
        if self.timing_bounds is None:
            return z
        return np.clip(z, self.timing_bounds[0], self.timing_bounds[1])

    def warp(self, beta: np.ndarray | None = None) -> np.ndarray:
        """``W(t)``: clip frame played at each reference frame, shape (n_ref,), W[0] = 0."""
        return warp_from_log_increments(self.log_increments(beta))

    def duration(self, beta: np.ndarray | None = None) -> float:
        """Seconds from the unit's first to its last keyframe."""
        return float(self.warp(beta)[-1] / self.fps)

    def encode_shape(self, poses: np.ndarray) -> np.ndarray:
        """Geometry coefficients alpha of pose vectors (n_ref, width)."""
        return self.geometry.coefficients(poses.reshape(-1) * self.column_weights)

    # -- the prior ---------------------------------------------------------------------------
    @cached_property
    def prior_factor(self) -> np.ndarray:
        """L, lower triangular, with ``L L' = `` the prior covariance of [alpha, beta]; a draw is
        ``L z`` for standard normal z. Read-only."""
        if self.prior_covariance is None:
            out = np.diag(self.sigma)
        else:
            out = np.linalg.cholesky(self.prior_covariance)
        out.flags.writeable = False
        return out

    @cached_property
    def prior_whitener(self) -> np.ndarray:
        """``L^-1``: maps [alpha, beta] to independent unit-variance coordinates. Read-only."""
        out = np.linalg.inv(self.prior_factor)
        out.flags.writeable = False
        return out

    def whiten(self, params: np.ndarray) -> np.ndarray:
        """[alpha, beta] (..., m + n) in the prior's whitened coordinates (same shape)."""
        return np.asarray(params, dtype=np.float64) @ self.prior_whitener.T

    def sample(
        self, rng: np.random.Generator, *, truncate: float | None = 3.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """(alpha, beta) drawn from the prior; whitened entries beyond ``truncate`` are redrawn."""
        if not isinstance(rng, np.random.Generator):
            raise ModelError("sample needs a numpy Generator, e.g. np.random.default_rng(seed)")
        z = rng.standard_normal(self.n_parameters)
        if truncate is not None:
            bad = np.abs(z) > truncate
            while np.any(bad):
                z[bad] = rng.standard_normal(int(bad.sum()))
                bad = np.abs(z) > truncate
        p = self.prior_factor @ z
        return p[: self.m], p[self.m :]

    def mahalanobis(self, alpha: np.ndarray, beta: np.ndarray) -> float:
        """``sqrt(p' C^-1 p)`` for p = [alpha, beta]: distance from the mean under the prior."""
        a, b = self.check_alpha_beta(alpha, beta)
        z = self.whiten(np.concatenate([a, b]))
        return float(np.sqrt(z @ z))
