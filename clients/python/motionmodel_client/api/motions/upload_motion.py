from http import HTTPStatus
from typing import Any, cast

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.motion_out import MotionOut
from ...models.problem import Problem
from ...models.upload_motion_body import UploadMotionBody
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: UploadMotionBody | Unset = UNSET,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/motions",
    }

    if not isinstance(body, Unset):
        _kwargs["files"] = body.to_multipart()

    headers["Content-Type"] = "multipart/form-data; boundary=+++"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Any | MotionOut | Problem | None:
    if response.status_code == 200:
        response_200 = cast(Any, None)
        return response_200

    if response.status_code == 201:
        response_201 = MotionOut.from_dict(response.json())

        return response_201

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Any | MotionOut | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadMotionBody | Unset = UNSET,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Any | MotionOut | Problem]:
    """Upload a motion clip

     Upload one BVH file (part `file`), or an ASF skeleton with its AMC motion (parts `asf` and
    `amc`). The clip is parsed and validated; a bad file gets a 422 naming the line and the
    reason, and nothing is stored. The same bytes uploaded again answer 200 with the motion
    already stored. With `Idempotency-Key`, a retried request gets the first one's response.
    `curl -H "Authorization: Bearer $KEY" -F file=@walk.bvh .../v1/motions`

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadMotionBody | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | MotionOut | Problem]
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
    body: UploadMotionBody | Unset = UNSET,
    idempotency_key: None | str | Unset = UNSET,
) -> Any | MotionOut | Problem | None:
    """Upload a motion clip

     Upload one BVH file (part `file`), or an ASF skeleton with its AMC motion (parts `asf` and
    `amc`). The clip is parsed and validated; a bad file gets a 422 naming the line and the
    reason, and nothing is stored. The same bytes uploaded again answer 200 with the motion
    already stored. With `Idempotency-Key`, a retried request gets the first one's response.
    `curl -H "Authorization: Bearer $KEY" -F file=@walk.bvh .../v1/motions`

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadMotionBody | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | MotionOut | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: UploadMotionBody | Unset = UNSET,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Any | MotionOut | Problem]:
    """Upload a motion clip

     Upload one BVH file (part `file`), or an ASF skeleton with its AMC motion (parts `asf` and
    `amc`). The clip is parsed and validated; a bad file gets a 422 naming the line and the
    reason, and nothing is stored. The same bytes uploaded again answer 200 with the motion
    already stored. With `Idempotency-Key`, a retried request gets the first one's response.
    `curl -H "Authorization: Bearer $KEY" -F file=@walk.bvh .../v1/motions`

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadMotionBody | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | MotionOut | Problem]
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
    body: UploadMotionBody | Unset = UNSET,
    idempotency_key: None | str | Unset = UNSET,
) -> Any | MotionOut | Problem | None:
    """Upload a motion clip

     Upload one BVH file (part `file`), or an ASF skeleton with its AMC motion (parts `asf` and
    `amc`). The clip is parsed and validated; a bad file gets a 422 naming the line and the
    reason, and nothing is stored. The same bytes uploaded again answer 200 with the motion
    already stored. With `Idempotency-Key`, a retried request gets the first one's response.
    `curl -H "Authorization: Bearer $KEY" -F file=@walk.bvh .../v1/motions`

    Args:
        idempotency_key (None | str | Unset): any printable ASCII token; a retry with the same key
            does not create twice
        body (UploadMotionBody | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | MotionOut | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
