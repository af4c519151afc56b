from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.get_video_tracks_format import GetVideoTracksFormat
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    video_id: UUID,
    *,
    format_: GetVideoTracksFormat | Unset = GetVideoTracksFormat.JSON,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_format_: str | Unset = UNSET
    if not isinstance(format_, Unset):
        json_format_ = format_.value

    params["format"] = json_format_

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/videos/{video_id}/tracks".format(
            video_id=quote(str(video_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Any | Problem | None:
    if response.status_code == 200:
        response_200 = cast(Any, None)
        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Any | Problem]:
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
    format_: GetVideoTracksFormat | Unset = GetVideoTracksFormat.JSON,
) -> Response[Any | Problem]:
    """Download the tracks (JSON or MOTChallenge text)

     The tracks once the job succeeded (409 before): JSON, or `?format=mot` for
    `frame,id,left,top,width,height,conf,x,y,z` rows with 1-based frames.

    Args:
        video_id (UUID):
        format_ (GetVideoTracksFormat | Unset): json, or mot for MOTChallenge text Default:
            GetVideoTracksFormat.JSON.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        format_=format_,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    format_: GetVideoTracksFormat | Unset = GetVideoTracksFormat.JSON,
) -> Any | Problem | None:
    """Download the tracks (JSON or MOTChallenge text)

     The tracks once the job succeeded (409 before): JSON, or `?format=mot` for
    `frame,id,left,top,width,height,conf,x,y,z` rows with 1-based frames.

    Args:
        video_id (UUID):
        format_ (GetVideoTracksFormat | Unset): json, or mot for MOTChallenge text Default:
            GetVideoTracksFormat.JSON.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem
    """

    return sync_detailed(
        video_id=video_id,
        client=client,
        format_=format_,
    ).parsed


async def asyncio_detailed(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    format_: GetVideoTracksFormat | Unset = GetVideoTracksFormat.JSON,
) -> Response[Any | Problem]:
    """Download the tracks (JSON or MOTChallenge text)

     The tracks once the job succeeded (409 before): JSON, or `?format=mot` for
    `frame,id,left,top,width,height,conf,x,y,z` rows with 1-based frames.

    Args:
        video_id (UUID):
        format_ (GetVideoTracksFormat | Unset): json, or mot for MOTChallenge text Default:
            GetVideoTracksFormat.JSON.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        format_=format_,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    format_: GetVideoTracksFormat | Unset = GetVideoTracksFormat.JSON,
) -> Any | Problem | None:
    """Download the tracks (JSON or MOTChallenge text)

     The tracks once the job succeeded (409 before): JSON, or `?format=mot` for
    `frame,id,left,top,width,height,conf,x,y,z` rows with 1-based frames.

    Args:
        video_id (UUID):
        format_ (GetVideoTracksFormat | Unset): json, or mot for MOTChallenge text Default:
            GetVideoTracksFormat.JSON.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Problem
    """

    return (
        await asyncio_detailed(
            video_id=video_id,
            client=client,
            format_=format_,
        )
    ).parsed
