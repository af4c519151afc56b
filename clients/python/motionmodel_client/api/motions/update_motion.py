from http import HTTPStatus
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.motion_out import MotionOut
from ...models.motion_patch import MotionPatch
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    motion_id: UUID,
    *,
    body: MotionPatch,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "patch",
        "url": "/v1/motions/{motion_id}".format(
            motion_id=quote(str(motion_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> MotionOut | Problem | None:
    if response.status_code == 200:
        response_200 = MotionOut.from_dict(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[MotionOut | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    body: MotionPatch,
) -> Response[MotionOut | Problem]:
    """Rename or relabel a motion

     Set the name and/or replace the labels (e.g. the action name).

    Args:
        motion_id (UUID):
        body (MotionPatch): Fields a client may change: the name and the labels (e.g. the action
            name).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MotionOut | Problem]
    """

    kwargs = _get_kwargs(
        motion_id=motion_id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    body: MotionPatch,
) -> MotionOut | Problem | None:
    """Rename or relabel a motion

     Set the name and/or replace the labels (e.g. the action name).

    Args:
        motion_id (UUID):
        body (MotionPatch): Fields a client may change: the name and the labels (e.g. the action
            name).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MotionOut | Problem
    """

    return sync_detailed(
        motion_id=motion_id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    body: MotionPatch,
) -> Response[MotionOut | Problem]:
    """Rename or relabel a motion

     Set the name and/or replace the labels (e.g. the action name).

    Args:
        motion_id (UUID):
        body (MotionPatch): Fields a client may change: the name and the labels (e.g. the action
            name).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MotionOut | Problem]
    """

    kwargs = _get_kwargs(
        motion_id=motion_id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    motion_id: UUID,
    *,
    client: AuthenticatedClient,
    body: MotionPatch,
) -> MotionOut | Problem | None:
    """Rename or relabel a motion

     Set the name and/or replace the labels (e.g. the action name).

    Args:
        motion_id (UUID):
        body (MotionPatch): Fields a client may change: the name and the labels (e.g. the action
            name).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MotionOut | Problem
    """

    return (
        await asyncio_detailed(
            motion_id=motion_id,
            client=client,
            body=body,
        )
    ).parsed
