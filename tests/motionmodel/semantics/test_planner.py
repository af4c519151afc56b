"""Plans into motion on real walk and run models: step counts, end points, joins, errors, the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.cli import main
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.core.rotations import heading_angles
from motionmodel.errors import CommandError, ModelError
from motionmodel.io.glb_read import read_glb_motion
from motionmodel.model.storage import save_model
from motionmodel.semantics import Plan, parse
from motionmodel.semantics.planner import ModelSet, PlannedMotion, plan_motion
from tests.motionmodel.io.gltf_validator import validate

WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
PER_STEP_M = 0.6


def pelvis_ground(motion: Motion) -> np.ndarray:
    pos, _ = ops.pelvis_transforms(motion)
    return pos[:, [0, 2]]


def headings_deg(motion: Motion, gaits: ModelSet) -> np.ndarray:
    _, quat = ops.pelvis_transforms(motion)
    return np.degrees(np.unwrap(heading_angles(quat, gaits["walk"].layout.characters[0].forward_axis)))


def play(script: str, gaits: ModelSet, points: dict[str, tuple[float, float]], **kwargs) -> PlannedMotion:
    return plan_motion(parse(script, actions=gaits.playable, points=points), gaits, points=points, **kwargs)


def assert_natural(result: PlannedMotion) -> None:
    for character in result.characters:
        assert character.quality is not None
        assert character.quality.natural, character.quality.problems
        for entry in character.timeline:
            assert entry.quality is None or entry.quality.natural, (entry.label, entry.quality.problems)


# One step only straight on; two steps turn at most 45 degrees each (feasibility.MAX_TURN_PER_STEP_DEG).
CASES = [(1, 0)] + [(n, a) for n in range(2, 11) for a in (-60, -30, 0, 30, 60) if n > 2 or abs(a) < 60]


@pytest.mark.parametrize(("steps", "angle"), CASES)
def test_walk_n_steps_to_a_counts_n_strikes_and_ends_at_a(steps: int, angle: int, gaits: ModelSet) -> None:
    d = steps * PER_STEP_M
    a = (d * math.sin(math.radians(angle)), d * math.cos(math.radians(angle)))
    result = play(f"walk {WORDS[steps - 1]} step{'s' if steps > 1 else ''} to A", gaits, {"A": a})
    (character,) = result.characters
    motion = character.motion
    assert measure(motion).step_count == steps
    assert np.hypot(*(pelvis_ground(motion)[-1] - a)) < 0.02
    assert_natural(result)
    (entry,) = character.timeline
    assert (entry.action, entry.steps, entry.start_frame, entry.end_frame) == (
        "walk",
        steps,
        0,
        motion.n_frames - 1,
    )


@pytest.mark.parametrize("a", [(0.0, -3.0), (3.0, -1.0), (-3.0, -3.0)])
def test_walk_to_a_behind_chooses_the_steps_and_ends_at_a(a: tuple[float, float], gaits: ModelSet) -> None:
    result = play("walk to A", gaits, {"A": a})
    (character,) = result.characters
    assert np.hypot(*(pelvis_ground(character.motion)[-1] - a)) < 0.02
    (entry,) = character.timeline
    assert entry.steps is not None and measure(character.motion).step_count == entry.steps
    assert_natural(result)


def test_two_steps_far_to_the_side_are_refused_with_the_turn_limit(gaits: ModelSet) -> None:
    with pytest.raises(CommandError, match=r"turns .* degrees in one step") as info:
        play("walk two steps to A", gaits, {"A": (1.04, 0.6)})
    assert (info.value.offset, info.value.end) == (0, len("walk two steps to A"))


def test_the_chinese_script_gives_the_same_plan_and_the_same_motion(gaits: ModelSet) -> None:
    points = {"A": (0.8, 2.2)}
    english = play("walk four steps to A", gaits, points)
    chinese = play("走四步到达点A", gaits, points)
    assert chinese.plan == english.plan
    a, b = english.characters[0].motion, chinese.characters[0].motion
    np.testing.assert_array_equal(a.root_pos, b.root_pos)
    np.testing.assert_array_equal(a.rotations, b.rotations)
    assert a.joint_translations.keys() == b.joint_translations.keys()
    for j in a.joint_translations:
        np.testing.assert_array_equal(a.joint_translations[j], b.joint_translations[j])
    assert measure(b).step_count == 4


def test_walk_then_run_ends_at_b_with_both_segments_in_order_and_a_smooth_join(gaits: ModelSet) -> None:
    points = {"A": (1.0, 4.5), "B": (6.0, 8.0)}
    result = play("walk to A, then run to B", gaits, points)
    (character,) = result.characters
    motion = character.motion
    path = pelvis_ground(motion)
    assert np.hypot(*(path[-1] - points["B"])) < 0.02
    walk, run = character.timeline
    assert (walk.action, walk.label, run.action, run.label) == ("walk", "walk to A", "run", "run to B")
    assert (
        walk.start_frame == 0 and walk.end_frame == run.start_frame and run.end_frame == motion.n_frames - 1
    )
    assert np.hypot(*(path[walk.end_frame] - points["A"])) < 0.02
    assert walk.span == (0, 9) and run.span == (16, 24)
    assert measure(motion).step_count == walk.steps + run.steps
    assert_natural(result)
    # Position and velocity continue across the join, and the blend is long enough for the
    # change from walking to running speed: the pelvis's ground-plane acceleration there stays
    # within 15% of the largest inside the segments (an 0.3 s blend gave 3x).
    accel = np.linalg.norm(np.diff(path, 2, axis=0), axis=1) * motion.fps**2
    j = walk.end_frame
    near = np.abs(np.arange(len(accel)) + 1 - j) <= 3
    assert accel[near].max() < 1.15 * accel[~near].max()


def test_a_u_turn_between_two_walks_is_natural_at_the_join(gaits: ModelSet) -> None:
    points = {"A": (0.0, 3.0), "B": (0.0, 0.0)}
    result = play("walk to A, then walk to B", gaits, points)
    assert np.hypot(*pelvis_ground(result.characters[0].motion)[-1]) < 0.02
    assert_natural(result)


def test_face_and_turn_set_the_end_or_start_heading(gaits: ModelSet) -> None:
    # The end heading is the walking direction; the pelvis sways some degrees about it.
    faced = play("walk four steps to A, then face B", gaits, {"A": (0.0, 2.4), "B": (3.0, 2.4)})
    motion = faced.characters[0].motion
    assert abs(headings_deg(motion, gaits)[-1] - 90.0) < 15.0
    assert [e.label for e in faced.characters[0].timeline] == ["walk four steps to A", "turn toward B"]
    left = play("turn left, then walk four steps", gaits, {})
    path = pelvis_ground(left.characters[0].motion)
    direction = math.degrees(math.atan2(*(path[-1] - path[0])))
    assert abs(direction - 90.0) < 15.0
    assert_natural(left)


def test_several_characters_each_start_from_their_own_place(gaits: ModelSet) -> None:
    points = {"P": (0.0, 2.4), "Q": (2.0, 3.5)}
    result = play(
        "A: walk four steps to P; B: walk six steps to Q", gaits, points, start={"A": (0, 0), "B": (2, 0)}
    )
    a, b = result.characters
    assert (a.name, b.name) == ("A", "B")
    np.testing.assert_allclose(pelvis_ground(a.motion)[0], (0, 0), atol=1e-6)
    np.testing.assert_allclose(pelvis_ground(b.motion)[0], (2, 0), atol=1e-6)
    assert np.hypot(*(pelvis_ground(b.motion)[-1] - points["Q"])) < 0.02
    assert (measure(a.motion).step_count, measure(b.motion).step_count) == (4, 6)


def test_an_action_without_a_model_points_at_its_segment(gaits: ModelSet) -> None:
    script = "walk to A, then wave"
    with pytest.raises(CommandError, match="no 'wave' model") as parsed:
        parse(script, actions=gaits.playable, points={"A"})
    # A plan that did not go through the parser with the model set's actions: the planner says it.
    with pytest.raises(CommandError, match="no 'wave' model") as planned:
        plan_motion(parse(script, points={"A"}), gaits, points={"A": (0.0, 3.0)})
    for info in (parsed, planned):
        assert info.value.offset == script.index("wave")
        assert set(info.value.expected) == {"run", "turn", "walk"}
    sent = Plan.from_dict({"characters": [{"name": None, "segments": [{"action": "bow"}]}]})
    with pytest.raises(CommandError, match="no 'bow' model") as json_plan:
        plan_motion(sent, gaits, points={})
    assert json_plan.value.path == "/characters/0/segments/0"


def test_an_unreachable_target_gives_what_is_reachable_at_its_segment(gaits: ModelSet) -> None:
    script = "walk to A, then walk two steps to B"
    with pytest.raises(CommandError, match=r"2 steps of this walk reach at most .* needs at least") as info:
        play(script, gaits, {"A": (0.0, 2.0), "B": (0.0, 8.0)})
    assert (info.value.offset, info.value.end) == (script.index("walk two"), len(script))


def test_an_unnatural_segment_is_refused_at_its_offset(gaits: ModelSet) -> None:
    # Measured on these models: running from A straight on to B, having turned to face it,
    # slides the feet on 3.8% of frame steps where the run takes slide on at most 3.0%.
    script = "walk to A, then face B, then run to B"
    points = {"A": (1.0, 4.5), "B": (6.0, 8.0)}
    with pytest.raises(CommandError, match="would not move like the takes") as info:
        play(script, gaits, points)
    assert (info.value.offset, info.value.word) == (script.index("run to B"), "run to B")
    allowed = play(script, gaits, points, allow_unnatural=True)
    assert [e.label for e in allowed.characters[0].timeline] == ["walk to A", "turn toward B", "run to B"]


def test_only_turning_is_refused(gaits: ModelSet) -> None:
    with pytest.raises(CommandError, match="turning in place needs a walk or run") as info:
        play("turn left", gaits, {})
    assert info.value.offset == 0


def test_a_model_set_shares_one_frame_rate_and_one_model_per_action(gaits: ModelSet) -> None:
    with pytest.raises(ModelError, match="two models for the action 'walk'"):
        ModelSet.of([gaits["walk"], gaits["walk"]])
    with pytest.raises(ModelError, match="shares one frame rate"):
        ModelSet({"walk": gaits["walk"], "run": dataclasses.replace(gaits["run"], fps=60.0)})
    # A take retargeted to exactly 30 fps chains with Bandai's 30.00003 (Frame Time 0.0333333).
    assert gaits.fps != 30.0
    ModelSet({"walk": gaits["walk"], "run": dataclasses.replace(gaits["run"], fps=30.0)})


@pytest.fixture(scope="module")
def model_files(gaits: ModelSet, tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    folder = tmp_path_factory.mktemp("models")
    paths = []
    for action in gaits.actions:
        save_model(gaits[action], folder / f"{action}.npz")
        paths.append(str(folder / f"{action}.npz"))
    return paths


def test_the_cli_writes_a_glb_the_khronos_validator_accepts(
    model_files: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, plan_file, report = tmp_path / "out.glb", tmp_path / "plan.json", tmp_path / "report.json"
    script = "walk to A, then run to B"
    args = [*model_files, script, "--point", "A=1,4.5", "--point", "B=6,8", "-o", str(out)]
    preview = tmp_path / "top.png"
    extra = ["--plan-json", str(plan_file), "--report", str(report), "--preview", str(preview)]
    assert main(["do", *args, *extra]) == 0
    printed = capsys.readouterr().out
    assert "walk to A, 8 steps" in printed and "run to B" in printed and "quality       natural" in printed
    ((_, verdict),) = validate([out]).items()
    assert (verdict["numErrors"], verdict["numWarnings"]) == (0, 0), verdict["messages"]
    motion = read_glb_motion(out)
    assert np.hypot(*(pelvis_ground(motion)[-1] - (6.0, 8.0))) < 0.02
    assert Plan.from_json(plan_file.read_text(encoding="utf-8")) == parse(script)
    image = cv2.imread(str(preview))
    assert image is not None and image.shape[0] > 240
    written = json.loads(report.read_text(encoding="utf-8"))
    assert [e["label"] for e in written["characters"][0]["timeline"]] == ["walk to A", "run to B"]
    # The plan file plays the same motion.
    again = tmp_path / "again.glb"
    assert (
        main(["do", *model_files, str(plan_file), "--point", "A=1,4.5", "--point", "B=6,8", "-o", str(again)])
        == 0
    )
    np.testing.assert_allclose(pelvis_ground(read_glb_motion(again)), pelvis_ground(motion))


def test_the_cli_reports_an_unknown_action_without_writing(
    model_files: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out.bvh"
    assert main(["do", *model_files, "walk to A, then wave", "--point", "A=1,3", "-o", str(out)]) == 2
    assert "offset 16 ('wave')" in capsys.readouterr().err
    assert not out.exists()


def test_durations_and_manners_reach_the_model(gaits: ModelSet) -> None:
    timed = play("walk for 3 seconds", gaits, {})
    motion = timed.characters[0].motion
    assert abs((motion.n_frames - 1) / motion.fps - 3.0) <= 1.0 / motion.fps
    assert_natural(timed)
    plain, slow = (play(f"walk {w}four steps", gaits, {}) for w in ("", "slowly "))
    q_plain, q_slow = plain.characters[0].quality, slow.characters[0].quality
    assert q_plain is not None and q_slow is not None
    # "slowly" is 0.75x the takes' mean speed (vocabulary.json); the report measures distance over time.
    assert q_slow.speed_mps < 0.9 * q_plain.speed_mps
