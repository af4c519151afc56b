""" "Walk N steps to A" from standing to standing on real models: played within the reach the
trained models give, refused beyond it with that reach, the same in English and Chinese."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.cli import main
from motionmodel.core import ops
from motionmodel.errors import CommandError
from motionmodel.model.storage import save_model
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from motionmodel.semantics.short_walks import ONE_STEP_SETTLE_SECONDS
from motionmodel.semantics.steps_reach import StepsReach, standing_reach
from motionmodel.semantics.two_steps import first_step_reach

REACH = (
    r"{n} steps? reach(es)? (\d\.\d\d)-(\d\.\d\d) m from where the character stands "
    r"\(this place is {d:.2f} m away\)"
)


def play(script: str, models: ModelSet, points: dict[str, tuple[float, float]]) -> PlannedMotion:
    return plan_motion(parse(script, actions=models.playable, points=points), models, points=points)


def reach_of(models: ModelSet, n: int) -> StepsReach:
    reach = standing_reach(models.models, "walk", n)
    assert reach is not None
    return reach


def test_the_reach_comes_from_the_models_and_grows_with_the_steps(everything: ModelSet) -> None:
    start = everything["walk_start"]
    one, two = reach_of(everything, 1), reach_of(everything, 2)
    assert (one.near, one.far) == pytest.approx(first_step_reach(start, ONE_STEP_SETTLE_SECONDS))
    assert (two.near, two.far) == pytest.approx(first_step_reach(start))
    reaches = [reach_of(everything, n) for n in range(3, 11)]
    for shorter, longer in itertools.pairwise(reaches):
        assert longer.near > shorter.near and longer.far > shorter.far
    # From four steps on the gait walks between the start and the close, and a step of the
    # takes is 0.3-0.9 m: each further step reaches that much farther.
    steps = np.diff([r.far for r in reaches[1:]])
    assert np.all((steps > 0.3) & (steps < 0.95)), steps
    # Without a start model or the idle there is no standing walk to give a reach for.
    no_start = ModelSet({k: v for k, v in everything.models.items() if k != "walk_start"})
    assert standing_reach(no_start.models, "walk", 4) is None


@pytest.mark.parametrize(("n", "beyond"), [(1, 0.15), (2, 0.3), (4, 0.25), (4, -0.3), (7, 0.5)])
def test_a_place_out_of_reach_is_refused_with_the_reach_in_english_and_chinese(
    n: int, beyond: float, everything: ModelSet
) -> None:
    reach = reach_of(everything, n)
    d = reach.far + beyond if beyond > 0 else reach.near + beyond
    points = {"A": (0.0, d)}
    numbers = {1: ("one", "一"), 2: ("two", "两"), 4: ("four", "四"), 7: ("seven", "七")}[n]
    messages = []
    for script in (f"walk {numbers[0]} steps to A", f"走{numbers[1]}步到达点A"):
        with pytest.raises(CommandError) as info:
            play(script, everything, points)
        assert re.search(REACH.format(n=n, d=d), info.value.message), info.value.message
        assert (info.value.offset, info.value.end) == (0, len(script))
        messages.append(info.value.message)
    assert messages[0] == messages[1]
    assert f"{reach.near:.2f}-{reach.far:.2f} m" in messages[0]


@pytest.mark.parametrize(("n", "share"), [(3, 0.5), (4, 0.1), (4, 0.9), (6, 0.5), (9, 0.25)])
def test_within_the_reach_n_steps_play_standing_to_standing_and_end_at_a(
    n: int, share: float, everything: ModelSet
) -> None:
    reach = reach_of(everything, n)
    d = reach.near + share * (reach.far - reach.near)
    a = (0.3 * d, 0.954 * d)  # 17 degrees to the right: the start bends toward it
    (character,) = play(f"walk {n} steps to A", everything, {"A": a}).characters
    motion = character.motion
    assert character.ends == reach.ends_for(float(np.hypot(*a))) or character.ends in ("start", "stand")
    assert character.ends != "none"
    assert measure(motion).step_count == n
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - a)) < 0.02
    ground = np.linalg.norm(np.diff(pelvis[:, [0, 2]], axis=0), axis=1) * motion.fps
    assert ground[:3].max() < 0.2 and ground[-round(0.3 * motion.fps) :].max() < 0.1
    for join in character.joins:
        assert join.quality is not None and join.quality.natural, (join.before, join.quality.problems)


def test_a_near_place_is_walked_from_the_idle_and_a_far_one_from_the_start(everything: ModelSet) -> None:
    reach = reach_of(everything, 5)
    assert reach.started_from is not None and reach.near < reach.started_from < reach.far
    for d, opening in ((reach.near + 0.05, "stand"), (reach.far - 0.05, "start to walk")):
        (character,) = play("walk five steps to A", everything, {"A": (0.0, d)}).characters
        assert character.joins[0].before == opening


def test_the_cli_refuses_a_place_out_of_reach_with_the_reach(
    everything: ModelSet, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = []
    for name in ("walk", "walk_start", "stand"):
        files.append(str(tmp_path / f"{name}.npz"))
        save_model(everything[name], files[-1])
    out = tmp_path / "four.bvh"
    assert main(["do", *files, "走四步到达点A", "--point", "A=0,4", "-o", str(out)]) == 2
    assert re.search(REACH.format(n=4, d=4.0), capsys.readouterr().err)
    assert not out.exists()


@pytest.mark.parametrize("then", ["bow", "wave with the right hand", "turn left"])
def test_steps_before_an_action_done_standing_close_standing_and_keep_their_reach(
    then: str, everything: ModelSet
) -> None:
    # The walk stops where the bow (or the wave, or the turn on the spot) begins: its fourth
    # step closes it, as at the end of a script, so four steps land four feet, not four and a
    # closing one, and a place four steps cannot reach from standing is refused the same way.
    reach = reach_of(everything, 4)
    a = (0.0, 0.5 * (reach.near + reach.far))
    character = play(f"walk four steps to A, then {then}", everything, {"A": a}).characters[0]
    walk = character.timeline[0]
    assert walk.steps == 4
    assert measure(character.motion[: walk.end_frame + 1]).step_count == 4
    pelvis, _ = ops.pelvis_transforms(character.motion)
    assert np.hypot(*(pelvis[walk.end_frame, [0, 2]] - a)) < 0.02
    far = reach.far + 0.3
    with pytest.raises(CommandError) as info:
        play(f"walk four steps to A, then {then}", everything, {"A": (0.0, far)})
    assert re.search(REACH.format(n=4, d=far), info.value.message), info.value.message


def test_a_set_that_can_stand_never_starts_or_ends_mid_stride(everything: ModelSet) -> None:
    # The set has the idle but no run start: runs start from the idle and stop onto it, or are
    # refused; before, a run the idle could not start played from and to mid-stride.
    played = []
    for d in (3.0, 5.0, 7.0, 9.0):
        try:
            (character,) = play("run six steps to A", everything, {"A": (0.0, d)}).characters
        except CommandError as exc:
            assert exc.offset == 0 and exc.message
            continue
        played.append(d)
        assert character.ends == "stand"
        pelvis, _ = ops.pelvis_transforms(character.motion)
        ground = np.linalg.norm(np.diff(pelvis[:, [0, 2]], axis=0), axis=1) * character.motion.fps
        assert ground[:3].max() < 0.2 and ground[-3:].max() < 0.2
    assert played


def test_the_reach_keeps_no_model_alive(everything: ModelSet) -> None:
    # Measured once per model and kept as long as the model is: a model the API's model cache
    # drops is freed, not held by the reach's memo.
    import gc
    import weakref

    from motionmodel.model.storage import model_from_bytes, model_to_bytes

    walk = model_from_bytes(model_to_bytes(everything["walk"]))
    models = {**everything.models, "walk": walk}
    reach = standing_reach(models, "walk", 6)
    assert reach is not None and reach == standing_reach(models, "walk", 6)
    gone = weakref.ref(walk)
    del walk, models
    gc.collect()
    assert gone() is None
