"""The OpenAPI document matches the service: schemathesis over every operation (a bounded number
of generated cases each), authenticated as a tenant: no server error, and every response's
status, content type, headers and body as documented."""

from __future__ import annotations

import schemathesis
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable
from schemathesis.checks import (
    content_type_conformance,
    negative_data_rejection,
    not_a_server_error,
    response_headers_conformance,
    response_schema_conformance,
    status_code_conformance,
)
from schemathesis.generation import GenerationMode

from tests.api.conftest import Api

# Generated cases per operation and mode (schema-valid, then schema-invalid: the error paths):
# enough to reach every parameter's bounds, few enough for the suite.
MAX_EXAMPLES = 15
# Server errors and conformance (status codes, content types, headers, bodies as documented), and
# schema-invalid requests rejected. Not "schema-valid requests accepted": a well-formed but bad
# BVH is valid to the schema and rightly a 422.


@schemathesis.check
def negative_data_rejected(
    ctx: schemathesis.CheckContext, response: schemathesis.Response, case: schemathesis.Case
) -> bool | None:
    """schemathesis's own check, with a 413 counted as a rejection: a schema-invalid body over
    the size limit is refused for its size before its content is read."""
    if response.status_code == 413:
        return None
    return negative_data_rejection(ctx, response, case)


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
