"""Every query and body number is bounded: absurd values are a 422 problem, never a 500."""

from __future__ import annotations

import uuid

import pytest

from tests.api.conftest import Api

HUGE = 9223372036854775808  # one past the largest 64-bit integer


@pytest.mark.parametrize("path", ["/v1/motions", "/v1/jobs", "/v1/models", "/v1/videos"])
@pytest.mark.parametrize("query", [f"offset={HUGE}", "offset=-1", f"limit={HUGE}", "limit=0"])
def test_listing_windows_are_bounded(api: Api, path: str, query: str) -> None:
    r = api.client.get(f"{path}?{query}", headers=api.auth())
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/problem+json"
    assert r.json()["errors"][0]["field"].startswith("query.")


@pytest.mark.parametrize(
    "body",
    [
        {"alpha": [1e300]},
        {"beta": [-1e300]},
        {"to": [1e308, 1e308]},
        {"start": [0.0, 1e30]},
        {"heading": 1e300},
        {"start_heading": -1e10},
        {"knobs": {"speed": 1e300}},
        {"knobs": {"x" * 101: 1.0}},
        {"seed": -1},
        {"seed": HUGE},
        {"cycles": 10**9},
        {"duration": 1e9},
        {"alpha": [0.0] * 501},
    ],
)
def test_synthesis_parameters_are_bounded(api: Api, body: dict) -> None:
    r = api.client.post(f"/v1/models/{uuid.uuid4()}/synthesize", headers=api.auth(), json=body)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/problem+json"


def test_non_finite_numbers_are_refused(api: Api) -> None:
    # Python's json module writes these; the API must not take them as numbers.
    for text in ('{"alpha": [NaN]}', '{"to": [Infinity, 0]}', '{"heading": 1e999}'):
        r = api.client.post(
            f"/v1/models/{uuid.uuid4()}/synthesize",
            headers={**api.auth(), "Content-Type": "application/json"},
            content=text,
        )
        assert r.status_code == 422, (text, r.text)


def test_keyframe_frames_and_export_numbers_are_bounded(api: Api) -> None:
    motion = uuid.uuid4()
    r = api.client.put(
        f"/v1/motions/{motion}/keyframes",
        headers=api.auth(),
        json={"keyframes": [{"frame": HUGE, "label": "x"}]},
    )
    assert r.status_code == 422
    for query in (f"fps={HUGE}", "fps=0", "fps=nan", "rotation_order=ABC"):
        assert api.client.get(f"/v1/motions/{motion}/bvh?{query}", headers=api.auth()).status_code == 422
    for query in (f"size={HUGE}", "fps=1e300"):
        assert (
            api.client.get(f"/v1/motions/{motion}/preview.gif?{query}", headers=api.auth()).status_code == 422
        )


def test_a_single_valued_query_parameter_given_twice_is_a_422(api: Api) -> None:
    response = api.client.get("/v1/jobs?kind=a&kind=b", headers=api.auth())
    assert response.status_code == 422
    problem = response.json()
    assert problem["type"] == "/problems/invalid-request"
    assert "more than once" in response.text and "kind" in response.text
    assert api.client.get("/v1/jobs?kind=a", headers=api.auth()).status_code == 200
