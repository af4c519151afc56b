from http import HTTPStatus
from typing import Any
from uuid import UUID

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.motion_page import MotionPage
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    label: None | str | Unset = UNSET,
    skeleton: None | str | Unset = UNSET,
    job_id: None | Unset | UUID = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["offset"] = offset

    params["limit"] = limit

    json_label: None | str | Unset
    if isinstance(label, Unset):
        json_label = UNSET
    else:
        json_label = label
    params["label"] = json_label

    json_skeleton: None | str | Unset
    if isinstance(skeleton, Unset):
        json_skeleton = UNSET
    else:
        json_skeleton = skeleton
    params["skeleton"] = json_skeleton

    json_job_id: None | str | Unset
    if isinstance(job_id, Unset):
        json_job_id = UNSET
    elif isinstance(job_id, UUID):
        json_job_id = str(job_id)
    else:
        json_job_id = job_id
    params["job_id"] = json_job_id

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/motions",
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> MotionPage | Problem | None:
    if response.status_code == 200:
        response_200 = MotionPage.from_dict(response.json())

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[MotionPage | Problem]:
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
    label: None | str | Unset = UNSET,
    skeleton: None | str | Unset = UNSET,
    job_id: None | Unset | UUID = UNSET,
) -> Response[MotionPage | Problem]:
    """List motions

     The tenant's motions, oldest first, filtered by label, skeleton or importing job.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        label (None | str | Unset): only motions with this label
        skeleton (None | str | Unset): only motions with this skeleton fingerprint
        job_id (None | Unset | UUID): only motions imported by this job

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MotionPage | Problem]
    """

    kwargs = _get_kwargs(
        offset=offset,
        limit=limit,
        label=label,
        skeleton=skeleton,
        job_id=job_id,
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
    label: None | str | Unset = UNSET,
    skeleton: None | str | Unset = UNSET,
    job_id: None | Unset | UUID = UNSET,
) -> MotionPage | Problem | None:
    """List motions

     The tenant's motions, oldest first, filtered by label, skeleton or importing job.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        label (None | str | Unset): only motions with this label
        skeleton (None | str | Unset): only motions with this skeleton fingerprint
        job_id (None | Unset | UUID): only motions imported by this job

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MotionPage | Problem
    """

    return sync_detailed(
        client=client,
        offset=offset,
        limit=limit,
        label=label,
        skeleton=skeleton,
        job_id=job_id,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    label: None | str | Unset = UNSET,
    skeleton: None | str | Unset = UNSET,
    job_id: None | Unset | UUID = UNSET,
) -> Response[MotionPage | Problem]:
    """List motions

     The tenant's motions, oldest first, filtered by label, skeleton or importing job.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        label (None | str | Unset): only motions with this label
        skeleton (None | str | Unset): only motions with this skeleton fingerprint
        job_id (None | Unset | UUID): only motions imported by this job

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MotionPage | Problem]
    """

    kwargs = _get_kwargs(
        offset=offset,
        limit=limit,
        label=label,
        skeleton=skeleton,
        job_id=job_id,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    offset: int | Unset = 0,
    limit: int | Unset = 50,
    label: None | str | Unset = UNSET,
    skeleton: None | str | Unset = UNSET,
    job_id: None | Unset | UUID = UNSET,
) -> MotionPage | Problem | None:
    """List motions

     The tenant's motions, oldest first, filtered by label, skeleton or importing job.

    Args:
        offset (int | Unset): items to skip Default: 0.
        limit (int | Unset): items per page Default: 50.
        label (None | str | Unset): only motions with this label
        skeleton (None | str | Unset): only motions with this skeleton fingerprint
        job_id (None | Unset | UUID): only motions imported by this job

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MotionPage | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            offset=offset,
            limit=limit,
            label=label,
            skeleton=skeleton,
            job_id=job_id,
        )
    ).parsed
