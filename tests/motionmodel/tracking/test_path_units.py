"""Speed/heading and path units on synthetic ground paths with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import Trajectory
from motionmodel.tracking.path_units import group_path_units, path_units, segment_path
from motionmodel.tracking.paths import path_kinematics

FPS = 10.0


def _straight(speed: float, seconds: float, heading: float = 0.0, start=(0.0, 0.0)) -> np.ndarray:
    t = np.arange(int(seconds * FPS)) / FPS
    d = np.array([np.cos(heading), np.sin(heading)])
    return np.asarray(start) + speed * t[:, None] * d


def _arc(
    speed: float, seconds: float, radius: float, left: bool, start: np.ndarray, heading: float
) -> np.ndarray:
    t = np.arange(1, int(seconds * FPS) + 1) / FPS
    sign = 1.0 if left else -1.0
    ang = heading + sign * speed * t / radius
    centre = start + radius * np.array(
        [np.cos(heading + sign * np.pi / 2), np.sin(heading + sign * np.pi / 2)]
    )
    return centre + radius * np.stack(
        [np.cos(ang - sign * np.pi / 2), np.sin(ang - sign * np.pi / 2)], axis=1
    )


def _track(pid: int, ground: np.ndarray) -> Trajectory:
    return Trajectory(pid, np.arange(len(ground)), ground=ground)


def test_kinematics_of_a_straight_walk() -> None:
    g = _straight(1.4, 5.0, heading=np.pi / 4)
    kin = path_kinematics(np.arange(len(g)), g, FPS)
    np.testing.assert_allclose(kin.speed[3:-3], 1.4, rtol=1e-6)
    np.testing.assert_allclose(kin.heading[3:-3], np.pi / 4, atol=1e-6)
    np.testing.assert_allclose(kin.turn_rate[3:-3], 0.0, atol=1e-6)
    # Frame gaps count: every other frame at the same positions is half the speed.
    half = path_kinematics(np.arange(len(g)) * 2, g, FPS)
    np.testing.assert_allclose(half.speed[3:-3], 0.7, rtol=1e-6)


def test_stand_walk_run_segments() -> None:
    stand = np.zeros((20, 2))
    walk = _straight(1.3, 3.0, start=(0.0, 0.0))[1:]
    run = _straight(3.5, 2.0, start=walk[-1])[1:]
    g = np.concatenate([stand, walk, run])
    segs = segment_path(_track(1, g), FPS)
    assert [s.label for s in segs] == ["stand", "walk", "run"]
    assert segs[1].mean_speed == pytest.approx(1.3, rel=0.1)
    assert segs[2].mean_speed == pytest.approx(3.5, rel=0.1)


@pytest.mark.parametrize("left", [True, False])
def test_turns_by_curvature(left: bool) -> None:
    walk = _straight(1.4, 2.0)
    arc = _arc(1.4, 2.5, 1.5, left, walk[-1], 0.0)
    after = arc[-1] + (arc[-1] - arc[-2]) * np.arange(1, 20)[:, None]
    g = np.concatenate([walk, arc, after])
    segs = segment_path(_track(1, g), FPS)
    labels = [s.label for s in segs]
    expected = "turn-left" if left else "turn-right"
    assert labels == ["walk", expected, "walk"]
    turn = segs[1].turn_angle
    assert (turn > 1.5) if left else (turn < -1.5)


def test_grouping_puts_alike_segments_together() -> None:
    tracks = [_track(k, _straight(1.3 + 0.02 * k, 3.0, start=(0.0, float(k)))) for k in range(4)]
    tracks += [
        _track(10 + k, _straight(1.3, 3.0, start=(0.0, 10.0 + k)) * np.array([[0.3, 0.3]])) for k in range(3)
    ]
    segs = path_units(tracks, FPS)
    by_track = {s.track_id: s.group for s in segs}
    assert len({by_track[k] for k in range(4)}) == 1
    assert by_track[0] not in {by_track[10 + k] for k in range(3)}
    again = group_path_units(segs)
    assert [s.group for s in again] == [s.group for s in segs]


def test_needs_ground_positions() -> None:
    with pytest.raises(TrackingError, match="ground"):
        segment_path(Trajectory(1, np.arange(5), image=np.zeros((5, 2))), FPS)
