"""Principal component analysis with a kept-variance threshold (an SVD of the centred data)."""

from __future__ import annotations

import numpy as np

from motionmodel.errors import ModelError


class PCA:
    """Linear subspace ``x = mean_ + coefficients @ components_``.

    Parameters
    ----------
    variance : fraction of the total variance to keep (0 < variance <= 1); the smallest number
        of leading components reaching it is kept. Ignored when ``n_components`` is given.
    n_components : keep exactly this many (capped at the rank of the data)

    Attributes (after ``fit``)
    --------------------------
    mean_ : array, shape (D,)
    components_ : array, shape (m, D), orthonormal rows
    explained_variance_ : array, shape (m,), variance along each kept component (ddof=1)
    all_explained_variance_ : array, shape (r,), every non-trivial component's variance
    explained_variance_ratio_ : array, shape (r,), ``all_explained_variance_ / total``
    n_components_ : int, m
    """

    def __init__(self, variance: float = 0.95, n_components: int | None = None) -> None:
        if not 0.0 < variance <= 1.0:
            raise ModelError(f"variance must be in (0, 1], got {variance}")
        if n_components is not None and n_components < 0:
            raise ModelError(f"n_components must be >= 0, got {n_components}")
        self.variance = variance
        self.n_components = n_components

    def fit(self, X: np.ndarray) -> PCA:
        """Learn the components of ``X``, shape (N, D), N >= 1."""
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[0] < 1:
            raise ModelError(f"PCA needs an (N, D) array with N >= 1, got {X.shape}")
        self.mean_ = X.mean(axis=0)
        centred = X - self.mean_
        # The thin SVD of the N x D data costs O(N^2 D) with N (clips) far below D (features).
        _, s, vt = np.linalg.svd(centred, full_matrices=False)
        var = s**2 / max(X.shape[0] - 1, 1)
        total = var.sum()
        rank = int(np.sum(s > s[0] * 1e-10)) if s.size and total > 0 else 0
        self.all_explained_variance_ = var[:rank]
        self.all_components_ = vt[:rank]
        self.explained_variance_ratio_ = var[:rank] / total if total > 0 else np.zeros(0)
        if self.n_components is not None:
            m = min(self.n_components, rank)
        elif rank == 0:
            m = 0
        else:
            cumulative = np.cumsum(self.explained_variance_ratio_)
            m = int(np.searchsorted(cumulative, self.variance - 1e-12) + 1)
            m = min(m, rank)
        self.n_components_ = m
        self.components_ = vt[:m]
        self.explained_variance_ = var[:m]
        return self

    def transform(self, X: np.ndarray) -> np.ndarray:
        """Coefficients, shape (..., m), of rows ``X`` (..., D)."""
        return (np.asarray(X, dtype=np.float64) - self.mean_) @ self.components_.T

    def inverse_transform(self, coefficients: np.ndarray) -> np.ndarray:
        """Rows (..., D) from coefficients (..., m)."""
        return self.mean_ + np.asarray(coefficients, dtype=np.float64) @ self.components_

    def cumulative_variance(self) -> np.ndarray:
        """The explained-variance curve: kept fraction after 1, 2, ... components."""
        return np.cumsum(self.explained_variance_ratio_)
