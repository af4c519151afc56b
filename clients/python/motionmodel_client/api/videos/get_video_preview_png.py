from http import HTTPStatus
from io import BytesIO
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...types import UNSET, File, Response, Unset


def _get_kwargs(
    video_id: UUID,
    *,
    frame: int | None | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_frame: int | None | Unset
    if isinstance(frame, Unset):
        json_frame = UNSET
    else:
        json_frame = frame
    params["frame"] = json_frame

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/videos/{video_id}/preview.png".format(
            video_id=quote(str(video_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> File | Problem | None:
    if response.status_code == 200:
        response_200 = File(payload=BytesIO(response.content))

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[File | Problem]:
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
    frame: int | None | Unset = UNSET,
) -> Response[File | Problem]:
    """A frame with the tracked paths drawn on it

     Every track's feet path over one frame, with the boxes and ids of the people in that frame
    (the bare frame while tracking is not finished).

    Args:
        video_id (UUID):
        frame (int | None | Unset): which frame; the middle one by default

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        frame=frame,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    frame: int | None | Unset = UNSET,
) -> File | Problem | None:
    """A frame with the tracked paths drawn on it

     Every track's feet path over one frame, with the boxes and ids of the people in that frame
    (the bare frame while tracking is not finished).

    Args:
        video_id (UUID):
        frame (int | None | Unset): which frame; the middle one by default

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return sync_detailed(
        video_id=video_id,
        client=client,
        frame=frame,
    ).parsed


async def asyncio_detailed(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    frame: int | None | Unset = UNSET,
) -> Response[File | Problem]:
    """A frame with the tracked paths drawn on it

     Every track's feet path over one frame, with the boxes and ids of the people in that frame
    (the bare frame while tracking is not finished).

    Args:
        video_id (UUID):
        frame (int | None | Unset): which frame; the middle one by default

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[File | Problem]
    """

    kwargs = _get_kwargs(
        video_id=video_id,
        frame=frame,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    video_id: UUID,
    *,
    client: AuthenticatedClient,
    frame: int | None | Unset = UNSET,
) -> File | Problem | None:
    """A frame with the tracked paths drawn on it

     Every track's feet path over one frame, with the boxes and ids of the people in that frame
    (the bare frame while tracking is not finished).

    Args:
        video_id (UUID):
        frame (int | None | Unset): which frame; the middle one by default

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        File | Problem
    """

    return (
        await asyncio_detailed(
            video_id=video_id,
            client=client,
            frame=frame,
        )
    ).parsed
