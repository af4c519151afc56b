"""Gestures trained through the service and played by commands, on real Bandai takes: a set of
walk, walk_start, stand, wave_right and bow trained in one job, "walk to A, then wave with the
right hand, then bow" over HTTP, POST /v1/models for any trainable action, and one script
naming several characters ("A walks to P; B waves", "A走到P；B挥手")."""

from __future__ import annotations

import io
import itertools
import json
import math
import re
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.analysis.semantic_keyframes import body_tracks, bows, hand_raises, standing_pose
from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh
from motionmodel.semantics import TRAINABLE_ACTIONS
from motionworker.pipelines import run_command, train_model, train_model_set
from tests.api.conftest import Api, open_api

POINTS = {"A": [0.8, 2.2], "P": [1.0, 3.0]}
WALKS = [f"walk/bandai2/dataset-2_walk_normal_00{k}.bvh" for k in (1, 2, 3)]
# Every right-hand wave and every bow: with two to four waves the wave -> bow join was refused
# as unnatural (joint acceleration p99 1.3-3.2x the jerkiest take of so few, allowed 1.2x).
WAVES = "misc/wave/dataset-2_wave-right-hand_*.bvh"
BOWS = "misc/bow/dataset-1_bow_*.bvh"
SET = {"walk": "walk", "walk_start": "walk", "stand": "bow", "wave_right": "wave", "bow": "bow"}
"""Action -> the label of its takes (the bows stand still long enough for the idle; the
walk_normal_001 take is the one that starts from standing)."""
CHAIN_EN = "walk to A, then wave with the right hand, then bow"
CHAIN_ZH = "走到A点，然后用右手挥手，然后鞠躬"


@pytest.fixture(scope="module")
def greeter(tmp_path_factory: pytest.TempPathFactory, mocap_dir: Path) -> Iterator[tuple[Api, dict]]:
    """An API whose tenant has the walk + gestures set "greeter", trained by one job."""
    with open_api(tmp_path_factory.mktemp("actions")) as api:
        for name in WALKS:
            api.upload(mocap_dir / name, "walk")
        for label, pattern in (("wave", WAVES), ("bow", BOWS)):
            paths = sorted(mocap_dir.glob(pattern))
            assert len(paths) >= 6, pattern
            for path in paths:
                api.upload(path, label)
        body = {"name": "greeter", "actions": [{"action": a, "label": label} for a, label in SET.items()]}
        r = api.client.post("/v1/model-sets", headers=api.auth(), json=body)
        assert r.status_code == 202, r.text
        assert api.run_queued_jobs(train_model_set.run) == ["succeeded"]
        job = api.client.get(r.headers["Location"], headers=api.auth()).json()
        yield api, job


def _stored_motions(api: Api) -> int:
    return int(api.client.get("/v1/motions", headers=api.auth()).json()["total"])


def _pelvis_ground(motion, frame: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    p = ops.pelvis_transforms(motion)[0][frame]
    return float(p[0]), float(p[2])


def test_one_job_trains_gestures_standing_and_the_start_and_each_model_says_how_few_takes_it_had(
    greeter: tuple[Api, dict],
) -> None:
    api, job = greeter
    assert job["state"] == "succeeded" and set(job["result"]["models"]) == set(SET)
    models = {
        action: api.client.get(f"/v1/models/{model_id}", headers=api.auth()).json()
        for action, model_id in job["result"]["models"].items()
    }
    assert {a: m["action"] for a, m in models.items()} == {a: a for a in SET}
    # One take starts from standing: the start model replays it, and says so.
    start = models["walk_start"]
    assert start["few_takes"] is True and start["units"] == 1
    assert start["report"]["few_takes"] is True and "replays its take" in start["report"]["note"]
    wave = models["wave_right"]
    assert wave["few_takes"] is False and wave["units"] >= 3 and wave["report"]["kind"] == "action"
    assert {"hand_up", "hand_down"} <= set(wave["report"]["label_sequence"])
    assert models["bow"]["report"]["label_sequence"][1] == "bow_deepest"
    assert models["walk"]["report"]["knobs"] and "few_takes" not in models["walk"]["report"]
    listed = api.client.get("/v1/models?action=wave_right", headers=api.auth()).json()
    assert [m["id"] for m in listed["items"]] == [wave["id"]] and listed["items"][0]["few_takes"] is False
    units = api.client.get("/v1/units", headers=api.auth()).json()["items"]
    assert {u["action"] for u in units} == set(SET)


def test_walk_to_a_then_wave_then_bow_plays_each_segment_in_order_and_ends_at_a(
    greeter: tuple[Api, dict],
) -> None:
    api, _ = greeter
    before = _stored_motions(api)
    payload = {"scene": POINTS, "characters": [{"script": CHAIN_EN}], "model_set": "greeter"}
    r = api.client.post("/v1/commands", headers=api.auth(), json=payload)
    assert r.status_code == 200, r.text
    motion = read_bvh(r.content)
    (character,) = json.loads(r.headers["X-MotionModel-Command"])["characters"]
    timeline = character["timeline"]
    assert [(e["action"], e["label"]) for e in timeline] == [
        ("walk", "walk to A"),
        ("wave", "wave with the right hand"),
        ("bow", "bow"),
    ]
    assert [e["span"] for e in timeline] == [[0, 9], [16, 40], [47, 50]]
    assert timeline[0]["start_frame"] == 0 and timeline[-1]["end_frame"] == motion.n_frames - 1
    for before_, after in itertools.pairwise(timeline):
        assert before_["start_frame"] < before_["end_frame"] <= after["start_frame"] < after["end_frame"]
    assert all(e["quality"]["natural"] for e in timeline) and character["quality"]["natural"]
    # The walk ends at A; the gestures play where it ended.
    a = POINTS["A"]
    walked = _pelvis_ground(motion, timeline[0]["end_frame"])
    assert math.hypot(walked[0] - a[0], walked[1] - a[1]) < 0.02
    end = _pelvis_ground(motion, -1)
    assert math.hypot(end[0] - a[0], end[1] - a[1]) < 0.1
    # Each gesture is there: the right hand up in the wave, one bow in the bow.
    tracks = body_tracks(motion)
    wave = range(timeline[1]["start_frame"], timeline[1]["end_frame"] + 1)
    assert any(k.side == "right" and k.start in wave for k in hand_raises(tracks))
    deepest = [k.frame for k in bows(tracks)]
    assert len(deepest) == 1 and timeline[2]["start_frame"] <= deepest[0] <= timeline[2]["end_frame"]
    pose = standing_pose(tracks)
    assert pose[0] and pose[-1]  # begins and ends standing
    assert measure(motion[: timeline[0]["end_frame"] + 1]).step_count >= 2
    chinese = api.client.post(
        "/v1/commands", headers=api.auth(), json={**payload, "characters": [{"script": CHAIN_ZH}]}
    )
    assert chinese.status_code == 200 and chinese.content == r.content
    assert _stored_motions(api) == before


def test_post_models_trains_any_trainable_action_and_refuses_the_rest(greeter: tuple[Api, dict]) -> None:
    api, _ = greeter
    headers = {**api.auth(), "Idempotency-Key": "wave-1"}
    first = api.client.post("/v1/models", headers=headers, json={"label": "wave", "action": "wave_right"})
    again = api.client.post("/v1/models", headers=headers, json={"label": "wave", "action": "wave_right"})
    assert first.status_code == again.status_code == 202, first.text
    assert first.json()["id"] == again.json()["id"] and len(api.queue.sent) == 1
    # The bows are not waves: the job fails with the library's reason and stores nothing.
    models = api.client.get("/v1/models", headers=api.auth()).json()["total"]
    failing = api.client.post("/v1/models", headers=api.auth(), json={"label": "bow", "action": "wave_right"})
    assert failing.status_code == 202
    assert api.run_queued_jobs(train_model.run) == ["succeeded", "failed"]
    job = api.client.get(f"/v1/jobs/{first.json()['id']}", headers=api.auth()).json()
    model = api.client.get(f"/v1/models/{job['result']['model_id']}", headers=api.auth()).json()
    assert (model["action"], model["few_takes"], model["name"]) == ("wave_right", False, "wave_right model")
    assert model["report"]["takes"] == model["units"] >= 3 and not model["report"]["left_out"]
    failed = api.client.get(f"/v1/jobs/{failing.json()['id']}", headers=api.auth()).json()
    assert failed["error"]["code"] == "training-failed"
    assert "none of the" in failed["error"]["message"] and "right wave" in failed["error"]["message"]
    assert api.client.get("/v1/models", headers=api.auth()).json()["total"] == models + 1
    # The other tenant sees neither the model nor the takes.
    other = api.auth(api.other_key)
    assert api.client.get(f"/v1/models/{model['id']}", headers=other).status_code == 404
    theirs = api.client.post("/v1/models", headers=other, json={"label": "wave", "action": "wave_right"})
    assert theirs.status_code == 422 and "no motions have the label 'wave'" in theirs.text
    # An action the library does not train, or a report it cannot make, is a 422 naming the field.
    for body, field, words in [
        ({"label": "wave", "action": "fly"}, "body.action", "'wave_right'"),
        ({"label": "wave", "action": "wave_right", "leave_one_take_out": True}, "body", "gaits only"),
    ]:
        r = api.client.post("/v1/models", headers=api.auth(), json=body)
        assert r.status_code == 422, r.text
        (error,) = r.json()["errors"]
        assert error["field"] == field and words in error["reason"]
    assert not api.queue.sent


def test_the_openapi_document_lists_every_trainable_action(greeter: tuple[Api, dict]) -> None:
    api, _ = greeter
    spec = api.client.get("/openapi.json").json()
    schemas = spec["components"]["schemas"]
    assert schemas["TrainableAction"]["enum"] == list(TRAINABLE_ACTIONS)
    ref = "#/components/schemas/TrainableAction"
    assert schemas["TrainRequest"]["properties"]["action"]["$ref"] == ref
    assert schemas["ActionClips"]["properties"]["action"]["$ref"] == ref
    assert schemas["ModelSetRequest"]["properties"]["labels"]["items"]["$ref"] == ref
    (action,) = [p for p in spec["paths"]["/v1/models"]["get"]["parameters"] if p["name"] == "action"]
    assert {"$ref": ref} in action["schema"]["anyOf"]
    assert {"walk", "walk_start", "stand", "wave_right", "bow", "punch_left"} <= set(TRAINABLE_ACTIONS)


def _zip_members(content: bytes) -> dict[str, bytes]:
    with zipfile.ZipFile(io.BytesIO(content)) as archive:
        return {name: archive.read(name) for name in archive.namelist()}


def _cast(api: Api, *characters: dict) -> object:
    body = {"scene": POINTS, "characters": list(characters), "model_set": "greeter"}
    return api.client.post("/v1/commands", headers=api.auth(), json=body)


def test_one_script_naming_two_characters_plays_as_two_entries_would_in_english_and_chinese(
    greeter: tuple[Api, dict],
) -> None:
    api, _ = greeter
    one = _cast(api, {"script": "A walks to P; B waves with the right hand"})
    two = _cast(
        api, {"name": "A", "script": "walk to P"}, {"name": "B", "script": "wave with the right hand"}
    )
    chinese = _cast(api, {"script": "A走到P；B用右手挥手"})
    for r in (one, two, chinese):
        assert r.status_code == 200, r.text  # type: ignore[attr-defined]
    assert _zip_members(one.content) == _zip_members(two.content) == _zip_members(chinese.content)  # type: ignore[attr-defined]
    facts = json.loads(one.headers["X-MotionModel-Command"])["characters"]  # type: ignore[attr-defined]
    assert [c["name"] for c in facts] == ["A", "B"]
    assert [[e["action"] for e in c["timeline"]] for c in facts] == [["walk"], ["wave"]]
    assert facts[1]["timeline"][0]["span"] == [16, 41]  # offsets in the one script
    anna, ben = (read_bvh(b) for _, b in sorted(_zip_members(one.content).items()))  # type: ignore[attr-defined]
    p = POINTS["P"]
    end = _pelvis_ground(anna, facts[0]["frames"] - 1)
    assert math.hypot(end[0] - p[0], end[1] - p[1]) < 0.02
    assert math.hypot(*_pelvis_ground(ben, 0)) > 1.0  # B stands beside A, as a second entry would


def test_declared_characters_place_a_scripts_characters_and_chinese_names_are_read(
    greeter: tuple[Api, dict],
) -> None:
    api, _ = greeter
    r = _cast(api, {"script": "小明走到P；小红挥手"}, {"name": "小明"}, {"name": "小红", "start": [3.0, 0.0]})
    assert r.status_code == 200, r.text  # type: ignore[attr-defined]
    facts = json.loads(r.headers["X-MotionModel-Command"])["characters"]  # type: ignore[attr-defined]
    assert [c["name"] for c in facts] == ["小明", "小红"]
    with zipfile.ZipFile(io.BytesIO(r.content)) as archive:  # type: ignore[attr-defined]
        red = read_bvh(archive.read(archive.namelist()[1]))  # in character order
    x, z = _pelvis_ground(red, 0)
    assert math.hypot(x - 3.0, z) < 0.3


@pytest.mark.parametrize(
    ("characters", "offset", "word", "expected"),
    [
        # a name the declared cast does not have
        ([{"script": "A walks to P; C waves"}, {"name": "A"}, {"name": "B"}], 14, "C", ["A", "B"]),
        # a named entry's script is its own
        ([{"name": "anna", "script": "ben waves"}], 0, "ben", ["anna"]),
    ],
)
def test_an_unknown_character_is_a_422_at_its_name_and_stores_nothing(
    greeter: tuple[Api, dict], characters: list[dict], offset: int, word: str, expected: list[str]
) -> None:
    api, _ = greeter
    before = _stored_motions(api)
    r = _cast(api, *characters)
    assert r.status_code == 422, r.text  # type: ignore[attr-defined]
    problem = r.json()  # type: ignore[attr-defined]
    assert problem["type"] == "/problems/invalid-command"
    assert (problem["character"], problem["field"], problem["offset"], problem["word"]) == (
        0,
        "characters/0/script",
        offset,
        word,
    )
    assert problem["expected"] == expected and f"no character {word!r}" in problem["detail"]
    assert _stored_motions(api) == before and not api.queue.sent


def test_a_declared_character_no_script_names_or_a_name_given_twice_is_a_422(
    greeter: tuple[Api, dict],
) -> None:
    api, _ = greeter
    r = _cast(api, {"script": "A walks to P"}, {"name": "A"}, {"name": "B"})
    assert r.status_code == 422  # type: ignore[attr-defined]
    assert r.json()["errors"][0]["file"] == "characters/2" and "no script names 'B'" in r.text  # type: ignore[attr-defined]
    r = _cast(api, {"script": "A walks to P; B waves"}, {"name": "B", "script": "bow"})
    assert r.status_code == 422 and "'B' given twice" in r.text  # type: ignore[attr-defined]
    r = _cast(api, {"plan": {"characters": [{"name": "C", "segments": [{"action": "bow"}]}]}}, {"name": "A"})
    assert r.status_code == 422 and r.json()["path"] == "/characters/0/name"  # type: ignore[attr-defined]
    # A plan of two characters whose second cannot play: the path names it in the entry's plan.
    far = {"action": "walk", "steps": 2, "target": {"position": [0.0, 9.0]}}
    plan = {"characters": [{"name": "A", "segments": [{"action": "bow"}]}, {"name": "B", "segments": [far]}]}
    r = _cast(api, {"plan": plan})
    assert r.status_code == 422, r.text  # type: ignore[attr-defined]
    assert (r.json()["field"], r.json()["path"]) == ("characters/0/plan", "/characters/1/segments/0")  # type: ignore[attr-defined]


def test_a_long_script_of_two_characters_is_one_job_storing_a_motion_each(greeter: tuple[Api, dict]) -> None:
    api, _ = greeter
    before = _stored_motions(api)
    r = _cast(api, {"script": "A walks 26 steps; B bows"})
    assert r.status_code == 202, r.text  # type: ignore[attr-defined]
    assert api.run_queued_jobs(run_command.run) == ["succeeded"]
    job = api.client.get(r.headers["Location"], headers=api.auth()).json()  # type: ignore[attr-defined]
    walker, bower = job["result"]["characters"]
    assert (walker["name"], bower["name"]) == ("A", "B")
    assert walker["timeline"][0]["steps"] == 26 and bower["timeline"][0]["action"] == "bow"
    motion = read_bvh(api.client.get(walker["bvh"], headers=api.auth()).content)
    assert measure(motion).step_count == 26
    assert _stored_motions(api) == before + 2


def test_n_steps_out_of_their_reach_are_a_422_stating_the_reach_in_english_and_chinese(
    greeter: tuple[Api, dict],
) -> None:
    api, _ = greeter
    before, jobs = _stored_motions(api), len(api.queue.sent)
    details = []
    for script in ("walk four steps to A", "走四步到达点A"):
        body = {"scene": {"A": [0.0, 5.0]}, "characters": [{"script": script}], "model_set": "greeter"}
        r = api.client.post("/v1/commands", headers=api.auth(), json=body)
        assert r.status_code == 422, r.text
        problem = r.json()
        assert problem["type"] == "/problems/invalid-command"
        assert (problem["offset"], problem["word"]) == (0, script)
        assert re.search(
            r"4 steps reach \d\.\d\d-\d\.\d\d m from where the character stands "
            r"\(this place is 5\.00 m away\)",
            problem["detail"],
        ), problem["detail"]
        details.append(problem["detail"].split("): ", 1)[1])  # after the word it points at
    assert details[0] == details[1]
    assert _stored_motions(api) == before and len(api.queue.sent) == jobs
