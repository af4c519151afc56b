"""/v1/model-sets and /v1/commands on real clips: a walk + run set trained in one job, "walk
four steps to A" in English and Chinese, two characters, the 422s, and the job path."""

from __future__ import annotations

import io
import json
import math
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh
from motionmodel.io.glb_read import read_glb_motion
from motionworker.pipelines import run_command, train_model_set
from tests.api.conftest import Api, open_api

POINTS = {"A": [0.8, 2.2], "B": [4.0, 7.0]}
WALKS = ("dataset-2_walk_normal_001", "dataset-2_walk_normal_002", "dataset-2_walk_normal_003")
RUNS = ("dataset-2_run_normal_001", "dataset-2_run_normal_002", "dataset-2_run_normal_003")


@pytest.fixture(scope="module")
def gaits(tmp_path_factory: pytest.TempPathFactory, mocap_dir: Path) -> Iterator[tuple[Api, dict]]:
    """An API whose tenant has a walk + run set called "gaits", trained by one job."""
    with open_api(tmp_path_factory.mktemp("commands")) as api:
        client, queue = api.client, api.queue
        for name in WALKS:
            api.upload(mocap_dir / "walk" / "bandai2" / f"{name}.bvh", "walk")
        for name in RUNS:
            api.upload(mocap_dir / "run" / "bandai2" / f"{name}.bvh", "run")
        r = client.post(
            "/v1/model-sets", headers=api.auth(), json={"name": "gaits", "labels": ["walk", "run"]}
        )
        assert r.status_code == 202, r.text
        assert r.json()["kind"] == "model-sets.train" and len(queue.sent) == 1
        assert api.run_queued_jobs(train_model_set.run) == ["succeeded"]
        job = client.get(r.headers["Location"], headers=api.auth()).json()
        yield api, job


def _command(api: Api, script: str, *, fmt: str | None = None, **body: object):  # type: ignore[no-untyped-def]
    payload = {"scene": POINTS, "characters": [{"script": script}], "model_set": "gaits", **body}
    url = "/v1/commands" + (f"?format={fmt}" if fmt else "")
    return api.client.post(url, headers=api.auth(), json=payload)


def _stored_motions(api: Api) -> int:
    return int(api.client.get("/v1/motions", headers=api.auth()).json()["total"])


def test_one_job_trains_a_model_per_action_and_the_set_is_found_by_id_and_name(
    gaits: tuple[Api, dict],
) -> None:
    api, job = gaits
    assert job["state"] == "succeeded" and job["progress"] == 1.0
    result = job["result"]
    assert set(result["models"]) == {"walk", "run"} and result["name"] == "gaits"
    by_name = api.client.get("/v1/model-sets/gaits", headers=api.auth()).json()
    by_id = api.client.get(f"/v1/model-sets/{result['model_set_id']}", headers=api.auth()).json()
    assert by_name == by_id and by_id["models"] == result["models"]
    for action, model_id in result["models"].items():
        model = api.client.get(f"/v1/models/{model_id}", headers=api.auth()).json()
        assert model["action"] == action and model["units"] >= 3
    assert api.client.get("/v1/model-sets", headers=api.auth()).json()["total"] == 1
    assert api.client.get("/v1/model-sets/gaits", headers=api.auth(api.other_key)).status_code == 404


def test_walk_four_steps_to_a_in_english_and_chinese_gives_the_same_bytes(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    english = _command(api, "walk four steps to A")
    chinese = _command(api, "走四步到达点A")
    assert english.status_code == 200, english.text
    assert chinese.status_code == 200, chinese.text
    assert english.headers["content-type"].startswith("application/x-bvh")
    assert english.content == chinese.content
    motion = read_bvh(english.content)
    assert measure(motion).step_count == 4
    end = ops.pelvis_transforms(motion)[0][-1]
    assert math.hypot(end[0] - POINTS["A"][0], end[2] - POINTS["A"][1]) < 0.02
    facts = json.loads(english.headers["X-MotionModel-Command"])
    (character,) = facts["characters"]
    (segment,) = character["timeline"]
    assert (segment["action"], segment["steps"], segment["span"]) == ("walk", 4, [0, 20])
    assert segment["quality"]["natural"] is True and character["frames"] == motion.n_frames
    zh = json.loads(chinese.headers["X-MotionModel-Command"])["characters"][0]["plan"]
    assert zh["script"] == "走四步到达点A"
    assert zh["characters"] == [
        {"name": None, "segments": [{"action": "walk", "steps": 4, "target": {"point": "A"}, "span": [0, 7]}]}
    ]
    assert _stored_motions(api) == 6  # the training clips only: a binary answer stores nothing


def test_json_answers_the_plan_and_quality_and_links_the_stored_motion(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    before = _stored_motions(api)
    bvh = _command(api, "walk four steps to A").content
    r = _command(api, "walk four steps to A", fmt="json")
    assert r.status_code == 200 and r.headers["content-type"].startswith("application/json")
    (character,) = r.json()["characters"]
    assert character["plan"]["characters"][0]["segments"][0]["steps"] == 4
    assert character["quality"]["natural"] is True
    stored = api.client.get(character["bvh"], headers=api.auth())
    assert stored.status_code == 200 and stored.content == bvh
    assert _stored_motions(api) == before + 1
    glb = api.client.get(character["glb"], headers=api.auth())
    assert glb.status_code == 200 and glb.headers["content-type"].startswith("model/gltf-binary")


def test_two_characters_a_script_and_a_plan_in_one_glb_or_zip(gaits: tuple[Api, dict]) -> None:
    api, job = gaits
    body = {
        "scene": POINTS,
        "characters": [
            {"name": "anna", "script": "walk to A, then walk to B"},
            {
                "name": "ben",
                "plan": {"characters": [{"segments": [{"action": "run", "steps": 4}]}]},
                "start": [-2.0, 0.0],
                "heading": 30.0,
            },
        ],
        "models": job["result"]["models"],
    }
    r = api.client.post("/v1/commands", headers=api.auth(), json=body)
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("application/zip")  # several characters: a zip of BVH
    with zipfile.ZipFile(io.BytesIO(r.content)) as archive:
        names = sorted(archive.namelist())
        assert len(names) == 2 and "anna" in names[0] and "ben" in names[1]
        anna, ben = (read_bvh(archive.read(n)) for n in names)
    facts = json.loads(r.headers["X-MotionModel-Command"])["characters"]
    assert [c["name"] for c in facts] == ["anna", "ben"]
    assert [s["action"] for s in facts[0]["timeline"]] == ["walk", "walk"]
    assert facts[1]["timeline"][0]["action"] == "run"
    # Each join's own report reaches the client: anna's walk -> walk at its frame, ben has none.
    (walk_to_walk,) = facts[0]["joins"]
    assert walk_to_walk["frame"] == facts[0]["timeline"][1]["start_frame"] and facts[1]["joins"] == []
    assert walk_to_walk["quality"]["natural"] is True
    end = ops.pelvis_transforms(anna)[0][-1]
    assert math.hypot(end[0] - POINTS["B"][0], end[2] - POINTS["B"][1]) < 0.02
    start = ops.pelvis_transforms(ben)[0][0]
    # The zip shares one time axis: ben, done first, holds his last pose to anna's end.
    assert ben.n_frames == anna.n_frames > facts[1]["frames"]
    assert math.hypot(start[0] + 2.0, start[2]) < 0.3
    assert measure(ben[: facts[1]["frames"]]).step_count == 4
    glb = api.client.post("/v1/commands?format=glb", headers=api.auth(), json=body)
    assert glb.status_code == 200 and glb.headers["content-type"].startswith("model/gltf-binary")
    assert read_glb_motion(glb.content).n_frames == max(anna.n_frames, ben.n_frames)
    bvh = api.client.post("/v1/commands?format=bvh", headers=api.auth(), json=body)
    assert bvh.status_code == 406 and "zip or glb" in bvh.json()["detail"]


@pytest.mark.parametrize(
    ("script", "offset", "word", "understood"),
    [
        ("walk four steps to A and fly", 25, "fly", "walk"),  # an unknown word
        ("walk to A, then wave", 16, "wave", "run"),  # an action the set has no model for
        ("walk to C", 8, "C", "A"),  # a point the scene does not have
        ("走两步到达点B", 0, "走两步到达点B", ""),  # two steps cannot reach B
    ],
)
def test_bad_commands_are_422_at_the_word_and_store_nothing(
    gaits: tuple[Api, dict], script: str, offset: int, word: str, understood: str
) -> None:
    api, _ = gaits
    before, jobs = _stored_motions(api), len(api.queue.sent)
    r = _command(api, script, fmt="json")
    assert r.status_code == 422, r.text
    problem = r.json()
    assert r.headers["content-type"].startswith("application/problem+json")
    assert problem["type"] == "/problems/invalid-command", problem
    assert (problem["character"], problem["field"], problem["offset"]) == (0, "characters/0/script", offset)
    assert script[problem["offset"] : problem["end"]] == problem["word"] == word
    assert understood in problem["expected"] or not understood
    assert _stored_motions(api) == before and len(api.queue.sent) == jobs


def test_a_bad_plan_is_422_at_its_json_path(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    plan = {"characters": [{"segments": [{"action": "walk", "steps": 4}, {"action": "fly"}]}]}
    r = api.client.post(
        "/v1/commands",
        headers=api.auth(),
        json={"characters": [{"plan": plan}], "model_set": "gaits"},
    )
    assert r.status_code == 422, r.text
    problem = r.json()
    assert (problem["field"], problem["path"]) == ("characters/0/plan", "/characters/0/segments/1/action")
    assert "walk" in problem["expected"]
    r = api.client.post(
        "/v1/commands",
        headers=api.auth(),
        json={"characters": [{"script": "walk"}], "model_set": "no-such-set"},
    )
    assert r.status_code == 404
    walk = gaits[1]["result"]["models"]["walk"]
    for models, reason in [
        ({"fly": walk}, "unknown action 'fly'"),
        ({"run": walk}, f"model {walk} plays 'walk', not 'run'"),
    ]:
        r = api.client.post(
            "/v1/commands", headers=api.auth(), json={"characters": [{"script": "run"}], "models": models}
        )
        assert r.status_code == 422 and r.json()["errors"][0]["reason"] == reason, r.text


def test_a_long_command_is_a_job_whose_result_is_the_stored_motion(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    before = _stored_motions(api)
    r = _command(api, "walk 30 steps")
    assert r.status_code == 202, r.text
    assert r.json()["kind"] == "commands.run" and r.headers["Location"] == f"/v1/jobs/{r.json()['id']}"
    assert _stored_motions(api) == before
    assert api.run_queued_jobs(run_command.run) == ["succeeded"]
    job = api.client.get(r.headers["Location"], headers=api.auth()).json()
    (character,) = job["result"]["characters"]
    assert character["timeline"][0]["steps"] == 30 and character["quality"]["natural"] is True
    motion = read_bvh(api.client.get(character["bvh"], headers=api.auth()).content)
    assert measure(motion).step_count == 30 and motion.n_frames == character["frames"]
    assert _stored_motions(api) == before + 1
    # A short one runs as a job too when asked (RFC 7240), and its motion is what the request gives.
    payload = {"scene": POINTS, "characters": [{"script": "walk four steps to A"}], "model_set": "gaits"}
    r = api.client.post("/v1/commands", headers={**api.auth(), "Prefer": "respond-async"}, json=payload)
    assert r.status_code == 202 and r.headers["Preference-Applied"] == "respond-async"
    assert api.run_queued_jobs(run_command.run) == ["succeeded"]
    link = api.client.get(r.headers["Location"], headers=api.auth()).json()["result"]["characters"][0]["bvh"]
    assert api.client.get(link, headers=api.auth()).content == _command(api, "walk four steps to A").content


def test_a_long_command_that_cannot_be_played_fails_its_job_at_the_word(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    before = _stored_motions(api)
    r = _command(api, "walk 30 steps, then walk two steps to A")
    assert r.status_code == 202, r.text
    assert api.run_queued_jobs(run_command.run) == ["failed"]
    job = api.client.get(r.headers["Location"], headers=api.auth()).json()
    assert job["error"]["code"] == "command-failed" and job["result"]["offset"] == 20
    assert _stored_motions(api) == before


def test_a_set_with_an_action_that_cannot_train_fails_naming_it_and_stores_nothing(
    gaits: tuple[Api, dict],
) -> None:
    api, _ = gaits
    models = api.client.get("/v1/models", headers=api.auth()).json()["total"]
    body = {"actions": [{"action": "run", "label": "run"}, {"action": "bow", "label": "walk"}]}
    r = api.client.post("/v1/model-sets", headers=api.auth(), json=body)
    assert r.status_code == 202, r.text
    assert api.run_queued_jobs(train_model_set.run) == ["failed"]
    job = api.client.get(r.headers["Location"], headers=api.auth()).json()
    assert job["error"]["code"] == "training-failed" and job["error"]["message"].startswith("bow: ")
    assert job["result"]["actions"]["run"] == "trained" and job["result"]["actions"]["bow"].startswith(
        "failed"
    )
    assert api.client.get("/v1/models", headers=api.auth()).json()["total"] == models
    # An action the library cannot train is the schema's 422, naming the field and the actions.
    r = api.client.post("/v1/model-sets", headers=api.auth(), json={"labels": ["walk", "fly"]})
    assert r.status_code == 422
    (error,) = r.json()["errors"]
    assert (
        error["field"] == "body.labels.1"
        and "'wave_right'" in error["reason"]
        and "'stand'" in error["reason"]
    )
    r = api.client.post("/v1/model-sets", headers=api.auth(), json={"labels": ["walk", "kick", "walk"]})
    assert r.status_code == 422
    reasons = [e["reason"] for e in r.json()["errors"]]
    assert reasons == ["no motions have the label 'kick'", "'walk' is given twice"]
    assert not api.queue.sent


def test_a_facts_header_too_large_for_http_keeps_each_segments_verdict(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    names = [f"walker_{k}" for k in range(10)]
    body = {
        "characters": [
            {"name": n, "script": "walk one step, then walk one step", "start": [2.0 * k, 0.0]}
            for k, n in enumerate(names)
        ],
        "model_set": "gaits",
    }
    r = api.client.post("/v1/commands?format=glb", headers=api.auth(), json=body)
    assert r.status_code == 200, r.text
    header = r.headers["X-MotionModel-Command"]
    assert len(header) <= 8 * 1024
    facts = json.loads(header)
    assert facts["full"] == "?format=json" and [c["name"] for c in facts["characters"]] == names
    for character in facts["characters"]:
        assert [e["steps"] for e in character["timeline"]] == [1, 1]
        assert all(set(e["quality"]) == {"natural", "problems"} for e in character["timeline"])
        (one_join,) = character["joins"]
        assert set(one_join["quality"]) == {"natural", "problems"}


def test_the_document_names_run_command_with_english_and_chinese_examples(api: Api) -> None:
    spec = api.client.get("/openapi.json").json()
    op = spec["paths"]["/v1/commands"]["post"]
    assert op["operationId"] == "runCommand"
    examples = op["requestBody"]["content"]["application/json"]["examples"]
    scripts = {name: e["value"]["characters"][0].get("script") for name, e in examples.items()}
    assert scripts["english"] == "walk four steps to A" and scripts["chinese"] == "走四步到达点A"
    assert {"200", "202", "406", "422"} <= set(op["responses"])
    ids = {
        spec["paths"]["/v1/model-sets"]["post"]["operationId"],
        spec["paths"]["/v1/model-sets"]["get"]["operationId"],
    }
    assert ids == {"createModelSet", "listModelSets"}
    plan = spec["components"]["schemas"]["CharacterCommand"]["properties"]["plan"]
    assert "segments" in str(plan)  # the plan's JSON schema, inline


def test_a_command_on_a_rig_is_performed_by_that_rig(gaits: tuple[Api, dict]) -> None:
    api, _ = gaits
    plain = _command(api, "walk four steps to A")
    url = "/v1/commands?rig=builtin:mixamo"
    payload = {"scene": POINTS, "characters": [{"script": "walk four steps to A"}], "model_set": "gaits"}
    on_rig = api.client.post(url, headers=api.auth(), json=payload)
    assert plain.status_code == on_rig.status_code == 200, on_rig.text
    rig = api.client.get("/v1/rigs/builtin:mixamo", headers=api.auth()).json()
    source, performed = read_bvh(plain.content), read_bvh(on_rig.content)
    assert performed.skeleton.names != source.skeleton.names
    assert performed.skeleton.n_joints == rig["joints"]
    assert performed.skeleton.names[0] == "mixamorig:Hips"
    assert performed.n_frames == source.n_frames
    unknown = api.client.post("/v1/commands?rig=builtin:nobody", headers=api.auth(), json=payload)
    assert unknown.status_code == 404 and unknown.json()["type"] == "/problems/not-found"


def test_a_scene_point_may_carry_a_height_and_a_gait_walks_to_its_ground_point(
    gaits: tuple[Api, dict],
) -> None:
    api, _ = gaits
    flat = _command(api, "walk to B", fmt="json", scene={"B": [1.0, 3.0]})
    high = _command(api, "walk to B", fmt="json", scene={"B": [1.0, 0.8, 3.0]})
    assert flat.status_code == high.status_code == 200, high.text
    timelines = [[c["timeline"] for c in r.json()["characters"]] for r in (flat, high)]
    assert timelines[0] == timelines[1]
    r = _command(api, "walk to B", scene={"B": [1.0, 0.8, 3.0, 2.0]})
    assert r.status_code == 422, r.text
