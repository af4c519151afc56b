from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.rig_detail import RigDetail
from ...types import Response


def _get_kwargs(
    rig_id: str,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/rigs/{rig_id}".format(
            rig_id=quote(str(rig_id), safe=""),
        ),
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | RigDetail | None:
    if response.status_code == 200:
        response_200 = RigDetail.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | RigDetail]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    rig_id: str,
    *,
    client: AuthenticatedClient,
) -> Response[Problem | RigDetail]:
    """Get a rig

     A rig's joints, naming family, leg length and the role -> joint map every retargeting
    onto it uses. Another tenant's id is a 404.

    Args:
        rig_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | RigDetail]
    """

    kwargs = _get_kwargs(
        rig_id=rig_id,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    rig_id: str,
    *,
    client: AuthenticatedClient,
) -> Problem | RigDetail | None:
    """Get a rig

     A rig's joints, naming family, leg length and the role -> joint map every retargeting
    onto it uses. Another tenant's id is a 404.

    Args:
        rig_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | RigDetail
    """

    return sync_detailed(
        rig_id=rig_id,
        client=client,
    ).parsed


async def asyncio_detailed(
    rig_id: str,
    *,
    client: AuthenticatedClient,
) -> Response[Problem | RigDetail]:
    """Get a rig

     A rig's joints, naming family, leg length and the role -> joint map every retargeting
    onto it uses. Another tenant's id is a 404.

    Args:
        rig_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | RigDetail]
    """

    kwargs = _get_kwargs(
        rig_id=rig_id,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    rig_id: str,
    *,
    client: AuthenticatedClient,
) -> Problem | RigDetail | None:
    """Get a rig

     A rig's joints, naming family, leg length and the role -> joint map every retargeting
    onto it uses. Another tenant's id is a 404.

    Args:
        rig_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | RigDetail
    """

    return (
        await asyncio_detailed(
            rig_id=rig_id,
            client=client,
        )
    ).parsed
