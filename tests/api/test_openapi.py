"""The OpenAPI document is one a client generator can use: short unique camelCase operation ids,
named request bodies, binary bodies declared as binary, one ``Problem`` schema on every error
response, and error examples that are what the live service sends for each documented status."""

from __future__ import annotations

import io
import json
import re
import threading
import uuid
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from motionapi.exports import FBXPool
from motionapi.motion_models.router import SYNTH_FORMATS
from motionapi.openapi import BINARY
from motionapi.problems import PROBLEM_JSON
from motionmodel.io.export import FORMATS
from tests.api.conftest import Api

METHODS = {"get", "post", "put", "patch", "delete"}
CAMEL_CASE = re.compile(r"^[a-z][a-z0-9]*(?:[A-Z][a-z0-9]+)*$")


def _operations(spec: dict[str, Any]) -> Iterator[tuple[str, str, dict[str, Any]]]:
    for path, item in spec["paths"].items():
        for method, op in item.items():
            if method in METHODS:
                yield path, method, op


def test_every_route_names_a_short_unique_camel_case_operation_id(api: Api) -> None:
    ids = [op["operationId"] for _, _, op in _operations(api.client.get("/openapi.json").json())]
    # camelCase means set on the route (operation_id=...): FastAPI derives snake_case ids
    # from the function, path and method (upload_motion_v1_motions_post).
    assert len(ids) >= 25
    assert [i for i in ids if not CAMEL_CASE.match(i) or len(i) > 30] == []
    assert len(set(ids)) == len(ids), sorted(i for i in ids if ids.count(i) > 1)
    assert {"uploadMotion", "listMotions", "getMotion", "downloadMotionBvh", "synthesize", "getJob"} <= set(
        ids
    )


def test_request_bodies_are_named_after_their_operation(api: Api) -> None:
    spec = api.client.get("/openapi.json").json()
    schemas = spec["components"]["schemas"]
    assert [name for name in schemas if name.startswith("Body_")] == []
    multipart = {
        op["operationId"]: op["requestBody"]["content"]["multipart/form-data"]["schema"]["$ref"]
        for _, _, op in _operations(spec)
        if "multipart/form-data" in op.get("requestBody", {}).get("content", {})
    }
    assert multipart["uploadMotion"] == "#/components/schemas/UploadMotionBody"
    for operation_id, ref in multipart.items():
        name = ref.rsplit("/", 1)[1]
        assert name == operation_id[0].upper() + operation_id[1:] + "Body" and name in schemas
        assert schemas[name]["title"] == name


def test_fastapi_validation_schemas_are_gone_and_every_error_is_a_problem(api: Api) -> None:
    spec = api.client.get("/openapi.json").json()
    text = json.dumps(spec)
    assert "HTTPValidationError" not in text and '"#/components/schemas/ValidationError"' not in text
    assert spec["components"]["schemas"]["Problem"]["properties"]["errors"]["items"] == {
        "$ref": "#/components/schemas/ProblemError"
    }
    for path, method, op in _operations(spec):
        for status, response in op["responses"].items():
            if not status.startswith(("4", "5")):
                continue
            where = f"{method.upper()} {path} {status}"
            assert list(response["content"]) == [PROBLEM_JSON], where
            media = response["content"][PROBLEM_JSON]
            assert media["schema"] == {"$ref": "#/components/schemas/Problem"}, where
            assert media["examples"], where
            for code, entry in media["examples"].items():
                assert entry["value"]["type"] == f"/problems/{code}", where
                assert entry["value"]["status"] == int(status), where
        if path.startswith("/v1/"):
            assert {"401", "422", "503"} <= set(op["responses"]), f"{method} {path}"
            assert "Retry-After" in op["responses"]["503"]["headers"]
            assert "WWW-Authenticate" in op["responses"]["401"]["headers"]


def test_binary_bodies_are_binary_strings_for_every_media_type(api: Api) -> None:
    spec = api.client.get("/openapi.json").json()
    binary_types = set()
    for path, method, op in _operations(spec):
        for status, response in op["responses"].items():
            for media, content in response.get("content", {}).items():
                if status.startswith("2") and media != "application/json" and not media.startswith("text/"):
                    assert content["schema"] == BINARY, f"{method.upper()} {path} {status} {media}"
                    binary_types.add(media)
    synthesize = spec["paths"]["/v1/models/{model_id}/synthesize"]["post"]["responses"]["200"]["content"]
    # Every format synthesis answers in, the motion formats before the JSON facts (a generator
    # reads one type per status: the first, here bytes).
    assert list(synthesize) == [FORMATS[f].media_type for f in SYNTH_FORMATS] + ["application/json"]
    assert {
        "application/x-bvh",
        "model/gltf-binary",
        "image/png",
        "image/gif",
        "application/zip",
    } <= binary_types


# --- the documented problems against the live app -------------------------------------------------

JSON = {"content-type": "application/json"}
BAD_MULTIPART = {"content-type": "multipart/form-data; boundary=x"}
NAMELESS_PART = b"--x\r\nContent-Type: text/plain\r\n\r\n1\r\n--x--\r\n"
# A body each operation accepts as far as the step being provoked (auth, lookup, negotiation);
# `{}` for the others. A new operation whose body has required fields adds one here, or its 404
# and 406 probes get the 422 of the missing fields.
JSON_BODIES: dict[str, Any] = {
    "updateMotion": {"name": "x"},
    "setMotionKeyframes": {"keyframes": []},
    "trainModel": {"label": "walk", "action": "walk"},
    "synthesize": {},
    "runCommand": {"scene": {"A": [0.8, 2.2]}, "characters": [{"script": "walk to A"}], "model_set": "gaits"},
    "createModelSet": {"name": "gaits", "labels": ["walk"]},
}


def _url(path: str) -> str:
    return re.sub(r"\{[^}]+\}", str(uuid.uuid4()), path)


def _body(op: dict[str, Any]) -> dict[str, Any]:
    content = op.get("requestBody", {}).get("content", {})
    if "multipart/form-data" in content:
        return {"files": {"file": ("x.txt", b"1,1,10,10,5,5,1\n", "text/plain")}}
    if "application/json" in content:
        return {"json": JSON_BODIES.get(op["operationId"], {})}
    return {}


def _file_parts(spec: dict[str, Any], op: dict[str, Any]) -> list[str]:
    """The multipart body's required file parts (or its first, when none is required)."""
    ref = op["requestBody"]["content"]["multipart/form-data"]["schema"]["$ref"]
    schema = spec["components"]["schemas"][ref.rsplit("/", 1)[1]]
    files = [n for n, p in schema["properties"].items() if "binary" in json.dumps(p)]
    return [n for n in files if n in schema.get("required", [])] or files[:1]


class Probe:
    """Requests that provoke a status; each answer is checked against the operation's documented
    problems for that status (type and title, and the documented headers)."""

    def __init__(self, api: Api) -> None:
        self.api = api
        self.spec = api.client.get("/openapi.json").json()
        self.provoked: set[tuple[str, int]] = set()

    def operations(self, status: int) -> Iterator[tuple[str, str, dict[str, Any]]]:
        for path, method, op in _operations(self.spec):
            if str(status) in op["responses"]:
                yield path, method, op

    def check(self, op: dict[str, Any], status: int, response: Any) -> None:
        where = f"{op['operationId']} {status}: {response.text[:300]}"
        assert response.status_code == status, where
        assert response.headers["content-type"] == PROBLEM_JSON, where
        documented = op["responses"][str(status)]
        examples = documented["content"][PROBLEM_JSON]["examples"].values()
        sent = response.json()
        assert (sent["type"], sent["title"]) in {
            (e["value"]["type"], e["value"]["title"]) for e in examples
        }, where
        for header in documented.get("headers", {}):
            assert header in response.headers, f"{where}: no {header}"
        self.provoked.add((op["operationId"], status))


def test_documented_problems_are_what_the_service_sends(api: Api, bandai2_clips: list[Path]) -> None:
    probe = Probe(api)
    client, auth = api.client, api.auth()
    for path, method, op in probe.operations(401):
        probe.check(op, 401, client.request(method, _url(path), **_body(op)))
    for path, method, op in probe.operations(404):
        probe.check(op, 404, client.request(method, _url(path), headers=auth, **_body(op)))
    for path, method, op in probe.operations(422):  # an unknown query parameter, on every operation
        response = client.request(method, _url(path), params={"lable": "walk"}, headers=auth, **_body(op))
        probe.check(op, 422, response)
    for path, method, op in probe.operations(400):  # bytes the body parser cannot take
        multipart = "multipart/form-data" in op["requestBody"]["content"]
        content, headers = (NAMELESS_PART, BAD_MULTIPART) if multipart else (b"\xff{", JSON)
        probe.check(op, 400, client.request(method, _url(path), content=content, headers={**auth, **headers}))
    for path, method, op in probe.operations(413):  # Content-Length over the path's limit
        big = {**auth, **JSON, "content-length": str(1 << 40)}
        probe.check(op, 413, client.request(method, _url(path), content=b"{}", headers=big))
    for path, method, op in probe.operations(415):  # file parts of a type the operation does not take
        files = dict.fromkeys(_file_parts(probe.spec, op), ("x.bin", b"1", "application/x-unknown"))
        probe.check(op, 415, client.request(method, _url(path), files=files, headers=auth))
    for path, method, op in probe.operations(406):
        response = client.request(method, _url(path), headers={**auth, "accept": "text/csv"}, **_body(op))
        probe.check(op, 406, response)

    ops = {op["operationId"]: (path, method, op) for path, method, op in _operations(probe.spec)}
    # No Content-Length: the limit is enforced as the body streams in (another code path).
    chunks = (b" " * 65536 for _ in range(20))
    streamed = client.post("/v1/models", content=chunks, headers={**auth, **JSON})
    probe.check(ops["trainModel"][2], 413, streamed)
    clip = bandai2_clips[0]
    _, _, upload = ops["uploadMotion"]
    bad_bvh = {"file": ("bad.bvh", b"HIERARCHY\nROOT x\n{\n", "application/octet-stream")}
    probe.check(upload, 422, client.post("/v1/motions", headers=auth, files=bad_bvh))
    # An Idempotency-Key already used by another operation.
    first = client.post(
        "/v1/motions",
        headers={**auth, "Idempotency-Key": "k1"},
        files={"file": (clip.name, clip.read_bytes())},
    )
    assert first.status_code == 201, first.text
    _, _, trajectories = ops["uploadTrajectories"]
    again = client.post(
        "/v1/trajectories", headers={**auth, "Idempotency-Key": "k1"}, files=_body(trajectories)["files"]
    )
    probe.check(trajectories, 409, again)
    # A finished job cannot be cancelled.
    archive = io.BytesIO()
    with zipfile.ZipFile(archive, "w") as z:
        z.writestr(clip.name, clip.read_bytes())
    files = {"archive": ("clips.zip", archive.getvalue(), "application/zip")}
    job = client.post("/v1/motions:batch", headers=auth, files=files).json()
    assert api.run_queued_jobs() == ["succeeded"]
    probe.check(ops["cancelJob"][2], 409, client.delete(f"/v1/jobs/{job['id']}", headers=auth))
    # The broker down: 503 with Retry-After.
    api.queue.broken = True
    probe.check(ops["importMotions"][2], 503, client.post("/v1/motions:batch", headers=auth, files=files))
    probe.check(ops["getReadiness"][2], 503, client.get("/readyz"))
    # Every FBX converter busy past the time limit: 504 (one converter, held by a blocked task).
    gate = threading.Event()
    api.runtime.fbx = FBXPool(workers=1, waiting=1, timeout_s=0.05)
    api.runtime.fbx._executor.submit(gate.wait)
    try:
        fbx = client.get(f"/v1/motions/{first.json()['id']}/fbx", headers=auth)
        probe.check(ops["downloadMotionFbx"][2], 504, fbx)
    finally:
        gate.set()

    documented = {int(s) for _, _, op in _operations(probe.spec) for s in op["responses"] if s[0] in "45"}
    assert {status for _, status in probe.provoked} == documented
