"""The OpenAPI document: helpers for operations (a response with an example, binary bodies, the
problem responses) and :func:`install`, which makes every documented error what the service sends
and the document one a client generator can use (named bodies, no FastAPI validation schemas)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from motionapi.problem_examples import INVALID_REQUEST, PROBLEM_EXAMPLES
from motionapi.problems import PROBLEM_JSON, RETRY_AFTER_S

BINARY = {"type": "string", "format": "binary"}
METHODS = {"get", "post", "put", "patch", "delete"}
DESCRIPTIONS = {
    400: "a body that cannot be parsed (JSON that is not UTF-8, broken multipart framing)",
    401: "missing or wrong API key",
    404: "no such resource for this tenant",
    406: "none of the media types in Accept (or ?format=) is offered",
    409: "conflicts with the resource's state",
    413: "body over the size limit",
    415: "content type not accepted",
    422: "invalid input: the file, line and reason (or the field) are in `errors`",
    503: "a dependency is unreachable, or every FBX converter is busy; retry after `Retry-After` seconds",
    504: "the work did not finish within its time limit (an FBX conversion)",
}
HEADERS: dict[int, dict[str, Any]] = {
    401: {
        "WWW-Authenticate": {
            "description": 'the scheme to use: `Bearer realm="motionmodel"`',
            "schema": {"type": "string"},
        }
    },
    503: {
        "Retry-After": {
            "description": f"seconds to wait before retrying ({RETRY_AFTER_S})",
            "schema": {"type": "integer"},
        }
    },
}


def example(
    status: int, description: str, value: Any, media: str = "application/json"
) -> dict[int | str, Any]:
    """An OpenAPI ``responses`` entry whose content carries ``value`` as its example (text is a
    string schema, so a generated client reads it as text)."""
    content: dict[str, Any] = {"example": value}
    if media.startswith("text/"):
        content["schema"] = {"type": "string"}
    return {status: {"description": description, "content": {media: content}}}


def binary_content(*media_types: str) -> dict[str, Any]:
    """Response content in any of ``media_types``, each a binary string (so a client generator
    keeps the bytes instead of dropping the response)."""
    return {media: {"schema": BINARY} for media in media_types}


def binary(status: int, description: str, *media_types: str) -> dict[int | str, Any]:
    """A ``responses`` entry whose body is binary in any of ``media_types``."""
    return {status: {"description": description, "content": binary_content(*media_types)}}


def problems(*statuses: int, more: Mapping[int, Mapping[str, Any]] | None = None) -> dict[int | str, Any]:
    """problem+json responses for ``statuses``, each with the problems the service sends at that
    status (a listed 422 is bad input in a file or field, `invalid-input`, beside the request
    FastAPI cannot bind, `invalid-request`); ``more`` adds an operation's own problems."""
    extra = more or {}
    return {s: _problem_response(s, {**PROBLEM_EXAMPLES[s], **extra.get(s, {})}) for s in statuses}


PROBLEM_ERROR_SCHEMA: dict[str, Any] = {
    "title": "ProblemError",
    "type": "object",
    "description": "One bad file (`file`, `line`, `column`, `reason`) or request field (`field`, `reason`).",
    "required": ["reason"],
    "properties": {
        "file": {"type": "string", "description": "the uploaded file's name, or the form part"},
        "field": {
            "type": "string",
            "description": "a request field as `query.limit`, `body.knobs`, or a file's header keyword",
        },
        "line": {"anyOf": [{"type": "integer"}, {"type": "null"}], "description": "1-based"},
        "column": {"anyOf": [{"type": "integer"}, {"type": "null"}], "description": "1-based"},
        "reason": {"type": "string"},
        "expected": {"type": "string", "description": "what the field should hold"},
    },
}
PROBLEM_SCHEMA: dict[str, Any] = {
    "title": "Problem",
    "type": "object",
    "description": "RFC 9457 problem details; `errors` lists each bad file, line or field. "
    "Some problems add members of their own (`limit_bytes`, `quality`, `job_id`, ...).",
    "required": ["type", "title", "status", "detail"],
    "properties": {
        "type": {"type": "string", "description": "a stable URI reference: /problems/<code>"},
        "title": {"type": "string"},
        "status": {"type": "integer"},
        "detail": {"type": "string"},
        "instance": {"type": "string", "description": "the request's path"},
        "errors": {"type": "array", "items": {"$ref": "#/components/schemas/ProblemError"}},
    },
    "additionalProperties": True,
}


def _problem_response(status: int, examples: Mapping[str, Any]) -> dict[str, Any]:
    response: dict[str, Any] = {
        "description": DESCRIPTIONS[status],
        "content": {
            PROBLEM_JSON: {
                "schema": {"$ref": "#/components/schemas/Problem"},
                "examples": {code: {"value": value} for code, value in examples.items()},
            }
        },
    }
    if status in HEADERS:
        response["headers"] = HEADERS[status]
    return response


def _documented_examples(response: dict[str, Any]) -> dict[str, Any]:
    media = response.get("content", {}).get(PROBLEM_JSON, {})
    return {code: entry["value"] for code, entry in media.get("examples", {}).items()}


def _body_name(operation_id: str) -> str:
    """``UploadMotionBody`` for ``uploadMotion`` (FastAPI names it ``Body_uploadMotion``)."""
    return operation_id[:1].upper() + operation_id[1:] + "Body"


def _rename_schemas(spec: dict[str, Any], names: Mapping[str, str]) -> dict[str, Any]:
    """``spec`` with the component schemas in ``names`` renamed, every ``$ref`` to them too."""
    schemas = spec["components"]["schemas"]
    for old, new in names.items():
        schemas[new] = {**schemas.pop(old), "title": new}
    text = json.dumps(spec)
    for old, new in names.items():
        text = text.replace(f'"#/components/schemas/{old}"', f'"#/components/schemas/{new}"')
    renamed: dict[str, Any] = json.loads(text)
    return renamed


def conform(spec: dict[str, Any]) -> dict[str, Any]:
    """``spec`` with every error response as the service sends it: problem+json with the
    ``Problem`` schema and the real examples (FastAPI's own 422 is application/json
    ``HTTPValidationError``, gone here), 400 where a body can be malformed, 401 (with
    ``WWW-Authenticate``), 422 (an unknown query parameter is one) and 503 (with ``Retry-After``)
    on every ``/v1`` operation, 413 where a body is taken, 409 with ``Idempotency-Key``, no body
    on 204; and the request bodies named after their operation."""
    schemas = spec.setdefault("components", {}).setdefault("schemas", {})
    schemas["Problem"] = PROBLEM_SCHEMA
    schemas["ProblemError"] = PROBLEM_ERROR_SCHEMA
    for schema in ("HTTPValidationError", "ValidationError"):
        schemas.pop(schema, None)
    bodies: dict[str, str] = {}
    for path, item in spec.get("paths", {}).items():
        for method, op in item.items():
            if method not in METHODS:
                continue
            _conform_operation(path, op)
            if op.get("operationId") and f"Body_{op['operationId']}" in schemas:
                bodies[f"Body_{op['operationId']}"] = _body_name(op["operationId"])
    return _rename_schemas(spec, bodies)


def _conform_operation(path: str, op: dict[str, Any]) -> None:
    responses = op.setdefault("responses", {})
    body = op.get("requestBody", {}).get("content", {})
    # The statuses the framework answers for every such operation, with their problems; the
    # operation's own `problems(...)` add what its service raises.
    implied: dict[int, dict[str, Any]] = {}
    if path.startswith("/v1/"):
        implied |= {401: PROBLEM_EXAMPLES[401], 422: INVALID_REQUEST, 503: PROBLEM_EXAMPLES[503]}
    if body:
        implied |= {400: PROBLEM_EXAMPLES[400], 413: PROBLEM_EXAMPLES[413], 422: INVALID_REQUEST}
    if any(p.get("name") == "Idempotency-Key" for p in op.get("parameters", [])):
        implied[409] = PROBLEM_EXAMPLES[409]
    if op.get("parameters") or "422" in responses:
        implied[422] = INVALID_REQUEST
    errors = {int(s) for s in responses if s.startswith(("4", "5"))} | set(implied)
    for status in sorted(errors):
        documented = _documented_examples(responses.get(str(status), {}))
        responses[str(status)] = _problem_response(status, {**implied.get(status, {}), **documented})
    responses.get("204", {}).pop("content", None)
    op["responses"] = dict(sorted(responses.items()))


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
