"""The problems the service sends, as OpenAPI examples: each rendered by problems.py itself (so
`type`, `title`, `status` and the members are the real ones; the details are typical)."""

from __future__ import annotations

import json
from typing import Any

from fastapi.responses import JSONResponse

from motionapi.problems import (
    HTTP_PROBLEMS,
    domain_error_response,
    invalid_request_response,
    problem,
    unavailable_response,
)
from motionstore.errors import (
    Conflict,
    DomainError,
    FileProblem,
    InvalidInput,
    NotAcceptable,
    NotFound,
    TimedOut,
    Unauthorized,
    UnnaturalOutput,
    UnsupportedMediaType,
)

SAMPLE_ID = "3fa85f64-5717-4562-b3fc-2c963f66afa6"


def _sent(response: JSONResponse) -> dict[str, Any]:
    """The JSON body of a response built by problems.py: the examples are those exact bytes."""
    body: dict[str, Any] = json.loads(bytes(response.body))
    return body


def problem_example(exc: DomainError, instance: str) -> dict[str, Any]:
    """What the service answers when a request to ``instance`` raises ``exc`` (for ``problems(more=)``)."""
    return _sent(domain_error_response(exc, instance))


# Per status, the problems an operation can answer with, keyed by the problem's code (the last
# part of its `type`).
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
    504: {
        "timeout": _sent(
            domain_error_response(
                TimedOut("the FBX conversion did not finish within 120 s"), f"/v1/motions/{SAMPLE_ID}/fbx"
            )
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
