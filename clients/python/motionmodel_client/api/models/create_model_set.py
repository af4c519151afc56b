from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.job_out import JobOut
from ...models.model_set_request import ModelSetRequest
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: ModelSetRequest,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/model-sets",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> JobOut | Problem | None:
    if response.status_code == 202:
        response_202 = JobOut.from_dict(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[JobOut | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: ModelSetRequest,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[JobOut | Problem]:
    """Train one model per action in one background job

     One job trains a model for each action (`labels`: the label is the action's name, or
    `actions`: each with its `label` or `motion_ids`). Poll `GET /v1/jobs/{id}` (the
    `Location` header): its stage names the action in training ("run: alignment"). If any
    action fails the job fails naming each one and why, and nothing is stored; otherwise its
    result holds `model_set_id` and the model id per action. Commands then take the set's id
    or name.

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (ModelSetRequest): Train one model per action in one job: ``labels`` (each both the
            action and the label of
            its clips) or ``actions`` (each action with its clips).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobOut | Problem]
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
    body: ModelSetRequest,
    idempotency_key: None | str | Unset = UNSET,
) -> JobOut | Problem | None:
    """Train one model per action in one background job

     One job trains a model for each action (`labels`: the label is the action's name, or
    `actions`: each with its `label` or `motion_ids`). Poll `GET /v1/jobs/{id}` (the
    `Location` header): its stage names the action in training ("run: alignment"). If any
    action fails the job fails naming each one and why, and nothing is stored; otherwise its
    result holds `model_set_id` and the model id per action. Commands then take the set's id
    or name.

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (ModelSetRequest): Train one model per action in one job: ``labels`` (each both the
            action and the label of
            its clips) or ``actions`` (each action with its clips).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobOut | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: ModelSetRequest,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[JobOut | Problem]:
    """Train one model per action in one background job

     One job trains a model for each action (`labels`: the label is the action's name, or
    `actions`: each with its `label` or `motion_ids`). Poll `GET /v1/jobs/{id}` (the
    `Location` header): its stage names the action in training ("run: alignment"). If any
    action fails the job fails naming each one and why, and nothing is stored; otherwise its
    result holds `model_set_id` and the model id per action. Commands then take the set's id
    or name.

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (ModelSetRequest): Train one model per action in one job: ``labels`` (each both the
            action and the label of
            its clips) or ``actions`` (each action with its clips).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobOut | Problem]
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
    body: ModelSetRequest,
    idempotency_key: None | str | Unset = UNSET,
) -> JobOut | Problem | None:
    """Train one model per action in one background job

     One job trains a model for each action (`labels`: the label is the action's name, or
    `actions`: each with its `label` or `motion_ids`). Poll `GET /v1/jobs/{id}` (the
    `Location` header): its stage names the action in training ("run: alignment"). If any
    action fails the job fails naming each one and why, and nothing is stored; otherwise its
    result holds `model_set_id` and the model id per action. Commands then take the set's id
    or name.

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (ModelSetRequest): Train one model per action in one job: ``labels`` (each both the
            action and the label of
            its clips) or ``actions`` (each action with its clips).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobOut | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
