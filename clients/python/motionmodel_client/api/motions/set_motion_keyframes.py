from http import HTTPStatus
from typing import Any
from urllib.parse import quote
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.keyframes_body import KeyframesBody
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    motion_id: UUID,
    *,
    body: KeyframesBody,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "put",
        "url": "/v1/motions/{motion_id}/keyframes".format(
            motion_id=quote(str(motion_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> KeyframesBody | Problem | None:
    if response.status_code == 200:
        response_200 = KeyframesBody.from_dict(response.json())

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[KeyframesBody | Problem]:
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
    body: KeyframesBody,
) -> Response[KeyframesBody | Problem]:
    """Label a motion's keyframes

     Replace the motion's labelled keyframes (exemplars for semi-automatic labelling: the
    same labels are then found on other clips by the Lee et al. frame distance). Frames
    beyond the clip are a 422.

    Args:
        motion_id (UUID):
        body (KeyframesBody): Keyframes a user labelled on a motion (exemplars for semi-automatic
            labelling).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[KeyframesBody | Problem]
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
    body: KeyframesBody,
) -> KeyframesBody | Problem | None:
    """Label a motion's keyframes

     Replace the motion's labelled keyframes (exemplars for semi-automatic labelling: the
    same labels are then found on other clips by the Lee et al. frame distance). Frames
    beyond the clip are a 422.

    Args:
        motion_id (UUID):
        body (KeyframesBody): Keyframes a user labelled on a motion (exemplars for semi-automatic
            labelling).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        KeyframesBody | Problem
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
    body: KeyframesBody,
) -> Response[KeyframesBody | Problem]:
    """Label a motion's keyframes

     Replace the motion's labelled keyframes (exemplars for semi-automatic labelling: the
    same labels are then found on other clips by the Lee et al. frame distance). Frames
    beyond the clip are a 422.

    Args:
        motion_id (UUID):
        body (KeyframesBody): Keyframes a user labelled on a motion (exemplars for semi-automatic
            labelling).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[KeyframesBody | Problem]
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
    body: KeyframesBody,
) -> KeyframesBody | Problem | None:
    """Label a motion's keyframes

     Replace the motion's labelled keyframes (exemplars for semi-automatic labelling: the
    same labels are then found on other clips by the Lee et al. frame distance). Frames
    beyond the clip are a 422.

    Args:
        motion_id (UUID):
        body (KeyframesBody): Keyframes a user labelled on a motion (exemplars for semi-automatic
            labelling).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        KeyframesBody | Problem
    """

    return (
        await asyncio_detailed(
            motion_id=motion_id,
            client=client,
            body=body,
        )
    ).parsed
