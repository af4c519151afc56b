"""Random synthesis: draws of (alpha, beta) that stay where the training units are.

The Gaussian prior of the PCA coordinates is right for the constraint solve (a smooth penalty)
but a poor generator: the takes form clusters (styles), and a Gaussian draw between or beyond
them makes motion no take shows. Measured on the Bandai walks with their turning takes, 20
draws from the joint Gaussian gave two with hands swinging at 70 m/s2 (all-joint p99 1.7-2.0x
the takes near their speed, beyond every take). So a draw is a kernel density estimate's: a
training unit chosen at random, moved by Gaussian noise of the prior's shape scaled by
Silverman's bandwidth, and redrawn until its stride, speed and cadence lie within the takes'
range.
"""

from __future__ import annotations

import numpy as np

from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel

BANDWIDTH_SHARE = 0.5
"""The kernel's width as a share of Silverman's bandwidth. Silverman's rule optimises the
density estimate's error, not the draws' realism: at full width (0.64 of the prior's spread
for 231 walk cycles in 12 dimensions) one draw in twenty paired a slow pace with the active
style's arm swing (hands at 50 m/s2, no take of that speed comes within 1.5x); at half width
the draws still differ visibly from every unit and none did."""
MAX_DRAWS = 64
TRUNCATE = 2.0
"""Whitened noise entries beyond this are redrawn: a draw stays within two bandwidths of its
unit."""


def bandwidth(n_units: int, dimensions: int) -> float:
    """Silverman's rule of thumb for a Gaussian kernel, in units of the prior's spread."""
    return float(
        (4.0 / (dimensions + 2.0)) ** (1.0 / (dimensions + 4.0)) * n_units ** (-1.0 / (dimensions + 4.0))
    )


def draw(model: DeformableModel, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(alpha, beta) for random synthesis (see the module docstring).

    A model without its training units' parameters (one saved before they were kept, or
    trained without knobs) draws from the Gaussian prior, truncated at 3 sigma.
    """
    if not isinstance(rng, np.random.Generator):
        raise ModelError("random synthesis needs a numpy Generator, e.g. np.random.default_rng(seed)")
    knobs = model.knobs
    if knobs is None or len(knobs.params) < 2:
        return model.sample(rng)
    from motionmodel.model.knobs import exact_attributes

    units = knobs.params
    h = BANDWIDTH_SHARE * bandwidth(len(units), model.n_parameters)
    names = [n for n in ("stride", "speed", "cadence") if n in knobs.names]
    bounds = [knobs.training_range(n) for n in names]
    p = units[0]
    for _ in range(MAX_DRAWS):
        z = rng.standard_normal(model.n_parameters)
        bad = np.abs(z) > TRUNCATE
        while np.any(bad):
            z[bad] = rng.standard_normal(int(bad.sum()))
            bad = np.abs(z) > TRUNCATE
        p = units[rng.integers(len(units))] + h * (model.prior_factor @ z)
        values = exact_attributes(model, p, names) if names else np.zeros(0)
        if all(lo <= v <= hi for v, (lo, hi) in zip(values, bounds, strict=True)):
            break
    return p[: model.m].copy(), p[model.m :].copy()
