"""The OpenAPI document matches the service: schemathesis over every operation (a bounded number
of generated cases each), authenticated as a tenant: no server error, and every response's
status, content type, headers and body as documented."""

from __future__ import annotations

import os

import schemathesis
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable
from jsonschema.validators import validator_for
from schemathesis.checks import (
    content_type_conformance,
    negative_data_rejection,
    not_a_server_error,
    response_headers_conformance,
    response_schema_conformance,
    status_code_conformance,
)
from schemathesis.core.parameters import ParameterLocation
from schemathesis.generation import GenerationMode

from tests.api.conftest import Api

# Generated cases per operation and mode (schema-valid, then schema-invalid: the error paths):
# enough to reach every parameter's bounds, few enough for the suite. `make schemathesis-long`
# raises it, and may pick operations by a part of their label ("POST /v1/videos,GET /v1/jobs").
MAX_EXAMPLES = int(os.environ.get("MOTIONMODEL_SCHEMATHESIS_EXAMPLES", "15"))
ONLY = [part.strip() for part in os.environ.get("MOTIONMODEL_SCHEMATHESIS_ONLY", "").split(",")]
ONLY = [part for part in ONLY if part]
# Server errors and conformance (status codes, content types, headers, bodies as documented), and
# schema-invalid requests rejected. Not "schema-valid requests accepted": a well-formed but bad
# BVH is valid to the schema and rightly a 422.


@schemathesis.check
def negative_data_rejected(
    ctx: schemathesis.CheckContext, response: schemathesis.Response, case: schemathesis.Case
) -> bool | None:
    """schemathesis's own check, with a 413 counted as a rejection: a schema-invalid body over
    the size limit is refused for its size before its content is read."""
    if response.status_code == 413 or _multipart_valid_as_sent(case):
        return None
    return negative_data_rejection(ctx, response, case)


def _multipart_valid_as_sent(case: schemathesis.Case) -> bool:
    """Whether a schema-invalid multipart case was a valid request on the wire: an empty list or
    object sends no part at all, so ``fps: []`` sends what leaving the optional ``fps`` out
    sends. schemathesis's own reading of the sent form gives up on a file part (bytes are no
    JSON), so it reported a 202 for a plain upload of one file as "schema-violating request
    accepted". Only when nothing but the body was generated invalid; files count as the binary
    strings the schema calls them."""
    meta = case.meta
    if case.media_type != "multipart/form-data" or not isinstance(case.body, dict) or meta is None:
        return False
    if any(
        mode.mode.is_negative
        for location, mode in meta.components.items()
        if location != ParameterLocation.BODY
    ):
        return False
    body = case.operation.get_body_for_media_type(case.media_type)
    if body is None:
        return False
    sent = {
        name: "" if isinstance(value, bytes | bytearray) else value
        for name, value in case.body.items()
        if value not in ([], {})
    }
    schema = body.optimized_schema
    return bool(validator_for(schema)(schema).is_valid(sent))


CHECKS = [
    not_a_server_error,
    status_code_conformance,
    content_type_conformance,
    response_headers_conformance,
    response_schema_conformance,
    negative_data_rejected,
]


def test_every_operation_conforms(api: Api) -> None:
    def credentials(case: schemathesis.Case) -> dict[str, str]:
        """The tenant's key, except where a schema-invalid case left the header out on purpose:
        sending it anyway made such a case valid, and schemathesis then reported a 200 as a
        "schema-violating request accepted" (seen once in five runs, with an extra query key)."""
        omitted = (
            case.meta is not None
            and case.meta.generation.mode.is_negative
            and not any(name.lower() == "authorization" for name in case.headers or {})
        )
        return {} if omitted else api.auth()

    schema = schemathesis.openapi.from_asgi("/openapi.json", api.client.app)
    failures: dict[str, str] = {}
    operations = [result.ok() for result in schema.get_all_operations()]
    assert len(operations) >= 25
    if ONLY:
        operations = [op for op in operations if any(part in op.label for part in ONLY)]
        assert operations, f"no operation's label contains any of {ONLY}"

    for operation, mode in [(op, mode) for op in operations for mode in GenerationMode]:

        @given(case=operation.as_strategy(generation_mode=mode))
        @settings(
            max_examples=MAX_EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck)
        )
        def check(case: schemathesis.Case) -> None:
            case.call_and_validate(headers=credentials(case), checks=CHECKS)

        try:
            check()
        except Unsatisfiable:
            continue  # no schema-invalid request exists for an operation without inputs
        except BaseException as exc:  # one operation's failure must not hide the others'
            if isinstance(exc, KeyboardInterrupt):
                raise
            failures[f"{operation.label} ({mode.value})"] = f"{type(exc).__name__}: {str(exc)[:1500]}"
    assert failures == {}, "\n\n".join(f"{k}\n{v}" for k, v in failures.items())
