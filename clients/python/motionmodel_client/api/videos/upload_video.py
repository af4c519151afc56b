from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.upload_video_body import UploadVideoBody
from ...models.video_out import VideoOut
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: UploadVideoBody,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/videos",
    }

    _kwargs["files"] = body.to_multipart()

    headers["Content-Type"] = "multipart/form-data; boundary=+++"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | VideoOut | None:
    if response.status_code == 202:
        response_202 = VideoOut.from_dict(response.json())

        return response_202

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | VideoOut]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadVideoBody,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | VideoOut]:
    """Upload a crowd video and track its pedestrians

     Upload a video (part `file`); it is probed at once (a file that is not a video, or over
    the size, resolution or duration limits, is refused and nothing is stored) and a tracking
    job follows every pedestrian in the worker, with progress by frame. With a `homography`
    the tracks get ground positions in metres. Poll `GET /v1/videos/{id}` (the `Location`).

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadVideoBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | VideoOut]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: UploadVideoBody,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | VideoOut | None:
    """Upload a crowd video and track its pedestrians

     Upload a video (part `file`); it is probed at once (a file that is not a video, or over
    the size, resolution or duration limits, is refused and nothing is stored) and a tracking
    job follows every pedestrian in the worker, with progress by frame. With a `homography`
    the tracks get ground positions in metres. Poll `GET /v1/videos/{id}` (the `Location`).

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadVideoBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | VideoOut
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadVideoBody,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | VideoOut]:
    """Upload a crowd video and track its pedestrians

     Upload a video (part `file`); it is probed at once (a file that is not a video, or over
    the size, resolution or duration limits, is refused and nothing is stored) and a tracking
    job follows every pedestrian in the worker, with progress by frame. With a `homography`
    the tracks get ground positions in metres. Poll `GET /v1/videos/{id}` (the `Location`).

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadVideoBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | VideoOut]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: UploadVideoBody,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | VideoOut | None:
    """Upload a crowd video and track its pedestrians

     Upload a video (part `file`); it is probed at once (a file that is not a video, or over
    the size, resolution or duration limits, is refused and nothing is stored) and a tracking
    job follows every pedestrian in the worker, with progress by frame. With a `homography`
    the tracks get ground positions in metres. Poll `GET /v1/videos/{id}` (the `Location`).

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadVideoBody):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | VideoOut
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
