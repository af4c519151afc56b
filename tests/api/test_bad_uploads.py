"""Bad uploads get problem+json naming the file, line and reason, and leave nothing stored."""

from __future__ import annotations

import io
import zipfile
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.api.conftest import Api

PROBLEM = "application/problem+json"
OCTETS = "application/octet-stream"


def post_clip(
    api: Api, name: str, data: bytes, content_type: str = "application/octet-stream"
) -> httpx.Response:
    return api.client.post("/v1/motions", headers=api.auth(), files={"file": (name, data, content_type)})


def assert_nothing_stored(api: Api) -> None:
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 0
    assert api.stored_blobs() == []
    assert api.queue.sent == []


def test_not_bvh(api: Api) -> None:
    response = post_clip(api, "photo.bvh", b"\x89PNG\r\n\x1a\n\x00\x00binary")
    assert response.status_code == 422 and response.headers["content-type"] == PROBLEM
    body = response.json()
    assert body["type"] == "/problems/invalid-input" and body["status"] == 422
    (error,) = body["errors"]
    assert error["file"] == "photo.bvh" and error["line"] == 1 and "binary" in error["reason"]
    assert_nothing_stored(api)


def test_text_that_is_not_bvh(api: Api) -> None:
    body = post_clip(api, "notes.bvh", b"hello world\nthis is not a motion\n").json()
    (error,) = body["errors"]
    assert error["file"] == "notes.bvh" and error["line"] == 1 and "HIERARCHY" in error["reason"]
    assert_nothing_stored(api)


def test_truncated_clip_names_the_line(api: Api, bandai2_clips: list[Path]) -> None:
    text = bandai2_clips[0].read_bytes()
    lines = text.splitlines(keepends=True)
    truncated = b"".join(lines[:-40]) + lines[-40][:30]
    body = post_clip(api, "cut.bvh", truncated).json()
    (error,) = body["errors"]
    assert body["status"] == 422 and error["file"] == "cut.bvh"
    assert error["line"] is not None and error["line"] > 100
    assert "cut.bvh" in body["detail"]
    assert_nothing_stored(api)


def test_empty_file(api: Api) -> None:
    body = post_clip(api, "empty.bvh", b"").json()
    (error,) = body["errors"]
    assert body["status"] == 422 and error["file"] == "empty.bvh" and "empty" in error["reason"]
    assert error["field"] == "file" and error["line"] is None
    assert_nothing_stored(api)


def test_over_the_limit_is_413(api: Api, bandai2_clips: list[Path]) -> None:
    data = b"".join(p.read_bytes() for p in bandai2_clips[:4])  # ~530 kB > the 400 kB limit
    response = post_clip(api, "big.bvh", data)
    assert response.status_code == 413 and response.headers["content-type"] == PROBLEM
    assert response.json()["type"] == "/problems/limit-exceeded"
    assert_nothing_stored(api)


def test_over_the_limit_while_streaming_is_413(api: Api) -> None:
    def chunks() -> Iterator[bytes]:
        yield b'--b\r\nContent-Disposition: form-data; name="file"; filename="x.bvh"\r\n\r\n'
        for _ in range(60):
            yield b"0" * 10_000

    response = api.client.post(
        "/v1/motions",
        headers={**api.auth(), "Content-Type": "multipart/form-data; boundary=b"},
        content=chunks(),
    )
    assert response.status_code == 413 and response.json()["type"] == "/problems/limit-exceeded"
    assert_nothing_stored(api)


def test_wrong_content_type_of_the_part_is_415(api: Api, bandai2_clips: list[Path]) -> None:
    response = post_clip(api, "walk.bvh", bandai2_clips[0].read_bytes(), "image/png")
    assert response.status_code == 415 and response.headers["content-type"] == PROBLEM
    assert "image/png" in response.json()["detail"]
    assert_nothing_stored(api)


def test_body_that_is_not_multipart_is_415(api: Api, bandai2_clips: list[Path]) -> None:
    response = api.client.post(
        "/v1/motions",
        headers={**api.auth(), "Content-Type": "text/plain"},
        content=bandai2_clips[0].read_bytes(),
    )
    assert response.status_code == 415 and response.headers["content-type"] == PROBLEM
    assert_nothing_stored(api)


def zip_bytes(entries: dict[str, bytes]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, data in entries.items():
            archive.writestr(name, data)
    return buffer.getvalue()


@pytest.mark.parametrize("evil", ["../../x.bvh", "/etc/x.bvh", "a/../../x.bvh"])
def test_zip_with_escaping_path(api: Api, bandai2_clips: list[Path], evil: str) -> None:
    archive = zip_bytes({"ok.bvh": bandai2_clips[0].read_bytes(), evil: b"x"})
    response = api.client.post(
        "/v1/motions:batch", headers=api.auth(), files={"archive": ("evil.zip", archive, "application/zip")}
    )
    assert response.status_code == 422 and response.headers["content-type"] == PROBLEM
    (error,) = response.json()["errors"]
    assert error["file"] == evil and "archive" in error["reason"]
    assert_nothing_stored(api)
    assert api.client.get("/v1/jobs", headers=api.auth()).json()["total"] == 0


def test_not_a_zip(api: Api) -> None:
    response = api.client.post(
        "/v1/motions:batch",
        headers=api.auth(),
        files={"archive": ("a.zip", b"PK\x03\x04 nope", "application/zip")},
    )
    assert response.status_code == 422 and response.json()["errors"][0]["file"] == "a.zip"
    assert_nothing_stored(api)


def test_broker_down_is_503_and_the_job_failed(api: Api, bandai2_clips: list[Path]) -> None:
    api.queue.broken = True
    archive = zip_bytes({"ok.bvh": bandai2_clips[0].read_bytes()})
    response = api.client.post(
        "/v1/motions:batch", headers=api.auth(), files={"archive": ("a.zip", archive, "application/zip")}
    )
    assert response.status_code == 503 and response.headers["content-type"] == PROBLEM
    (job,) = api.client.get("/v1/jobs", headers=api.auth()).json()["items"]
    assert job["state"] == "failed" and job["error"]["code"] == "broker-unavailable"
    assert api.client.get("/readyz").status_code == 503


def test_validation_error_names_the_field(api: Api) -> None:
    response = api.client.get("/v1/motions", headers=api.auth(), params={"limit": 0})
    assert response.status_code == 422 and response.headers["content-type"] == PROBLEM
    assert response.json()["errors"][0]["field"] == "query.limit"
