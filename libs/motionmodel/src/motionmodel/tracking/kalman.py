"""A constant-velocity Kalman filter on boxes, batched over all tracks at once.

State per track: ``(cx, cy, w, h, vcx, vcy, vw, vh)`` in pixels and pixels per frame.
Noise scales with the box height, as in SORT/DeepSORT, so near and far people are treated alike.
"""

from __future__ import annotations

import numpy as np

_DIM = 4
_F = np.eye(2 * _DIM)
_F[:_DIM, _DIM:] = np.eye(_DIM)
_H = np.eye(_DIM, 2 * _DIM)


class BoxKalman:
    """Kalman filter for many boxes in (cx, cy, w, h); arrays are (T, 8) means and (T, 8, 8) covariances.

    Parameters
    ----------
    pos_noise : process and measurement standard deviation of position and size, as a fraction of height.
    vel_noise : process standard deviation of velocity, as a fraction of height per frame.
    initial_velocity : standard deviation of a new track's velocity, as a fraction of height per
        frame (how far a person may move between frames before the filter has seen them move).
    """

    def __init__(
        self,
        pos_noise: float = 1.0 / 20.0,
        vel_noise: float = 1.0 / 160.0,
        initial_velocity: float = 1.0 / 16.0,
    ) -> None:
        self.pos_noise = pos_noise
        self.vel_noise = vel_noise
        self.initial_velocity = initial_velocity

    def initiate(self, measurements: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Means (T, 8) and covariances (T, 8, 8) for new tracks from (T, 4) (cx, cy, w, h) measurements."""
        z = np.asarray(measurements, dtype=np.float64).reshape(-1, _DIM)
        mean = np.concatenate([z, np.zeros_like(z)], axis=1)
        h = z[:, 3:4]
        std = np.concatenate(
            [2 * self.pos_noise * h * np.ones((1, _DIM)), self.initial_velocity * h * np.ones((1, _DIM))],
            axis=1,
        )
        cov = np.einsum("ti,ij->tij", std**2, np.eye(2 * _DIM))
        return mean, cov

    def predict(self, mean: np.ndarray, cov: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One frame ahead."""
        h = np.maximum(mean[:, 3:4], 1.0)
        std = np.concatenate(
            [self.pos_noise * h * np.ones((1, _DIM)), self.vel_noise * h * np.ones((1, _DIM))], axis=1
        )
        q = np.einsum("ti,ij->tij", std**2, np.eye(2 * _DIM))
        mean = mean @ _F.T
        # Sizes cannot shrink below a pixel, whatever the velocity says.
        mean[:, 2:4] = np.maximum(mean[:, 2:4], 1.0)
        cov = _F @ cov @ _F.T + q
        return mean, cov

    def update(
        self, mean: np.ndarray, cov: np.ndarray, measurements: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Correct (T, 8) means and (T, 8, 8) covariances with (T, 4) measurements."""
        z = np.asarray(measurements, dtype=np.float64).reshape(-1, _DIM)
        h = np.maximum(mean[:, 3:4], 1.0)
        r = np.einsum("ti,ij->tij", (self.pos_noise * h * np.ones((1, _DIM))) ** 2, np.eye(_DIM))
        s = _H @ cov @ _H.T + r
        pht = cov @ _H.T
        gain = np.linalg.solve(s, np.swapaxes(pht, 1, 2))  # (T, 4, 8) = K^T
        gain = np.swapaxes(gain, 1, 2)
        innovation = z - mean @ _H.T
        mean = mean + np.einsum("tij,tj->ti", gain, innovation)
        cov = cov - gain @ _H @ cov
        return mean, cov
