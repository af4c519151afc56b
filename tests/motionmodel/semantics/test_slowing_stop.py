"""A walk comes to stand as the real stops in the shared data do (``semantics.slowing_stop``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.ndimage import uniform_filter1d

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.slowing_stop import slowed_stop

REAL_STOPS = {
    "pairs/cmu_18_01_subjectA_120fps.bvh": (0.05, 1.6),
    "pairs/cmu_19_01_subjectB_120fps.bvh": (0.05, 1.6),
    "walk/cmu_3dsmax/131_01.bvh": (4.7, 8.2),
}
"""The real walks that come to rest, and the stretch of each that walks and stops (seconds;
each starts walking steadily): the handshake approach of CMU 18_01 / 19_01 and 131_01's stop
(``benchmarks/real_stops.py`` scans every take for these)."""


def ground_speed(motion: Motion) -> np.ndarray:
    """The pelvis ground speed, 0.1 s average (m/s)."""
    pelvis = ops.pelvis_transforms(motion)[0][:, [0, 2]]
    speed = np.linalg.norm(np.diff(pelvis, axis=0), axis=1) * motion.fps
    return uniform_filter1d(speed, max(1, round(0.1 * motion.fps)))


def stop_figures(motion: Motion, steady: float) -> tuple[float, float]:
    """Seconds from the last frame at 90% of ``steady`` to the first under 0.1 m/s, and the
    peak deceleration (m/s2) between them."""
    v = ground_speed(motion)
    cruising = int(np.flatnonzero(v > 0.9 * steady)[-1])
    rest = cruising + int(np.flatnonzero(v[cruising:] < 0.1)[0])
    decel = -np.gradient(v, 1.0 / motion.fps)
    return (rest - cruising) / motion.fps, float(decel[cruising : rest + 1].max())


@pytest.fixture(scope="module")
def real_stops(mocap_dir: Path) -> list[tuple[float, float]]:
    out = []
    for path, (a, b) in REAL_STOPS.items():
        take = read_bvh(mocap_dir / path)
        stretch = take[round(a * take.fps) : round(b * take.fps)]
        steady = float(np.median(ground_speed(stretch)[: round(0.5 * take.fps)]))
        out.append(stop_figures(stretch, steady))
    return out


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


@pytest.mark.parametrize("a", [(0.0, 3.72), (2.63, 2.63)])
def test_six_steps_to_a_stop_as_long_and_as_gently_as_the_real_stops(
    a: tuple[float, float], everything: ModelSet, real_stops: list[tuple[float, float]]
) -> None:
    (character,) = play("walk six steps to A", everything, {"A": a}).characters
    motion = character.motion
    v = ground_speed(motion)
    seconds, peak = stop_figures(motion, float(np.median(v[v > 0.3])))
    real_seconds = [s for s, _ in real_stops]
    # 0.36-0.90 s and at most 6.6 m/s2 (131_01's); the blend alone stopped in 0.20 s at 7.4.
    assert min(real_seconds) <= seconds <= max(real_seconds), (seconds, real_stops)
    assert peak <= max(p for _, p in real_stops), (peak, real_stops)
    # Still exactly six steps, ending on A and standing.
    assert measure(motion).step_count == 6
    pelvis = ops.pelvis_transforms(motion)[0]
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    assert v[-round(0.3 * motion.fps) :].max() < 0.1
    assert all(j.quality is None or j.quality.natural for j in character.joins)
    assert character.quality is not None and character.quality.natural, character.quality.problems


def test_a_real_stop_slowed_lands_the_same_feet_in_the_same_order_and_ends_on_its_pose(
    mocap_dir: Path,
) -> None:
    # The Bandai kick take's first approach: it walks in at 1 m/s and stops within 0.4 s.
    take = read_bvh(mocap_dir / "misc/kick/dataset-1_kick_normal_001.bvh")
    motion = take[: round(3.5 * take.fps)]
    walking_until = round(2.5 * take.fps)
    slowed, to_output = slowed_stop(motion, walking_until)
    assert slowed.n_frames > motion.n_frames
    assert to_output(walking_until - round(1.0 * take.fps)) == walking_until - round(1.0 * take.fps)
    sides = [side for _, side in foot_plants(detect_contacts(motion))]
    assert [side for _, side in foot_plants(detect_contacts(slowed))] == sides
    pelvis = ops.pelvis_transforms(motion)[0]
    assert np.allclose(ops.pelvis_transforms(slowed)[0][-1], pelvis[-1])
    decel = [-np.gradient(ground_speed(m), 1.0 / m.fps)[walking_until:].max() for m in (motion, slowed)]
    assert decel[1] < 0.7 * decel[0], decel


def test_a_walk_that_never_comes_to_rest_is_left_as_it_is(walk_clips: list[Motion]) -> None:
    walk = walk_clips[0]
    slowed, to_output = slowed_stop(walk, walk.n_frames // 2)
    assert slowed is walk and to_output(walk.n_frames - 1) == walk.n_frames - 1


@pytest.mark.parametrize("distance", [4.0, 6.0])
def test_six_running_steps_stop_no_harder_than_the_real_walks_stop(
    distance: float, everything: ModelSet, real_stops: list[tuple[float, float]]
) -> None:
    # Exactly six running steps play no walking steps to slow down with: their own closing
    # step brakes, from 2-3 m/s.
    (character,) = play("run six steps to A", everything, {"A": (0.0, distance)}).characters
    assert character.ends != "none"
    motion = character.motion
    v = ground_speed(motion)
    seconds, peak = stop_figures(motion, float(np.median(v[v > 0.3])))
    assert seconds >= min(s for s, _ in real_stops), (seconds, real_stops)
    assert peak <= max(p for _, p in real_stops), (peak, real_stops)
    assert measure(motion).step_count == 6
    assert np.hypot(*(ops.pelvis_transforms(motion)[0][-1, [0, 2]] - (0.0, distance))) < 0.02
