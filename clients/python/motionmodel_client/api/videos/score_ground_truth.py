from http import HTTPStatus
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.ground_truth_scores import GroundTruthScores
from ...models.problem import Problem
from ...models.score_ground_truth_body import ScoreGroundTruthBody
from ...types import Response


def _get_kwargs(
    video_id: UUID,
    *,
    body: ScoreGroundTruthBody,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/videos/{video_id}/ground-truth".format(
            video_id=quote(str(video_id), safe=""),
        ),
    }

    _kwargs["files"] = body.to_multipart()

    headers["Content-Type"] = "multipart/form-data; boundary=+++"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> GroundTruthScores | Problem | None:
    if response.status_code == 200:
        response_200 = GroundTruthScores.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[GroundTruthScores | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    body: ScoreGroundTruthBody,
) -> Response[GroundTruthScores | Problem]:
    """Score the tracks against your ground truth (MOTChallenge text)

     Upload ground truth for a tracked video (409 before its tracks exist) and get its tracks
    scored: HOTA beside MOTA, IDF1 and ID switches. Rows with conf 0 are not scored; with a
    stride, only the frames tracked are. The scores also appear in `GET /v1/videos/{id}` as
    `ground_truth`; a new upload replaces them.

    Args:
        video_id (UUID):
        body (ScoreGroundTruthBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[GroundTruthScores | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    body: ScoreGroundTruthBody,
) -> GroundTruthScores | Problem | None:
    """Score the tracks against your ground truth (MOTChallenge text)

     Upload ground truth for a tracked video (409 before its tracks exist) and get its tracks
    scored: HOTA beside MOTA, IDF1 and ID switches. Rows with conf 0 are not scored; with a
    stride, only the frames tracked are. The scores also appear in `GET /v1/videos/{id}` as
    `ground_truth`; a new upload replaces them.

    Args:
        video_id (UUID):
        body (ScoreGroundTruthBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        GroundTruthScores | Problem
    """

    return sync_detailed(
        video_id=video_id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    body: ScoreGroundTruthBody,
) -> Response[GroundTruthScores | Problem]:
    """Score the tracks against your ground truth (MOTChallenge text)

     Upload ground truth for a tracked video (409 before its tracks exist) and get its tracks
    scored: HOTA beside MOTA, IDF1 and ID switches. Rows with conf 0 are not scored; with a
    stride, only the frames tracked are. The scores also appear in `GET /v1/videos/{id}` as
    `ground_truth`; a new upload replaces them.

    Args:
        video_id (UUID):
        body (ScoreGroundTruthBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[GroundTruthScores | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    body: ScoreGroundTruthBody,
) -> GroundTruthScores | Problem | None:
    """Score the tracks against your ground truth (MOTChallenge text)

     Upload ground truth for a tracked video (409 before its tracks exist) and get its tracks
    scored: HOTA beside MOTA, IDF1 and ID switches. Rows with conf 0 are not scored; with a
    stride, only the frames tracked are. The scores also appear in `GET /v1/videos/{id}` as
    `ground_truth`; a new upload replaces them.

    Args:
        video_id (UUID):
        body (ScoreGroundTruthBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        GroundTruthScores | Problem
    """

    return (
        await asyncio_detailed(
            video_id=video_id,
            client=client,
            body=body,
        )
    ).parsed
