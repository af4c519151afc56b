"""The OpenAPI document: helpers for operations (a response with an example, binary bodies, the
problem responses) and :func:`install`, which makes every documented error what the service sends
and the document one a client generator can use (named bodies, no FastAPI validation schemas)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from fastapi.responses import JSONResponse

from motionapi.problems import (
    HTTP_PROBLEMS,
    PROBLEM_JSON,
    RETRY_AFTER_S,
    domain_error_response,
    invalid_request_response,
    problem,
    unavailable_response,
)
from motionstore.errors import (
    Conflict,
    FileProblem,
    InvalidInput,
    NotAcceptable,
    NotFound,
    Unauthorized,
    UnnaturalOutput,
    UnsupportedMediaType,
)

BINARY = {"type": "string", "format": "binary"}
METHODS = {"get", "post", "put", "patch", "delete"}
SAMPLE_ID = "3fa85f64-5717-4562-b3fc-2c963f66afa6"


def _sent(response: JSONResponse) -> dict[str, Any]:
    """The JSON body of a response built by problems.py: the examples are those exact bytes."""
    body: dict[str, Any] = json.loads(bytes(response.body))
    return body


# Per status, the problems an operation can answer with, each rendered by the code that renders it
# at run time (so `type`, `title`, `status` and the fields are the real ones; the details are
# typical). Keyed by status, then by the problem's code (the last part of its `type`).
PROBLEM_EXAMPLES: dict[int, dict[str, dict[str, Any]]] = {
    400: {
        "bad-request": _sent(
            problem(
                400,
                *HTTP_PROBLEMS[400],
                'The Content-Disposition header field "name" must be provided.',
                instance="/v1/motions",
            )
        )
    },
    401: {
        "unauthorized": _sent(
            domain_error_response(
                Unauthorized("missing API key: send 'Authorization: Bearer <key>'"), "/v1/motions"
            )
        )
    },
    404: {
        "not-found": _sent(
            domain_error_response(NotFound(f"no motion {SAMPLE_ID}"), f"/v1/motions/{SAMPLE_ID}")
        )
    },
    406: {
        "not-acceptable": _sent(
            domain_error_response(
                NotAcceptable(
                    "cannot answer with any type in Accept: 'text/csv'; offered: application/x-bvh, "
                    "model/gltf-binary"
                ),
                f"/v1/models/{SAMPLE_ID}/synthesize",
            )
        )
    },
    409: {
        "conflict": _sent(
            domain_error_response(
                Conflict("a request with Idempotency-Key 'import-42' is still running; retry later"),
                "/v1/motions",
            )
        )
    },
    413: {
        "limit-exceeded": _sent(
            problem(
                413,
                *HTTP_PROBLEMS[413],
                "request body exceeds the limit of 52494336 bytes for /v1/motions",
                limit_bytes=52494336,
            )
        )
    },
    415: {
        "unsupported-media-type": _sent(
            domain_error_response(
                UnsupportedMediaType("send the file as multipart/form-data (curl -F file=@clip.bvh)"),
                "/v1/motions",
            )
        )
    },
    422: {
        "invalid-input": _sent(
            domain_error_response(
                InvalidInput(
                    "walk.bvh: expected a number for channel Yrotation, got 'x' (line 212)",
                    [FileProblem(file="walk.bvh", line=212, column=17, reason="expected a number, got 'x'")],
                ),
                "/v1/motions",
            )
        ),
        "invalid-request": _sent(
            invalid_request_response(
                [{"field": "query.limit", "reason": "Input should be less than or equal to 500"}],
                "/v1/motions",
            )
        ),
    },
    503: {
        "unavailable": _sent(
            unavailable_response("the database is unreachable or busy; retry shortly", "/v1/motions")
        )
    },
}
UNNATURAL_EXAMPLE = _sent(
    domain_error_response(
        UnnaturalOutput(
            "the synthesised motion fails its quality report: foot skating 0.031 over the limit 0.019",
            {"natural": False, "problems": ["skating"], "skating": 0.031, "skating_limit": 0.019},
        ),
        f"/v1/models/{SAMPLE_ID}/synthesize",
    )
)
INVALID_REQUEST = {"invalid-request": PROBLEM_EXAMPLES[422]["invalid-request"]}
DESCRIPTIONS = {
    400: "a body that cannot be parsed (JSON that is not UTF-8, broken multipart framing)",
    401: "missing or wrong API key",
    404: "no such resource for this tenant",
    406: "none of the media types in Accept (or ?format=) is offered",
    409: "conflicts with the resource's state",
    413: "body over the size limit",
    415: "content type not accepted",
    422: "invalid input: the file, line and reason (or the field) are in `errors`",
    503: "a dependency is unreachable; retry after `Retry-After` seconds",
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
    """An OpenAPI ``responses`` entry whose content carries ``value`` as its example."""
    return {status: {"description": description, "content": {media: {"example": value}}}}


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
