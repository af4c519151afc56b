from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.model_set_out import ModelSetOut
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    model_set: str,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/model-sets/{model_set}".format(
            model_set=quote(str(model_set), safe=""),
        ),
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ModelSetOut | Problem | None:
    if response.status_code == 200:
        response_200 = ModelSetOut.from_dict(response.json())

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ModelSetOut | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    model_set: str,
    *,
    client: AuthenticatedClient,
) -> Response[ModelSetOut | Problem]:
    """Get a model set by id or name

     The set's model per action (a name gives the newest set of that name).

    Args:
        model_set (str): the set's id or name

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelSetOut | Problem]
    """

    kwargs = _get_kwargs(
        model_set=model_set,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    model_set: str,
    *,
    client: AuthenticatedClient,
) -> ModelSetOut | Problem | None:
    """Get a model set by id or name

     The set's model per action (a name gives the newest set of that name).

    Args:
        model_set (str): the set's id or name

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelSetOut | Problem
    """

    return sync_detailed(
        model_set=model_set,
        client=client,
    ).parsed


async def asyncio_detailed(
    model_set: str,
    *,
    client: AuthenticatedClient,
) -> Response[ModelSetOut | Problem]:
    """Get a model set by id or name

     The set's model per action (a name gives the newest set of that name).

    Args:
        model_set (str): the set's id or name

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ModelSetOut | Problem]
    """

    kwargs = _get_kwargs(
        model_set=model_set,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    model_set: str,
    *,
    client: AuthenticatedClient,
) -> ModelSetOut | Problem | None:
    """Get a model set by id or name

     The set's model per action (a name gives the newest set of that name).

    Args:
        model_set (str): the set's id or name

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ModelSetOut | Problem
    """

    return (
        await asyncio_detailed(
            model_set=model_set,
            client=client,
        )
    ).parsed
