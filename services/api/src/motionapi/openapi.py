"""Helpers for documenting operations: a response with an example, the common problem responses."""

from __future__ import annotations

from typing import Any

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
        401: "missing or wrong API key",
        404: "no such resource for this tenant",
        406: "none of the media types in Accept (or ?format=) is offered",
        409: "conflicts with the resource's state",
        413: "body over the size limit",
        415: "content type not accepted",
        422: "invalid input: the file, line and reason are in `errors`",
        503: "a dependency is unreachable",
    }
    return {
        s: {
            "description": descriptions[s],
            "content": {PROBLEM_JSON: {"example": {**PROBLEM_EXAMPLE, "status": s}}},
        }
        for s in statuses
    }
