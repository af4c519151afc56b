"""The OpenAPI document: helpers for operations (a response with an example, the problem responses)
and :func:`install`, which makes every documented error what the service sends."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from motionapi.problems import PROBLEM_JSON

PROBLEM_EXAMPLE = {
    "type": "/problems/invalid-input",
    "title": "Invalid input",
    "status": 422,
    "detail": "walk.bvh: expected a number for channel Yrotation, got 'x' (line 212)",
    "errors": [{"file": "walk.bvh", "line": 212, "column": 17, "reason": "expected a number, got 'x'"}],
}


def example(
    status: int, description: str, value: Any, media: str = "application/json"
) -> dict[int | str, Any]:
    """An OpenAPI ``responses`` entry whose content carries ``value`` as its example."""
    return {status: {"description": description, "content": {media: {"example": value}}}}


def problems(*statuses: int) -> dict[int | str, Any]:
    """problem+json responses for the given statuses, each with the same illustrative example."""
    descriptions = {
        400: "malformed body (JSON or multipart framing)",
        401: "missing or wrong API key",
        404: "no such resource for this tenant",
        406: "none of the media types in Accept (or ?format=) is offered",
        409: "conflicts with the resource's state",
        413: "body over the size limit",
        415: "content type not accepted",
        422: "invalid input: the file, line and reason are in `errors`",
        503: "a dependency is unreachable, or the FBX converters are all busy (see Retry-After)",
        504: "the work did not finish within its time limit",
    }
    return {
        s: {
            "description": descriptions[s],
            "content": {PROBLEM_JSON: {"example": {**PROBLEM_EXAMPLE, "status": s}}},
        }
        for s in statuses
    }


PROBLEM_SCHEMA: dict[str, Any] = {
    "title": "Problem",
    "type": "object",
    "description": "RFC 9457 problem details; `errors` lists each bad file, line or field.",
    "required": ["type", "title", "status", "detail"],
    "properties": {
        "type": {"type": "string", "description": "a stable URI reference: /problems/<code>"},
        "title": {"type": "string"},
        "status": {"type": "integer"},
        "detail": {"type": "string"},
        "instance": {"type": "string"},
        "errors": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "file": {"type": "string"},
                    "field": {"type": "string"},
                    "line": {"type": ["integer", "null"]},
                    "column": {"type": ["integer", "null"]},
                    "reason": {"type": "string"},
                    "expected": {"type": "string"},
                },
            },
        },
    },
    "additionalProperties": True,
}
RETRY_AFTER = {"Retry-After": {"description": "seconds to wait", "schema": {"type": "integer"}}}


def _problem_response(description: str, example: Any = None) -> dict[str, Any]:
    media: dict[str, Any] = {"schema": {"$ref": "#/components/schemas/Problem"}}
    if example is not None:
        media["example"] = example
    return {"description": description, "content": {PROBLEM_JSON: media}}


def conform(spec: dict[str, Any]) -> dict[str, Any]:
    """``spec`` with every error response as the service sends it: problem+json with the
    ``Problem`` schema (FastAPI's own 422 is application/json ``HTTPValidationError``), 400 where
    a body can be malformed (bad JSON bytes, broken multipart framing), 401 on every authenticated
    operation, 413 where a body is taken, 503 with ``Retry-After`` wherever the database or broker
    is used, and no body on 204."""
    spec.setdefault("components", {}).setdefault("schemas", {})["Problem"] = PROBLEM_SCHEMA
    for schema in ("HTTPValidationError", "ValidationError"):
        spec["components"]["schemas"].pop(schema, None)
    for path, item in spec.get("paths", {}).items():
        for method, op in item.items():
            if method not in {"get", "post", "put", "patch", "delete"}:
                continue
            responses = op.setdefault("responses", {})
            body = op.get("requestBody", {}).get("content", {})
            if path.startswith("/v1/"):
                responses.setdefault("401", _problem_response("missing or wrong API key"))
                responses.setdefault("503", _problem_response("a dependency is unreachable; retry"))
                responses["503"]["headers"] = RETRY_AFTER
            if body:
                responses.setdefault("400", _problem_response("malformed body (JSON or multipart framing)"))
                responses.setdefault("413", _problem_response("body over the size limit"))
            if any(p.get("name") == "Idempotency-Key" for p in op.get("parameters", [])):
                responses.setdefault(
                    "409", _problem_response("the Idempotency-Key is in use by a running or another request")
                )
            if op.get("parameters") or body:
                responses.setdefault("422", _problem_response("invalid request: see `errors`"))
            for status, response in responses.items():
                if status.startswith(("4", "5")):
                    media = response.get("content", {}).get(PROBLEM_JSON) or response.get("content", {}).get(
                        "application/json", {}
                    )
                    example = media.get("example")
                    response["content"] = _problem_response("", example)["content"]
                elif status == "204":
                    response.pop("content", None)
    return spec


def install(app: FastAPI) -> None:
    """Serve the conformed document at ``/openapi.json`` (built once, on first request)."""

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = conform(
                get_openapi(
                    title=app.title,
                    version=app.version,
                    description=app.description,
                    routes=app.routes,
                    tags=app.openapi_tags,
                )
            )
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
