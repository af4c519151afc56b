from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_page import JobPage
from ...models.list_jobs_state_type_0 import ListJobsStateType0
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    state: ListJobsStateType0 | None | Unset = UNSET,
    kind: None | str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["offset"] = offset

    params["limit"] = limit

    json_state: None | str | Unset
    if isinstance(state, Unset):
        json_state = UNSET
    elif isinstance(state, ListJobsStateType0):
        json_state = state.value
    else:
        json_state = state
    params["state"] = json_state

    json_kind: None | str | Unset
    if isinstance(kind, Unset):
        json_kind = UNSET
    else:
        json_kind = kind
    params["kind"] = json_kind

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/jobs",
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> JobPage | Problem | None:
    if response.status_code == 200:
        response_200 = JobPage.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[JobPage | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    state: ListJobsStateType0 | None | Unset = UNSET,
    kind: None | str | Unset = UNSET,
) -> Response[JobPage | Problem]:
    """List jobs

     The tenant's jobs, newest first.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        state (ListJobsStateType0 | None | Unset): only jobs in this state
        kind (None | str | Unset): only jobs of this kind, e.g. motions.import

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobPage | Problem]
    """

    kwargs = _get_kwargs(
        offset=offset,
        limit=limit,
        state=state,
        kind=kind,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    state: ListJobsStateType0 | None | Unset = UNSET,
    kind: None | str | Unset = UNSET,
) -> JobPage | Problem | None:
    """List jobs

     The tenant's jobs, newest first.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        state (ListJobsStateType0 | None | Unset): only jobs in this state
        kind (None | str | Unset): only jobs of this kind, e.g. motions.import

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobPage | Problem
    """

    return sync_detailed(
        client=client,
        offset=offset,
        limit=limit,
        state=state,
        kind=kind,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    state: ListJobsStateType0 | None | Unset = UNSET,
    kind: None | str | Unset = UNSET,
) -> Response[JobPage | Problem]:
    """List jobs

     The tenant's jobs, newest first.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        state (ListJobsStateType0 | None | Unset): only jobs in this state
        kind (None | str | Unset): only jobs of this kind, e.g. motions.import

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobPage | Problem]
    """

    kwargs = _get_kwargs(
        offset=offset,
        limit=limit,
        state=state,
        kind=kind,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    state: ListJobsStateType0 | None | Unset = UNSET,
    kind: None | str | Unset = UNSET,
) -> JobPage | Problem | None:
    """List jobs

     The tenant's jobs, newest first.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        state (ListJobsStateType0 | None | Unset): only jobs in this state
        kind (None | str | Unset): only jobs of this kind, e.g. motions.import

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobPage | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            offset=offset,
            limit=limit,
            state=state,
            kind=kind,
        )
    ).parsed
